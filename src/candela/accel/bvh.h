// The default acceleration structure: a wide bounding volume hierarchy, 8 children per node
// with AVX2 traversal where the processor has AVX2 and POPCNT (checked at run time: the project
// builds without -march), else 4 with SSE2 (the x86-64 baseline).
//
// Build: a binary tree by binned SAH (Wald, "On fast Construction of SAH-based Bounding Volume
// Hierarchies", 2007: 4 + n/20 bins, at most 32, on each of the three axes as Embree's object
// binning; leaf cost counted in blocks of four triangles — at W = 8 in passes of eight, 1.5
// blocks each — a node visit as two blocks), over contiguous primitive references, in parallel
// over subtrees and, for large nodes, in the binning too (oneTBB); then collapsed to W children
// per node by the SAH-optimal choice of each wide node's children and leaves (Ylitie, Karras &
// Laine, "Efficient Incoherent Ray Traversal on GPUs Through Compressed Wide BVHs", 2017, §4: a
// dynamic program over the binary tree, computed bottom-up within the parallel build, with the
// build's own node and leaf prices), the subtrees below the top levels in parallel.
// The tree's shape and layout depend only on the input and W, never on the thread count. Mixed
// primitive kinds share one tree: a leaf holds up to sixteen primitives, its triangles packed in
// up to four Triangle4 blocks (structure of arrays), the rest listed by id.
//
// Traversal (bvh_traverse.inc): W boxes at once, front to back (at W = 8 three or more hit
// children are ordered by counting, without branches; the 8-wide path needs AVX2 and POPCNT),
// prefetching the hit children (nearest-hit queries), robust far distances (Ize 2013); leaves
// test W triangles at once (one block at width 4, two consecutive blocks at width 8) with the
// watertight test (Woop et al. 2013). Both widths perform the same IEEE operations per box and
// triangle, so they find the same hits; where two surfaces meet at exactly the same t (a shared
// edge) the one reported may differ between widths, as between any two structures.
#pragma once

#include <cstdint>

namespace candela::accel::bvh {

// Node of the W-wide tree, structure of arrays: bounds[2·axis + (0 lo, 1 hi)][child].
// 128 bytes for W = 4, 256 for W = 8.
template <int W>
struct alignas(64) Node {
    float bounds[6][W];
    int32_t child[W];   // ≥ 0: inner node; < 0: leaf, first block ~child; kEmpty: unused slot
    uint32_t blocks[W]; // leaf children: their block count (for prefetching)
};
static_assert(sizeof(Node<4>) == 128 && sizeof(Node<8>) == 256);
constexpr int32_t kEmpty = INT32_MIN;

// A block of a leaf: up to four triangles as v[3·vertex + axis][lane] (unused lanes repeat lane
// 0), and the ids of the leaf's other primitives in the tree's id list. Exactly three cache
// lines, the counts in the first, so a block costs three line fetches, issued together (the
// traversal prefetches a leaf's first two blocks). A leaf is one or more consecutive blocks (up
// to kMaxLeaf primitives); the first carries the other primitives.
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
