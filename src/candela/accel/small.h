// An intersector for small scenes (internal to accel/): a few dozen triangles and a few other
// primitives, where a hierarchy costs more in traversal than it saves in tests (McGuire's Cornell
// box: 36 triangles and one quad). Every triangle is tested, 8 or 16 at a time, one pass for
// the nearest hit and an early-out pass for shadow rays; the other primitives and the planes
// follow as the brute intersector tests them. The hits are the brute intersector's bit for bit,
// ties included (see small.cpp).
#pragma once

#include <memory>

#include "candela/accel/intersector.h"

namespace candela::accel {

// Scenes of at most this many bounded primitives (and more than the direct intersector's 8), at
// most 8 of them not triangles (those are tested one by one) and no Bézier patches, take the
// small-scene intersector in make_intersector(kBvh), where the processor has AVX2.
constexpr size_t kSmallScenePrimitives = 64;

// Whether this processor runs the small-scene intersector (AVX2).
bool small_intersector_available();
// Eight triangles at a time (AVX2) or sixteen (AVX-512F); lanes 0 picks 16 where the processor
// has AVX-512F. The same hits either way. Throws candela::Error where the processor lacks what
// `lanes` needs. Reports Kind::kBrute (it is brute force, vectorised).
std::unique_ptr<Intersector> make_small_intersector(Geometry&& geometry, int lanes = 0);

}  // namespace candela::accel
