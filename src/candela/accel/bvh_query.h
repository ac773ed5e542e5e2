// The nearest hit through the BVH with only what Embree's rtcIntersect1 reports: the distance,
// the barycentrics, the primitive (and its mesh or kind) and the geometric normal, not
// normalised — no position, unit normals, uv or derivatives. For renderers and tools that need
// no more than that (visibility with a distance, ambient occlusion, picking, the peer benchmark),
// so that they do not pay for Intersector::intersect's complete record.
//
// The hit is the one Intersector::intersect finds on the same BVH (the same traversal, then the
// planes), with the same t, primitive, mesh, shape and cost counters; for triangles ng is
// (v1 − v0) × (v2 − v0), which normalised is exactly intersect's Hit::ng, and (u, v) are the
// barycentrics of v1 and v2. Other shape kinds are completed as intersect completes them and
// report its unit ng (u, v: a Bézier patch's parameters, else 0).
#pragma once

#include <cstdint>

#include "candela/accel/intersector.h"

namespace candela::accel {

struct PrimitiveHit {
    float t = INFINITY;
    float u = 0, v = 0;
    Vec3f ng;                 // triangles: (v1 − v0) × (v2 − v0), not unit length
    uint32_t primitive = 0;   // as Hit::primitive (for meshes: the triangle within the mesh)
    int shape = -1;
    int mesh = -1;
    ShapeKind kind = ShapeKind::kTriangle;
    uint32_t nodes_visited = 0;  // as Hit's cost counters, filled on a miss too
    uint32_t prims_tested = 0;
};

// Bound once (per render or tile) to an intersector; valid() where that is a BVH tree —
// make_intersector(Kind::kBvh, …) over more than 64 primitives, or more than 8 that are not
// triangles, or any patch (smaller scenes are tested directly or by accel/small.h, not through a
// tree). Thread-safe like the intersector; plain calls, no allocation.
class PrimitiveQuery {
public:
    explicit PrimitiveQuery(const Intersector& accel);
    bool valid() const { return impl_ != nullptr; }
    // The nearest hit with t in (ray.t_min, ray.t_max), or false. Only where valid().
    bool intersect(const Ray& ray, PrimitiveHit* hit) const;

private:
    const void* impl_ = nullptr;  // the BVH intersector (bvh.cpp)
};

}  // namespace candela::accel
