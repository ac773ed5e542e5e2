#include "candela/accel/bvh.h"

#include <emmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <vector>

#include "candela/accel/primitives.h"
#include "candela/accel/structures.h"

namespace candela::accel {

namespace {

using bvh::kEmpty;
using bvh::Node4;
using bvh::Triangle4;

constexpr int kBins = 32;                   // at most; small nodes use fewer (bin_count)
constexpr uint32_t kMaxLeaf = 8;             // primitives: up to two Triangle4 blocks
constexpr uint32_t kParallelBuild = 4096;   // subtrees above this size build in parallel
constexpr uint32_t kParallelBinning = 65536;
constexpr int kMaxSahDepth = 48;            // beyond: object median, which bounds the depth
constexpr float kTraversalCost = 1.0f;      // relative to one Triangle4 block (Embree's choice)
constexpr int kStackSize = 256;

float half_area(const Bounds3f& b) {
    if (b.empty()) return 0;
    Vec3f d = b.diagonal();
    return d.x * d.y + d.y * d.z + d.z * d.x;
}

float blocks(uint32_t n) { return float((n + 3) / 4); }

// --- build ----------------------------------------------------------------------------------
//
// The build sorts primitive references (bounds + id, 32 bytes, contiguous) rather than an id list
// gathering into per-primitive arrays, so binning and partitioning stream through memory (as
// Embree's PrimRef). Boxes are SSE registers, lane 3 unused; centroids are kept doubled
// (lo + hi), which bins the same and saves a multiply. Everything a node needs for its children —
// their bounds and centroid bounds — comes out of the binning pass (each bin keeps both), so a
// node costs one binning pass and one partition pass. Determinism: bins are merged with min, max
// and integer sums, exact in any order, and whether a node bins or partitions in parallel depends
// on its size only, never on the thread count.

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

// Plain data (no initialisers), so that a BinSet sets up only the bins it uses.
struct Bin {
    __m128 lo, hi, clo, chi;  // primitive bounds, doubled-centroid bounds
    uint32_t count;
    void clear() {
        lo = clo = _mm_set1_ps(INFINITY);
        hi = chi = _mm_set1_ps(-INFINITY);
        count = 0;
    }
    void add(__m128 l, __m128 h, __m128 c) {
        lo = _mm_min_ps(lo, l);
        hi = _mm_max_ps(hi, h);
        clo = _mm_min_ps(clo, c);
        chi = _mm_max_ps(chi, c);
        ++count;
    }
    void merge(const Bin& o) {
        lo = _mm_min_ps(lo, o.lo);
        hi = _mm_max_ps(hi, o.hi);
        clo = _mm_min_ps(clo, o.clo);
        chi = _mm_max_ps(chi, o.chi);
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

inline int lane(__m128i v, int a) {
    alignas(16) int32_t x[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(x), v);
    return x[a];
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

struct Split {
    int axis = -1, bin = 0;
    float cost = INFINITY;
    Box4 b[2], cb[2];  // left, right children
};

class Builder {
public:
    explicit Builder(const PrimitiveSet& prims) {
        const std::vector<uint32_t>& live = prims.live();
        n_ = uint32_t(live.size());
        refs_.reset(new PrimRef[n_]);
        nodes_.reset(new BinaryNode[2 * size_t(n_) + 1]);
        PrimRef* refs = refs_.get();
        tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n_, 4096),
                          [&](const tbb::blocked_range<uint32_t>& r) {
                              for (uint32_t i = r.begin(); i != r.end(); ++i) {
                                  const Bounds3f b = prims.bounds(live[i]);
                                  refs[i] = {{b.lo.x, b.lo.y, b.lo.z}, live[i],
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

    const BinaryNode* nodes() const { return nodes_.get(); }
    const PrimRef* refs() const { return refs_.get(); }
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
                s.bins[0][k[0]].add(lo, hi, c);
                s.bins[1][k[1]].add(lo, hi, c);
                s.bins[2][k[2]].add(lo, hi, c);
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
                    half_area(acc) * blocks(cnt) + right_area[i] * blocks(right_count[i]);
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
                const int side = i < best.bin ? 0 : 1;
                best.b[side].extend(bn.lo, bn.hi);
                best.cb[side].extend(bn.clo, bn.chi);
            }
        }
        return best;
    }

    // Moves the references whose bin on `axis` is below `split` to the front; returns the middle.
    uint32_t partition(uint32_t begin, uint32_t end, const Binner& binner, int axis, int split) {
        PrimRef* refs = refs_.get();
        return uint32_t(std::partition(refs + begin, refs + end,
                                       [&](const PrimRef& p) {
                                           return lane(binner.index(doubled_centroid(p)), axis) <
                                                  split;
                                       }) -
                        refs);
    }

    uint32_t make_leaf(uint32_t index, uint32_t begin, uint32_t end) {
        BinaryNode& node = nodes_[index];
        node.a = begin;
        node.b = (end - begin) | BinaryNode::kLeaf;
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
        if (n <= 1) return make_leaf(index, begin, end);

        Split split;
        if (depth < kMaxSahDepth) split = find_split(begin, end, cb);
        const float area = half_area(b);
        if (n <= kMaxLeaf &&
            (split.axis < 0 || blocks(n) * area <= kTraversalCost * area + split.cost))
            return make_leaf(index, begin, end);

        uint32_t mid;
        Box4 cb_l, cb_r, b_l, b_r;
        if (split.axis >= 0) {
            mid = partition(begin, end, Binner(cb, bin_count(n)), split.axis, split.bin);
            b_l = split.b[0];
            b_r = split.b[1];
            cb_l = split.cb[0];
            cb_r = split.cb[1];
        } else {
            // Object median along the widest centroid axis, ties by id (every centroid may
            // coincide, or the depth limit was reached).
            const Vec3f d = cb.bounds().diagonal();
            const int a = d.x > d.y ? (d.x > d.z ? 0 : 2) : (d.y > d.z ? 1 : 2);
            mid = begin + n / 2;
            std::nth_element(refs_.get() + begin, refs_.get() + mid, refs_.get() + end,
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
        return index;
    }

    uint32_t n_ = 0;
    std::unique_ptr<PrimRef[]> refs_;
    std::unique_ptr<BinaryNode[]> nodes_;
    std::atomic<uint32_t> next_{0}, leaves_{0}, blocks_{0};
};

// Pads a box outwards by a few ulps so that rays grazing a face still enter it.
void padded(const Bounds3f& b, Vec3f* lo, Vec3f* hi) {
    for (int a = 0; a < 3; ++a) {
        (*lo)[a] = b.lo[a] - std::fabs(b.lo[a]) * 4e-7f - 1e-30f;
        (*hi)[a] = b.hi[a] + std::fabs(b.hi[a]) * 4e-7f + 1e-30f;
    }
}

// --- traversal ------------------------------------------------------------------------------

// Ize 2013: with the slab distances computed in float, scaling the far distance by 1 + 2γ₃
// makes the box test conservative.
constexpr float kRobustFar = 1.0f + 2.0f * (3 * 0x1p-24f) / (1 - 3 * 0x1p-24f);

struct TraversalRay {
    __m128 ox, oy, oz, ix, iy, iz;
    int near_x, near_y, near_z, far_x, far_y, far_z;
    // Watertight triangle test (see shapes.h), broadcast.
    int kx, ky, kz;
    __m128 sx, sy, sz, okx, oky, okz;

    TraversalRay(const Ray& r, const WatertightRay& w) {
        auto inv = [](float d) {
            constexpr float kTiny = 1e-20f;
            return 1.0f / (std::fabs(d) < kTiny ? std::copysign(kTiny, d) : d);
        };
        ox = _mm_set1_ps(r.o.x);
        oy = _mm_set1_ps(r.o.y);
        oz = _mm_set1_ps(r.o.z);
        ix = _mm_set1_ps(inv(r.d.x));
        iy = _mm_set1_ps(inv(r.d.y));
        iz = _mm_set1_ps(inv(r.d.z));
        near_x = std::signbit(r.d.x) ? 1 : 0;
        near_y = std::signbit(r.d.y) ? 3 : 2;
        near_z = std::signbit(r.d.z) ? 5 : 4;
        far_x = near_x ^ 1;
        far_y = near_y ^ 1;
        far_z = near_z ^ 1;
        kx = w.kx;
        ky = w.ky;
        kz = w.kz;
        sx = _mm_set1_ps(w.sx);
        sy = _mm_set1_ps(w.sy);
        sz = _mm_set1_ps(w.sz);
        okx = _mm_set1_ps(r.o[kx]);
        oky = _mm_set1_ps(r.o[ky]);
        okz = _mm_set1_ps(r.o[kz]);
    }
};

inline int box_mask(const Node4& n, const TraversalRay& r, __m128 t_min, __m128 t_max,
                    __m128* t_near) {
    const __m128 nx = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.bounds[r.near_x]), r.ox), r.ix);
    const __m128 ny = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.bounds[r.near_y]), r.oy), r.iy);
    const __m128 nz = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.bounds[r.near_z]), r.oz), r.iz);
    const __m128 fx = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.bounds[r.far_x]), r.ox), r.ix);
    const __m128 fy = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.bounds[r.far_y]), r.oy), r.iy);
    const __m128 fz = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.bounds[r.far_z]), r.oz), r.iz);
    const __m128 tn = _mm_max_ps(_mm_max_ps(nx, ny), _mm_max_ps(nz, t_min));
    const __m128 tf = _mm_min_ps(
        _mm_mul_ps(_mm_min_ps(_mm_min_ps(fx, fy), fz), _mm_set1_ps(kRobustFar)), t_max);
    *t_near = tn;
    return _mm_movemask_ps(_mm_cmple_ps(tn, tf));
}

inline int ctz(unsigned m) { return __builtin_ctz(m); }

// Four watertight tests at once. Returns the mask of lanes hit in (t_min, t_best) and T, det,
// V, W per lane; *fallback is set when an edge function is exactly zero in a used lane (the
// caller then decides that block with the scalar test, which resolves it in double).
inline int triangle4_mask(const Triangle4& b, const TraversalRay& r, float t_min, float t_best,
                          float* T_out, float* det_out, float* V_out, float* W_out,
                          bool* fallback) {
    const int kx = r.kx, ky = r.ky, kz = r.kz;
    const __m128 a_x = _mm_sub_ps(_mm_load_ps(b.v[kx]), r.okx);
    const __m128 a_y = _mm_sub_ps(_mm_load_ps(b.v[ky]), r.oky);
    const __m128 a_z = _mm_sub_ps(_mm_load_ps(b.v[kz]), r.okz);
    const __m128 b_x = _mm_sub_ps(_mm_load_ps(b.v[3 + kx]), r.okx);
    const __m128 b_y = _mm_sub_ps(_mm_load_ps(b.v[3 + ky]), r.oky);
    const __m128 b_z = _mm_sub_ps(_mm_load_ps(b.v[3 + kz]), r.okz);
    const __m128 c_x = _mm_sub_ps(_mm_load_ps(b.v[6 + kx]), r.okx);
    const __m128 c_y = _mm_sub_ps(_mm_load_ps(b.v[6 + ky]), r.oky);
    const __m128 c_z = _mm_sub_ps(_mm_load_ps(b.v[6 + kz]), r.okz);
    const __m128 ax = _mm_sub_ps(a_x, _mm_mul_ps(r.sx, a_z));
    const __m128 ay = _mm_sub_ps(a_y, _mm_mul_ps(r.sy, a_z));
    const __m128 bx = _mm_sub_ps(b_x, _mm_mul_ps(r.sx, b_z));
    const __m128 by = _mm_sub_ps(b_y, _mm_mul_ps(r.sy, b_z));
    const __m128 cx = _mm_sub_ps(c_x, _mm_mul_ps(r.sx, c_z));
    const __m128 cy = _mm_sub_ps(c_y, _mm_mul_ps(r.sy, c_z));
    const __m128 U = _mm_sub_ps(_mm_mul_ps(cx, by), _mm_mul_ps(cy, bx));
    const __m128 V = _mm_sub_ps(_mm_mul_ps(ax, cy), _mm_mul_ps(ay, cx));
    const __m128 W = _mm_sub_ps(_mm_mul_ps(bx, ay), _mm_mul_ps(by, ax));
    const __m128 zero = _mm_setzero_ps();
    const int used = (1 << b.tri_count) - 1;
    const __m128 any_zero =
        _mm_or_ps(_mm_or_ps(_mm_cmpeq_ps(U, zero), _mm_cmpeq_ps(V, zero)), _mm_cmpeq_ps(W, zero));
    if (_mm_movemask_ps(any_zero) & used) {
        *fallback = true;
        return 0;
    }
    const __m128 neg =
        _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(U, zero), _mm_cmplt_ps(V, zero)), _mm_cmplt_ps(W, zero));
    const __m128 pos =
        _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(U, zero), _mm_cmpgt_ps(V, zero)), _mm_cmpgt_ps(W, zero));
    const __m128 det = _mm_add_ps(_mm_add_ps(U, V), W);
    const __m128 az = _mm_mul_ps(r.sz, a_z);
    const __m128 bz = _mm_mul_ps(r.sz, b_z);
    const __m128 cz = _mm_mul_ps(r.sz, c_z);
    const __m128 T = _mm_add_ps(_mm_add_ps(_mm_mul_ps(U, az), _mm_mul_ps(V, bz)), _mm_mul_ps(W, cz));
    const __m128 sign = _mm_and_ps(det, _mm_set1_ps(-0.0f));
    const __m128 ts = _mm_xor_ps(T, sign);
    const __m128 da = _mm_xor_ps(det, sign);
    __m128 ok = _mm_andnot_ps(_mm_and_ps(neg, pos), _mm_cmpneq_ps(det, zero));
    ok = _mm_and_ps(ok, _mm_cmpgt_ps(ts, _mm_mul_ps(_mm_set1_ps(t_min), da)));
    ok = _mm_and_ps(ok, _mm_cmplt_ps(ts, _mm_mul_ps(_mm_set1_ps(t_best), da)));
    const int mask = _mm_movemask_ps(ok) & used;
    if (mask) {
        _mm_store_ps(T_out, T);
        _mm_store_ps(det_out, det);
        _mm_store_ps(V_out, V);
        _mm_store_ps(W_out, W);
    }
    return mask;
}

class BvhIntersector final : public PrimitiveSetIntersector<BvhIntersector, Kind::kBvh> {
    friend PrimitiveSetIntersector;

public:
    explicit BvhIntersector(Geometry&& g) : PrimitiveSetIntersector(std::move(g)) {
        auto start = std::chrono::steady_clock::now();
        if (!prims_.live().empty()) {
            Builder builder(prims_);
            uint32_t root = builder.build();
            binary_ = builder.nodes();
            refs_in_ = builder.refs();
            // Upper bounds (each wide node takes at least one binary inner node), so that the
            // arrays never move; the untouched rest of a reservation costs no memory.
            nodes_.reserve(builder.node_count() - builder.leaf_count() + 1);
            blocks_.reserve(builder.block_count());
            root_ = collapse(root);
            binary_ = nullptr;
            refs_in_ = nullptr;
        }
        others_.shrink_to_fit();
        stats_.build_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        stats_.nodes = nodes_.size();
        stats_.leaves = leaves_;
        stats_.primitives = prims_.live().size();
        stats_.memory_bytes = nodes_.size() * sizeof(Node4) + blocks_.size() * sizeof(Triangle4) +
                              others_.size() * 4;
    }

private:
    void prefetch(int32_t ref) const {
        if (ref >= 0) {
            const char* p = reinterpret_cast<const char*>(&nodes_[ref]);
            _mm_prefetch(p, _MM_HINT_T0);
            _mm_prefetch(p + 64, _MM_HINT_T0);
        } else {
            prefetch_block(~ref);
        }
    }
    void prefetch_block(int32_t block) const {
        const char* p = reinterpret_cast<const char*>(&blocks_[block]);
        _mm_prefetch(p, _MM_HINT_T0);
        _mm_prefetch(p + 64, _MM_HINT_T0);
        _mm_prefetch(p + 128, _MM_HINT_T0);
    }

    // Returns whether anything was hit; for kAny stops at the first hit.
    template <bool kAny>
    bool traverse(const Ray& ray, PrimHit* best, uint32_t* nodes_visited,
                  uint32_t* prims_tested) const {
        if (root_ == kEmpty) return false;
        const WatertightRay wr(ray);
        const TraversalRay tr(ray, wr);
        const float t_min = ray.t_min;
        const __m128 t_min4 = _mm_set1_ps(t_min);
        struct Entry {
            int32_t ref;
            float t;
        };
        Entry stack[kStackSize];
        int sp = 0;
        int32_t ref = root_;
        bool any = false;
        uint32_t visited = 0, tested = 0;
        for (;;) {
            bool pop = false;
            if (ref >= 0) {
                const Node4& n = nodes_[ref];
                ++visited;
                __m128 tn;
                unsigned mask = unsigned(box_mask(n, tr, t_min4, _mm_set1_ps(best->t), &tn));
                if (mask == 0) {
                    pop = true;
                } else {
                    // Fetch every child that will be visited now: incoherent rays are bound by
                    // memory latency, and this overlaps the children's misses.
                    for (unsigned m = mask; m; m &= m - 1) {
                        const int c = ctz(m);
                        prefetch(n.child[c]);
                        if (n.child[c] < 0 && n.blocks[c] > 1) prefetch_block(~n.child[c] + 1);
                    }
                    alignas(16) float d[4];
                    _mm_store_ps(d, tn);
                    const int i0 = ctz(mask);
                    mask &= mask - 1;
                    if (mask == 0) {
                        ref = n.child[i0];
                        continue;
                    }
                    const int i1 = ctz(mask);
                    mask &= mask - 1;
                    if (mask == 0) {
                        if (d[i0] <= d[i1]) {
                            stack[sp++] = {n.child[i1], d[i1]};
                            ref = n.child[i0];
                        } else {
                            stack[sp++] = {n.child[i0], d[i0]};
                            ref = n.child[i1];
                        }
                        continue;
                    }
                    // Three or four: push in order far to near, continue with the nearest.
                    int idx[4] = {i0, i1, 0, 0};
                    int k = 2;
                    while (mask) {
                        idx[k++] = ctz(mask);
                        mask &= mask - 1;
                    }
                    for (int i = 1; i < k; ++i)
                        for (int j = i; j > 0 && d[idx[j]] > d[idx[j - 1]]; --j)
                            std::swap(idx[j], idx[j - 1]);
                    for (int i = 0; i < k - 1; ++i) stack[sp++] = {n.child[idx[i]], d[idx[i]]};
                    ref = n.child[idx[k - 1]];
                    continue;
                }
            } else {
                bool done = false;
                for (const Triangle4* bp = &blocks_[~ref];; ++bp) {
                const Triangle4& b = *bp;
                if (b.tri_count) {
                    tested += b.tri_count;
                    alignas(16) float T[4], det[4], V[4], W[4];
                    bool fallback = false;
                    unsigned mask = unsigned(
                        triangle4_mask(b, tr, t_min, best->t, T, det, V, W, &fallback));
                    if (fallback) {
                        for (uint32_t l = 0; l < b.tri_count; ++l) {
                            Vec3f v0{b.v[0][l], b.v[1][l], b.v[2][l]};
                            Vec3f v1{b.v[3][l], b.v[4][l], b.v[5][l]};
                            Vec3f v2{b.v[6][l], b.v[7][l], b.v[8][l]};
                            float t, b1, b2;
                            if (intersect_triangle(wr, v0, v1, v2, t_min, best->t, &t, &b1, &b2)) {
                                *best = {t, b.prim[l], b1, b2, &b.v[0][0], l};
                                any = true;
                                if (kAny) break;
                            }
                        }
                    } else if (mask) {
                        any = true;
                        if (!kAny) {
                            while (mask) {
                                const int l = ctz(mask);
                                mask &= mask - 1;
                                const float inv = 1.0f / det[l];
                                const float t = T[l] * inv;
                                if (t < best->t)
                                    *best = {t, b.prim[l], V[l] * inv, W[l] * inv, &b.v[0][0],
                                             uint32_t(l)};
                            }
                        }
                    }
                    if (kAny && any) {
                        done = true;
                        break;
                    }
                }
                for (uint32_t i = 0; i < b.other_count; ++i) {
                    ++tested;
                    if (prims_.intersect(others_[b.other_first + i], ray, wr, t_min, best)) {
                        any = true;
                        if (kAny) break;
                    }
                }
                if ((kAny && any) || !b.more) {
                    done = kAny && any;
                    break;
                }
                }
                if (done) break;
                pop = true;
            }
            if (pop) {
                bool found = false;
                while (sp > 0) {
                    const Entry& e = stack[--sp];
                    if (e.t <= best->t) {
                        ref = e.ref;
                        found = true;
                        break;
                    }
                }
                if (!found) break;
            }
        }
        *nodes_visited = visited;
        *prims_tested = tested;
        return any;
    }

    // A binary leaf as consecutive blocks of four triangles (the last one padded by repeating
    // its first lane), the other primitives listed from the first block. Returns ~first block.
    int32_t make_leaf(const BinaryNode& leaf, uint32_t* block_count) {
        ++leaves_;
        const int32_t first = int32_t(blocks_.size());
        const uint32_t other_first = uint32_t(others_.size());
        Triangle4 b;
        std::memset(&b, 0, sizeof b);
        auto flush = [&] {
            for (uint32_t l = b.tri_count; l < 4 && b.tri_count > 0; ++l) {
                for (int r = 0; r < 9; ++r) b.v[r][l] = b.v[r][0];
                b.prim[l] = b.prim[0];
            }
            b.more = 1;
            blocks_.push_back(b);
            std::memset(&b, 0, sizeof b);
        };
        for (uint32_t i = 0; i < leaf.count(); ++i) {
            const uint32_t id = refs_in_[leaf.first() + i].id;
            if (!prims_.is_triangle(id)) {
                others_.push_back(id);
                continue;
            }
            if (b.tri_count == 4) flush();
            const Vec3f* v = prims_.triangle(id);
            const uint32_t l = b.tri_count++;
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) b.v[3 * k + a][l] = v[k][a];
            b.prim[l] = id;
        }
        if (b.tri_count > 0 || int32_t(blocks_.size()) == first) flush();
        blocks_.back().more = 0;
        blocks_[first].other_first = other_first;
        blocks_[first].other_count = uint32_t(others_.size()) - other_first;
        *block_count = uint32_t(blocks_.size()) - uint32_t(first);
        return ~first;
    }

    int32_t collapse(uint32_t index) {
        const BinaryNode* bin = binary_;
        if (bin[index].leaf()) {
            uint32_t blocks;
            return make_leaf(bin[index], &blocks);
        }
        uint32_t kids[4] = {bin[index].left(), bin[index].right(), 0, 0};
        int k = 2;
        while (k < 4) {
            int open = -1;
            float best_area = -1;
            for (int i = 0; i < k; ++i) {
                if (bin[kids[i]].leaf()) continue;
                float a = half_area(node_bounds(bin[kids[i]]));
                if (a > best_area) {
                    best_area = a;
                    open = i;
                }
            }
            if (open < 0) break;
            const uint32_t o = kids[open];
            kids[open] = bin[o].left();
            kids[k++] = bin[o].right();
        }
        const int32_t me = int32_t(nodes_.size());
        nodes_.emplace_back();
        for (int i = 0; i < 4; ++i) {
            Node4& n = nodes_[me];
            if (i >= k) {
                for (int a = 0; a < 3; ++a) {
                    n.bounds[2 * a][i] = INFINITY;
                    n.bounds[2 * a + 1][i] = -INFINITY;
                }
                n.child[i] = kEmpty;
                n.blocks[i] = 0;
                continue;
            }
            Vec3f lo, hi;
            padded(node_bounds(bin[kids[i]]), &lo, &hi);
            for (int a = 0; a < 3; ++a) {
                n.bounds[2 * a][i] = lo[a];
                n.bounds[2 * a + 1][i] = hi[a];
            }
            uint32_t blocks = 0;
            int32_t c;
            if (bin[kids[i]].leaf()) c = make_leaf(bin[kids[i]], &blocks);
            else c = collapse(kids[i]);  // may grow nodes_: re-index afterwards
            nodes_[me].child[i] = c;
            nodes_[me].blocks[i] = blocks;
        }
        return me;
    }

    std::vector<Node4> nodes_;
    std::vector<Triangle4> blocks_;
    std::vector<uint32_t> others_;
    int32_t root_ = kEmpty;
    uint32_t leaves_ = 0;
    const BinaryNode* binary_ = nullptr;  // during the build only
    const PrimRef* refs_in_ = nullptr;
};

}  // namespace

std::unique_ptr<Intersector> make_bvh_intersector(Geometry&& geometry) {
    return std::make_unique<BvhIntersector>(std::move(geometry));
}

}  // namespace candela::accel
