// The small-scene intersector (small.h). Brute force, reorganised for a few dozen triangles:
//
// - The live triangles, in ascending id order and less exact copies, are packed 16 (AVX-512F) or
//   8 (AVX2) to a block as a structure of arrays, one copy of the blocks per dominant ray axis kz
//   (vertex k's x', y', z' = kz in rows 3k, 3k + 1, 3k + 2), the last block padded with copies of
//   its first triangle (finite, masked off).
// - One block is 16 or 8 watertight tests at once (Woop, Benthin & Wald, JCGT 2013) with the very
//   IEEE operations of the scalar intersect_triangle (no fused multiply-add: accel/ is compiled
//   with -ffp-contract=off), so each lane decides as the scalar test would. A block with an edge
//   function exactly zero in a used lane is decided lane by lane by the scalar test, which
//   resolves it in double, as the BVH's leaves do.
// - Ties: the brute intersector takes a triangle when t·det beats the best t so far scaled by
//   |det|, in ascending id order. A block's mask is computed against the best t at its start;
//   the lanes it leaves are then taken in ascending order, each compared again against the best
//   t as it stands — the same comparisons in the same order, so the same hit, ties included.
// - The other primitives (the Cornell box's quad) and the planes are then tested through
//   PrimitiveSet in id order, as brute force does; a polygon only where a cheap exact pre-test
//   (polygon_may_hit) leaves it possible.
// - A triangle's hit record uses its unit normal, edges and vertex normals stored at build time
//   (surface_triangle's values, its arithmetic per hit) where its mesh has no uvs, and no search
//   for its mesh (the mesh and the index in it are stored per triangle).
#include "candela/accel/small.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "candela/accel/primitives.h"
#include "candela/core/error.h"
#include "candela/core/target.h"

namespace candela::accel {

namespace {

constexpr int kLanes = 8;

struct alignas(32) Block8 {
    float v[9][kLanes];
};

// Per triangle, what its hit record needs beyond the barycentrics.
struct TriangleRecord {
    Vec3f ng, e1, e2;      // unit normal, v1 − v0, v2 − v0
    Vec3f n[3];            // the vertex normals, where the mesh has them
    uint32_t mesh = 0;     // index in Geometry::meshes
    uint32_t index = 0;    // triangle within the mesh
    bool normals = false;  // the mesh has vertex normals
    bool uvs = false;      // the mesh has uvs: surface_triangle makes the record
};

CANDELA_TARGET_BEGIN("avx2")

// The ray broadcast for the block tests, for blocks laid out for its dominant axis kz (rows
// x' = kz + 1, y' = kz + 2 mod 3, z' = kz of each vertex). The watertight test swaps x and y where
// d[kz] < 0 to keep the winding; unswapped, U, V, W, T and det come out negated — exactly, as
// IEEE subtraction is antisymmetric — which leaves T·sign, |det|, T/det, V/det and W/det and
// every decision the same.
struct Ray8 {
    int kz;
    __m256 sx, sy, sz, ox, oy, oz;
    explicit Ray8(const WatertightRay& w) : kz(w.kz) {
        const bool swapped = w.kx != (kz == 2 ? 0 : kz + 1);
        sx = _mm256_set1_ps(swapped ? w.sy : w.sx);
        sy = _mm256_set1_ps(swapped ? w.sx : w.sy);
        sz = _mm256_set1_ps(w.sz);
        ox = _mm256_set1_ps(w.o[swapped ? w.ky : w.kx]);
        oy = _mm256_set1_ps(w.o[swapped ? w.kx : w.ky]);
        oz = _mm256_set1_ps(w.o[kz]);
    }
};

// Eight watertight tests over (t_min, t_best): the mask of `used` lanes hit; T·sign, |det| and
// T, det, V, W per lane into the arrays (when the mask is not zero); *fallback when an edge
// function is exactly zero in a used lane (nothing else is then set).
inline int block_mask(const Block8& b, int used, const Ray8& r, float t_min, float t_best,
                      float* ts_out, float* da_out, float* T_out, float* det_out, float* V_out,
                      float* W_out, bool* fallback) {
    const __m256 a_x = _mm256_sub_ps(_mm256_load_ps(b.v[0]), r.ox);
    const __m256 a_y = _mm256_sub_ps(_mm256_load_ps(b.v[1]), r.oy);
    const __m256 a_z = _mm256_sub_ps(_mm256_load_ps(b.v[2]), r.oz);
    const __m256 b_x = _mm256_sub_ps(_mm256_load_ps(b.v[3]), r.ox);
    const __m256 b_y = _mm256_sub_ps(_mm256_load_ps(b.v[4]), r.oy);
    const __m256 b_z = _mm256_sub_ps(_mm256_load_ps(b.v[5]), r.oz);
    const __m256 c_x = _mm256_sub_ps(_mm256_load_ps(b.v[6]), r.ox);
    const __m256 c_y = _mm256_sub_ps(_mm256_load_ps(b.v[7]), r.oy);
    const __m256 c_z = _mm256_sub_ps(_mm256_load_ps(b.v[8]), r.oz);
    const __m256 ax = _mm256_sub_ps(a_x, _mm256_mul_ps(r.sx, a_z));
    const __m256 ay = _mm256_sub_ps(a_y, _mm256_mul_ps(r.sy, a_z));
    const __m256 bx = _mm256_sub_ps(b_x, _mm256_mul_ps(r.sx, b_z));
    const __m256 by = _mm256_sub_ps(b_y, _mm256_mul_ps(r.sy, b_z));
    const __m256 cx = _mm256_sub_ps(c_x, _mm256_mul_ps(r.sx, c_z));
    const __m256 cy = _mm256_sub_ps(c_y, _mm256_mul_ps(r.sy, c_z));
    const __m256 U = _mm256_sub_ps(_mm256_mul_ps(cx, by), _mm256_mul_ps(cy, bx));
    const __m256 V = _mm256_sub_ps(_mm256_mul_ps(ax, cy), _mm256_mul_ps(ay, cx));
    const __m256 W = _mm256_sub_ps(_mm256_mul_ps(bx, ay), _mm256_mul_ps(by, ax));
    const __m256 zero = _mm256_setzero_ps();
    const __m256 any_zero = _mm256_or_ps(
        _mm256_or_ps(_mm256_cmp_ps(U, zero, _CMP_EQ_OQ), _mm256_cmp_ps(V, zero, _CMP_EQ_OQ)),
        _mm256_cmp_ps(W, zero, _CMP_EQ_OQ));
    if (_mm256_movemask_ps(any_zero) & used) {
        *fallback = true;
        return 0;
    }
    // Scalar: reject when some edge function is negative and some positive. No used lane has a
    // zero left, so there a sign bit is "< 0" and its absence "> 0"; the edge functions' signs
    // are mixed where the OR of the three has the sign bit and the AND has not. A NaN (whatever
    // its sign bit) makes det and T NaN, which the t comparisons below reject as the scalar
    // test's do.
    const __m256 mixed = _mm256_andnot_ps(_mm256_and_ps(_mm256_and_ps(U, V), W),
                                          _mm256_or_ps(_mm256_or_ps(U, V), W));
    const __m256 det = _mm256_add_ps(_mm256_add_ps(U, V), W);
    const __m256 az = _mm256_mul_ps(r.sz, a_z);
    const __m256 bz = _mm256_mul_ps(r.sz, b_z);
    const __m256 cz = _mm256_mul_ps(r.sz, c_z);
    const __m256 T = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(U, az), _mm256_mul_ps(V, bz)),
                                   _mm256_mul_ps(W, cz));
    // tt·sign and det·sign with sign = ±1 from det's sign (det = 0 fails the t comparisons below):
    // the sign bit flipped, exactly the scalar products.
    const __m256 sign = _mm256_and_ps(det, _mm256_set1_ps(-0.0f));
    const __m256 ts = _mm256_xor_ps(T, sign);
    const __m256 da = _mm256_xor_ps(det, sign);
    // det = 0 needs no test of its own: |det| = 0 scales both ends of the interval to 0 (or NaN),
    // and no T·sign is both above and below 0.
    const __m256 ok =
        _mm256_and_ps(_mm256_cmp_ps(ts, _mm256_mul_ps(_mm256_set1_ps(t_min), da), _CMP_GT_OS),
                      _mm256_cmp_ps(ts, _mm256_mul_ps(_mm256_set1_ps(t_best), da), _CMP_LT_OS));
    const int mask = _mm256_movemask_ps(ok) & ~_mm256_movemask_ps(mixed) & used;
    if (mask) {
        _mm256_store_ps(ts_out, ts);
        _mm256_store_ps(da_out, da);
        _mm256_store_ps(T_out, T);
        _mm256_store_ps(det_out, det);
        _mm256_store_ps(V_out, V);
        _mm256_store_ps(W_out, W);
    }
    return mask;
}

CANDELA_TARGET_END

CANDELA_TARGET_BEGIN("avx512f")

struct alignas(64) Block16 {
    float v[9][16];
};

// Ray8 at sixteen lanes.
struct Ray16 {
    int kz;
    __m512 sx, sy, sz, ox, oy, oz;
    explicit Ray16(const WatertightRay& w) : kz(w.kz) {
        const bool swapped = w.kx != (kz == 2 ? 0 : kz + 1);
        sx = _mm512_set1_ps(swapped ? w.sy : w.sx);
        sy = _mm512_set1_ps(swapped ? w.sx : w.sy);
        sz = _mm512_set1_ps(w.sz);
        ox = _mm512_set1_ps(w.o[swapped ? w.ky : w.kx]);
        oy = _mm512_set1_ps(w.o[swapped ? w.kx : w.ky]);
        oz = _mm512_set1_ps(w.o[kz]);
    }
};

// block_mask at sixteen lanes (AVX-512F): the same operations, the same decisions.
inline int block_mask16(const Block16& b, int used, const Ray16& r, float t_min, float t_best,
                        float* ts_out, float* da_out, float* T_out, float* det_out, float* V_out,
                        float* W_out, bool* fallback) {
    const __m512 a_x = _mm512_sub_ps(_mm512_load_ps(b.v[0]), r.ox);
    const __m512 a_y = _mm512_sub_ps(_mm512_load_ps(b.v[1]), r.oy);
    const __m512 a_z = _mm512_sub_ps(_mm512_load_ps(b.v[2]), r.oz);
    const __m512 b_x = _mm512_sub_ps(_mm512_load_ps(b.v[3]), r.ox);
    const __m512 b_y = _mm512_sub_ps(_mm512_load_ps(b.v[4]), r.oy);
    const __m512 b_z = _mm512_sub_ps(_mm512_load_ps(b.v[5]), r.oz);
    const __m512 c_x = _mm512_sub_ps(_mm512_load_ps(b.v[6]), r.ox);
    const __m512 c_y = _mm512_sub_ps(_mm512_load_ps(b.v[7]), r.oy);
    const __m512 c_z = _mm512_sub_ps(_mm512_load_ps(b.v[8]), r.oz);
    const __m512 ax = _mm512_sub_ps(a_x, _mm512_mul_ps(r.sx, a_z));
    const __m512 ay = _mm512_sub_ps(a_y, _mm512_mul_ps(r.sy, a_z));
    const __m512 bx = _mm512_sub_ps(b_x, _mm512_mul_ps(r.sx, b_z));
    const __m512 by = _mm512_sub_ps(b_y, _mm512_mul_ps(r.sy, b_z));
    const __m512 cx = _mm512_sub_ps(c_x, _mm512_mul_ps(r.sx, c_z));
    const __m512 cy = _mm512_sub_ps(c_y, _mm512_mul_ps(r.sy, c_z));
    const __m512 U = _mm512_sub_ps(_mm512_mul_ps(cx, by), _mm512_mul_ps(cy, bx));
    const __m512 V = _mm512_sub_ps(_mm512_mul_ps(ax, cy), _mm512_mul_ps(ay, cx));
    const __m512 W = _mm512_sub_ps(_mm512_mul_ps(bx, ay), _mm512_mul_ps(by, ax));
    const __m512 zero = _mm512_setzero_ps();
    const int any_zero =
        int(_mm512_cmp_ps_mask(U, zero, _CMP_EQ_OQ) | _mm512_cmp_ps_mask(V, zero, _CMP_EQ_OQ) |
            _mm512_cmp_ps_mask(W, zero, _CMP_EQ_OQ));
    if (any_zero & used) {
        *fallback = true;
        return 0;
    }
    // Mixed signs of the edge functions from their sign bits, as block_mask.
    const __m512i ui = _mm512_castps_si512(U), vi = _mm512_castps_si512(V),
                  wi = _mm512_castps_si512(W);
    const __m512i sign_bit = _mm512_set1_epi32(int(0x80000000u));
    const int mixed =
        int(_mm512_test_epi32_mask(_mm512_or_si512(_mm512_or_si512(ui, vi), wi), sign_bit)) &
        ~int(_mm512_test_epi32_mask(_mm512_and_si512(_mm512_and_si512(ui, vi), wi), sign_bit));
    const __m512 det = _mm512_add_ps(_mm512_add_ps(U, V), W);
    const __m512 az = _mm512_mul_ps(r.sz, a_z);
    const __m512 bz = _mm512_mul_ps(r.sz, b_z);
    const __m512 cz = _mm512_mul_ps(r.sz, c_z);
    const __m512 T = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(U, az), _mm512_mul_ps(V, bz)),
                                   _mm512_mul_ps(W, cz));
    // The sign bit of det flipped into T and det (integer operations: AVX-512F has no float
    // and/xor).
    const __m512i sign = _mm512_and_epi32(_mm512_castps_si512(det), sign_bit);
    const __m512 ts = _mm512_castsi512_ps(_mm512_xor_epi32(_mm512_castps_si512(T), sign));
    const __m512 da = _mm512_castsi512_ps(_mm512_xor_epi32(_mm512_castps_si512(det), sign));
    int ok = ~mixed;  // det = 0 fails the t comparisons, as in block_mask
    ok &= int(_mm512_cmp_ps_mask(ts, _mm512_mul_ps(_mm512_set1_ps(t_min), da), _CMP_GT_OS));
    ok &= int(_mm512_cmp_ps_mask(ts, _mm512_mul_ps(_mm512_set1_ps(t_best), da), _CMP_LT_OS));
    const int mask = ok & used;
    if (mask) {
        _mm512_store_ps(ts_out, ts);
        _mm512_store_ps(da_out, da);
        _mm512_store_ps(T_out, T);
        _mm512_store_ps(det_out, det);
        _mm512_store_ps(V_out, V);
        _mm512_store_ps(W_out, W);
    }
    return mask;
}

CANDELA_TARGET_END

class SmallIntersector final : public Intersector {
public:
    SmallIntersector(Geometry&& g, int width) : prims_(std::move(g)), lanes_(width) {
        stats_.primitives = prims_.live().size();
        const Geometry& geo = prims_.geometry();
        first_polygon_ = prims_.triangle_count() +
                         uint32_t(geo.spheres.size() + geo.quadrics.size() + geo.disks.size());
        polygon_end_ = first_polygon_ + uint32_t(geo.polygons.size());
        for (const Polygon& pg : geo.polygons) {
            PolygonBounds b;
            const int drop = polygon_drop_axis(pg.normal);  // as PrimitiveSet projects it
            b.ax = drop == 0 ? 1 : 0;
            b.ay = drop == 2 ? 1 : 2;
            float x_lo = INFINITY, x_hi = -INFINITY;
            for (uint32_t k = 0; k < pg.count; ++k) {
                const Vec3f& v = geo.polygon_vertices[pg.first + k];
                x_lo = std::min(x_lo, v[b.ax]);
                x_hi = std::max(x_hi, v[b.ax]);
                b.y_lo = std::min(b.y_lo, v[b.ay]);
                b.y_hi = std::max(b.y_hi, v[b.ay]);
            }
            b.x_hi = x_hi + 1e-5f * (std::max(std::fabs(x_lo), std::fabs(x_hi)) + (x_hi - x_lo)) +
                     1e-30f;
            if (!std::isfinite(b.x_hi)) b.x_hi = INFINITY;
            polygon_bounds_.push_back(b);
        }
        records_.resize(prims_.triangle_count());
        for (size_t m = 0; m < geo.meshes.size(); ++m) {
            const TriangleMesh& mesh = geo.meshes[m];
            const bool normals = mesh.normals.size() == mesh.positions.size();
            const bool uvs = mesh.uvs.size() == mesh.positions.size();
            for (uint32_t i = 0; i < mesh.triangle_count(); ++i) {
                const uint32_t p = prims_.mesh_first(m) + i;
                const Vec3f* v = prims_.triangle(p);
                TriangleRecord& r = records_[p];
                r.e1 = v[1] - v[0];
                r.e2 = v[2] - v[0];
                r.ng = normalize(cross(r.e1, r.e2));  // as surface_triangle computes it
                r.mesh = uint32_t(m);
                r.index = i;
                r.normals = normals;
                r.uvs = uvs;
                if (normals)
                    for (int k = 0; k < 3; ++k)
                        r.n[k] = mesh.normals[mesh.indices[3 * i + uint32_t(k)]];
            }
        }
        // The live triangles, less exact copies of an earlier one: the same vertices in the same
        // order, the same mesh, the same vertex normals, no uvs. A copy's test gives bit for bit
        // the values of its original's, so it could only tie with it (McGuire's boxes each list a
        // face twice); the original, first in id order, is the hit brute force reports, unless
        // the copy also passes the scaled comparison against its original's t, when brute force
        // reports the copy: the same record but for Hit::primitive.
        std::vector<uint32_t> tris;
        for (uint32_t p : prims_.live()) {
            if (!prims_.is_triangle(p)) {
                others_.push_back(p);
                continue;
            }
            bool copy = false;
            for (uint32_t q : tris) copy = copy || same_triangle(p, q);
            if (!copy) tris.push_back(p);
        }
        const size_t lanes = size_t(lanes_);  // 8 or 16
        const size_t nblocks = (tris.size() + lanes - 1) / lanes;
        for (int kz = 0; kz < 3; ++kz)
            (lanes == 16 ? blocks16_[kz].resize(nblocks) : blocks_[kz].resize(nblocks));
        block_prim_.resize(nblocks * lanes);
        block_used_.resize(nblocks);
        for (size_t b = 0; b < nblocks; ++b) {
            const size_t first = b * lanes;
            const size_t count = std::min(lanes, tris.size() - first);
            block_used_[b] = int((1u << count) - 1);
            for (size_t l = 0; l < lanes; ++l) {
                const uint32_t p = tris[first + (l < count ? l : 0)];
                block_prim_[b * lanes + l] = p;
                const Vec3f* v = prims_.triangle(p);
                for (int kz = 0; kz < 3; ++kz) {
                    const int kx = kz == 2 ? 0 : kz + 1, ky = kx == 2 ? 0 : kx + 1;
                    float(*rows)[16] = nullptr;
                    float(*rows8)[8] = nullptr;
                    if (lanes == 16)
                        rows = blocks16_[kz][b].v;
                    else
                        rows8 = blocks_[kz][b].v;
                    for (int k = 0; k < 3; ++k) {
                        const float xyz[3] = {v[k][kx], v[k][ky], v[k][kz]};
                        for (int a = 0; a < 3; ++a) {
                            if (rows)
                                rows[3 * k + a][l] = xyz[a];
                            else
                                rows8[3 * k + a][l] = xyz[a];
                        }
                    }
                }
            }
        }
        stats_.memory_bytes = prims_.memory_bytes() + 3 * nblocks * 9 * lanes * sizeof(float) +
                              block_prim_.size() * 4 + records_.size() * sizeof(TriangleRecord);
    }

    bool intersect(const Ray& ray, Hit* hit) const override {
        PrimHit best;
        best.t = ray.t_max;
        test<false>(ray, &best);
        hit->nodes_visited = 0;
        hit->prims_tested = uint32_t(prims_.live().size());
        if (best.prim == ~0u) return false;
        finalize(ray, best, hit);
        return true;
    }

    bool occluded(const Ray& ray, float t_max) const override {
        PrimHit best;
        best.t = t_max;
        return test<true>(ray, &best);
    }

    Kind kind() const override { return Kind::kBrute; }
    BuildStats stats() const override { return stats_; }
    const Geometry& geometry() const override { return prims_.geometry(); }

private:
    // Every primitive over (ray.t_min, best->t) in id order, then the planes; kAny: stop at the
    // first hit.
    template <bool kAny>
    bool test(const Ray& ray, PrimHit* best) const {
        const WatertightRay wr(ray);
        const float t_min = ray.t_min;
        bool any =
            lanes_ == 16 ? triangles16<kAny>(wr, t_min, best) : triangles<kAny>(wr, t_min, best);
        if (kAny && any) return true;
        for (uint32_t p : others_) {
            if (p >= first_polygon_ && p < polygon_end_ && !polygon_may_hit(p, ray, t_min, best->t))
                continue;
            if (!prims_.intersect(p, ray, wr, t_min, best)) continue;
            if (kAny) return true;
            any = true;
        }
        if (prims_.has_planes() && prims_.intersect_planes(ray, t_min, best)) any = true;
        return any;
    }

    // Whether triangle p is an exact copy of triangle q (see the constructor).
    bool same_triangle(uint32_t p, uint32_t q) const {
        const TriangleRecord &a = records_[p], &b = records_[q];
        if (a.mesh != b.mesh || a.uvs) return false;
        // Bit for bit (−0 is not +0 to the tests).
        if (std::memcmp(prims_.triangle(p), prims_.triangle(q), 3 * sizeof(Vec3f)) != 0)
            return false;
        return !a.normals || std::memcmp(a.n, b.n, sizeof(a.n)) == 0;
    }

    // Whether intersect_polygon may find a hit: its first steps, the same arithmetic (the ray
    // meets the polygon's plane within (t_min, t_max), at the same point p), then p's projection
    // against the projected bounds. Its even–odd test counts an edge only where p's y lies in
    // [lower end, upper end) and p's x is left of where the edge crosses that y, which is within
    // rounding of the edge's own x range: a p outside [y_lo, y_hi) or right of x_hi (the largest
    // x, padded for that rounding) crosses no edge. Most rays do not meet the plane before the
    // nearest triangle, or meet it outside (the Cornell box's lid spans a fraction of the
    // ceiling); they skip the call and its divisions. Rays that leave the plane skip the
    // division here too.
    bool polygon_may_hit(uint32_t p, const Ray& ray, float t_min, float t_max) const {
        const uint32_t i = p - first_polygon_;
        const Polygon& pg = prims_.geometry().polygons[i];
        const float denom = dot(ray.d, pg.normal);
        if (denom == 0) return false;
        const float num = dot(pg.origin - ray.o, pg.normal);
        // Signs that differ make the quotient negative or −0, which no t_min ≥ 0 lies below:
        // rays leaving the plane (half the Cornell box's, away from its lid) skip the division.
        if (t_min >= 0 && ((num < 0 && denom > 0) || (num > 0 && denom < 0))) return false;
        const float tt = num / denom;
        if (!(tt > t_min && tt < t_max)) return false;
        const Vec3f q = ray.at(tt);
        const PolygonBounds& b = polygon_bounds_[i];
        return q[b.ay] >= b.y_lo && q[b.ay] < b.y_hi && q[b.ax] < b.x_hi;
    }

    template <bool kAny>
    __attribute__((target("avx2"))) bool triangles(const WatertightRay& wr, float t_min,
                                                   PrimHit* best) const {
        const Ray8 r(wr);
        const std::vector<Block8>& blocks = blocks_[size_t(r.kz)];
        if (blocks.empty()) return false;
        bool any = false;
        alignas(32) float ts[kLanes], da[kLanes], T[kLanes], det[kLanes], V[kLanes], W[kLanes];
        for (size_t b = 0; b < blocks.size(); ++b) {
            const int used = block_used_[b];
            bool fallback = false;
            unsigned mask = unsigned(
                block_mask(blocks[b], used, r, t_min, best->t, ts, da, T, det, V, W, &fallback));
            const uint32_t* prim = &block_prim_[b * kLanes];
            if (fallback) {
                for (int l = 0; l < kLanes; ++l) {
                    if (!(used >> l & 1)) continue;
                    const Vec3f* v = prims_.triangle(prim[l]);
                    float t, b1, b2;
                    if (!intersect_triangle(wr, v[0], v[1], v[2], t_min, best->t, &t, &b1, &b2))
                        continue;
                    *best = {t, prim[l], b1, b2};
                    if (kAny) return true;
                    any = true;
                }
                continue;
            }
            if (mask == 0) continue;
            if (kAny) return true;
            while (mask) {
                const int l = __builtin_ctz(mask);
                mask &= mask - 1;
                if (!(ts[l] < best->t * da[l])) continue;  // beaten by a lane before it
                const float inv = 1.0f / det[l];
                *best = {T[l] * inv, prim[l], V[l] * inv, W[l] * inv};
                any = true;
            }
        }
        return any;
    }

    template <bool kAny>
    __attribute__((target("avx512f"))) bool triangles16(const WatertightRay& wr, float t_min,
                                                        PrimHit* best) const {
        const Ray16 r(wr);
        const std::vector<Block16>& blocks = blocks16_[size_t(r.kz)];
        if (blocks.empty()) return false;
        bool any = false;
        alignas(64) float ts[16], da[16], T[16], det[16], V[16], W[16];
        for (size_t b = 0; b < blocks.size(); ++b) {
            const int used = block_used_[b];
            bool fallback = false;
            unsigned mask = unsigned(
                block_mask16(blocks[b], used, r, t_min, best->t, ts, da, T, det, V, W, &fallback));
            const uint32_t* prim = &block_prim_[b * 16];
            if (fallback) {
                for (int l = 0; l < 16; ++l) {
                    if (!(used >> l & 1)) continue;
                    const Vec3f* v = prims_.triangle(prim[l]);
                    float t, b1, b2;
                    if (!intersect_triangle(wr, v[0], v[1], v[2], t_min, best->t, &t, &b1, &b2))
                        continue;
                    *best = {t, prim[l], b1, b2};
                    if (kAny) return true;
                    any = true;
                }
                continue;
            }
            if (mask == 0) continue;
            if (kAny) return true;
            while (mask) {
                const int l = __builtin_ctz(mask);
                mask &= mask - 1;
                if (!(ts[l] < best->t * da[l])) continue;  // beaten by a lane before it
                const float inv = 1.0f / det[l];
                *best = {T[l] * inv, prim[l], V[l] * inv, W[l] * inv};
                any = true;
            }
        }
        return any;
    }

    // PrimitiveSet::finalize, with a triangle's mesh and normal looked up instead of searched
    // for and recomputed.
    void finalize(const Ray& ray, const PrimHit& best, Hit* hit) const {
        const uint32_t p = best.prim;
        if (!prims_.is_triangle(p)) {
            prims_.finalize(ray, best, hit);
            return;
        }
        const TriangleRecord& r = records_[p];
        const TriangleMesh& mesh = prims_.geometry().meshes[r.mesh];
        hit->t = best.t;
        hit->kind = ShapeKind::kTriangle;
        hit->primitive = r.index;
        hit->shape = mesh.shape;
        hit->mesh = int(r.mesh);
        const Vec3f* v = prims_.triangle(p);
        if (r.uvs) {
            surface_triangle(mesh, r.index, v, best.u, best.v, hit);
            return;
        }
        // surface_triangle's arithmetic for a mesh without uvs.
        const float b1 = best.u, b2 = best.v, b0 = 1 - b1 - b2;
        hit->p = v[0] * b0 + v[1] * b1 + v[2] * b2;
        hit->ng = r.ng;
        if (r.normals) {
            const Vec3f ns = normalize(r.n[0] * b0 + r.n[1] * b1 + r.n[2] * b2);
            hit->ns = dot(ns, ns) > 0 ? ns : r.ng;
        } else {
            hit->ns = r.ng;
        }
        hit->uv = {b1, b2};
        hit->dpdu = r.e1;
        hit->dpdv = r.e2;
    }

    PrimitiveSet prims_;
    BuildStats stats_;
    int lanes_;                            // 8 (AVX2) or 16 (AVX-512F)
    std::vector<Block8> blocks_[3];        // the triangles laid out for each dominant axis kz
    std::vector<Block16> blocks16_[3];     // the same, sixteen lanes
    std::vector<uint32_t> block_prim_;     // kLanes per block: the lane's triangle id
    std::vector<int> block_used_;          // per block: the mask of lanes holding triangles
    std::vector<uint32_t> others_;         // live ids past the triangles, ascending
    std::vector<TriangleRecord> records_;  // per triangle id
    uint32_t first_polygon_ = 0, polygon_end_ = 0;  // PrimitiveSet's polygon ids
    // Per polygon: the projection intersect_polygon uses (axes ax, ay), the projected vertices'
    // y range and largest x (padded), for polygon_may_hit.
    struct PolygonBounds {
        int ax = 0, ay = 1;
        float y_lo = INFINITY, y_hi = -INFINITY, x_hi = INFINITY;
    };
    std::vector<PolygonBounds> polygon_bounds_;
};

}  // namespace

bool small_intersector_available() { return __builtin_cpu_supports("avx2"); }

std::unique_ptr<Intersector> make_small_intersector(Geometry&& geometry, int lanes) {
    if (lanes == 0) lanes = __builtin_cpu_supports("avx512f") ? 16 : 8;
    if (lanes != 8 && lanes != 16) throw Error("the small-scene intersector tests 8 or 16 lanes");
    const bool supported =
        lanes == 16 ? __builtin_cpu_supports("avx512f") : __builtin_cpu_supports("avx2");
    if (!supported)
        throw Error(lanes == 16 ? "16 lanes need a processor with AVX-512F"
                                : "the small-scene intersector needs a processor with AVX2");
    return std::make_unique<SmallIntersector>(std::move(geometry), lanes);
}

}  // namespace candela::accel
