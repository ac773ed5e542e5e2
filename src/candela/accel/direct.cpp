// The direct intersector for scenes of a few primitives (make_direct_intersector, accel/
// structures.h): every primitive tested in its own loop per analytic kind, 16 rays of a packet at
// once in AVX-512 lanes where the CPU has them.
#include <immintrin.h>

#include "candela/accel/primitives.h"
#include "candela/accel/small.h"
#include "candela/accel/structures.h"
#include "candela/core/error.h"
#include "candela/core/target.h"

namespace candela::accel {

namespace {

// The most spheres (or rectangles) the packet feelers' lane masks are kept for.
constexpr size_t kMaxDirect = kDirectPrimitives;

// The product of the transmissions along a one-pass feeler (DirectIntersector::transmittance):
// each crossing of a shape multiplies in its kt; cross() is false once nothing gets through — an
// opaque shape, one without a transmission, or more than kMaxFeelerCrossings crossings. The
// shape `ignore` (≥ 0) is seen through at no cost.
struct FeelerProduct {
    std::span<const Vec3f> transmission;
    int ignore;
    Vec3f s = Vec3f(1);
    int crossings = 0;

    bool cross(int shape) {
        if (ignore >= 0 && shape == ignore) return true;
        if (shape < 0 || size_t(shape) >= transmission.size()) return false;
        s = s * transmission[size_t(shape)];
        return max_component(s) > 0 && ++crossings <= kMaxFeelerCrossings;
    }
};

// The direct intersector's compact lists: similarity spheres and axis-aligned rectangles.
struct SimpleSphere {
    Vec3f center;
    float radius;
    uint32_t prim;
    int shape;
};
struct SimpleRect {
    Vec3f normal, origin;
    ProjectedRect bounds;
    int ax, ay;
    uint32_t prim;
    int shape;
    PolygonFrame frame;  // for its hit record
};

// Up to 16 rays as a structure of arrays, one ray per lane.
struct PacketRays {
    alignas(64) float ox[16], oy[16], oz[16], dx[16], dy[16], dz[16], t_min[16], t_max[16];
};

CANDELA_TARGET_BEGIN("avx512f")
inline __m512 mul(__m512 a, __m512 b) { return _mm512_mul_ps(a, b); }
inline __m512 add(__m512 a, __m512 b) { return _mm512_add_ps(a, b); }
inline __m512 sub(__m512 a, __m512 b) { return _mm512_sub_ps(a, b); }
// dot(a, b) as math.h sums it: (a.x·b.x + a.y·b.y) + a.z·b.z.
inline __m512 dot3(__m512 ax, __m512 ay, __m512 az, __m512 bx, __m512 by, __m512 bz) {
    return add(add(mul(ax, bx), mul(ay, by)), mul(az, bz));
}
// Bitwise operations on floats with AVX-512F alone (the _ps forms need AVX-512DQ).
inline __m512 bits_xor(__m512 a, __m512 b) {
    return _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a), _mm512_castps_si512(b)));
}
// The magnitude of a with the sign of b (std::copysign): per bit, sign ? b : a (table 0xAC).
inline __m512 copysign16(__m512 a, __m512 b) {
    const __m512i sign = _mm512_set1_epi32(int32_t(0x80000000u));
    return _mm512_castsi512_ps(
        _mm512_ternarylogic_epi32(sign, _mm512_castps_si512(a), _mm512_castps_si512(b), 0xAC));
}

// sphere_roots_at for 16 rays (a = d·d per lane, a_pos its lanes with a > 0): the lanes past
// its `if (disc < 0) return false` (NaN goes on, as there), their roots in *lo ≤ *hi.
inline __mmask16 sphere_roots16(const SimpleSphere& s, __m512 ox, __m512 oy, __m512 oz, __m512 dx,
                                __m512 dy, __m512 dz, __m512 a, __mmask16 a_pos, __m512* lo,
                                __m512* hi) {
    const __m512 zero = _mm512_setzero_ps();
    const __m512 sign = _mm512_castsi512_ps(_mm512_set1_epi32(int32_t(0x80000000u)));
    const __m512 fx = sub(ox, _mm512_set1_ps(s.center.x));
    const __m512 fy = sub(oy, _mm512_set1_ps(s.center.y));
    const __m512 fz = sub(oz, _mm512_set1_ps(s.center.z));
    const __m512 b = bits_xor(dot3(fx, fy, fz, dx, dy, dz), sign);
    const __m512 ba = _mm512_div_ps(b, a);
    const __m512 lx = add(fx, mul(dx, ba)), ly = add(fy, mul(dy, ba)), lz = add(fz, mul(dz, ba));
    const __m512 r2 = _mm512_set1_ps(s.radius * s.radius);
    const __m512 disc = sub(r2, dot3(lx, ly, lz, lx, ly, lz));
    const __mmask16 m = a_pos & _mm512_cmp_ps_mask(disc, zero, _CMP_NLT_UQ);
    if (!m) return 0;
    const __m512 c = sub(dot3(fx, fy, fz, fx, fy, fz), r2);
    // (maskz: the plain form trips GCC 12's -Wmaybe-uninitialized on _mm512_undefined_ps.)
    const __m512 root = _mm512_maskz_sqrt_ps(0xFFFF, mul(a, disc));
    const __m512 q = add(b, copysign16(root, b));
    const __mmask16 q0 = _mm512_cmp_ps_mask(q, zero, _CMP_EQ_OQ);
    const __m512 t0 = _mm512_mask_blend_ps(q0, _mm512_div_ps(c, q), zero);
    const __m512 t1 = _mm512_mask_blend_ps(q0, _mm512_div_ps(q, a), zero);
    const __mmask16 swap = _mm512_cmp_ps_mask(t0, t1, _CMP_GT_OQ);
    *lo = _mm512_mask_blend_ps(swap, t0, t1);
    *hi = _mm512_mask_blend_ps(swap, t1, t0);
    return m;
}

// The lanes with t in (t_min, t_max).
inline __mmask16 inside(__m512 t, __m512 t_min, __m512 t_max) {
    return _mm512_cmp_ps_mask(t, t_min, _CMP_GT_OQ) & _mm512_cmp_ps_mask(t, t_max, _CMP_LT_OQ);
}

// intersect_polygon_rect for 16 rays: the lanes that meet rectangle re at *t in (t_min, t_max).
inline __mmask16 rect_hits16(const SimpleRect& re, __m512 ox, __m512 oy, __m512 oz, __m512 dx,
                             __m512 dy, __m512 dz, __m512 t_min, __m512 t_max, __m512* t) {
    const __m512 nx = _mm512_set1_ps(re.normal.x), ny = _mm512_set1_ps(re.normal.y),
                 nz = _mm512_set1_ps(re.normal.z);
    const __m512 denom = dot3(dx, dy, dz, nx, ny, nz);
    const __m512 num =
        dot3(sub(_mm512_set1_ps(re.origin.x), ox), sub(_mm512_set1_ps(re.origin.y), oy),
             sub(_mm512_set1_ps(re.origin.z), oz), nx, ny, nz);
    const __m512 tt = _mm512_div_ps(num, denom);
    *t = tt;
    __mmask16 m =
        _mm512_cmp_ps_mask(denom, _mm512_setzero_ps(), _CMP_NEQ_UQ) & inside(tt, t_min, t_max);
    if (!m) return 0;
    const __m512 o[3] = {ox, oy, oz}, d[3] = {dx, dy, dz};
    const __m512 px = add(o[re.ax], mul(d[re.ax], tt)), py = add(o[re.ay], mul(d[re.ay], tt));
    return m & _mm512_cmp_ps_mask(_mm512_set1_ps(re.bounds.lo[0]), px, _CMP_LE_OQ) &
           _mm512_cmp_ps_mask(px, _mm512_set1_ps(re.bounds.hi[0]), _CMP_LT_OQ) &
           _mm512_cmp_ps_mask(_mm512_set1_ps(re.bounds.lo[1]), py, _CMP_LE_OQ) &
           _mm512_cmp_ps_mask(py, _mm512_set1_ps(re.bounds.hi[1]), _CMP_LT_OQ);
}

// test_simple<false> on 16 rays at once, lane i the ray in lane i of `r`: each sphere's
// sphere_roots_at and intersect_sphere_at choice, then each rectangle's intersect_polygon_rect,
// in the same order and with the same operations (AVX-512 division and square root are
// correctly rounded as the scalar ones are, and this file is compiled without contraction into
// fused multiply-adds), the nearest t so far narrowing each later test. Writes each lane's t and
// primitive id and returns the lanes that hit.
uint32_t nearest16(const PacketRays& r, std::span<const SimpleSphere> spheres,
                   std::span<const SimpleRect> rects, float* t_out, uint32_t* prim_out) {
    const __m512 ox = _mm512_load_ps(r.ox), oy = _mm512_load_ps(r.oy), oz = _mm512_load_ps(r.oz);
    const __m512 dx = _mm512_load_ps(r.dx), dy = _mm512_load_ps(r.dy), dz = _mm512_load_ps(r.dz);
    const __m512 t_min = _mm512_load_ps(r.t_min);
    __m512 t_best = _mm512_load_ps(r.t_max);
    __m512i prim = _mm512_set1_epi32(-1);
    __mmask16 any = 0;
    const __m512 zero = _mm512_setzero_ps();
    const __m512 a = dot3(dx, dy, dz, dx, dy, dz);
    const __mmask16 a_pos = _mm512_cmp_ps_mask(a, zero, _CMP_GT_OQ);
    for (const SimpleSphere& s : spheres) {
        __m512 lo, hi;
        __mmask16 m = sphere_roots16(s, ox, oy, oz, dx, dy, dz, a, a_pos, &lo, &hi);
        if (!m) continue;
        const __mmask16 in0 = inside(lo, t_min, t_best), in1 = inside(hi, t_min, t_best);
        m &= in0 | in1;
        const __m512 t = _mm512_mask_blend_ps(in0, hi, lo);
        t_best = _mm512_mask_blend_ps(m, t_best, t);
        prim = _mm512_mask_blend_epi32(m, prim, _mm512_set1_epi32(int32_t(s.prim)));
        any |= m;
    }
    for (const SimpleRect& re : rects) {
        __m512 tt;
        const __mmask16 m = rect_hits16(re, ox, oy, oz, dx, dy, dz, t_min, t_best, &tt);
        t_best = _mm512_mask_blend_ps(m, t_best, tt);
        prim = _mm512_mask_blend_epi32(m, prim, _mm512_set1_epi32(int32_t(re.prim)));
        any |= m;
    }
    _mm512_store_ps(t_out, t_best);
    _mm512_store_si512(prim_out, prim);
    return any;
}

// The crossings of 16 feelers with the compact lists, lane by lane as transmittance_simple
// counts them over (t_min, t_max): for sphere j, the lanes that cross it at least once into
// once[j] and twice into twice[j] (sphere_crossings_at's answer: 0, 1 or 2); for rectangle j,
// the lanes that cross it into rect[j] (intersect_polygon_rect). Operations as in nearest16.
void crossings16(const PacketRays& r, std::span<const SimpleSphere> spheres,
                 std::span<const SimpleRect> rects, uint16_t* once, uint16_t* twice,
                 uint16_t* rect) {
    const __m512 ox = _mm512_load_ps(r.ox), oy = _mm512_load_ps(r.oy), oz = _mm512_load_ps(r.oz);
    const __m512 dx = _mm512_load_ps(r.dx), dy = _mm512_load_ps(r.dy), dz = _mm512_load_ps(r.dz);
    const __m512 t_min = _mm512_load_ps(r.t_min), t_max = _mm512_load_ps(r.t_max);
    const __m512 zero = _mm512_setzero_ps();
    const __m512 a = dot3(dx, dy, dz, dx, dy, dz);
    const __mmask16 a_pos = _mm512_cmp_ps_mask(a, zero, _CMP_GT_OQ);
    for (size_t j = 0; j < spheres.size(); ++j) {
        const SimpleSphere& s = spheres[j];
        once[j] = twice[j] = 0;
        __m512 lo, hi;
        const __mmask16 m = sphere_roots16(s, ox, oy, oz, dx, dy, dz, a, a_pos, &lo, &hi);
        if (!m) continue;
        const __mmask16 in0 = inside(lo, t_min, t_max), in1 = inside(hi, t_min, t_max);
        once[j] = m & (in0 | in1);
        twice[j] = m & in0 & _mm512_cmp_ps_mask(hi, lo, _CMP_GT_OQ) &
                   _mm512_cmp_ps_mask(hi, t_max, _CMP_LT_OQ);
    }
    for (size_t j = 0; j < rects.size(); ++j) {
        __m512 tt;
        rect[j] = rect_hits16(rects[j], ox, oy, oz, dx, dy, dz, t_min, t_max, &tt);
    }
}
CANDELA_TARGET_END

// A scene of a few primitives (Whitted's two spheres and a floor): every primitive tested, as the
// brute intersector does and in its order (ascending ids, so that ties go the same way), but each
// analytic kind in a loop of its own calling its shape test directly — spheres inline, d·d once
// per ray — and triangles and Bézier pieces through PrimitiveSet, the watertight shear computed
// only when there are any. intersect_surface leaves out a sphere's uv and derivatives (an atan2,
// an acos, sines and cosines), which complete_hit adds when a texture needs them.
class DirectIntersector final : public Intersector {
public:
    explicit DirectIntersector(Geometry&& g) : prims_(std::move(g)) {
        stats_.primitives = prims_.live().size();
        stats_.memory_bytes = prims_.memory_bytes();
        const Geometry& geo = prims_.geometry();
        first_sphere_ = prims_.triangle_count();
        first_quadric_ = first_sphere_ + uint32_t(geo.spheres.size());
        first_disk_ = first_quadric_ + uint32_t(geo.quadrics.size());
        first_polygon_ = first_disk_ + uint32_t(geo.disks.size());
        first_bezier_ = first_polygon_ + uint32_t(geo.polygons.size());
        for (const Sphere& sp : geo.spheres)
            untransformed_.push_back(sp.world_from_object == Mat4::identity() &&
                                     sp.object_from_world == Mat4::identity());
        counts_ = {uint32_t(geo.spheres.size()), uint32_t(geo.quadrics.size()),
                   uint32_t(geo.disks.size()), uint32_t(geo.polygons.size())};
        for (uint32_t p : prims_.live()) {
            if (p < first_sphere_) triangles_.push_back(p);
            if (p >= first_bezier_) pieces_.push_back(p);
        }
        polygon_2d_.resize(geo.polygon_vertices.size());
        for (const Polygon& pg : geo.polygons) {
            const int drop = polygon_drop_axis(pg.normal);
            polygon_drop_.push_back(drop);
            const int ax = drop == 0 ? 1 : 0, ay = drop == 2 ? 1 : 2;
            for (uint32_t i = 0; i < pg.count; ++i) {
                const Vec3f& v = geo.polygon_vertices[pg.first + i];
                polygon_2d_[pg.first + i] = {v[ax], v[ay]};
            }
            PolygonTest pt;
            pt.ax = ax;
            pt.ay = ay;
            pt.rect = projected_rectangle(&polygon_2d_[pg.first], pg.count, &pt.bounds);
            polygon_test_.push_back(pt);
        }
        // Only similarity spheres and axis-aligned rectangles (Whitted's scene): the compact
        // lists that test() and transmittance() then walk instead of the general loops.
        simple_ = triangles_.empty() && pieces_.empty() && geo.quadrics.empty() &&
                  geo.disks.empty() && geo.planes.empty();
        for (const Sphere& sp : geo.spheres) simple_ = simple_ && sp.similarity;
        for (const PolygonTest& pt : polygon_test_) simple_ = simple_ && pt.rect;
        if (simple_) {
            for (uint32_t i = 0; i < counts_.spheres; ++i) {
                const Sphere& sp = geo.spheres[i];
                simple_spheres_.push_back(
                    {sp.world_center, sp.world_radius, first_sphere_ + i, sp.shape});
            }
            for (uint32_t i = 0; i < counts_.polygons; ++i) {
                const Polygon& pg = geo.polygons[i];
                const PolygonTest& pt = polygon_test_[i];
                simple_rects_.push_back({pg.normal, pg.origin, pt.bounds, pt.ax, pt.ay,
                                         first_polygon_ + i, pg.shape, polygon_frame(pg)});
            }
        }
    }

    bool intersect(const Ray& ray, Hit* hit) const override {
        PrimHit best;
        if (!nearest(ray, &best, hit)) return false;
        prims_.finalize(ray, best, hit);
        return true;
    }

    bool intersect_surface(const Ray& ray, Hit* hit) const override {
        PrimHit best;
        if (!nearest(ray, &best, hit)) return false;
        surface_record(ray, best, hit);
        return true;
    }

    // The compact lists' nearest hits for up to 16 rays in the lanes of AVX-512 registers
    // (nearest16: test_simple's operations in its order, lane by lane, so the same t and
    // primitive), then each hit's record as intersect_surface makes it.
    uint32_t intersect_surface_packet(std::span<const Ray> rays, Hit* hit) const override {
        if (!simple_ || !packet_simd_ || rays.size() > kMaxPacket)
            return Intersector::intersect_surface_packet(rays, hit);
        const size_t n = rays.size();
        PacketRays soa;
        to_lanes(rays, &soa);
        alignas(64) float t[kMaxPacket];
        alignas(64) uint32_t prim[kMaxPacket];
        uint32_t mask = nearest16(soa, simple_spheres_, simple_rects_, t, prim);
        mask &= (1u << n) - 1;  // n ≤ kMaxPacket = 16
        const uint32_t tested = uint32_t(prims_.live().size());
        for (size_t i = 0; i < n; ++i) {
            hit[i].nodes_visited = 0;
            hit[i].prims_tested = tested;
            if (mask >> i & 1) surface_record(rays[i], PrimHit{t[i], prim[i], 0, 0}, &hit[i]);
        }
        return mask;
    }

    // Rays into lanes, the unused lanes filled with the first ray (their answers ignored).
    static void to_lanes(std::span<const Ray> rays, PacketRays* soa) {
        for (size_t i = 0; i < kMaxPacket; ++i) {
            const Ray& r = rays[i < rays.size() ? i : 0];
            soa->ox[i] = r.o.x, soa->oy[i] = r.o.y, soa->oz[i] = r.o.z;
            soa->dx[i] = r.d.x, soa->dy[i] = r.d.y, soa->dz[i] = r.d.z;
            soa->t_min[i] = r.t_min, soa->t_max[i] = r.t_max;
        }
    }

    // intersect_surface's record of the nearest hit `best`.
    void surface_record(const Ray& ray, const PrimHit& best, Hit* hit) const {
        if (simple_ && best.prim >= first_polygon_) {  // finalize's record, its frame kept
            const uint32_t i = best.prim - first_polygon_;
            const Polygon& pg = prims_.geometry().polygons[i];
            hit->t = best.t;
            hit->mesh = -1;
            hit->kind = ShapeKind::kPolygon;
            hit->primitive = i;
            hit->shape = pg.shape;
            surface_polygon(pg, simple_rects_[i].frame, ray, best.t, hit);
            return;
        }
        if (best.prim < first_sphere_ || best.prim >= first_quadric_) {
            prims_.finalize(ray, best, hit);  // complete at once
            return;
        }
        const uint32_t i = best.prim - first_sphere_;
        const Sphere& s = prims_.geometry().spheres[i];
        hit->t = best.t;
        hit->kind = ShapeKind::kSphere;
        hit->primitive = i;
        hit->shape = s.shape;
        hit->mesh = -1;
        if (untransformed_[i]) {
            surface_sphere_point_untransformed(s, ray, best.t, hit);
        } else {
            surface_sphere_point(s, ray, best.t, hit);
        }
    }

    void complete_hit(const Ray& ray, Hit* hit) const override {
        if (hit->kind != ShapeKind::kSphere) return;
        surface_sphere(prims_.geometry().spheres[hit->primitive], ray, hit->t, hit);
    }

    bool occluded(const Ray& ray, float t_max) const override {
        PrimHit best;
        best.t = t_max;
        return simple_ ? test_simple<true>(ray, &best) : test<true>(ray, &best);
    }

    // Each analytic primitive's crossings: a sphere's roots on the feeler from one solution of
    // its quadratic, other closed shapes' by asking for the next root after the last one (a
    // deterministic function of the ray, so the root found is never found again); planar ones
    // cross once at most. Triangles would need their mesh's shape id, and Bézier pieces may
    // cross many times: those scenes take the caller's walk.
    bool transmittance(const Ray& ray, std::span<const Vec3f> transmission, int ignore,
                       Vec3f* out) const override {
        if (simple_) return *out = transmittance_simple(ray, transmission, ignore), true;
        if (!triangles_.empty() || !pieces_.empty()) return false;
        const Geometry& geo = prims_.geometry();
        const float t_min = ray.t_min, t_max = ray.t_max;
        FeelerProduct f{transmission, ignore};
        // Up to two crossings of a closed shape whose test(t_from, &t) finds the first root.
        auto closed = [&](int shape, auto&& test) {
            float t0, t1;
            if (!test(t_min, &t0)) return true;
            if (!f.cross(shape)) return false;
            return !test(t0, &t1) || f.cross(shape);
        };
        const float a = dot(ray.d, ray.d);
        for (uint32_t i = 0; i < counts_.spheres; ++i) {
            const Sphere& sp = geo.spheres[i];
            bool through;
            if (sp.similarity) {
                const int n = sphere_crossings_at(sp.world_center, sp.world_radius, ray.o, ray.d, a,
                                                  t_min, t_max);
                through = n == 0 || (f.cross(sp.shape) && (n == 1 || f.cross(sp.shape)));
            } else {
                through = closed(sp.shape, [&](float from, float* t) {
                    return intersect_sphere(sp, ray, from, t_max, t);
                });
            }
            if (!through) return *out = Vec3f(0), true;
        }
        for (uint32_t i = 0; i < counts_.quadrics; ++i) {
            const Quadric& q = geo.quadrics[i];
            const bool through = closed(q.shape, [&](float from, float* t) {
                return intersect_quadric(q, ray, from, t_max, t);
            });
            if (!through) return *out = Vec3f(0), true;
        }
        float t;
        for (uint32_t i = 0; i < counts_.disks; ++i)
            if (intersect_disk(geo.disks[i], ray, t_min, t_max, &t) && !f.cross(geo.disks[i].shape))
                return *out = Vec3f(0), true;
        for (uint32_t i = 0; i < counts_.polygons; ++i)
            if (polygon(i, ray, t_min, t_max, &t) && !f.cross(geo.polygons[i].shape))
                return *out = Vec3f(0), true;
        for (const Plane& pl : geo.planes)
            if (intersect_plane(pl, ray, t_min, t_max, &t) && !f.cross(pl.shape))
                return *out = Vec3f(0), true;
        *out = f.s;
        return true;
    }

    // transmittance_simple for up to 16 feelers: their crossings counted side by side
    // (crossings16), then each lane's product taken over them in transmittance_simple's order.
    bool transmittance_packet(std::span<const Ray> rays, std::span<const Vec3f> transmission,
                              int ignore, Vec3f* out) const override {
        if (!simple_ || !packet_simd_ || rays.size() > kMaxPacket ||
            simple_spheres_.size() > kMaxDirect || simple_rects_.size() > kMaxDirect)
            return Intersector::transmittance_packet(rays, transmission, ignore, out);
        PacketRays soa;
        to_lanes(rays, &soa);
        uint16_t once[kMaxDirect], twice[kMaxDirect], rect[kMaxDirect];
        crossings16(soa, simple_spheres_, simple_rects_, once, twice, rect);
        for (size_t i = 0; i < rays.size(); ++i) {
            FeelerProduct f{transmission, ignore};
            bool through = true;
            for (size_t j = 0; j < simple_spheres_.size() && through; ++j) {
                const int shape = simple_spheres_[j].shape;
                if (once[j] >> i & 1)
                    through = f.cross(shape) && (!(twice[j] >> i & 1) || f.cross(shape));
            }
            for (size_t j = 0; j < simple_rects_.size() && through; ++j)
                if (rect[j] >> i & 1) through = f.cross(simple_rects_[j].shape);
            out[i] = through ? f.s : Vec3f(0);
        }
        return true;
    }

    Kind kind() const override { return Kind::kBrute; }
    BuildStats stats() const override { return stats_; }
    const Geometry& geometry() const override { return prims_.geometry(); }

private:
    // The nearest hit into *best, the cost counters into *hit (as the brute intersector counts).
    bool nearest(const Ray& ray, PrimHit* best, Hit* hit) const {
        best->t = ray.t_max;
        if (simple_) {
            test_simple<false>(ray, best);  // small enough to inline here, unlike test()
        } else {
            test<false>(ray, best);
        }
        hit->nodes_visited = 0;
        hit->prims_tested = uint32_t(prims_.live().size());
        return best->prim != ~0u;
    }

    // Polygon i's test: two interval checks for an axis-aligned rectangle (the same answers as
    // the even–odd test, shapes.h), the even–odd test otherwise.
    bool polygon(uint32_t i, const Ray& ray, float t_min, float t_max, float* t) const {
        const Polygon& pg = prims_.geometry().polygons[i];
        const PolygonTest& pt = polygon_test_[i];
        if (pt.rect)
            return intersect_polygon_rect(pg.normal, pg.origin, pt.bounds, pt.ax, pt.ay, ray, t_min,
                                          t_max, t);
        return intersect_polygon(pg, &polygon_2d_[pg.first], polygon_drop_[i], ray, t_min, t_max,
                                 t);
    }

    // Every primitive over (t_min, best->t), then the planes; kAny: stop at the first hit.
    template <bool kAny>
    bool test(const Ray& ray, PrimHit* best) const {
        if (simple_) return test_simple<kAny>(ray, best);
        const Geometry& geo = prims_.geometry();
        const float t_min = ray.t_min;
        bool any = false;
        auto found = [&](float t, uint32_t prim) {
            *best = {t, prim, 0, 0};
            any = true;
        };
        auto through_set = [&](const std::vector<uint32_t>& ids) {
            const WatertightRay wr(ray);
            for (uint32_t p : ids) {
                if (!prims_.intersect(p, ray, wr, t_min, best)) continue;
                any = true;
                if (kAny) return;
            }
        };
        if (!triangles_.empty()) {
            through_set(triangles_);
            if (kAny && any) return true;
        }
        const float a = dot(ray.d, ray.d);
        for (uint32_t i = 0; i < counts_.spheres; ++i) {
            const Sphere& s = geo.spheres[i];
            float t;
            if (s.similarity ? intersect_sphere_at(s.world_center, s.world_radius, ray.o, ray.d, a,
                                                   t_min, best->t, &t)
                             : intersect_sphere(s, ray, t_min, best->t, &t)) {
                found(t, first_sphere_ + i);
                if (kAny) return true;
            }
        }
        for (uint32_t i = 0; i < counts_.quadrics; ++i) {
            float t;
            if (intersect_quadric(geo.quadrics[i], ray, t_min, best->t, &t)) {
                found(t, first_quadric_ + i);
                if (kAny) return true;
            }
        }
        for (uint32_t i = 0; i < counts_.disks; ++i) {
            float t;
            if (intersect_disk(geo.disks[i], ray, t_min, best->t, &t)) {
                found(t, first_disk_ + i);
                if (kAny) return true;
            }
        }
        for (uint32_t i = 0; i < counts_.polygons; ++i) {
            float t;
            if (polygon(i, ray, t_min, best->t, &t)) {
                found(t, first_polygon_ + i);
                if (kAny) return true;
            }
        }
        if (!pieces_.empty()) {
            through_set(pieces_);
            if (kAny && any) return true;
        }
        if (prims_.has_planes() && prims_.intersect_planes(ray, t_min, best)) any = true;
        return any;
    }

    // test() over the compact lists: the same tests in the same order, the nearest hit kept in
    // a local until the end.
    template <bool kAny>
    bool test_simple(const Ray& ray, PrimHit* best) const {
        const float t_min = ray.t_min, a = dot(ray.d, ray.d);
        float t_best = best->t;
        uint32_t prim = ~0u;
        for (const SimpleSphere& s : simple_spheres_) {
            float t;
            if (intersect_sphere_at(s.center, s.radius, ray.o, ray.d, a, t_min, t_best, &t)) {
                t_best = t;
                prim = s.prim;
                if (kAny) break;
            }
        }
        if (!kAny || prim == ~0u) {
            for (const SimpleRect& r : simple_rects_) {
                float t;
                if (intersect_polygon_rect(r.normal, r.origin, r.bounds, r.ax, r.ay, ray, t_min,
                                           t_best, &t)) {
                    t_best = t;
                    prim = r.prim;
                    if (kAny) break;
                }
            }
        }
        if (prim == ~0u) return false;
        *best = {t_best, prim, 0, 0};
        return true;
    }

    // transmittance() over the compact lists, the same crossings in the same order.
    Vec3f transmittance_simple(const Ray& ray, std::span<const Vec3f> transmission,
                               int ignore) const {
        const float t_min = ray.t_min, t_max = ray.t_max, a = dot(ray.d, ray.d);
        FeelerProduct f{transmission, ignore};
        for (const SimpleSphere& sp : simple_spheres_) {
            const int n = sphere_crossings_at(sp.center, sp.radius, ray.o, ray.d, a, t_min, t_max);
            if (n > 0 && !(f.cross(sp.shape) && (n == 1 || f.cross(sp.shape)))) return Vec3f(0);
        }
        for (const SimpleRect& r : simple_rects_) {
            float t;
            if (intersect_polygon_rect(r.normal, r.origin, r.bounds, r.ax, r.ay, ray, t_min, t_max,
                                       &t) &&
                !f.cross(r.shape))
                return Vec3f(0);
        }
        return f.s;
    }

    PrimitiveSet prims_;
    BuildStats stats_;
    bool simple_ = false;
    bool packet_simd_ = __builtin_cpu_supports("avx512f");  // nearest16 may run
    std::vector<SimpleSphere> simple_spheres_;
    std::vector<SimpleRect> simple_rects_;
    // PrimitiveSet's id ranges (primitives.h): triangles, spheres, quadrics, disks, polygons,
    // Bézier pieces.
    uint32_t first_sphere_ = 0, first_quadric_ = 0, first_disk_ = 0, first_polygon_ = 0,
             first_bezier_ = 0;
    std::vector<uint32_t> triangles_, pieces_;  // their live ids
    std::vector<Vec2f> polygon_2d_;             // polygon vertices with the drop axis removed
    std::vector<int> polygon_drop_;
    struct PolygonTest {
        int ax = 0, ay = 1;  // the kept axes of the projection
        bool rect = false;   // an axis-aligned rectangle in it (shapes.h: projected_rectangle)
        ProjectedRect bounds{};
    };
    std::vector<PolygonTest> polygon_test_;
    std::vector<char> untransformed_;  // per sphere: world_from_object is the identity
    struct {
        uint32_t spheres = 0, quadrics = 0, disks = 0, polygons = 0;
    } counts_;
};

}  // namespace

std::unique_ptr<Intersector> make_direct_intersector(Geometry&& geometry) {
    return std::make_unique<DirectIntersector>(std::move(geometry));
}

}  // namespace candela::accel
