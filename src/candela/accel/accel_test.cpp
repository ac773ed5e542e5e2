// Every acceleration structure against brute force: random scenes, random and adversarial rays,
// watertightness on closed meshes, occluded() against intersect().
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "candela/accel/bvh_query.h"
#include "candela/accel/intersector.h"
#include "candela/accel/structures.h"
#include "support/test_geometry.h"
#include "support/test_rays.h"
#include "support/test_random.h"
#include "candela/core/error.h"

namespace candela::accel {
namespace {

// Candela's own structures share the exact primitive tests with brute force, so they must agree
// on every ray; Embree has its own triangle test and is checked apart, statistically.
std::vector<Kind> structures() { return {Kind::kBvh, Kind::kGrid, Kind::kOctree}; }

using testing::random_unit;

// A soup of random triangles of mixed sizes plus adversarial ones: zero-area (collinear and
// repeated vertices), duplicated and coplanar overlapping triangles, axis-aligned ones.
Geometry random_soup(uint32_t seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1, 1);
    TriangleMesh m;
    for (int i = 0; i < count; ++i) {
        Vec3f c{u(rng), u(rng), u(rng)};
        float s = (i % 10 == 0) ? 0.6f : 0.08f;
        for (int k = 0; k < 3; ++k) m.positions.push_back(c + Vec3f{u(rng), u(rng), u(rng)} * s);
    }
    auto add = [&](Vec3f a, Vec3f b, Vec3f c) {
        m.positions.push_back(a);
        m.positions.push_back(b);
        m.positions.push_back(c);
    };
    add({0, 0, 0}, {0.5f, 0.5f, 0.5f}, {1, 1, 1});        // collinear
    add({0.2f, 0.1f, 0}, {0.2f, 0.1f, 0}, {0.4f, 0, 0});  // repeated vertex
    add({-0.5f, -0.5f, 0.3f}, {0.5f, -0.5f, 0.3f}, {0, 0.5f, 0.3f});
    add({-0.5f, -0.5f, 0.3f}, {0.5f, -0.5f, 0.3f}, {0, 0.5f, 0.3f});     // duplicate
    add({-0.3f, -0.6f, 0.3f}, {0.7f, -0.4f, 0.3f}, {0.1f, 0.6f, 0.3f});  // coplanar, overlapping
    add({-1, -1, -0.9f}, {1, -1, -0.9f}, {1, 1, -0.9f});                 // axis-aligned
    add({-1, -1, -0.9f}, {1, 1, -0.9f}, {-1, 1, -0.9f});
    for (uint32_t i = 0; i < m.positions.size(); ++i) m.indices.push_back(i);
    m.shape = 0;
    Geometry g;
    g.meshes.push_back(std::move(m));
    return g;
}

// Every shape kind at once.
Geometry mixed_scene(uint32_t seed) {
    Geometry g = random_soup(seed, 300);
    std::mt19937 rng(seed + 1);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 20; ++i)
        append_sphere(g, {u(rng), u(rng), u(rng)}, 0.05f + 0.1f * std::fabs(u(rng)), {}, 1);
    append_sphere(g, {0, 0, 0}, 1, scale({0.3f, 0.1f, 0.2f}) * translate({2, 1, 0}), 1);
    Quadric q = make_cylinder(0.2f, -0.3f, 0.3f);
    set_transform(q, translate({0.5f, 0.5f, -0.5f}) * rotate(0.7f, {1, 0, 0}));
    append_quadric(g, q, 2);
    q = make_cone(0.3f, 0.5f);
    set_transform(q, translate({-0.5f, 0.2f, 0.4f}));
    append_quadric(g, q, 2);
    q = make_paraboloid(0.3f, 0.4f);
    set_transform(q, translate({-0.6f, -0.6f, -0.2f}));
    append_quadric(g, q, 2);
    q = make_hyperboloid(0.1f, 0.2f, -0.3f, 0.3f);
    set_transform(q, translate({0.6f, -0.5f, 0.5f}));
    append_quadric(g, q, 2);
    append_quadric(g, make_ellipsoid({0.2f, 0.1f, 0.3f}), 2);
    for (int i = 0; i < 10; ++i)
        append_disk(g, {u(rng), u(rng), u(rng)}, random_unit(rng), 0.2f, i % 2 ? 0.05f : 0, 3);
    testing::append_concave_pentagon(g, 4);
    append_rectangle(g, {0.1f, -0.9f, -0.8f}, {0.5f, 0, 0.1f}, {0, 0.4f, 0}, 4);
    append_teapot(g, translate({0.3f, 0.3f, 0.2f}) * scale(Vec3f(0.12f)), 5);
    append_plane(g, {0, -1.5f, 0}, {0.1f, 1, 0}, 6);
    return g;
}

using testing::random_rays;

struct Reference {
    std::vector<Hit> hits;
    std::vector<char> hit;
};

Reference trace_all(const Intersector& s, const std::vector<Ray>& rays) {
    Reference r;
    r.hits.resize(rays.size());
    r.hit.resize(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) r.hit[i] = s.intersect(rays[i], &r.hits[i]);
    return r;
}

void expect_same(const Reference& ref, const Intersector& test, const std::vector<Ray>& rays,
                 bool check_occluded) {
    int mismatches = 0;
    for (size_t i = 0; i < rays.size() && mismatches < 10; ++i) {
        const Ray& r = rays[i];
        const Hit& a = ref.hits[i];
        const bool ha = ref.hit[i];
        Hit b;
        bool hb = test.intersect(r, &b);
        bool ok = ha == hb;
        if (ok && ha) {
            // Same t; the same surface too unless two meet at that very t (duplicates, coplanar
            // overlaps, shared edges), where either is right.
            float tol = 2e-5f * std::max(1.0f, std::fabs(a.t)) * std::max(1.0f, length(r.d));
            ok = std::fabs(a.t - b.t) <= tol;
        }
        if (!ok) {
            ++mismatches;
            ADD_FAILURE() << kind_name(test.kind()) << " ray " << i << " o=(" << r.o.x << ","
                          << r.o.y << "," << r.o.z << ") d=(" << r.d.x << "," << r.d.y << ","
                          << r.d.z << ") brute " << ha << " t=" << a.t << " prim " << a.primitive
                          << " kind " << int(a.kind) << " vs " << hb << " t=" << b.t << " prim "
                          << b.primitive << " kind " << int(b.kind);
        }
        if (check_occluded) {
            // occluded() over (t_min, t_max) must agree with the nearest hit; away from the hit
            // distance itself, where rounding may decide either way.
            if (ha && i % 2 && a.t * 0.5f <= r.t_min) continue;
            float t_max = ha ? a.t * (i % 2 ? 0.5f : 1.5f) : r.t_max;
            bool expect = ha && a.t < t_max;
            if (test.occluded(r, t_max) != expect) {
                ++mismatches;
                ADD_FAILURE() << kind_name(test.kind()) << " occluded disagrees on ray " << i;
            }
        }
    }
    EXPECT_EQ(mismatches, 0);
}

void expect_same(const Intersector& reference, const Intersector& test,
                 const std::vector<Ray>& rays, bool check_occluded) {
    expect_same(trace_all(reference, rays), test, rays, check_occluded);
}

TEST(Accel, EveryStructureMatchesBruteForceOnTriangleSoups) {
    Geometry g = random_soup(7, 1000);
    std::vector<Ray> rays = random_rays(g, 11, 100000);
    Reference ref = trace_all(*make_intersector(Kind::kBrute, g), rays);
    for (Kind k : structures()) {
        SCOPED_TRACE(kind_name(k));
        auto s = make_intersector(k, g);
        expect_same(ref, *s, rays, true);
    }
}

TEST(Accel, EveryStructureMatchesBruteForceOnMixedShapes) {
    Geometry g = mixed_scene(3);
    std::vector<Ray> rays = random_rays(g, 5, 20000);
    Reference ref = trace_all(*make_intersector(Kind::kBrute, g), rays);
    for (Kind k : structures()) {
        SCOPED_TRACE(kind_name(k));
        auto s = make_intersector(k, g);
        expect_same(ref, *s, rays, true);
    }
}

bool same_vec(Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
bool same_bits(Vec3f a, Vec3f b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The few-primitive path of make_intersector(kBvh) (make_direct_intersector, any count here):
// bit for bit the brute intersector's hits, occluded() agreeing, and its lazy records — the hit
// of intersect_surface, then complete_hit — the very same values.
TEST(Accel, DirectIntersectorIsBruteForceBitForBit) {
    for (uint32_t seed : {3u, 8u}) {
        Geometry g = mixed_scene(seed);
        std::vector<Ray> rays = random_rays(g, seed + 40, 3000);
        auto brute = make_intersector(Kind::kBrute, g);
        auto direct = make_direct_intersector(Geometry(g));
        expect_same(*brute, *direct, rays, true);
        int mismatches = 0;
        for (size_t i = 0; i < rays.size() && mismatches < 10; ++i) {
            Hit a, b, c;
            const bool ha = brute->intersect(rays[i], &a);
            const bool hb = direct->intersect(rays[i], &b);
            const bool hc = direct->intersect_surface(rays[i], &c);
            bool ok = ha == hb && ha == hc && a.prims_tested == c.prims_tested;
            if (ok && ha) {
                ok = a.t == b.t && a.t == c.t && a.shape == c.shape && a.kind == c.kind &&
                     a.primitive == c.primitive && a.mesh == c.mesh && same_vec(a.p, c.p) &&
                     same_vec(a.ng, c.ng) && same_vec(a.ns, c.ns) && same_vec(a.p, b.p) &&
                     same_vec(a.dpdu, b.dpdu) && a.uv.x == b.uv.x && a.uv.y == b.uv.y;
                direct->complete_hit(rays[i], &c);
                ok = ok && a.uv.x == c.uv.x && a.uv.y == c.uv.y && same_vec(a.dpdu, c.dpdu) &&
                     same_vec(a.dpdv, c.dpdv) && same_vec(a.p, c.p) && same_vec(a.ng, c.ng);
            }
            if (!ok) {
                ++mismatches;
                ADD_FAILURE() << "ray " << i << ": brute " << ha << " kind " << int(a.kind)
                              << " prim " << a.primitive << " t=" << a.t << " vs direct " << hb
                              << "/" << hc << " kind " << int(c.kind) << " prim " << c.primitive
                              << " t=" << c.t;
            }
        }
        EXPECT_EQ(mismatches, 0);
    }
}

// make_intersector(kBvh) takes the direct path for a scene of a few primitives, and its hits are
// those of the brute intersector there too.
TEST(Accel, FewPrimitivesAreTestedDirectly) {
    Geometry g;
    append_sphere(g, {0, 0, 0}, 1, {}, 0);
    append_sphere(g, {0.5f, 0.2f, 0.1f}, 0.3f, scale({1, 2, 1}), 1);  // not a similarity
    append_rectangle(g, {-2, -1, -2}, {4, 0, 0}, {0, 0, 4}, 2);
    append_disk(g, {0, 1.5f, 0}, {0, 1, 0}, 0.5f, 0.1f, 3);
    append_plane(g, {0, -3, 0}, {0, 1, 0}, 4);
    auto bvh = make_intersector(Kind::kBvh, g);
    EXPECT_EQ(bvh->kind(), Kind::kBrute);
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> u(-3, 3);
    auto brute = make_intersector(Kind::kBrute, g);
    int agree = 0, n = 5000;
    for (int i = 0; i < n; ++i) {
        Vec3f o{u(rng), u(rng), u(rng)}, target{u(rng) / 3, u(rng) / 3, u(rng) / 3};
        Ray r(o, target - o);
        Hit a, b;
        const bool ha = brute->intersect(r, &a), hb = bvh->intersect_surface(r, &b);
        if (ha == hb && (!ha || (a.t == b.t && a.shape == b.shape && same_vec(a.p, b.p)))) ++agree;
        EXPECT_EQ(brute->occluded(r, 1.0f), bvh->occluded(r, 1.0f));
    }
    EXPECT_EQ(agree, n);
}

// The direct intersector's one-pass transmittance against a walk from hit to hit with the brute
// intersector (each crossing's shape multiplied in; a ray's interval restarted just past the hit),
// on rays that do not meet two surfaces within that step of each other.
TEST(Accel, DirectTransmittanceIsTheProductOverEveryCrossing) {
    Geometry g;
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> u(-1, 1);
    int shape = 0;
    for (int i = 0; i < 3; ++i)
        append_sphere(g, {u(rng), u(rng), u(rng)}, 0.3f + 0.2f * std::fabs(u(rng)), {}, shape++);
    append_sphere(g, {0, 0, 0}, 1, scale({0.3f, 0.5f, 0.2f}) * translate({1, 0.5f, 0}), shape++);
    Quadric q = make_cylinder(0.3f, -0.4f, 0.4f);
    set_transform(q, translate({-0.5f, 0.3f, 0.2f}) * rotate(0.5f, {1, 0, 0}));
    append_quadric(g, q, shape++);
    append_disk(g, {0.2f, -0.5f, 0.1f}, {0.3f, 1, 0.2f}, 0.6f, 0.1f, shape++);
    append_rectangle(g, {-1, -1, -0.9f}, {2, 0, 0}, {0, 2, 0.2f}, shape++);
    append_plane(g, {0, -1.5f, 0}, {0.1f, 1, 0}, shape++);
    const int opaque = 1;  // one shape blocks everything
    std::vector<Vec3f> kt;
    for (int i = 0; i < shape; ++i)
        kt.push_back(i == opaque ? Vec3f(0) : Vec3f{0.9f, 0.7f + 0.05f * i, 0.5f});
    const int ignore = 2;
    auto brute = make_intersector(Kind::kBrute, g);
    auto direct = make_direct_intersector(Geometry(g));
    Vec3f unused;
    EXPECT_FALSE(make_intersector(Kind::kBrute, g)->transmittance(Ray(), kt, -1, &unused));
    int n = 0, agree = 0, blocked = 0, through = 0;
    for (int i = 0; i < 4000; ++i) {
        const Vec3f o{2 * u(rng), 2 * u(rng), 2 * u(rng)}, target{u(rng), u(rng), u(rng)};
        const Ray r(o, (target - o) * 2.0f, 0, i % 2 ? 1.0f : INFINITY);
        Vec3f expect(1);
        bool clean = true;
        Ray walk = r;
        for (int k = 0; k < 64; ++k) {
            Hit h;
            if (!brute->intersect(walk, &h)) break;
            const float step = 1e-3f * std::max(1.0f, h.t);
            Hit next;
            Ray probe = walk;
            probe.t_min = h.t;
            if (brute->intersect(probe, &next) && next.t < h.t + step) clean = false;
            if (h.shape != ignore) expect = expect * kt[size_t(h.shape)];
            walk.t_min = h.t + step;
        }
        if (!clean) continue;
        ++n;
        Vec3f got;
        ASSERT_TRUE(direct->transmittance(r, kt, ignore, &got));
        const Vec3f e = expect - got;
        if (std::max({std::fabs(e.x), std::fabs(e.y), std::fabs(e.z)}) <= 1e-5f) ++agree;
        if (max_component(expect) == 0)
            ++blocked;
        else if (max_component(expect) < 1)
            ++through;
    }
    EXPECT_GE(agree, n * 999 / 1000);
    EXPECT_GT(blocked, n / 20);
    EXPECT_GT(through, n / 20);
}

// Whitted's kind of scene: a floor and a wall (axis-aligned rectangles), two similarity spheres
// and a sphere under a uniform scale — only the direct intersector's compact lists.
Geometry whitted_like_geometry() {
    Geometry g;
    append_rectangle(g, {-8, 0, -10}, {16, 0, 0}, {0, 0, 16}, 0);
    append_sphere(g, {1.2f, 1.2f, -1.2f}, 1.2f, {}, 1);
    append_sphere(g, {-0.5f, 1, 1.2f}, 0.9f, {}, 2);
    append_rectangle(g, {-3, 0, -3}, {0, 3, 0}, {6, 0, 0}, 3);  // a wall in z = −3
    append_sphere(g, {0, 0, 0}, 1, translate({0.5f, 2.5f, 0}) * scale({0.5f, 0.5f, 0.5f}), 4);
    return g;
}

// Only similarity spheres and axis-aligned rectangles (Whitted's scene): the direct intersector's
// compact loops give the brute intersector's hits and occlusion bit for bit, and the general
// loops' transmittance (forced by a disk that no ray reaches) bit for bit.
TEST(Accel, DirectSpheresAndRectanglesAreTheGeneralPath) {
    Geometry g = whitted_like_geometry();
    Geometry general = g;
    append_disk(general, {900, 900, 900}, {0, 1, 0}, 1e-3f, 0, 5);
    const std::vector<Vec3f> kt = {
        Vec3f(0), Vec3f(0), {0.9f, 0.8f, 0.7f}, {0.5f, 0.5f, 0.5f}, {0.8f, 0.9f, 1}};
    auto brute = make_intersector(Kind::kBrute, g);
    auto direct = make_direct_intersector(Geometry(g));
    auto slow = make_direct_intersector(std::move(general));
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-4, 4);
    int hits = 0, through = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3f o{u(rng), u(rng) + 2, u(rng)}, target{u(rng) / 2, u(rng) / 2 + 1, u(rng) / 2};
        const Ray r(o, target - o, 0, i % 2 ? 1.0f : INFINITY);
        Hit a, b;
        const bool ha = brute->intersect(r, &a), hb = direct->intersect_surface(r, &b);
        ASSERT_EQ(ha, hb) << i;
        if (ha) {
            ++hits;
            ASSERT_EQ(a.t, b.t) << i;
            EXPECT_EQ(a.shape, b.shape);
            EXPECT_TRUE(same_vec(a.p, b.p));
        }
        EXPECT_EQ(brute->occluded(r, r.t_max), direct->occluded(r, r.t_max)) << i;
        for (int ignore : {-1, 2}) {
            Vec3f x, y;
            ASSERT_TRUE(direct->transmittance(r, kt, ignore, &x));
            ASSERT_TRUE(slow->transmittance(r, kt, ignore, &y));
            EXPECT_TRUE(same_vec(x, y)) << i;
            if (max_component(x) > 0 && max_component(x) < 1) ++through;
        }
    }
    EXPECT_GT(hits, 5000);
    EXPECT_GT(through, 500);
}

// A packet of up to 16 rays (the direct intersector's AVX-512 lanes over its compact lists) finds
// what intersect_surface finds ray by ray, bit for bit: t, the surface, its point and normals —
// also for rays that start on a surface, a zero direction, empty intervals, partial packets; and
// as shadow feelers, transmittance's products.
TEST(Accel, DirectPacketIsOneRayAtATimeBitForBit) {
    Geometry g = whitted_like_geometry();
    auto direct = make_direct_intersector(Geometry(g));
    const std::vector<Vec3f> kt = {
        Vec3f(0), Vec3f(0), {0.9f, 0.8f, 0.7f}, {0.5f, 0.5f, 0.5f}, {0.8f, 0.9f, 1}};
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-4, 4);
    int hits = 0, through = 0, blocked = 0;
    for (int round = 0; round < 3000; ++round) {
        const size_t n = 1 + size_t(round) % Intersector::kMaxPacket;
        Ray rays[Intersector::kMaxPacket];
        for (size_t i = 0; i < n; ++i) {
            const Vec3f o{u(rng), u(rng) + 2, u(rng)},
                target{u(rng) / 2, u(rng) / 2 + 1, u(rng) / 2};
            rays[i] = Ray(o, target - o, 0, (round + int(i)) % 3 ? INFINITY : 1.0f);
            // Every 23rd ray of each kind: no direction, an empty interval, an origin on the
            // floor, an origin on a sphere, a direction parallel to the floor.
            const int special = (round * 7 + int(i)) % 23;
            if (special == 0) rays[i].d = Vec3f(0);
            if (special == 1) rays[i].t_min = rays[i].t_max = 0.5f;
            if (special == 2) rays[i].o = {0.3f, 0, 0.2f};
            if (special == 3) rays[i].o = {1.2f, 2.4f, -1.2f};
            if (special == 4) rays[i].d = {u(rng), 0, u(rng)};
        }
        Hit packet[Intersector::kMaxPacket];
        const uint32_t found = direct->intersect_surface_packet({rays, n}, packet);
        ASSERT_EQ(found >> n, 0u);
        for (size_t i = 0; i < n; ++i) {
            Hit one;
            const bool h = direct->intersect_surface(rays[i], &one);
            ASSERT_EQ(h, bool(found >> i & 1)) << round << " " << i;
            EXPECT_EQ(one.prims_tested, packet[i].prims_tested);
            if (!h) continue;
            ++hits;
            ASSERT_TRUE(same_bits(Vec3f(one.t), Vec3f(packet[i].t))) << round << " " << i;
            EXPECT_EQ(one.shape, packet[i].shape);
            EXPECT_EQ(one.primitive, packet[i].primitive);
            EXPECT_EQ(one.kind, packet[i].kind);
            EXPECT_TRUE(same_bits(one.p, packet[i].p));
            EXPECT_TRUE(same_bits(one.ng, packet[i].ng));
            EXPECT_TRUE(same_bits(one.ns, packet[i].ns));
        }
        // The same rays as shadow feelers: transmittance_packet's products are transmittance's.
        for (int ignore : {-1, 2}) {
            Vec3f out[Intersector::kMaxPacket];
            ASSERT_TRUE(direct->transmittance_packet({rays, n}, kt, ignore, out));
            for (size_t i = 0; i < n; ++i) {
                Vec3f one;
                ASSERT_TRUE(direct->transmittance(rays[i], kt, ignore, &one));
                ASSERT_TRUE(same_bits(one, out[i])) << round << " " << i << " " << ignore;
                if (max_component(one) > 0 && max_component(one) < 1) ++through;
                if (max_component(one) == 0) ++blocked;
            }
        }
    }
    EXPECT_GT(hits, 10000);
    EXPECT_GT(through, 2000);
    EXPECT_GT(blocked, 2000);
}

// A feeler sees through at most kMaxFeelerCrossings surfaces, in the compact and the general
// loops alike: a stack of that many clear panes lets kt^n through, one more blocks it.
TEST(Accel, TransmittanceSeesThroughAtMostTheCrossingLimit) {
    for (int extra : {0, 1}) {
        for (bool general : {false, true}) {
            Geometry g;
            const int n = kMaxFeelerCrossings + extra;
            for (int i = 0; i < n; ++i)
                append_rectangle(g, {-1, float(i) * 0.1f, -1}, {2, 0, 0}, {0, 0, 2}, i);
            if (general) append_disk(g, {900, 900, 900}, {0, 1, 0}, 1e-3f, 0, n);
            const std::vector<Vec3f> kt(size_t(n) + 1, Vec3f(0.5f));
            auto direct = make_direct_intersector(std::move(g));
            Vec3f got;
            ASSERT_TRUE(direct->transmittance(Ray({0, -1, 0}, {0, 1, 0}), kt, -1, &got));
            EXPECT_EQ(got.x, extra ? 0.0f : std::pow(0.5f, float(n))) << general;
        }
    }
}

TEST(Accel, BruteForceAgreesWithItselfOnOccluded) {
    Geometry g = mixed_scene(9);
    auto brute = make_intersector(Kind::kBrute, g);
    expect_same(*brute, *brute, random_rays(g, 2, 2000), true);
}

// The node widths the processor can run: 4 (SSE2) always, 8 where it has AVX2.
std::vector<int> bvh_widths() {
    std::vector<int> w = {4};
    if (bvh_avx2_available()) w.push_back(8);
    return w;
}

std::unique_ptr<Intersector> make_bvh(const Geometry& g, int width) {
    return make_bvh_intersector(Geometry(g), width);
}

// A closed mesh (a subdivided cube with shared vertices, far from the origin): rays from inside
// through every vertex and every edge midpoint must hit — a gap would let them escape. Also
// 10⁵ from the origin, where a float's ulp is 2⁻⁷; the BVH at both widths among the structures.
// (Without both the boxes' padding and Ize's far scaling the BVH misses such rays.)
TEST(Accel, WatertightOnSharedEdgesAndVertices) {
    for (float offset : {0.0f, 1000.0f, 1e5f}) {
        TriangleMesh m;
        const int n = 8;
        auto idx = [&](Vec3f p) {
            m.positions.push_back(p + Vec3f(offset));
            return uint32_t(m.positions.size() - 1);
        };
        // Six faces of a cube of side 2, n×n quads each, vertices shared within a face and
        // duplicated bit-exactly along the cube's edges.
        for (int axis = 0; axis < 3; ++axis) {
            for (float side : {-1.0f, 1.0f}) {
                std::vector<uint32_t> grid;
                for (int i = 0; i <= n; ++i)
                    for (int j = 0; j <= n; ++j) {
                        Vec3f p;
                        p[axis] = side;
                        p[(axis + 1) % 3] = -1 + 2.0f * float(i) / n;
                        p[(axis + 2) % 3] = -1 + 2.0f * float(j) / n;
                        grid.push_back(idx(p));
                    }
                for (int i = 0; i < n; ++i)
                    for (int j = 0; j < n; ++j) {
                        uint32_t a = grid[i * (n + 1) + j], b = grid[(i + 1) * (n + 1) + j],
                                 c = grid[(i + 1) * (n + 1) + j + 1], d = grid[i * (n + 1) + j + 1];
                        m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
                    }
            }
        }
        Geometry g;
        g.meshes.push_back(m);
        std::vector<std::unique_ptr<Intersector>> all;
        all.push_back(make_intersector(Kind::kBrute, g));
        for (Kind k : structures()) all.push_back(make_intersector(k, g));
        for (int w : bvh_widths()) all.push_back(make_bvh(g, w));
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(-0.9f, 0.9f);
        int misses = 0;
        for (size_t t = 0; t < m.triangle_count(); ++t) {
            Vec3f v0 = m.positions[m.indices[3 * t]], v1 = m.positions[m.indices[3 * t + 1]];
            Vec3f v2 = m.positions[m.indices[3 * t + 2]];
            for (Vec3f target :
                 {v0, v1, v2, (v0 + v1) * 0.5f, (v1 + v2) * 0.5f, (v0 + v2) * 0.5f}) {
                Vec3f o = Vec3f{u(rng), u(rng), u(rng)} + Vec3f(offset);
                Ray r(o, target - o);
                for (const auto& s : all) {
                    Hit h;
                    if (!s->intersect(r, &h)) {
                        ++misses;
                        ADD_FAILURE() << kind_name(s->kind()) << " missed o=(" << o.x << "," << o.y
                                      << "," << o.z << ") target=(" << target.x << "," << target.y
                                      << "," << target.z << ")";
                    } else {
                        EXPECT_NEAR(h.t, 1.0f, 1e-3f) << kind_name(s->kind());
                    }
                    if (!s->occluded(r, 2.0f)) ++misses;
                }
            }
        }
        EXPECT_EQ(misses, 0) << "offset " << offset;
    }
}

TEST(Accel, EmbreeBackendAgreesOnGenericRays) {
    if (!embree_available()) GTEST_SKIP() << "built without Embree";
    Geometry g = mixed_scene(3);
    auto brute = make_intersector(Kind::kBrute, g);
    auto e = make_intersector(Kind::kEmbree, g);
    std::vector<Ray> rays = random_rays(g, 17, 20000);
    int n = 0, agree = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        if (i % 8 > 1) continue;  // generic rays only: Embree's own test decides edges its way
        ++n;
        Hit a, b;
        bool ha = brute->intersect(rays[i], &a), hb = e->intersect(rays[i], &b);
        if (ha == hb && (!ha || std::fabs(a.t - b.t) < 1e-4f * std::max(1.0f, a.t))) ++agree;
        if (ha && hb) {
            EXPECT_EQ(a.shape, b.shape);
        }
    }
    EXPECT_GE(agree, n * 999 / 1000);
}

TEST(Accel, ZeroAreaTrianglesAreNeverHit) {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 1, 0}, {2, 2, 0}, {0, 0, 1}, {0, 0, 1},
                   {1, 0, 1}, {3, 3, 3}, {3, 3, 3}, {3, 3, 3}};
    m.indices = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    Geometry g;
    g.meshes.push_back(m);
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(-1, 4);
    for (Kind k : {Kind::kBrute, Kind::kBvh, Kind::kGrid, Kind::kOctree}) {
        auto s = make_intersector(k, g);
        for (int i = 0; i < 2000; ++i) {
            Vec3f target =
                i % 3 == 0 ? Vec3f{1, 1, 0} : (i % 3 == 1 ? Vec3f{0, 0, 1} : Vec3f{3, 3, 3});
            Vec3f o{u(rng), u(rng), u(rng)};
            Hit h;
            EXPECT_FALSE(s->intersect(Ray(o, target - o), &h)) << kind_name(k);
        }
    }
}

TEST(Accel, EmptyGeometryAndRayIntervals) {
    Geometry empty;
    for (Kind k : {Kind::kBrute, Kind::kBvh, Kind::kGrid, Kind::kOctree}) {
        auto s = make_intersector(k, empty);
        Hit h;
        EXPECT_FALSE(s->intersect(Ray({0, 0, 0}, {0, 0, 1}), &h));
        EXPECT_FALSE(s->occluded(Ray({0, 0, 0}, {0, 0, 1}), INFINITY));
    }
    Geometry g;
    append_rectangle(g, {-1, -1, 5}, {2, 0, 0}, {0, 2, 0});
    for (Kind k : {Kind::kBrute, Kind::kBvh, Kind::kGrid, Kind::kOctree}) {
        auto s = make_intersector(k, g);
        Hit h;
        EXPECT_TRUE(s->intersect(Ray({0, 0, 0}, {0, 0, 1}), &h));
        EXPECT_FLOAT_EQ(h.t, 5);
        EXPECT_FALSE(s->intersect(Ray({0, 0, 0}, {0, 0, 1}, 0, 4.9f), &h));
        EXPECT_FALSE(s->intersect(Ray({0, 0, 0}, {0, 0, 1}, 5.1f), &h));
        EXPECT_FALSE(s->occluded(Ray({0, 0, 0}, {0, 0, 1}), 5.0f));
        EXPECT_TRUE(s->occluded(Ray({0, 0, 0}, {0, 0, 1}), 5.01f));
    }
}

TEST(Accel, KindNamesAndEmbreeAvailability) {
    for (Kind k : {Kind::kBvh, Kind::kGrid, Kind::kOctree, Kind::kEmbree, Kind::kBrute})
        EXPECT_EQ(parse_kind(kind_name(k)), k);
    EXPECT_THROW(parse_kind("kdtree"), Error);
    if (!embree_available()) {
        try {
            make_intersector(Kind::kEmbree, Geometry{});
            ADD_FAILURE() << "expected an error";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("built without Embree"), std::string::npos);
        }
    }
}

TEST(Bvh, BuildIsIndependentOfThreadsAndReportsStats) {
    Geometry g = random_soup(21, 20000);
    auto a = make_intersector(Kind::kBvh, g);
    BuildStats s = a->stats();
    EXPECT_GT(s.nodes, 0u);
    EXPECT_GT(s.leaves, 0u);
    EXPECT_EQ(s.primitives, g.triangle_count() - 2);  // without the two zero-area triangles
    EXPECT_GT(s.memory_bytes, 0u);
    // Same rays, same answers, twice (the build is deterministic, so the traversal is too).
    auto b = make_intersector(Kind::kBvh, g);
    for (const Ray& r : random_rays(g, 3, 2000)) {
        Hit ha, hb;
        bool x = a->intersect(r, &ha), y = b->intersect(r, &hb);
        ASSERT_EQ(x, y);
        if (x) {
            EXPECT_EQ(ha.t, hb.t);
            EXPECT_EQ(ha.primitive, hb.primitive);
            EXPECT_EQ(ha.nodes_visited, hb.nodes_visited);
        }
    }
}

// The default (widest) BVH is covered by the tests above; this runs the same comparison with brute
// force for every width, on triangles and on every shape kind.
TEST(Bvh, EveryWidthMatchesBruteForce) {
    Geometry soup = random_soup(17, 1000), mixed = mixed_scene(4);
    std::vector<Ray> soup_rays = random_rays(soup, 19, 25000);
    std::vector<Ray> mixed_rays = random_rays(mixed, 6, 5000);
    Reference soup_ref = trace_all(*make_intersector(Kind::kBrute, soup), soup_rays);
    Reference mixed_ref = trace_all(*make_intersector(Kind::kBrute, mixed), mixed_rays);
    for (int w : bvh_widths()) {
        SCOPED_TRACE("width " + std::to_string(w));
        expect_same(soup_ref, *make_bvh(soup, w), soup_rays, true);
        expect_same(mixed_ref, *make_bvh(mixed, w), mixed_rays, true);
    }
    EXPECT_THROW(make_bvh(soup, 3), Error);
}

// Both widths perform the same IEEE operations per triangle — the 8-wide traversal sets its ray
// up in vectors (a table lookup for the watertight axes, permutations for d[k] and o[k]), the
// 4-wide one in scalars as WatertightRay — so every hit has the same t to the bit, and occluded()
// the same answer; also for directions whose axis choice is a tie or whose components are ±0.
// (Except through an edge two triangles share, where either may be reported.)
TEST(Bvh, BothWidthsFindTheSameTBitForBit) {
    if (!bvh_avx2_available()) GTEST_SKIP() << "the processor lacks AVX2";
    for (const Geometry& g : {random_soup(53, 4000), mixed_scene(11)}) {
        auto w4 = make_bvh(g, 4), w8 = make_bvh(g, 8);
        std::vector<Ray> rays = random_rays(g, 59, 20000);
        const Vec3f c = g.bounds().center();
        const float r = length(g.bounds().diagonal());
        std::mt19937 rng(61);
        const float z = 0.0f, m0 = -0.0f;
        const Vec3f dirs[] = {{1, 0, 0},   {-1, 0, 0},  {0, 1, 0},    {0, -1, 0},  {0, 0, 1},
                              {0, 0, -1},  {m0, z, 1},  {z, m0, -1},  {1, 1, 1},   {-1, 1, -1},
                              {1, -1, z},  {z, 1, -1},  {-1, m0, 1},  {m0, m0, -1}, {2, 2, -1}};
        for (const Vec3f& d : dirs)
            for (int i = 0; i < 300; ++i) {
                // From points spread over a disc around the centre, back along d.
                const Vec3f o = c + random_unit(rng) * (0.4f * r) - normalize(d) * r;
                rays.push_back(Ray(o, d));
            }
        int differ = 0, hits = 0, occluded = 0, shared_edge = 0;
        for (const Ray& ray : rays) {
            Hit a, b;
            const bool x = w4->intersect(ray, &a), y = w8->intersect(ray, &b);
            const float t_max = x ? 1.5f * a.t : 10.0f * r;
            const bool oa = w4->occluded(ray, t_max), ob = w8->occluded(ray, t_max);
            occluded += oa;
            differ += oa != ob;
            hits += x;
            const int32_t ulps = std::abs(std::bit_cast<int32_t>(a.t) - std::bit_cast<int32_t>(b.t));
            if (x && y && ulps != 0 && ulps <= 2 && a.primitive != b.primitive) {
                // Two triangles sharing the edge the ray passes through, their t an ulp apart:
                // which is found first (the trees differ) decides which one the division-free
                // test t·det < t_best·det keeps.
                ++shared_edge;
                continue;
            }
            if (x != y || (x && ulps != 0)) ++differ;
        }
        EXPECT_GT(hits, 4000);
        EXPECT_GT(occluded, 4000);
        EXPECT_EQ(differ, 0);
        EXPECT_LE(shared_edge, 10);
    }
}

// PrimitiveQuery: intersect's hit (t, ids, kind, cost counters) with the unnormalised geometric
// normal and the barycentrics, at both widths, on triangles and on every other shape kind; not
// bound to what is not a BVH tree.
TEST(Bvh, PrimitiveQueryFindsIntersectsHit) {
    Geometry soup = random_soup(31, 1000), mixed = mixed_scene(8);
    for (int w : bvh_widths()) {
        SCOPED_TRACE("width " + std::to_string(w));
        for (const Geometry* g : {&soup, &mixed}) {
            std::unique_ptr<Intersector> bvh = make_bvh(*g, w);
            PrimitiveQuery query(*bvh);
            ASSERT_TRUE(query.valid());
            int differ = 0, hits = 0;
            for (const Ray& r : random_rays(*g, 37, 5000)) {
                Hit a;
                PrimitiveHit b;
                const bool x = bvh->intersect(r, &a), y = query.intersect(r, &b);
                if (x != y || a.nodes_visited != b.nodes_visited ||
                    a.prims_tested != b.prims_tested) {
                    ++differ;
                    continue;
                }
                if (!x) continue;
                ++hits;
                const bool tri = a.kind == ShapeKind::kTriangle;
                const Vec3f n = tri ? normalize(b.ng) : b.ng;
                if (a.t != b.t || a.primitive != b.primitive || a.shape != b.shape ||
                    a.mesh != b.mesh || a.kind != b.kind || n.x != a.ng.x || n.y != a.ng.y ||
                    n.z != a.ng.z || (tri && (b.u != a.uv.x || b.v != a.uv.y)))
                    ++differ;
            }
            EXPECT_GT(hits, 500);
            EXPECT_EQ(differ, 0);
        }
    }
    Geometry few = random_soup(1, 1);  // eight triangles with the adversarial ones: direct tests
    EXPECT_FALSE(PrimitiveQuery(*make_intersector(Kind::kBvh, few)).valid());
    EXPECT_FALSE(PrimitiveQuery(*make_intersector(Kind::kGrid, soup)).valid());
}

// Large enough for the parallel paths (subtrees above 4096 primitives, binning above 65536): the
// tree built on one thread and on two is the same, so every ray costs the same and finds the same.
TEST(Bvh, SameTreeAtOneAndTwoThreads) {
    Geometry g = random_soup(23, 70000);
    std::vector<Ray> rays = random_rays(g, 29, 4000);
    for (int w : bvh_widths()) {
        SCOPED_TRACE("width " + std::to_string(w));
        std::unique_ptr<Intersector> one, two;
        tbb::task_arena(1).execute([&] { one = make_bvh(g, w); });
        tbb::task_arena(2).execute([&] { two = make_bvh(g, w); });
        EXPECT_EQ(one->stats().nodes, two->stats().nodes);
        EXPECT_EQ(one->stats().leaves, two->stats().leaves);
        EXPECT_EQ(one->stats().memory_bytes, two->stats().memory_bytes);
        int differ = 0;
        for (const Ray& r : rays) {
            Hit a, b;
            const bool x = one->intersect(r, &a), y = two->intersect(r, &b);
            if (x != y || a.nodes_visited != b.nodes_visited || a.prims_tested != b.prims_tested ||
                (x && (a.t != b.t || a.primitive != b.primitive)))
                ++differ;
        }
        EXPECT_EQ(differ, 0);
    }
}

// Leaves of several Triangle4 blocks, which the 8-wide traversal tests two at a time: far-apart
// fans of 8 or 16 triangles around a shared centre (no split beats one leaf), some with two
// spheres in the leaf beside 6 or 14 triangles. Rays through the centres and along the spokes
// (edge functions exactly zero: the scalar fallback over both blocks of a pass), and random ones.
TEST(Bvh, MultiBlockLeavesMatchBruteForce) {
    std::mt19937 rng(53);
    std::uniform_real_distribution<float> u(-1, 1);
    Geometry g;
    TriangleMesh m;
    std::vector<Vec3f> centres;
    std::vector<uint32_t> fan_rim;  // a rim vertex of each fan
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 6; ++k) {
                const Vec3f c = Vec3f{float(i), float(j), float(k)} * 2.0f +
                                Vec3f{u(rng), u(rng), u(rng)} * 0.2f;
                centres.push_back(c);
                const bool mixed = (i + j + k) % 3 == 0, big = (i + 2 * j + k) % 2 == 0;
                const int fan = (big ? 16 : 8) - (mixed ? 2 : 0);
                const Vec3f tilt{u(rng) * 0.3f, u(rng) * 0.3f, 1};
                const uint32_t base = uint32_t(m.positions.size());
                fan_rim.push_back(base + 1);
                m.positions.push_back(c);
                for (int s = 0; s < fan; ++s) {
                    const float a = 6.2831853f * float(s) / float(fan);
                    m.positions.push_back(c + Vec3f{0.5f * std::cos(a), 0.5f * std::sin(a), 0} +
                                          tilt * (0.1f * std::sin(3 * a)));
                }
                for (int s = 0; s < fan; ++s)
                    m.indices.insert(m.indices.end(), {base, base + 1 + uint32_t(s),
                                                       base + 1 + uint32_t((s + 1) % fan)});
                if (mixed) {
                    append_sphere(g, c + Vec3f{0.2f, 0.1f, 0}, 0.08f, {}, 1);
                    append_sphere(g, c + Vec3f{-0.2f, -0.1f, 0}, 0.08f, {}, 1);
                }
            }
    m.shape = 0;
    g.meshes.push_back(m);
    std::vector<Ray> rays = random_rays(g, 59, 6000);
    const Vec3f eye{-3.1f, 5.3f, -4.7f};
    for (size_t c = 0; c < centres.size(); ++c) {
        rays.push_back(Ray(eye, centres[c] - eye));  // the shared vertex
        rays.push_back(Ray(eye, (m.positions[fan_rim[c]] + centres[c]) * 0.5f - eye));  // a spoke
        rays.push_back(Ray(centres[c] + Vec3f{0.1f, 0.05f, 3}, Vec3f{0, 0, -1}));
    }
    Reference ref = trace_all(*make_intersector(Kind::kBrute, g), rays);
    size_t hits = 0;
    for (char h : ref.hit) hits += h;
    EXPECT_GT(hits, rays.size() / 4);
    for (int w : bvh_widths()) {
        SCOPED_TRACE("width " + std::to_string(w));
        auto bvh = make_bvh(g, w);
        // One leaf per fan: two or four blocks (the last with two lanes unused where the fan
        // shares its leaf with two spheres). At width 8 a leaf costs its passes of eight, so a
        // few neighbouring fans may share one leaf of up to four blocks.
        if (w == 8) {
            EXPECT_LE(bvh->stats().leaves, centres.size());
            EXPECT_GE(bvh->stats().leaves, centres.size() * 9 / 10);
        } else {
            EXPECT_EQ(bvh->stats().leaves, centres.size());
        }
        expect_same(ref, *bvh, rays, true);
    }
}

// Degenerate inputs: every primitive with the same bounding-box centre (no split plane separates
// them, so the build must fall back to a median split), and the smallest trees.
TEST(Bvh, DegenerateInputsMatchBruteForce) {
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> u(0.05f, 1);
    Geometry same;
    TriangleMesh m;
    for (int i = 0; i < 300; ++i) {
        // Bounds [−a, a] × [−b, b] × [−e, e]: centre exactly 0 whatever a, b, e.
        const float a = u(rng), b = u(rng), e = u(rng);
        const uint32_t k = uint32_t(m.positions.size());
        m.positions.push_back({-a, -b, i % 2 ? e : -e});
        m.positions.push_back({a, 0, i % 2 ? -e : e});
        m.positions.push_back({0, b, 0});
        m.indices.insert(m.indices.end(), {k, k + 1, k + 2});
    }
    m.shape = 0;
    same.meshes.push_back(m);
    append_sphere(same, {0, 0, 0}, 0.3f, {}, 1);  // a non-triangle with the same centre
    std::vector<Geometry> scenes = {same};
    for (int n : {1, 2, 3, 5}) scenes.push_back(random_soup(37 + n, n));
    for (size_t s = 0; s < scenes.size(); ++s) {
        Geometry& g = scenes[s];
        if (s > 0) {
            // random_soup appends its fixed adversarial triangles: keep only the first n.
            TriangleMesh& t = g.meshes[0];
            const int n = s == 1 ? 1 : s == 2 ? 2 : s == 3 ? 3 : 5;
            t.positions.resize(3 * size_t(n));
            t.indices.resize(3 * size_t(n));
        }
        std::vector<Ray> rays = random_rays(g, 41 + uint32_t(s), 4000);
        Reference ref = trace_all(*make_intersector(Kind::kBrute, g), rays);
        size_t hits = 0;
        for (char h : ref.hit) hits += h;
        EXPECT_GT(hits, 0u) << "scene " << s;  // the comparison is not vacuous
        for (int w : bvh_widths()) {
            SCOPED_TRACE("scene " + std::to_string(s) + " width " + std::to_string(w));
            auto bvh = make_bvh(g, w);
            EXPECT_EQ(bvh->stats().primitives,
                      s == 0 ? 301u : uint32_t(g.meshes[0].triangle_count()));
            expect_same(ref, *bvh, rays, true);
        }
    }
}

TEST(Grid, HandlesFlatScenes) {
    Geometry g;
    TriangleMesh m;
    for (int i = 0; i < 50; ++i)
        for (int j = 0; j < 50; ++j) {
            uint32_t b = uint32_t(m.positions.size());
            m.positions.push_back({float(i), float(j), 0});
            m.positions.push_back({float(i) + 1, float(j), 0});
            m.positions.push_back({float(i), float(j) + 1, 0});
            m.indices.insert(m.indices.end(), {b, b + 1, b + 2});
        }
    g.meshes.push_back(m);
    auto brute = make_intersector(Kind::kBrute, g);
    std::vector<Ray> rays;
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> u(0, 50);
    for (int i = 0; i < 5000; ++i) {
        Vec3f o{u(rng), u(rng), 5};
        rays.push_back(Ray(o, Vec3f{u(rng), u(rng), 0} - o));
    }
    for (Kind k : {Kind::kGrid, Kind::kOctree, Kind::kBvh}) {
        auto s = make_intersector(k, g);
        expect_same(*brute, *s, rays, true);
    }
}

// A triangle across the whole scene diagonally: its bounding box covers every cell, its surface
// only a slab of them. Clipped insertion lists it in few cells (and rays still agree with brute
// force, so no cell it touches was dropped).
TEST(Grid, ClipsTrianglesToTheCellsTheyOverlap) {
    Geometry g = random_soup(43, 2000);
    TriangleMesh& m = g.meshes[0];
    // Triangles 0 and 1 become tiny ones at two opposite corners A and B; then triangle 0 the
    // diagonal one from A to B. Same primitive count and bounds, so the same cells.
    const Vec3f a{-1.5f, -1.5f, -1.5f}, b{1.5f, 1.5f, 1.5f};
    auto tiny = [&](int t, Vec3f p) {
        m.positions[3 * t] = p;
        m.positions[3 * t + 1] = p + Vec3f{0.01f, 0, 0};
        m.positions[3 * t + 2] = p + Vec3f{0, 0.01f, 0};
    };
    tiny(0, a);
    tiny(1, b);
    auto without = make_intersector(Kind::kGrid, g);
    m.positions[0] = a;
    m.positions[1] = {b.x, b.y, a.z};
    m.positions[2] = b;
    auto with = make_intersector(Kind::kGrid, g);
    ASSERT_EQ(with->stats().leaves, without->stats().leaves);  // the same cells
    const size_t cells = with->stats().leaves;
    // memory_bytes = 4·(cells + 1) + 4·references: the diagonal triangle's references.
    const double extra =
        (double(with->stats().memory_bytes) - double(without->stats().memory_bytes)) / 4;
    EXPECT_GT(extra, 0.0);
    EXPECT_LT(extra, 0.25 * double(cells));  // a box insertion would add ≈ all of them
    std::vector<Ray> rays = random_rays(g, 47, 6000);
    expect_same(*make_intersector(Kind::kBrute, g), *with, rays, true);
}

TEST(Octree, AdaptsToClusteredPrimitives) {
    // Most triangles in a tiny cluster, a few spread out: the octree must subdivide the cluster.
    Geometry g = random_soup(5, 200);
    TriangleMesh& m = g.meshes[0];
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 3000; ++i) {
        uint32_t b = uint32_t(m.positions.size());
        Vec3f c = Vec3f{u(rng), u(rng), u(rng)} * 0.01f;
        for (int k = 0; k < 3; ++k)
            m.positions.push_back(c + Vec3f{u(rng), u(rng), u(rng)} * 0.002f);
        m.indices.insert(m.indices.end(), {b, b + 1, b + 2});
    }
    auto brute = make_intersector(Kind::kBrute, g);
    auto oct = make_intersector(Kind::kOctree, g);
    EXPECT_GT(oct->stats().leaves, 64u);
    std::vector<Ray> rays;
    for (int i = 0; i < 5000; ++i) {
        Vec3f o = random_unit(rng) * 3.0f;
        rays.push_back(Ray(o, Vec3f{u(rng), u(rng), u(rng)} * 0.01f - o));
    }
    expect_same(*brute, *oct, rays, true);
}

// Back-face culling (Geometry::cull_back_faces, glTF doubleSided false) in every structure: two
// parallel squares of many triangles each (so that the trees are trees), the culled one at z = 1
// facing −z, an unculled one at z = 0 facing +z. A ray from +z meets the culled square's back
// and passes on to the far one, with that one's t on the caller's ray; a ray from −z meets the
// culled square's front, which is there; feelers agree (occluded) either way.
TEST(Accel, BackFaceCullingInEveryStructure) {
    Geometry g;
    auto square = [&](float z, bool up, int shape) {
        TriangleMesh m;
        const int n = 8;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
                m.positions.push_back({-1 + 2.0f * i / n, -1 + 2.0f * j / n, z});
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + n + 1, d = c + 1;
                if (up)
                    m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
                else
                    m.indices.insert(m.indices.end(), {a, d, b, a, c, d});
            }
        m.shape = shape;
        g.meshes.push_back(m);
    };
    square(0, true, 0);
    square(1, false, 1);
    g.cull_back_faces = {0, 1};
    for (Kind kind : {Kind::kBvh, Kind::kGrid, Kind::kOctree, Kind::kBrute}) {
        const auto acc = make_intersector(kind, g);
        Geometry plain = g;
        plain.cull_back_faces.clear();
        const auto ref = make_intersector(kind, plain);
        std::mt19937 rng(11);
        std::uniform_real_distribution<float> xy(-0.7f, 0.7f);  // both squares hit
        for (int k = 0; k < 200; ++k) {
            const Vec3f target{xy(rng), xy(rng), 0.5f};
            // From above: through the culled back face to the square at z = 0.
            const Vec3f top{0.3f, -0.2f, 3};
            const Ray down(top, (target - top) * 0.5f);
            Hit h;
            ASSERT_TRUE(acc->intersect(down, &h)) << kind_name(kind);
            EXPECT_EQ(h.shape, 0) << kind_name(kind);
            EXPECT_NEAR(down.at(h.t).z, 0, 1e-5f) << kind_name(kind);  // t in the caller's units
            Hit r;
            ASSERT_TRUE(ref->intersect(down, &r));
            EXPECT_EQ(r.shape, 1);  // without culling the back face is what it meets
            Hit lazy;
            ASSERT_TRUE(acc->intersect_surface(down, &lazy));
            EXPECT_EQ(lazy.shape, 0);
            EXPECT_EQ(lazy.t, h.t);
            // A feeler stopping between the squares sees nothing; one reaching past z = 0 is
            // blocked.
            EXPECT_FALSE(acc->occluded(down, 0.9f * h.t)) << kind_name(kind);
            EXPECT_TRUE(acc->occluded(down, 1.1f * h.t)) << kind_name(kind);
            // From below: the square at z = 0 is seen from its back, but it is not culled.
            const Vec3f bottom{-0.1f, 0.4f, -2};
            const Ray up(bottom, target - bottom);
            ASSERT_TRUE(acc->intersect(up, &h)) << kind_name(kind);
            EXPECT_EQ(h.shape, 0) << kind_name(kind);
            EXPECT_NEAR(up.at(h.t).z, 0, 1e-5f);
            EXPECT_TRUE(acc->occluded(up, INFINITY));
        }
        // Both culled (they face each other): from below, the back of z = 0 is passed and the
        // front of z = 1 is met; from above, the reverse; past both, a miss.
        g.cull_back_faces = {1, 1};
        const auto both = make_intersector(kind, g);
        g.cull_back_faces = {0, 1};
        Hit h;
        ASSERT_TRUE(both->intersect(Ray({0.1f, 0.1f, -3}, {0, 0, 1}), &h)) << kind_name(kind);
        EXPECT_EQ(h.shape, 1);
        EXPECT_NEAR(h.t, 4, 1e-5f);
        ASSERT_TRUE(both->intersect(Ray({0.1f, 0.1f, 3}, {0, 0, -1}), &h)) << kind_name(kind);
        EXPECT_EQ(h.shape, 0);
        EXPECT_NEAR(h.t, 3, 1e-5f);
        EXPECT_FALSE(both->intersect(Ray({0.1f, 0.1f, 0.5f}, {0, 0, 1}, 1.0f), &h));  // t ≥ 1 only
    }
}

}  // namespace
}  // namespace candela::accel
