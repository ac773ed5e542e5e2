#include "candela/accel/bvh.h"

#include <immintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>


#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <new>
#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <vector>

#include "candela/accel/bvh_query.h"
#include "candela/accel/primitives.h"
#include "candela/accel/structures.h"
#include "candela/core/error.h"
#include "candela/core/huge_pages.h"

namespace candela::accel {

namespace {

using bvh::kEmpty;
using bvh::Triangle4;

constexpr int kBins = 32;                   // at most; small nodes use fewer (bin_count)
constexpr uint32_t kMaxLeaf = 16;            // primitives: up to four Triangle4 blocks
constexpr uint32_t kParallelBuild = 4096;   // subtrees above this size build in parallel
constexpr uint32_t kParallelBinning = 65536;
constexpr int kMaxSahDepth = 48;            // beyond: object median, which bounds the depth
// Relative to testing one Triangle4 block. Embree's choice is 1; 2 gives shallower trees with
// larger leaves (bunny: 5.1 instead of 5.6 nodes per incoherent ray, 13.6 instead of 6.7
// primitives, 12 % less memory), faster on incoherent and shadow rays, where a node visit is a
// dependent cache miss and a leaf's consecutive blocks are fetched together.
constexpr float kTraversalCost = 2.0f;
// At width 8 a leaf's triangles are tested eight at a time, two blocks per pass, so a leaf costs
// its passes, each kPassCost blocks' worth (an 8-lane pass costs more than a 4-lane one, less
// than two): larger leaves where they fill a pass. Measured against counting blocks (best of 10
// alternated runs, CPU Mrays/s): bunny shadow rays 6.32 -> 7.21, the 1M mesh's 5.53 -> 6.00,
// incoherent rays unchanged; 58.0 instead of 59.3 bytes per bunny triangle.
constexpr float kPassCost = 1.5f;

// A leaf of n triangles, relative to testing one Triangle4 block: its blocks (width 4) or its
// passes of two blocks (width 8).
float leaf_cost(uint32_t n, int width) {
    return width == 8 ? kPassCost * float((n + 7) / 8) : float((n + 3) / 4);
}

// --- memory ---------------------------------------------------------------------------------

// A fixed-capacity array of plain data for the build's large buffers and the tree itself. Large
// ones are asked to sit on transparent huge pages (Linux, madvise): a 1M-triangle build touches
// ~150 MB, and on 4 KiB pages the page faults alone cost as much as the binning (and a traversal
// misses the TLB on most nodes). Elements are not initialised.
template <typename T>
class LargeArray {
public:
    LargeArray() = default;
    explicit LargeArray(size_t capacity) { reserve(capacity); }
    LargeArray(const LargeArray&) = delete;
    LargeArray& operator=(const LargeArray&) = delete;
    ~LargeArray() { std::free(data_); }

    void reserve(size_t capacity) {
        std::free(data_);
        data_ = nullptr;
        size_ = 0;
        capacity_ = capacity;
        if (capacity == 0) return;
        static_assert(alignof(T) <= 64);
        data_ = static_cast<T*>(allocate_large(capacity * sizeof(T)));  // core/huge_pages.h
    }
    T* data() { return data_; }
    const T* data() const { return data_; }
    size_t size() const { return size_; }
    T& operator[](size_t i) { return data_[i]; }
    const T& operator[](size_t i) const { return data_[i]; }
    T& back() { return data_[size_ - 1]; }
    // Appends an uninitialised element (within the capacity).
    T& grow() {
        assert(size_ < capacity_);
        return data_[size_++];
    }
    void push_back(const T& x) { grow() = x; }
    // Sets the size (within the capacity); new elements are not initialised.
    void resize(size_t n) {
        assert(n <= capacity_);
        size_ = n;
    }

private:
    T* data_ = nullptr;
    size_t size_ = 0, capacity_ = 0;
};

// --- build ----------------------------------------------------------------------------------
//
// The build sorts primitive references (bounds + id, 32 bytes, contiguous) rather than an id list
// gathering into per-primitive arrays, so binning and partitioning stream through memory (as
// Embree's PrimRef). Boxes are SSE registers, lane 3 unused; centroids are kept doubled
// (lo + hi), which bins the same and saves a multiply. Everything a node needs for its children
// comes out of its two passes: their bounds from the binning pass (each bin keeps its primitives'
// bounds), their centroid bounds from the partition pass. Determinism: bins are merged with min,
// max and integer sums, exact in any order, and whether a node bins or partitions in parallel
// depends on its size only, never on the thread count.

struct alignas(32) PrimRef {
    float lo[3];
    uint32_t id;
    float hi[3];
    uint32_t pad;
};

struct Box4 {
    __m128 lo = _mm_set1_ps(INFINITY), hi = _mm_set1_ps(-INFINITY);
    void extend(__m128 l, __m128 h) {
        lo = _mm_min_ps(lo, l);
        hi = _mm_max_ps(hi, h);
    }
    void extend(const Box4& b) { extend(b.lo, b.hi); }
    Bounds3f bounds() const {
        alignas(16) float l[4], h[4];
        _mm_store_ps(l, lo);
        _mm_store_ps(h, hi);
        Bounds3f b;
        b.lo = {l[0], l[1], l[2]};
        b.hi = {h[0], h[1], h[2]};
        return b;
    }
};

// Half the surface area of a box known to be non-empty (dx·dy + dy·dz + dz·dx).
float half_area(const Box4& b) {
    const __m128 d = _mm_sub_ps(b.hi, b.lo);
    const __m128 r = _mm_shuffle_ps(d, d, _MM_SHUFFLE(3, 0, 2, 1));  // (dy, dz, dx, ·)
    alignas(16) float p[4];
    _mm_store_ps(p, _mm_mul_ps(d, r));
    return p[0] + p[1] + p[2];
}

// Plain data (no initialisers), so that a BinSet sets up only the bins it uses. A bin keeps its
// primitives' bounds and count only; the children's centroid bounds come out of the partition
// pass, which looks at every centroid anyway (half the min/max work of keeping them per bin).
struct Bin {
    __m128 lo, hi;
    uint32_t count;
    void clear() {
        lo = _mm_set1_ps(INFINITY);
        hi = _mm_set1_ps(-INFINITY);
        count = 0;
    }
    void add(__m128 l, __m128 h) {
        lo = _mm_min_ps(lo, l);
        hi = _mm_max_ps(hi, h);
        ++count;
    }
    void merge(const Bin& o) {
        lo = _mm_min_ps(lo, o.lo);
        hi = _mm_max_ps(hi, o.hi);
        count += o.count;
    }
};

// The bins of one node on the three axes; only the first `count` per axis are used (and
// initialised: a small node does not pay for 96 bins).
struct BinSet {
    int count;
    Bin bins[3][kBins];
    explicit BinSet(int n) : count(n) {
        for (int a = 0; a < 3; ++a)
            for (int i = 0; i < n; ++i) bins[a][i].clear();
    }
    BinSet(const BinSet& o) : count(o.count) {
        for (int a = 0; a < 3; ++a) std::copy(o.bins[a], o.bins[a] + count, bins[a]);
    }
    BinSet& operator=(const BinSet& o) {
        count = o.count;
        for (int a = 0; a < 3; ++a) std::copy(o.bins[a], o.bins[a] + count, bins[a]);
        return *this;
    }
    void merge(const BinSet& o) {
        for (int a = 0; a < 3; ++a)
            for (int i = 0; i < count; ++i) bins[a][i].merge(o.bins[a][i]);
    }
};

// Embree's choice (ObjectBinning): 4 + n/20 bins, at most kBins. Depends on n only.
int bin_count(uint32_t n) { return int(std::min<uint32_t>(kBins, 4 + n / 20)); }

// Maps doubled centroids to bins on the three axes at once (Wald 2007, eq. 1).
struct Binner {
    __m128 origin, scale, last;
    Binner(const Box4& cb, int bins) {
        alignas(16) float lo[4], hi[4], k[4] = {0, 0, 0, 0};
        _mm_store_ps(lo, cb.lo);
        _mm_store_ps(hi, cb.hi);
        for (int a = 0; a < 3; ++a) {
            const float ext = hi[a] - lo[a];
            k[a] = ext > 0 ? float(bins) * (1 - 1e-6f) / ext : 0;
        }
        origin = cb.lo;
        scale = _mm_load_ps(k);
        last = _mm_set1_ps(float(bins - 1));
    }
    // Lane a: the bin on axis a. max() before min() maps lane 3's NaN (if any) to 0.
    __m128i index(__m128 c2) const {
        __m128 f = _mm_mul_ps(_mm_sub_ps(c2, origin), scale);
        f = _mm_min_ps(_mm_max_ps(f, _mm_setzero_ps()), last);
        return _mm_cvttps_epi32(f);
    }
};

inline __m128 load_lo(const PrimRef& r) { return _mm_load_ps(r.lo); }
inline __m128 load_hi(const PrimRef& r) { return _mm_load_ps(r.hi); }
inline __m128 doubled_centroid(const PrimRef& r) { return _mm_add_ps(load_lo(r), load_hi(r)); }

// A triangle's reference: the bounds PrimitiveSet::bounds gives (Bounds3f::extend's std::min
// and std::max, as minps/maxps with the new vertex first), without its dispatch. The last vertex
// is read as the 16 bytes ending with it, so that no load runs past the triangle list.
inline void triangle_ref(const Vec3f* v, uint32_t id, PrimRef* out) {
    const float* f = &v[0].x;
    const __m128 v0 = _mm_loadu_ps(f), v1 = _mm_loadu_ps(f + 3);
    const __m128 t = _mm_loadu_ps(f + 5);  // v1.z, v2.x, v2.y, v2.z
    const __m128 v2 = _mm_shuffle_ps(t, t, _MM_SHUFFLE(0, 3, 2, 1));
    _mm_store_ps(out->lo, _mm_min_ps(v2, _mm_min_ps(v1, v0)));
    _mm_store_ps(out->hi, _mm_max_ps(v2, _mm_max_ps(v1, v0)));
    out->id = id;
    out->pad = 0;
}

// Plain data (the node array is allocated, not initialised), 32 bytes.
struct BinaryNode {
    static constexpr uint32_t kLeaf = 0x80000000u;
    float lo[3], hi[3];
    uint32_t a, b;  // inner: left, right child; leaf: first reference, count | kLeaf
    bool leaf() const { return b & kLeaf; }
    uint32_t left() const { return a; }
    uint32_t right() const { return b; }
    uint32_t first() const { return a; }
    uint32_t count() const { return b & ~kLeaf; }
};

Bounds3f node_bounds(const BinaryNode& n) {
    Bounds3f b;
    b.lo = {n.lo[0], n.lo[1], n.lo[2]};
    b.hi = {n.hi[0], n.hi[1], n.hi[2]};
    return b;
}

// The SAH-optimal collapse of the binary tree to W-wide nodes (Ylitie, Karras & Laine 2017,
// §4), computed bottom-up with the binary build. cost[j − 1]: the least SAH cost of the node's
// subtree spread over at most j child slots of a wide node (j = 1: one child, a leaf or a wide
// node of its own); pick[j − 1]: 0 where the node takes one slot itself, else the slots given to
// its left child (the rest go to the right one); wide: the left child's slots where the node is
// a wide node of its own. The node's primitives are refs [begin, begin + count); kAsLeaf in
// count: as one slot the node is a leaf (of all its primitives), not a wide node.
struct Collapse {
    static constexpr uint32_t kAsLeaf = 0x80000000u;
    float cost[8];
    uint8_t pick[8];
    uint32_t begin, count;
    uint8_t wide;
    bool as_leaf() const { return count & kAsLeaf; }
    uint32_t size() const { return count & ~kAsLeaf; }
};

struct Split {
    int axis = -1, bin = 0;
    float cost = INFINITY;
    Box4 b[2];  // left, right children's bounds
};

class Builder {
public:
    // width: the wide tree's, which prices the leaves (leaf_cost).
    Builder(const PrimitiveSet& prims, int width) : width_(width) {
        const std::vector<uint32_t>& live = prims.live();
        n_ = uint32_t(live.size());
        // The references and the binary nodes (at most 2n − 1, the first few touched) in one
        // allocation: fewer huge pages to clear than two (a bunny build touches 3 MB, three
        // huge pages apart, two together).
        static_assert(sizeof(BinaryNode) == sizeof(PrimRef));
        refs_.reserve(3 * size_t(n_) + 1);
        nodes_ = reinterpret_cast<BinaryNode*>(refs_.data() + n_);
        dp_.reserve(2 * size_t(n_));
        PrimRef* refs = refs_.data();
        tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n_, 4096),
                          [&](const tbb::blocked_range<uint32_t>& r) {
                              for (uint32_t i = r.begin(); i != r.end(); ++i) {
                                  const uint32_t id = live[i];
                                  if (prims.is_triangle(id)) {
                                      triangle_ref(prims.triangle(id), id, &refs[i]);
                                      continue;
                                  }
                                  const Bounds3f b = prims.bounds(id);
                                  refs[i] = {{b.lo.x, b.lo.y, b.lo.z}, id,
                                             {b.hi.x, b.hi.y, b.hi.z}, 0};
                              }
                          });
    }

    // Returns the root's index in nodes().
    uint32_t build() {
        Box4 b, cb;
        bounds_of(0, n_, &b, &cb);
        return build(0, n_, b, cb, 0);
    }

    const BinaryNode* nodes() const { return nodes_; }
    const Collapse* collapse() const { return dp_.data(); }
    const PrimRef* refs() const { return refs_.data(); }
    uint32_t leaf_count() const { return leaves_; }
    uint32_t node_count() const { return next_; }
    uint32_t block_count() const { return blocks_; }  // an upper bound

private:
    void bounds_of(uint32_t begin, uint32_t end, Box4* b, Box4* cb) const {
        struct Acc {
            Box4 b, cb;
        };
        auto body = [this](const tbb::blocked_range<uint32_t>& r, Acc s) {
            for (uint32_t i = r.begin(); i != r.end(); ++i) {
                const PrimRef& p = refs_[i];
                s.b.extend(load_lo(p), load_hi(p));
                const __m128 c = doubled_centroid(p);
                s.cb.extend(c, c);
            }
            return s;
        };
        Acc acc = end - begin < kParallelBinning
                      ? body(tbb::blocked_range<uint32_t>(begin, end), Acc{})
                      : tbb::parallel_reduce(tbb::blocked_range<uint32_t>(begin, end, 16384),
                                             Acc{}, body, [](Acc x, const Acc& y) {
                                                 x.b.extend(y.b);
                                                 x.cb.extend(y.cb);
                                                 return x;
                                             });
        *b = acc.b;
        *cb = acc.cb;
    }

    void bin(uint32_t begin, uint32_t end, const Binner& binner, BinSet* out) const {
        auto body = [&](const tbb::blocked_range<uint32_t>& r, BinSet& s) {
            for (uint32_t i = r.begin(); i != r.end(); ++i) {
                const PrimRef& p = refs_[i];
                const __m128 lo = load_lo(p), hi = load_hi(p), c = _mm_add_ps(lo, hi);
                alignas(16) int32_t k[4];
                _mm_store_si128(reinterpret_cast<__m128i*>(k), binner.index(c));
                s.bins[0][k[0]].add(lo, hi);
                s.bins[1][k[1]].add(lo, hi);
                s.bins[2][k[2]].add(lo, hi);
            }
        };
        if (end - begin < kParallelBinning) {
            body(tbb::blocked_range<uint32_t>(begin, end), *out);
            return;
        }
        *out = tbb::parallel_reduce(
            tbb::blocked_range<uint32_t>(begin, end, 16384), BinSet(out->count),
            [&](const tbb::blocked_range<uint32_t>& r, BinSet s) {
                body(r, s);
                return s;
            },
            [](BinSet a, const BinSet& b) {
                a.merge(b);
                return a;
            });
    }

    // The binned SAH split of [begin, end) (axis −1: none, all centroids coincide). Apart from
    // build() so that the bins do not sit in the recursion's stack frames.
    __attribute__((noinline)) Split find_split(uint32_t begin, uint32_t end,
                                               const Box4& cb) const {
        const int nb = bin_count(end - begin);
        const Binner binner(cb, nb);
        BinSet bins(nb);
        bin(begin, end, binner, &bins);
        const Bounds3f cbb = cb.bounds();
        Split best;
        for (int a = 0; a < 3; ++a) {
            if (!(cbb.hi[a] - cbb.lo[a] > 0)) continue;
            const Bin* row = bins.bins[a];
            float right_area[kBins];
            uint32_t right_count[kBins];
            Box4 acc;
            uint32_t cnt = 0;
            for (int i = nb - 1; i > 0; --i) {
                acc.extend(row[i].lo, row[i].hi);
                cnt += row[i].count;
                right_area[i] = half_area(acc);
                right_count[i] = cnt;
            }
            acc = Box4{};
            cnt = 0;
            for (int i = 1; i < nb; ++i) {
                acc.extend(row[i - 1].lo, row[i - 1].hi);
                cnt += row[i - 1].count;
                if (cnt == 0 || right_count[i] == 0) continue;
                const float cost =
                    half_area(acc) * leaf_cost(cnt, width_) +
                    right_area[i] * leaf_cost(right_count[i], width_);
                if (cost < best.cost) {
                    best.cost = cost;
                    best.axis = a;
                    best.bin = i;
                }
            }
        }
        if (best.axis >= 0) {
            for (int i = 0; i < nb; ++i) {
                const Bin& bn = bins.bins[best.axis][i];
                best.b[i < best.bin ? 0 : 1].extend(bn.lo, bn.hi);
            }
        }
        return best;
    }

    // Moves the references whose bin on `axis` is below `split` to the front and returns the
    // middle; *cb_l, *cb_r: the (doubled) centroid bounds of the two sides. Each reference is
    // classified once: a left one stays, a right one is swapped with the last unclassified one.
    uint32_t partition(uint32_t begin, uint32_t end, const Binner& binner, int axis, int split,
                       Box4* cb_l, Box4* cb_r) {
        PrimRef* refs = refs_.data();
        uint32_t l = begin, r = end;
        Box4 left, right;
        // The bin test on one axis in scalar code: bin < split exactly when !(f >= split) for
        // f = (c − origin)·scale, the same IEEE operations as Binner::index's lane (clamping and
        // truncation do not move f across an integer split; a NaN f bins to 0, left, in both).
        // It decides sooner than extracting the lane from the vector, which matters here: the
        // branch is unpredictable, and a misprediction costs the whole chain of the decision.
        alignas(16) float origin[4], scale[4];
        _mm_store_ps(origin, binner.origin);
        _mm_store_ps(scale, binner.scale);
        const float o = origin[axis], k = scale[axis], s = float(split);
        while (l < r) {
            const PrimRef& p = refs[l];
            const __m128 c = doubled_centroid(p);
            if (!((p.lo[axis] + p.hi[axis] - o) * k >= s)) {
                left.extend(c, c);
                ++l;
            } else {
                right.extend(c, c);
                std::swap(refs[l], refs[--r]);
            }
        }
        *cb_l = left;
        *cb_r = right;
        return l;
    }

    uint32_t make_leaf(uint32_t index, uint32_t begin, uint32_t end, float area) {
        BinaryNode& node = nodes_[index];
        node.a = begin;
        node.b = (end - begin) | BinaryNode::kLeaf;
        Collapse& c = dp_[index];
        const float cost = area * leaf_cost(end - begin, width_);
        for (int j = 0; j < 8; ++j) {
            c.cost[j] = cost;
            c.pick[j] = 0;
        }
        c.begin = begin;
        c.count = (end - begin) | Collapse::kAsLeaf;
        c.wide = 0;
        leaves_.fetch_add(1, std::memory_order_relaxed);
        blocks_.fetch_add((end - begin + 3) / 4, std::memory_order_relaxed);
        return index;
    }

    uint32_t build(uint32_t begin, uint32_t end, const Box4& b, const Box4& cb, int depth) {
        const uint32_t index = next_.fetch_add(1, std::memory_order_relaxed);
        const Bounds3f bb = b.bounds();
        for (int a = 0; a < 3; ++a) {
            nodes_[index].lo[a] = bb.lo[a];
            nodes_[index].hi[a] = bb.hi[a];
        }
        const uint32_t n = end - begin;
        // One block: a leaf costs at most kPassCost·A < kTraversalCost·A + any split's cost.
        const float area = half_area(b);
        if (n <= 4) return make_leaf(index, begin, end, area);

        Split split;
        if (depth < kMaxSahDepth) split = find_split(begin, end, cb);
        if (n <= kMaxLeaf &&
            (split.axis < 0 || leaf_cost(n, width_) * area <= kTraversalCost * area + split.cost))
            return make_leaf(index, begin, end, area);

        uint32_t mid;
        Box4 cb_l, cb_r, b_l, b_r;
        if (split.axis >= 0) {
            mid = partition(begin, end, Binner(cb, bin_count(n)), split.axis, split.bin, &cb_l,
                            &cb_r);
            b_l = split.b[0];
            b_r = split.b[1];
        } else {
            // Object median along the widest centroid axis, ties by id (every centroid may
            // coincide, or the depth limit was reached).
            const Vec3f d = cb.bounds().diagonal();
            const int a = d.x > d.y ? (d.x > d.z ? 0 : 2) : (d.y > d.z ? 1 : 2);
            mid = begin + n / 2;
            std::nth_element(refs_.data() + begin, refs_.data() + mid, refs_.data() + end,
                             [a](const PrimRef& x, const PrimRef& y) {
                                 const float cx = x.lo[a] + x.hi[a], cy = y.lo[a] + y.hi[a];
                                 return cx < cy || (cx == cy && x.id < y.id);
                             });
            bounds_of(begin, mid, &b_l, &cb_l);
            bounds_of(mid, end, &b_r, &cb_r);
        }

        uint32_t left = 0, right = 0;
        if (n > kParallelBuild) {
            tbb::parallel_invoke([&] { left = build(begin, mid, b_l, cb_l, depth + 1); },
                                 [&] { right = build(mid, end, b_r, cb_r, depth + 1); });
        } else {
            left = build(begin, mid, b_l, cb_l, depth + 1);
            right = build(mid, end, b_r, cb_r, depth + 1);
        }
        nodes_[index].a = left;
        nodes_[index].b = right;
        plan(index, left, right, begin, n, area);
        return index;
    }

    // The node's Collapse from its children's.
    void plan(uint32_t index, uint32_t left, uint32_t right, uint32_t begin, uint32_t n,
              float area) {
        const Collapse &l = dp_[left], &r = dp_[right];
        const int w = width_;
        float split[9];
        uint8_t k_of[9];
        for (int j = 2; j <= w; ++j) {
            split[j] = INFINITY;
            k_of[j] = 1;
            for (int k = 1; k < j; ++k) {
                const float c = l.cost[k - 1] + r.cost[j - k - 1];
                if (c < split[j]) {
                    split[j] = c;
                    k_of[j] = uint8_t(k);
                }
            }
        }
        Collapse& c = dp_[index];
        const float as_node = kTraversalCost * area + split[w];
        const float as_leaf = n <= kMaxLeaf ? leaf_cost(n, w) * area : INFINITY;
        const float one = std::min(as_leaf, as_node);
        c.cost[0] = one;
        c.pick[0] = 0;
        for (int j = 2; j <= 8; ++j) {
            if (j > w || one <= split[j]) {
                c.cost[j - 1] = one;
                c.pick[j - 1] = 0;
            } else {
                c.cost[j - 1] = split[j];
                c.pick[j - 1] = k_of[j];
            }
        }
        c.begin = begin;
        c.count = n | (as_leaf <= as_node ? Collapse::kAsLeaf : 0);
        c.wide = k_of[w];
    }

    uint32_t n_ = 0;
    LargeArray<PrimRef> refs_;  // n references, then the nodes; indexed directly
    BinaryNode* nodes_ = nullptr;
    LargeArray<Collapse> dp_;  // by node index
    std::atomic<uint32_t> next_{0}, leaves_{0}, blocks_{0};
    int width_;
};

// Pads a box outwards by a few ulps so that rays grazing a face still enter it.
void padded(const Bounds3f& b, Vec3f* lo, Vec3f* hi) {
    for (int a = 0; a < 3; ++a) {
        (*lo)[a] = b.lo[a] - std::fabs(b.lo[a]) * 4e-7f - 1e-30f;
        (*hi)[a] = b.hi[a] + std::fabs(b.hi[a]) * 4e-7f + 1e-30f;
    }
}

// --- traversal ------------------------------------------------------------------------------

// What a traversal reads: the tree of one width.
template <int W>
struct TreeView {
    const bvh::Node<W>* nodes;
    const Triangle4* blocks;
    const uint32_t* others;
    const PrimitiveSet* prims;
    int32_t root;
};

namespace w4 {
#define CANDELA_BVH_WIDTH 4
#include "candela/accel/bvh_traverse.inc"
#undef CANDELA_BVH_WIDTH
}  // namespace w4

// The 8-wide traversal is compiled for AVX2 and POPCNT whatever the build flags, and only called
// where the processor has both (default_width).
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,popcnt"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,popcnt")
#endif
namespace w8 {
#define CANDELA_BVH_WIDTH 8
#include "candela/accel/bvh_traverse.inc"
#undef CANDELA_BVH_WIDTH
}  // namespace w8
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

int default_width() {
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt") ? 8 : 4;
}

class BvhIntersector final : public PrimitiveSetIntersector<BvhIntersector, Kind::kBvh> {
    friend PrimitiveSetIntersector;

public:
    BvhIntersector(Geometry&& g, int width)
        : PrimitiveSetIntersector(std::move(g)), width_(width == 8 ? 8 : 4) {
        auto start = std::chrono::steady_clock::now();
        if (!prims_.live().empty()) {
            Builder builder(prims_, width_);
            uint32_t root = builder.build();
            binary_ = builder.nodes();
            plan_ = builder.collapse();
            refs_in_ = builder.refs();
            // Upper bounds (each wide node takes at least one binary inner node), so that the
            // arrays never move; the untouched rest of a reservation costs no memory.
            const size_t max_nodes = builder.node_count() - builder.leaf_count() + 1;
            blocks_.reserve(builder.block_count());
            if (width_ == 8) {
                nodes8_.reserve(max_nodes);
                root_ = collapse_tree(root, &nodes8_);
            } else {
                nodes4_.reserve(max_nodes);
                root_ = collapse_tree(root, &nodes4_);
            }
            binary_ = nullptr;
            plan_ = nullptr;
            refs_in_ = nullptr;
        }
        others_.shrink_to_fit();
        stats_.build_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        stats_.nodes = nodes4_.size() + nodes8_.size();
        stats_.leaves = leaves_;
        stats_.primitives = prims_.live().size();
        stats_.memory_bytes = nodes4_.size() * sizeof(bvh::Node<4>) +
                              nodes8_.size() * sizeof(bvh::Node<8>) +
                              blocks_.size() * sizeof(Triangle4) + others_.size() * 4;
    }

    // PrimitiveQuery::intersect: intersect's traversal and plane test, then only the fields
    // rtcIntersect1 reports.
    bool intersect_primitive(const Ray& ray, PrimitiveHit* hit) const {
        PrimHit best;
        best.t = ray.t_max;
        uint32_t nodes = 0, tested = 0;
        traverse<false>(ray, &best, &nodes, &tested);
        if (prims_.has_planes()) prims_.intersect_planes(ray, ray.t_min, &best);
        hit->nodes_visited = nodes;
        hit->prims_tested = tested;
        if (best.prim == ~0u) return false;
        const uint32_t p = best.prim;
        hit->t = best.t;
        if (!prims_.is_triangle(p)) {
            Hit full;
            prims_.finalize(ray, best, &full);
            hit->u = full.kind == ShapeKind::kBezier ? best.u : 0;
            hit->v = full.kind == ShapeKind::kBezier ? best.v : 0;
            hit->ng = full.ng;
            hit->primitive = full.primitive;
            hit->shape = full.shape;
            hit->mesh = full.mesh;
            hit->kind = full.kind;
            return true;
        }
        // The mesh: the last whose first triangle id is at most p (as PrimitiveSet::finalize).
        const std::vector<TriangleMesh>& meshes = prims_.geometry().meshes;
        size_t lo = 0, hi = meshes.size();
        while (hi - lo > 1) {
            const size_t mid = (lo + hi) / 2;
            if (prims_.mesh_first(mid) <= p) lo = mid;
            else hi = mid;
        }
        Vec3f v[3];
        if (best.soa) {
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) v[k][a] = best.soa[4 * (3 * k + a) + best.lane];
        } else {
            for (int k = 0; k < 3; ++k) v[k] = prims_.triangle(p)[k];
        }
        hit->u = best.u;
        hit->v = best.v;
        hit->ng = cross(v[1] - v[0], v[2] - v[0]);
        hit->primitive = p - prims_.mesh_first(lo);
        hit->shape = meshes[lo].shape;
        hit->mesh = int(lo);
        hit->kind = ShapeKind::kTriangle;
        return true;
    }

private:
    template <bool kAny>
    bool traverse(const Ray& ray, PrimHit* best, uint32_t* nodes_visited,
                  uint32_t* prims_tested) const {
        if (width_ == 8)
            return w8::traverse<kAny>(TreeView<8>{nodes8_.data(), blocks_.data(), others_.data(),
                                                  &prims_, root_},
                                      ray, best, nodes_visited, prims_tested);
        return w4::traverse<kAny>(
            TreeView<4>{nodes4_.data(), blocks_.data(), others_.data(), &prims_, root_}, ray,
            best, nodes_visited, prims_tested);
    }

    // Where a collapse writes next: wide node, block and other-primitive slots, and the leaves
    // made so far.
    struct Cursor {
        uint32_t node = 0, block = 0, other = 0, leaves = 0;
    };
    // A subtree the top of the tree leaves to be collapsed in parallel: the binary node, and the
    // wide node and slot that will point at it.
    struct Task {
        uint32_t binary;
        int32_t parent;
        int slot;
        Cursor first, end;  // its ranges in the output arrays
    };
    // Wide nodes at this depth hand their inner children to tasks: up to W² subtrees, enough to
    // balance two threads or a few more, decided by the tree alone (not the thread count).
    static constexpr int kTaskDepth = 1;

    // A binary leaf as consecutive blocks of four triangles (the last one padded by repeating
    // its first lane), the other primitives listed from the first block, written at the cursor
    // (kWrite; otherwise only counted). Returns ~first block and sets *block_count.
    template <bool kWrite>
    int32_t make_leaf(const BinaryNode& leaf, Cursor* at, uint32_t* block_count) {
        ++at->leaves;
        const uint32_t first = at->block, other_first = at->other;
        uint32_t tris = 0;
        Triangle4* b = kWrite ? &blocks_[first] : nullptr;
        for (uint32_t i = 0; i < leaf.count(); ++i) {
            const uint32_t id = refs_in_[leaf.first() + i].id;
            if (!prims_.is_triangle(id)) {
                if (kWrite) others_[at->other] = id;
                ++at->other;
                continue;
            }
            if (kWrite) {
                const uint32_t l = tris % 4;
                if (l == 0) {
                    b = &blocks_[first + tris / 4];
                    std::memset(b, 0, sizeof *b);
                    b->more = 1;
                }
                const Vec3f* v = prims_.triangle(id);
                for (int k = 0; k < 3; ++k)
                    for (int a = 0; a < 3; ++a) b->v[3 * k + a][l] = v[k][a];
                b->prim[l] = id;
                b->tri_count = l + 1;
            }
            ++tris;
        }
        const uint32_t count = std::max<uint32_t>(1, (tris + 3) / 4);
        if (kWrite) {
            if (tris == 0) std::memset(&blocks_[first], 0, sizeof(Triangle4));
            // Pad the last block's unused lanes with its first triangle.
            Triangle4& last = blocks_[first + count - 1];
            for (uint32_t l = last.tri_count; l < 4 && last.tri_count > 0; ++l) {
                for (int r = 0; r < 9; ++r) last.v[r][l] = last.v[r][0];
                last.prim[l] = last.prim[0];
            }
            last.more = 0;
            blocks_[first].other_first = other_first;
            blocks_[first].other_count = at->other - other_first;
        }
        at->block += count;
        *block_count = count;
        return ~int32_t(first);
    }

    // The binary node's primitives as one leaf.
    BinaryNode leaf_of(uint32_t index) const {
        BinaryNode leaf = binary_[index];
        leaf.a = plan_[index].begin;
        leaf.b = plan_[index].size() | BinaryNode::kLeaf;
        return leaf;
    }

    // Collapses the binary subtree at `index` into W-wide nodes written at the cursor, in
    // depth-first order (kWrite; otherwise counts what it would write). With `tasks`, inner
    // children of nodes at kTaskDepth are left to tasks (their slots are filled later).
    template <int W, bool kWrite>
    int32_t collapse(uint32_t index, LargeArray<bvh::Node<W>>* nodes, Cursor* at, int depth,
                     std::vector<Task>* tasks) {
        const BinaryNode* bin = binary_;
        const Collapse* plan = plan_;
        if (bin[index].leaf() || plan[index].as_leaf()) {
            uint32_t blocks;
            return make_leaf<kWrite>(leaf_of(index), at, &blocks);
        }
        // The children the plan chose: the binary nodes that take one slot each.
        uint32_t kids[W];
        int k = 0;
        struct Item {
            uint32_t node, slots;
        };
        Item stack[2 * W];
        int top = 0;
        stack[top++] = {bin[index].right(), uint32_t(W - plan[index].wide)};
        stack[top++] = {bin[index].left(), plan[index].wide};
        while (top > 0) {
            const Item it = stack[--top];
            const uint32_t pk = bin[it.node].leaf() ? 0 : plan[it.node].pick[it.slots - 1];
            if (pk == 0) {
                kids[k++] = it.node;
                continue;
            }
            stack[top++] = {bin[it.node].right(), it.slots - pk};
            stack[top++] = {bin[it.node].left(), pk};
        }
        const int32_t me = int32_t(at->node++);
        for (int i = 0; i < W; ++i) {
            if (i >= k) {
                if (kWrite) {
                    bvh::Node<W>& n = (*nodes)[me];
                    for (int a = 0; a < 3; ++a) {
                        n.bounds[2 * a][i] = INFINITY;
                        n.bounds[2 * a + 1][i] = -INFINITY;
                    }
                    n.child[i] = kEmpty;
                    n.blocks[i] = 0;
                }
                continue;
            }
            uint32_t blocks = 0;
            int32_t c = 0;
            if (bin[kids[i]].leaf() || plan[kids[i]].as_leaf())
                c = make_leaf<kWrite>(leaf_of(kids[i]), at, &blocks);
            else if (tasks && depth == kTaskDepth) tasks->push_back({kids[i], me, i, {}, {}});
            else c = collapse<W, kWrite>(kids[i], nodes, at, depth + 1, tasks);
            if (kWrite) {
                bvh::Node<W>& n = (*nodes)[me];
                Vec3f lo, hi;
                padded(node_bounds(bin[kids[i]]), &lo, &hi);
                for (int a = 0; a < 3; ++a) {
                    n.bounds[2 * a][i] = lo[a];
                    n.bounds[2 * a + 1][i] = hi[a];
                }
                n.child[i] = c;
                n.blocks[i] = blocks;
            }
        }
        return me;
    }

    // The whole collapse: the top kTaskDepth + 1 levels on this thread, then the subtrees below
    // in parallel — each first counted, so that every one writes to ranges fixed by the counts
    // of those before it (the same layout for any thread count).
    template <int W>
    int32_t collapse_tree(uint32_t root, LargeArray<bvh::Node<W>>* nodes) {
        // An upper bound, shrunk below: the live primitives that are not triangles (ids are
        // ascending, triangles first), none for a mesh.
        const std::vector<uint32_t>& live = prims_.live();
        others_.resize(size_t(live.end() - std::lower_bound(live.begin(), live.end(),
                                                            prims_.triangle_count())));
        std::vector<Task> tasks;
        Cursor at;
        const int32_t top = collapse<W, true>(root, nodes, &at, 0, &tasks);
        tbb::parallel_for(size_t(0), tasks.size(), [&](size_t t) {
            collapse<W, false>(tasks[t].binary, nodes, &tasks[t].end, 0, nullptr);
        });
        for (Task& t : tasks) {
            const Cursor count = t.end;
            t.first = at;
            at.node += count.node;
            at.block += count.block;
            at.other += count.other;
            at.leaves += count.leaves;
        }
        nodes->resize(at.node);
        blocks_.resize(at.block);
        tbb::parallel_for(size_t(0), tasks.size(), [&](size_t t) {
            Cursor c = tasks[t].first;
            const int32_t sub = collapse<W, true>(tasks[t].binary, nodes, &c, 0, nullptr);
            (*nodes)[tasks[t].parent].child[tasks[t].slot] = sub;
        });
        others_.resize(at.other);
        leaves_ = at.leaves;
        return top;
    }

    int width_;
    LargeArray<bvh::Node<4>> nodes4_;  // the tree, one of the two by width_
    LargeArray<bvh::Node<8>> nodes8_;
    LargeArray<Triangle4> blocks_;
    std::vector<uint32_t> others_;
    int32_t root_ = kEmpty;
    uint32_t leaves_ = 0;
    const BinaryNode* binary_ = nullptr;  // during the build only
    const Collapse* plan_ = nullptr;
    const PrimRef* refs_in_ = nullptr;
};

}  // namespace

std::unique_ptr<Intersector> make_bvh_intersector(Geometry&& geometry) {
    return std::make_unique<BvhIntersector>(std::move(geometry), default_width());
}

std::unique_ptr<Intersector> make_bvh_intersector(Geometry&& geometry, int width) {
    if (width == 8 && !bvh_avx2_available())
        throw Error("an 8-wide BVH needs a processor with AVX2 and POPCNT");
    if (width != 4 && width != 8) throw Error("a BVH is 4 or 8 wide");
    return std::make_unique<BvhIntersector>(std::move(geometry), width);
}

bool bvh_avx2_available() { return default_width() == 8; }

PrimitiveQuery::PrimitiveQuery(const Intersector& accel)
    : impl_(dynamic_cast<const BvhIntersector*>(&accel)) {}

bool PrimitiveQuery::intersect(const Ray& ray, PrimitiveHit* hit) const {
    return static_cast<const BvhIntersector*>(impl_)->intersect_primitive(ray, hit);
}

}  // namespace candela::accel
