// The default acceleration structure: a 4-wide bounding volume hierarchy with SSE traversal.
//
// Build: a binary tree by binned SAH (Wald, "On fast Construction of SAH-based Bounding Volume
// Hierarchies", 2007: 32 bins on each of the three axes, leaf cost counted in blocks of four
// triangles as Embree does), in parallel over subtrees with oneTBB above a size threshold, then
// collapsed to four children per node by repeatedly opening the child of largest surface area
// (Dammertz et al., "Shallow Bounding Volume Hierarchies for Fast SIMD Ray Tracing of Incoherent
// Rays", 2008; Wald et al. 2008). The tree's shape depends only on the input, never on the
// thread count. Mixed primitive kinds share one tree: a leaf holds up to four primitives, its
// triangles packed in a Triangle4 block (structure of arrays), the rest listed by id.
//
// Traversal: one ray against the four child boxes at once (slab test with per-ray near/far plane
// selection, far distances scaled by 1 + 2γ₃ as in Ize, "Robust BVH Ray Traversal", JCGT 2013,
// and boxes padded outwards by a few ulps), children visited front to back from a small stack,
// popped entries culled against the best hit; occluded() stops at the first hit. Leaves test
// four triangles at once with the watertight test (Woop et al. 2013) in SSE, falling back to
// the scalar double-precision edge test when an edge function is exactly zero.
//
// Needs only SSE2 (the x86-64 baseline); CANDELA_NATIVE builds may let the compiler use more.
#pragma once

#include <cstdint>

namespace candela::accel::bvh {

// Node of the 4-wide tree, structure of arrays: bounds[2·axis + (0 lo, 1 hi)][child].
struct alignas(64) Node4 {
    float bounds[6][4];
    int32_t child[4];  // ≥ 0: inner node; < 0: leaf, first block ~child; kEmpty: unused slot
    uint32_t blocks[4];  // leaf children: their block count (for prefetching)
};
static_assert(sizeof(Node4) == 128);
constexpr int32_t kEmpty = INT32_MIN;

// A leaf: up to four triangles as v[3·vertex + axis][lane] (unused lanes repeat lane 0), and the
// ids of the leaf's other primitives in the tree's id list. Exactly three cache lines, the counts
// in the first, so a leaf costs three line fetches, issued together (the traversal prefetches).
// A leaf is one or more consecutive blocks (up to kMaxLeaf primitives); the first carries the
// other primitives.
struct alignas(64) Triangle4 {
    uint32_t prim[4];
    uint32_t tri_count;
    uint32_t other_first;
    uint32_t other_count;
    uint32_t more;  // 1: the leaf goes on in the next block
    float v[9][4];
    float pad2_[4];
};
static_assert(sizeof(Triangle4) == 192);

}  // namespace candela::accel::bvh
