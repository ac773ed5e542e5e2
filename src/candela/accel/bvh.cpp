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
#include <vector>

#include "candela/accel/primitives.h"
#include "candela/accel/structures.h"

namespace candela::accel {

namespace {

using bvh::kEmpty;
using bvh::Node4;
using bvh::Triangle4;

constexpr int kBins = 32;
constexpr uint32_t kMaxLeaf = 4;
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

struct BinaryNode {
    Bounds3f bounds;
    uint32_t left = 0, right = 0;  // inner
    uint32_t first = 0, count = 0; // leaf: ids[first, first + count)
    bool leaf = false;
};

struct Bin {
    Bounds3f bounds;
    uint32_t count = 0;
};

struct BinSet {
    Bin bins[3][kBins];
    void merge(const BinSet& o) {
        for (int a = 0; a < 3; ++a)
            for (int i = 0; i < kBins; ++i) {
                bins[a][i].bounds.extend(o.bins[a][i].bounds);
                bins[a][i].count += o.bins[a][i].count;
            }
    }
};

struct SideBounds {
    Bounds3f b[2], cb[2];
    void merge(const SideBounds& o) {
        for (int i = 0; i < 2; ++i) {
            b[i].extend(o.b[i]);
            cb[i].extend(o.cb[i]);
        }
    }
};

class Builder {
public:
    explicit Builder(const PrimitiveSet& prims) : prims_(prims) {
        ids_ = prims.live();
        const uint32_t n = uint32_t(ids_.size());
        bounds_.resize(prims.size());
        centroids_.resize(prims.size());
        tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 4096),
                          [&](const tbb::blocked_range<uint32_t>& r) {
                              for (uint32_t i = r.begin(); i != r.end(); ++i) {
                                  const uint32_t id = ids_[i];
                                  bounds_[id] = prims.bounds(id);
                                  centroids_[id] = bounds_[id].center();
                              }
                          });
        nodes_.resize(n > 0 ? 2 * size_t(n) : 1);
    }

    // Returns the root's index in nodes().
    uint32_t build() {
        const uint32_t n = uint32_t(ids_.size());
        SideBounds all = side_bounds(0, n, [](uint32_t) { return 0; });
        return build(0, n, all.b[0], all.cb[0], 0);
    }

    const std::vector<BinaryNode>& nodes() const { return nodes_; }
    const std::vector<uint32_t>& ids() const { return ids_; }

private:
    template <typename Side>
    SideBounds side_bounds(uint32_t begin, uint32_t end, Side side) const {
        auto body = [&](const tbb::blocked_range<uint32_t>& r, SideBounds s) {
            for (uint32_t i = r.begin(); i != r.end(); ++i) {
                uint32_t id = ids_[i];
                int k = side(i);
                s.b[k].extend(bounds_[id]);
                s.cb[k].extend(centroids_[id]);
            }
            return s;
        };
        if (end - begin < kParallelBinning)
            return body(tbb::blocked_range<uint32_t>(begin, end), SideBounds{});
        return tbb::parallel_reduce(
            tbb::blocked_range<uint32_t>(begin, end, 8192), SideBounds{}, body,
            [](SideBounds a, const SideBounds& b) {
                a.merge(b);
                return a;
            });
    }

    BinSet bin(uint32_t begin, uint32_t end, const Bounds3f& cb) const {
        float k[3];
        for (int a = 0; a < 3; ++a) {
            float ext = cb.hi[a] - cb.lo[a];
            k[a] = ext > 0 ? float(kBins) * (1 - 1e-6f) / ext : 0;
        }
        auto body = [&](const tbb::blocked_range<uint32_t>& r, BinSet s) {
            for (uint32_t i = r.begin(); i != r.end(); ++i) {
                uint32_t id = ids_[i];
                for (int a = 0; a < 3; ++a) {
                    int bi = std::clamp(int((centroids_[id][a] - cb.lo[a]) * k[a]), 0, kBins - 1);
                    s.bins[a][bi].count++;
                    s.bins[a][bi].bounds.extend(bounds_[id]);
                }
            }
            return s;
        };
        if (end - begin < kParallelBinning)
            return body(tbb::blocked_range<uint32_t>(begin, end), BinSet{});
        return tbb::parallel_reduce(
            tbb::blocked_range<uint32_t>(begin, end, 16384), BinSet{}, body,
            [](BinSet a, const BinSet& b) {
                a.merge(b);
                return a;
            });
    }

    uint32_t make_leaf(uint32_t index, uint32_t begin, uint32_t end) {
        BinaryNode& node = nodes_[index];
        node.leaf = true;
        node.first = begin;
        node.count = end - begin;
        return index;
    }

    uint32_t build(uint32_t begin, uint32_t end, const Bounds3f& b, const Bounds3f& cb, int depth) {
        const uint32_t index = next_.fetch_add(1, std::memory_order_relaxed);
        nodes_[index].bounds = b;
        const uint32_t n = end - begin;
        if (n <= 1) return make_leaf(index, begin, end);

        // Binned SAH over the three axes.
        int best_axis = -1, best_split = 0;
        float best_cost = INFINITY;
        float k_axis = 0;
        if (depth < kMaxSahDepth) {
            BinSet bins = bin(begin, end, cb);
            for (int a = 0; a < 3; ++a) {
                if (!(cb.hi[a] - cb.lo[a] > 0)) continue;
                float right_area[kBins];
                uint32_t right_count[kBins];
                Bounds3f acc;
                uint32_t cnt = 0;
                for (int i = kBins - 1; i > 0; --i) {
                    acc.extend(bins.bins[a][i].bounds);
                    cnt += bins.bins[a][i].count;
                    right_area[i] = half_area(acc);
                    right_count[i] = cnt;
                }
                acc = Bounds3f{};
                cnt = 0;
                for (int i = 1; i < kBins; ++i) {
                    acc.extend(bins.bins[a][i - 1].bounds);
                    cnt += bins.bins[a][i - 1].count;
                    if (cnt == 0 || right_count[i] == 0) continue;
                    float cost = half_area(acc) * blocks(cnt) + right_area[i] * blocks(right_count[i]);
                    if (cost < best_cost) {
                        best_cost = cost;
                        best_axis = a;
                        best_split = i;
                    }
                }
            }
            if (best_axis >= 0) {
                float ext = cb.hi[best_axis] - cb.lo[best_axis];
                k_axis = float(kBins) * (1 - 1e-6f) / ext;
            }
        }
        const float area = half_area(b);
        if (n <= kMaxLeaf && (best_axis < 0 || blocks(n) * area <= kTraversalCost * area + best_cost))
            return make_leaf(index, begin, end);

        uint32_t mid;
        if (best_axis >= 0) {
            const int a = best_axis;
            const float lo = cb.lo[a];
            uint32_t* first = ids_.data() + begin;
            uint32_t* last = ids_.data() + end;
            mid = uint32_t(std::partition(first, last, [&](uint32_t id) {
                                int bi = std::clamp(int((centroids_[id][a] - lo) * k_axis), 0,
                                                    kBins - 1);
                                return bi < best_split;
                            }) - ids_.data());
        } else {
            // Object median along the widest centroid axis (every centroid may coincide).
            Vec3f d = cb.diagonal();
            int a = d.x > d.y ? (d.x > d.z ? 0 : 2) : (d.y > d.z ? 1 : 2);
            mid = begin + n / 2;
            std::nth_element(ids_.data() + begin, ids_.data() + mid, ids_.data() + end,
                             [&](uint32_t x, uint32_t y) {
                                 return centroids_[x][a] < centroids_[y][a] ||
                                        (centroids_[x][a] == centroids_[y][a] && x < y);
                             });
        }
        if (mid == begin || mid == end) mid = begin + n / 2;

        SideBounds sb = side_bounds(begin, end, [mid](uint32_t i) { return i < mid ? 0 : 1; });
        uint32_t left = 0, right = 0;
        if (n > kParallelBuild) {
            tbb::parallel_invoke([&] { left = build(begin, mid, sb.b[0], sb.cb[0], depth + 1); },
                                 [&] { right = build(mid, end, sb.b[1], sb.cb[1], depth + 1); });
        } else {
            left = build(begin, mid, sb.b[0], sb.cb[0], depth + 1);
            right = build(mid, end, sb.b[1], sb.cb[1], depth + 1);
        }
        nodes_[index].left = left;
        nodes_[index].right = right;
        return index;
    }

    const PrimitiveSet& prims_;
    std::vector<Bounds3f> bounds_;
    std::vector<Vec3f> centroids_;
    std::vector<uint32_t> ids_;
    std::vector<BinaryNode> nodes_;
    std::atomic<uint32_t> next_{0};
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
            binary_ = &builder.nodes();
            ids_in_ = &builder.ids();
            nodes_.reserve(prims_.size() / 2 + 1);
            blocks_.reserve(prims_.size() / 2 + 1);
            root_ = collapse(root);
            binary_ = nullptr;
            ids_in_ = nullptr;
        }
        nodes_.shrink_to_fit();
        blocks_.shrink_to_fit();
        others_.shrink_to_fit();
        stats_.build_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        stats_.nodes = nodes_.size();
        stats_.leaves = blocks_.size();
        stats_.primitives = prims_.live().size();
        stats_.memory_bytes = nodes_.size() * sizeof(Node4) + blocks_.size() * sizeof(Triangle4) +
                              others_.size() * 4;
    }

private:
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
                const Triangle4& b = blocks_[~ref];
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
                                *best = {t, b.prim[l], b1, b2};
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
                                if (t < best->t) *best = {t, b.prim[l], V[l] * inv, W[l] * inv};
                            }
                        }
                    }
                    if (kAny && any) break;
                }
                for (uint32_t i = 0; i < b.other_count; ++i) {
                    ++tested;
                    if (prims_.intersect(others_[b.other_first + i], ray, wr, t_min, best)) {
                        any = true;
                        if (kAny) break;
                    }
                }
                if (kAny && any) break;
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

    int32_t make_leaf(const BinaryNode& leaf) {
        Triangle4 b;
        std::memset(&b, 0, sizeof b);
        b.other_first = uint32_t(others_.size());
        for (uint32_t i = 0; i < leaf.count; ++i) {
            const uint32_t id = (*ids_in_)[leaf.first + i];
            if (prims_.is_triangle(id) && b.tri_count < 4) {
                const Vec3f* v = prims_.triangle(id);
                const uint32_t l = b.tri_count++;
                for (int k = 0; k < 3; ++k)
                    for (int a = 0; a < 3; ++a) b.v[3 * k + a][l] = v[k][a];
                b.prim[l] = id;
            } else {
                others_.push_back(id);
            }
        }
        b.other_count = uint32_t(others_.size()) - b.other_first;
        for (uint32_t l = b.tri_count; l < 4 && b.tri_count > 0; ++l) {
            for (int r = 0; r < 9; ++r) b.v[r][l] = b.v[r][0];
            b.prim[l] = b.prim[0];
        }
        blocks_.push_back(b);
        return ~int32_t(blocks_.size() - 1);
    }

    int32_t collapse(uint32_t index) {
        const std::vector<BinaryNode>& bin = *binary_;
        if (bin[index].leaf) return make_leaf(bin[index]);
        uint32_t kids[4] = {bin[index].left, bin[index].right, 0, 0};
        int k = 2;
        while (k < 4) {
            int open = -1;
            float best_area = -1;
            for (int i = 0; i < k; ++i) {
                if (bin[kids[i]].leaf) continue;
                float a = half_area(bin[kids[i]].bounds);
                if (a > best_area) {
                    best_area = a;
                    open = i;
                }
            }
            if (open < 0) break;
            const uint32_t o = kids[open];
            kids[open] = bin[o].left;
            kids[k++] = bin[o].right;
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
                continue;
            }
            Vec3f lo, hi;
            padded(bin[kids[i]].bounds, &lo, &hi);
            for (int a = 0; a < 3; ++a) {
                n.bounds[2 * a][i] = lo[a];
                n.bounds[2 * a + 1][i] = hi[a];
            }
            const int32_t c = collapse(kids[i]);  // may grow nodes_: re-index afterwards
            nodes_[me].child[i] = c;
        }
        return me;
    }

    std::vector<Node4> nodes_;
    std::vector<Triangle4> blocks_;
    std::vector<uint32_t> others_;
    int32_t root_ = kEmpty;
    const std::vector<BinaryNode>* binary_ = nullptr;  // during the build only
    const std::vector<uint32_t>* ids_in_ = nullptr;
};

}  // namespace

std::unique_ptr<Intersector> make_bvh_intersector(Geometry&& geometry) {
    return std::make_unique<BvhIntersector>(std::move(geometry));
}

}  // namespace candela::accel
