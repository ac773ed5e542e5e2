// The factories behind make_intersector, one per structure (internal to accel/).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "candela/accel/intersector.h"

namespace candela::accel {

// Below this many primitives a tree only adds traversal to the tests it cannot avoid (Whitted's
// three-primitive scene: 13 % fewer instructions tested directly, the same image):
// make_intersector(kBvh) takes the direct intersector.
constexpr size_t kDirectPrimitives = 8;

std::unique_ptr<Intersector> make_brute_intersector(Geometry&& geometry);
// Brute force for a few primitives (make_intersector(kBvh) takes it for ≤ 8): the same hits as
// make_brute_intersector, lazy records for spheres (Intersector::intersect_surface).
std::unique_ptr<Intersector> make_direct_intersector(Geometry&& geometry);
std::unique_ptr<Intersector> make_bvh_intersector(Geometry&& geometry);
// The BVH at a given node width, 4 (SSE2) or 8 (AVX2 and POPCNT; throws candela::Error without
// them). The default picks 8 where the processor has both. For the tests, which check both widths.
std::unique_ptr<Intersector> make_bvh_intersector(Geometry&& geometry, int width);
bool bvh_avx2_available();
std::unique_ptr<Intersector> make_grid_intersector(Geometry&& geometry);
std::unique_ptr<Intersector> make_octree_intersector(Geometry&& geometry);
std::unique_ptr<Intersector> make_embree_intersector(Geometry&& geometry);  // throws without Embree
// `inner` with back faces of the shapes in `cull` (Geometry::cull_back_faces) made invisible: each
// query walks the ray past culled hits (culling.cpp). The traversal itself stays as it is.
std::unique_ptr<Intersector> make_culling_intersector(std::unique_ptr<Intersector> inner,
                                                      std::vector<uint8_t> cull);

}  // namespace candela::accel
