// The Bézier patch intersector (accel/shapes.cpp, intersect_bezier over the pieces of
// accel/primitives.cpp) on the Utah teapot: watertight where patches and pieces meet, hit points
// on the surface with the analytic normal, and the nearest hit of random rays against an
// independent double-precision reference (subdivision to tiny convex hulls, no Newton step).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "candela/accel/intersector.h"
#include "candela/accel/shapes.h"
#include "support/test_random.h"

namespace candela::accel {
namespace {

using testing::random_unit;

// The teapot as the example scene has it (z up turned to y up).
Geometry teapot() {
    Geometry g;
    append_teapot(g, rotate(-0.5f * 3.14159265f, {1, 0, 0}));
    return g;
}

// The analytic unit normal ∂B/∂u × ∂B/∂v at (u, v), in double; at a collapsed edge (the lid's and
// the bottom's centres, where one derivative vanishes) the limit from just inside the domain.
struct D3 {
    double x = 0, y = 0, z = 0;
};
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
D3 to_d(Vec3f v) { return {v.x, v.y, v.z}; }

void bernstein(double t, double b[4], double d[4]) {
    const double s = 1 - t;
    b[0] = s * s * s;
    b[1] = 3 * s * s * t;
    b[2] = 3 * s * t * t;
    b[3] = t * t * t;
    d[0] = -3 * s * s;
    d[1] = 3 * s * s - 6 * s * t;
    d[2] = 6 * s * t - 3 * t * t;
    d[3] = 3 * t * t;
}

D3 eval_d(const BezierPatch& p, double u, double v, D3* du = nullptr, D3* dv = nullptr) {
    double bu[4], du_[4], bv[4], dv_[4];
    bernstein(u, bu, du_);
    bernstein(v, bv, dv_);
    D3 pt, a, b;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            const D3 q = to_d(p.cp[4 * r + c]);
            pt = pt + q * (bu[c] * bv[r]);
            a = a + q * (du_[c] * bv[r]);
            b = b + q * (bu[c] * dv_[r]);
        }
    if (du) *du = a;
    if (dv) *dv = b;
    return pt;
}

D3 analytic_normal(const BezierPatch& p, double u, double v) {
    D3 du, dv;
    eval_d(p, u, v, &du, &dv);
    D3 n = cross(du, dv);
    if (dot(n, n) < 1e-18) {
        const double e = 1e-4;
        eval_d(p, std::clamp(u, e, 1 - e), std::clamp(v, e, 1 - e), &du, &dv);
        n = cross(du, dv);
    }
    return n * (1 / std::sqrt(dot(n, n)));
}

// The split: the pieces of each patch tile [0,1]² (their areas add to one and none is empty), and
// each piece's box and its oriented box hold the surface over its domain (dense samples of the
// patch itself, not of the piece's own control points).
TEST(Bezier, PiecesTileThePatchAndTheirBoundsHoldIt) {
    const Geometry g = teapot();
    for (uint32_t i = 0; i < g.patches.size(); ++i) {
        std::vector<BezierPiece> pieces;
        split_bezier_patch(g.patches[i], i, &pieces);
        ASSERT_FALSE(pieces.empty());
        double area = 0;
        for (const BezierPiece& pc : pieces) {
            ASSERT_EQ(pc.patch, i);
            ASSERT_LT(pc.u0, pc.u1);
            ASSERT_LT(pc.v0, pc.v1);
            area += double(pc.u1 - pc.u0) * (pc.v1 - pc.v0);
            const Bounds3f b = bounds_of(pc);
            for (int a = 0; a <= 10; ++a)
                for (int c = 0; c <= 10; ++c) {
                    const float u = pc.u0 + (pc.u1 - pc.u0) * a / 10;
                    const float v = pc.v0 + (pc.v1 - pc.v0) * c / 10;
                    const Vec3f q = bezier_eval(g.patches[i].cp, u, v);
                    for (int k = 0; k < 3; ++k) {
                        ASSERT_GE(q[k], b.lo[k]);
                        ASSERT_LE(q[k], b.hi[k]);
                        const float d = dot(q, pc.axis[k]);
                        ASSERT_GE(d, pc.lo[k]);
                        ASSERT_LE(d, pc.hi[k]);
                    }
                }
        }
        EXPECT_NEAR(area, 1.0, 1e-9);
        // Flat pieces: the teapot's patches split at least once, none into thousands.
        EXPECT_GT(pieces.size(), 1u);
        EXPECT_LT(pieces.size(), 1000u);
    }
}

// Rays aimed at a point p of the surface from random directions (none within ~3° of the tangent
// plane, where a hit is ill-conditioned): the nearest hit can be no farther than p. Returns how
// many of `count` rays found nothing at p's distance or nearer.
int misses_at(const Intersector& s, Vec3f p, D3 n, std::mt19937& rng, int count) {
    int misses = 0;
    for (int i = 0; i < count;) {
        const Vec3f d = random_unit(rng);
        if (std::fabs(dot(to_d(d), n)) < 0.05) continue;
        ++i;
        const float dist = 6;
        const Ray r(p - d * dist, d);
        Hit h;
        if (!s.intersect(r, &h) || h.t > dist * (1 + 1e-5f)) ++misses;
    }
    return misses;
}

TEST(Bezier, RaysAtPatchEdgesAndCornersNeverMiss) {
    const Geometry g = teapot();
    auto s = make_intersector(Kind::kBvh, g);
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u01(0, 1);
    int rays = 0, misses = 0;
    for (const BezierPatch& p : g.patches) {
        // The four corners (where four patches meet, or a collapsed edge's pole) and points on
        // the four edges, each at the parameters that patch and its neighbour share exactly.
        std::vector<std::pair<float, float>> uv = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
        for (int k = 0; k < 6; ++k) {
            const float a = u01(rng);
            uv.insert(uv.end(), {{a, 0}, {a, 1}, {0, a}, {1, a}});
        }
        // Where the intersector's own pieces meet inside the patch: quarters, eighths.
        for (float a : {0.25f, 0.5f, 0.75f, 0.125f})
            uv.insert(uv.end(), {{a, u01(rng)}, {u01(rng), a}, {a, a}});
        for (auto [a, b] : uv) {
            const Vec3f q = bezier_eval(p.cp, a, b);
            misses += misses_at(*s, q, analytic_normal(p, a, b), rng, 24);
            rays += 24;
        }
    }
    EXPECT_EQ(misses, 0) << "of " << rays << " rays";
}

// The reference: every patch subdivided in double precision, in an orthonormal frame about the
// ray, until its control-point hull is a hundred-millionth of the teapot across — the convex hull
// holds the surface, so the nearest such hull that still holds the ray is the nearest hit, to
// that size. No Newton step, no float. Returns t (or infinity) and the patch and (u, v).
struct RefHit {
    double t = INFINITY;
    int patch = -1;
    double u = 0, v = 0;
};

struct RefNode {
    D3 cp[16];
    double u0, u1, v0, v1;
};

void halve(const D3* a, int stride, D3* lo, D3* hi) {
    const D3 p0 = a[0], p1 = a[stride], p2 = a[2 * stride], p3 = a[3 * stride];
    const D3 p01 = (p0 + p1) * 0.5, p12 = (p1 + p2) * 0.5, p23 = (p2 + p3) * 0.5;
    const D3 p012 = (p01 + p12) * 0.5, p123 = (p12 + p23) * 0.5, m = (p012 + p123) * 0.5;
    lo[0] = p0;
    lo[stride] = p01;
    lo[2 * stride] = p012;
    lo[3 * stride] = m;
    hi[0] = m;
    hi[stride] = p123;
    hi[2 * stride] = p23;
    hi[3 * stride] = p3;
}

RefHit reference_hit(const Geometry& g, const Ray& ray, double leaf) {
    const double dl = std::sqrt(dot(to_d(ray.d), to_d(ray.d)));
    const D3 dz = to_d(ray.d) * (1 / dl);
    D3 a = std::fabs(dz.x) < 0.9 ? D3{1, 0, 0} : D3{0, 1, 0};
    a = a - dz * dot(a, dz);
    const D3 dx = a * (1 / std::sqrt(dot(a, a))), dy = cross(dz, dx);
    RefHit best;
    for (size_t p = 0; p < g.patches.size(); ++p) {
        std::vector<RefNode> stack(1);
        for (int i = 0; i < 16; ++i) {
            const D3 q = to_d(g.patches[p].cp[i]) - to_d(ray.o);
            stack[0].cp[i] = {dot(q, dx), dot(q, dy), dot(q, dz)};
        }
        stack[0].u0 = stack[0].v0 = 0;
        stack[0].u1 = stack[0].v1 = 1;
        while (!stack.empty()) {
            const RefNode n = stack.back();
            stack.pop_back();
            D3 lo = n.cp[0], hi = n.cp[0];
            for (const D3& q : n.cp) {
                lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
                hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
            }
            if (lo.x > 0 || hi.x < 0 || lo.y > 0 || hi.y < 0) continue;
            if (hi.z <= 0 || lo.z / dl >= best.t) continue;
            if (std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}) < leaf) {
                best = {0.5 * (lo.z + hi.z) / dl, int(p), 0.5 * (n.u0 + n.u1), 0.5 * (n.v0 + n.v1)};
                continue;
            }
            RefNode k[4];
            D3 l[16], h[16];
            for (int r = 0; r < 4; ++r) halve(n.cp + 4 * r, 1, l + 4 * r, h + 4 * r);
            for (int c = 0; c < 4; ++c) {
                halve(l + c, 4, k[0].cp + c, k[1].cp + c);
                halve(h + c, 4, k[2].cp + c, k[3].cp + c);
            }
            const double um = 0.5 * (n.u0 + n.u1), vm = 0.5 * (n.v0 + n.v1);
            k[0].u0 = n.u0;
            k[0].u1 = um;
            k[0].v0 = n.v0;
            k[0].v1 = vm;
            k[1].u0 = n.u0;
            k[1].u1 = um;
            k[1].v0 = vm;
            k[1].v1 = n.v1;
            k[2].u0 = um;
            k[2].u1 = n.u1;
            k[2].v0 = n.v0;
            k[2].v1 = vm;
            k[3].u0 = um;
            k[3].u1 = n.u1;
            k[3].v0 = vm;
            k[3].v1 = n.v1;
            stack.insert(stack.end(), k, k + 4);
        }
    }
    return best;
}

// Random rays from around the teapot at random points of its bounds, and rays through the example
// scene's camera pixels on the rim: the nearest hit against the reference. Where the reference
// hits steeper than ~3° to the surface, the intersector hits at the same t; it never hits where
// the reference finds nothing, nor nearer than it; its hit lies on the surface, on the ray, with
// the analytic normal.
TEST(Bezier, NearestHitMatchesADoublePrecisionReference) {
    const Geometry g = teapot();
    auto s = make_intersector(Kind::kBvh, g);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u01(0, 1);
    const Bounds3f b = g.bounds();
    std::vector<Ray> rays;
    for (int i = 0; i < 1500; ++i) {
        const Vec3f o = b.center() + random_unit(rng) * 8.0f;
        rays.emplace_back(o, b.lo + Vec3f{u01(rng), u01(rng), u01(rng)} * b.diagonal() - o);
    }
    // scenes/teapot.json's camera at 640×480, the rows around the rim's seam with the body.
    const Vec3f eye{0, 4.2f, 8.5f}, at{0, 1.3f, 0};
    const Vec3f w = normalize(eye - at), ru = normalize(cross({0, 1, 0}, w)), up = cross(w, ru);
    const float th = std::tan(0.5f * 38 * 3.14159265f / 180);
    for (int y = 165; y < 180; ++y)
        for (int x = 180; x < 460; x += 3) {
            const float px = (2 * (x + 0.5f) / 640 - 1) * th * 640 / 480;
            const float py = (1 - 2 * (y + 0.5f) / 480) * th;
            rays.emplace_back(eye, ru * px + up * py - w);
        }
    int ref_hits = 0, steep = 0;
    for (const Ray& r : rays) {
        const RefHit ref = reference_hit(g, r, 1e-8);
        Hit h;
        const bool hit = s->intersect(r, &h);
        const double tol = 1e-5 * (1 + ref.t * length(r.d));
        if (hit) {
            ASSERT_LT(ref.t, INFINITY) << "a hit where the reference finds none";
            EXPECT_GE(h.t, ref.t - tol / length(r.d)) << "nearer than the nearest hit";
            const BezierPatch& p = g.patches[h.primitive];
            const D3 on = eval_d(p, h.uv.x, h.uv.y);
            EXPECT_LT(std::sqrt(dot(on - to_d(h.p), on - to_d(h.p))), 1e-5);
            const D3 along = to_d(r.o) + to_d(r.d) * h.t - on;
            EXPECT_LT(std::sqrt(dot(along, along)), 1e-4);
            const D3 n = analytic_normal(p, h.uv.x, h.uv.y);
            EXPECT_GT(dot(n, to_d(h.ng)), 1 - 1e-5);
        }
        if (ref.t == INFINITY) continue;
        ++ref_hits;
        const D3 n = analytic_normal(g.patches[ref.patch], ref.u, ref.v);
        if (std::fabs(dot(n, to_d(r.d))) < 0.05 * length(r.d)) continue;
        ++steep;
        ASSERT_TRUE(hit) << "missed the reference hit at t = " << ref.t;
        EXPECT_NEAR(h.t * length(r.d), ref.t * length(r.d), tol);
    }
    EXPECT_GT(steep, 2000);
    EXPECT_GT(ref_hits, steep);
}

}  // namespace
}  // namespace candela::accel
