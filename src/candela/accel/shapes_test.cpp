// Analytic checks for every shape: hit distance where it is known in closed form, the hit point on
// the surface, the normal orthogonal to ∂p/∂u and ∂p/∂v, uv in range; ray offsetting.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "candela/accel/intersector.h"
#include "candela/accel/shapes.h"
#include "candela/scene/scene.h"
#include "support/test_random.h"

namespace candela::accel {
namespace {

void expect_frame(const Hit& h, float tol = 2e-3f) {
    EXPECT_NEAR(length(h.ng), 1.0f, 1e-4f);
    EXPECT_NEAR(length(h.ns), 1.0f, 1e-4f);
    if (length(h.dpdu) > 0) {
        EXPECT_NEAR(dot(h.ng, normalize(h.dpdu)), 0.0f, tol);
    }
    if (length(h.dpdv) > 0) {
        EXPECT_NEAR(dot(h.ng, normalize(h.dpdv)), 0.0f, tol);
    }
    EXPECT_TRUE(is_finite(h.p));
}

using testing::random_unit;

TEST(Shape, SphereHitsAnalyticallyAndFarFromTheOrigin) {
    for (Vec3f c : {Vec3f{0, 0, 0}, Vec3f{1e4f, -2e4f, 3e4f}}) {
        Geometry g;
        append_sphere(g, c, 1.5f);
        auto s = make_intersector(Kind::kBvh, g);
        Hit h;
        ASSERT_TRUE(s->intersect(Ray(c + Vec3f{0, 0, 10}, {0, 0, -2}), &h));
        EXPECT_NEAR(h.t, (10 - 1.5f) / 2, 1e-3f);
        EXPECT_NEAR(h.ng.z, 1, 1e-5f);
        std::mt19937 rng(3);
        for (int i = 0; i < 2000; ++i) {
            Vec3f o = c + random_unit(rng) * 5.0f;
            Vec3f target = c + random_unit(rng) * 1.4f;
            ASSERT_TRUE(s->intersect(Ray(o, target - o), &h));
            // Within a few ulps of the coordinates (2e-3 at 3e4).
            EXPECT_NEAR(length(h.p - c), 1.5f, 1e-4f + 2e-7f * max_component(max(c, -c)));
            EXPECT_NEAR(dot(h.ng, normalize(h.p - c)), 1, 1e-4f);
            EXPECT_GE(h.uv.x, 0); EXPECT_LE(h.uv.x, 1);
            EXPECT_GE(h.uv.y, 0); EXPECT_LE(h.uv.y, 1);
            expect_frame(h);
            // A ray spawned outwards from the hit must not hit the sphere again; one spawned
            // inwards must hit its far side.
            Hit h2;
            EXPECT_FALSE(s->intersect(spawn_ray(h.p, h.ng, h.ng + random_unit(rng) * 0.5f), &h2));
            EXPECT_TRUE(s->intersect(spawn_ray(h.p, h.ng, -h.ng), &h2));
            // The offset is a fixed number of ulps, so it grows with the coordinates.
            EXPECT_NEAR(h2.t, 3.0f, 1e-2f + 3e-5f * max_component(max(c, -c)));
        }
    }
}

TEST(Shape, SphereUvMatchesTessellationConvention) {
    // u = φ/2π from +x towards −z, v = 1 − θ/π from +y.
    Geometry g;
    append_sphere(g, {0, 0, 0}, 1);
    auto s = make_intersector(Kind::kBrute, g);
    Hit h;
    ASSERT_TRUE(s->intersect(Ray({5, 0, 0}, {-1, 0, 0}), &h));
    EXPECT_NEAR(h.uv.x, 0, 1e-5f);
    EXPECT_NEAR(h.uv.y, 0.5f, 1e-5f);
    ASSERT_TRUE(s->intersect(Ray({0, 0, -5}, {0, 0, 1}), &h));
    EXPECT_NEAR(h.uv.x, 0.25f, 1e-5f);
    ASSERT_TRUE(s->intersect(Ray({0.001f, 5, 0}, {0, -1, 0}), &h));
    EXPECT_NEAR(h.uv.y, 1, 1e-3f);
}

TEST(Shape, TransformedSphereIsAnEllipsoid) {
    Geometry g;
    append_sphere(g, {0, 0, 0}, 1, translate({1, 2, 3}) * scale({2, 1, 0.5f}));
    auto s = make_intersector(Kind::kBvh, g);
    Hit h;
    ASSERT_TRUE(s->intersect(Ray({10, 2, 3}, {-1, 0, 0}), &h));
    EXPECT_NEAR(h.t, 7, 1e-4f);
    ASSERT_TRUE(s->intersect(Ray({1, 2, 10}, {0, 0, -1}), &h));
    EXPECT_NEAR(h.t, 6.5f, 1e-4f);
    EXPECT_NEAR(h.ng.z, 1, 1e-5f);
}

TEST(Shape, QuadricsLieOnTheirSurfaces) {
    struct Case {
        Quadric q;
        float hit_t;  // of the ray from (5, 0, z0) towards −x, or < 0 to skip
        float z0;
    };
    std::vector<Case> cases = {
        {make_cylinder(1, -1, 1), 4, 0.5f},
        {make_cone(1, 2), 4.5f, 1},            // radius 0.5 at z = 1
        {make_paraboloid(1, 1), 5 - std::sqrt(0.25f), 0.25f},
        {make_hyperboloid(1, 1, -1, 1), 5 - std::sqrt(1.25f), 0.5f},
        {make_ellipsoid({2, 1, 1}), 3, 0},
    };
    std::mt19937 rng(5);
    for (size_t ci = 0; ci < cases.size(); ++ci) {
        Geometry g;
        Mat4 xf = translate({0.5f, -0.25f, 2}) * rotate(0.3f, {0, 1, 1});
        Quadric q = cases[ci].q;
        append_quadric(g, q);
        Quadric moved = q;
        set_transform(moved, xf);
        append_quadric(g, moved);
        auto s = make_intersector(Kind::kBvh, g);
        Geometry alone;
        append_quadric(alone, q);
        Hit h;
        ASSERT_TRUE(make_intersector(Kind::kBvh, alone)->intersect(Ray({5, 0, cases[ci].z0}, {-1, 0, 0}), &h)) << ci;
        EXPECT_NEAR(h.t, cases[ci].hit_t, 1e-4f) << ci;
        EXPECT_GT(h.ng.x, 0.3f) << ci;  // outward
        int hits = 0;
        for (int i = 0; i < 3000; ++i) {
            const Quadric& qq = i % 2 ? moved : q;
            Vec3f c = transform_point(qq.world_from_object, q.clip.center());
            Vec3f o = c + random_unit(rng) * 6.0f;
            Vec3f target = transform_point(
                qq.world_from_object,
                q.clip.lo + Vec3f{std::uniform_real_distribution<float>(0, 1)(rng),
                                  std::uniform_real_distribution<float>(0, 1)(rng),
                                  std::uniform_real_distribution<float>(0, 1)(rng)} *
                                q.clip.diagonal());
            if (!s->intersect(Ray(o, target - o), &h)) continue;
            ++hits;
            const Quadric& hq = g.quadrics[h.primitive];
            Vec3f p = transform_point(hq.object_from_world, h.p);
            const float* k = hq.c;
            float f = k[0] * p.x * p.x + k[1] * p.y * p.y + k[2] * p.z * p.z + k[3] * p.x * p.y +
                      k[4] * p.x * p.z + k[5] * p.y * p.z + k[6] * p.x + k[7] * p.y + k[8] * p.z +
                      k[9];
            EXPECT_NEAR(f, 0, 1e-3f) << ci;
            EXPECT_GE(p.z, hq.clip.lo.z - 1e-4f);
            EXPECT_LE(p.z, hq.clip.hi.z + 1e-4f);
            EXPECT_GE(h.uv.x, 0); EXPECT_LE(h.uv.x, 1);
            EXPECT_GE(h.uv.y, -1e-4f); EXPECT_LE(h.uv.y, 1 + 1e-4f);
            expect_frame(h, 5e-3f);
        }
        EXPECT_GT(hits, 100) << ci;
    }
}

TEST(Shape, DiskAnnulusAndPlane) {
    Geometry g;
    append_disk(g, {0, 0, 0}, {0, 0, 1}, 2, 0.5f);
    append_plane(g, {0, 0, -3}, {0, 0, 1});
    auto s = make_intersector(Kind::kBvh, g);
    Hit h;
    ASSERT_TRUE(s->intersect(Ray({1, 0, 5}, {0, 0, -1}), &h));
    EXPECT_EQ(h.kind, ShapeKind::kDisk);
    EXPECT_FLOAT_EQ(h.t, 5);
    EXPECT_NEAR(h.uv.y, (2 - 1) / 1.5f, 1e-5f);
    expect_frame(h);
    ASSERT_TRUE(s->intersect(Ray({0.2f, 0, 5}, {0, 0, -1}), &h));  // through the hole
    EXPECT_EQ(h.kind, ShapeKind::kPlane);
    EXPECT_FLOAT_EQ(h.t, 8);
    ASSERT_TRUE(s->intersect(Ray({2.5f, 0, 5}, {0, 0, -1}), &h));  // outside the rim
    EXPECT_EQ(h.kind, ShapeKind::kPlane);
    EXPECT_FALSE(s->intersect(Ray({0, 0, 5}, {1, 0, 0}), &h));  // parallel
    EXPECT_TRUE(s->occluded(Ray({0.2f, 0, 5}, {0, 0, -1}), 9));
    EXPECT_FALSE(s->occluded(Ray({0.2f, 0, 5}, {0, 0, -1}), 7.9f));
}

TEST(Shape, ConcavePolygonEvenOdd) {
    // A "U": the notch between the arms is outside.
    Geometry g;
    append_polygon(g, {{0, 0, 0}, {3, 0, 0}, {3, 3, 0}, {2, 3, 0}, {2, 1, 0}, {1, 1, 0}, {1, 3, 0},
                       {0, 3, 0}});
    auto s = make_intersector(Kind::kBvh, g);
    Hit h;
    EXPECT_TRUE(s->intersect(Ray({0.5f, 2, 1}, {0, 0, -1}), &h));
    EXPECT_NEAR(h.ng.z, 1, 1e-6f);  // counter-clockwise seen from +z
    EXPECT_GE(h.uv.x, 0); EXPECT_LE(h.uv.x, 1);
    EXPECT_TRUE(s->intersect(Ray({2.5f, 2, 1}, {0, 0, -1}), &h));
    EXPECT_TRUE(s->intersect(Ray({1.5f, 0.5f, 1}, {0, 0, -1}), &h));
    EXPECT_FALSE(s->intersect(Ray({1.5f, 2, 1}, {0, 0, -1}), &h));  // in the notch
    EXPECT_FALSE(s->intersect(Ray({3.5f, 2, 1}, {0, 0, -1}), &h));
}

TEST(Shape, AxisAlignedRectangleTestIsTheEvenOddTest) {
    // The interval test of an axis-aligned rectangle gives the even–odd test's answers and t to
    // the bit: random rays, and rays aimed exactly at edges, corners and just beside them.
    Geometry g;
    append_rectangle(g, {-8, 0, -10}, {16, 0, 0}, {0, 0, 16});     // a floor, normal −y
    append_rectangle(g, {0.5f, -1, 2}, {0, 3, 0}, {0, 0, 0.75f});  // a wall in x = 0.5
    append_rectangle(g, {0, 0, 2}, {0, 3, 0}, {1, 0, 0.5f});  // tilted about y: projects to one
    append_polygon(g, {{0, 0, 0}, {1, 0.25f, 0}, {1, 1.25f, 0.5f}, {0, 1, 0.5f}});  // not one
    Vec2f pv[4];
    int rects = 0;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-12, 12);
    for (const Polygon& pg : g.polygons) {
        const int drop = polygon_drop_axis(pg.normal);
        const int ax = drop == 0 ? 1 : 0, ay = drop == 2 ? 1 : 2;
        for (uint32_t i = 0; i < pg.count; ++i) {
            const Vec3f& v = g.polygon_vertices[pg.first + i];
            pv[i] = {v[ax], v[ay]};
        }
        ProjectedRect r;
        if (!projected_rectangle(pv, pg.count, &r)) continue;
        ++rects;
        auto check = [&](const Ray& ray) {
            float t0 = -1, t1 = -1;
            const bool a = intersect_polygon(pg, pv, drop, ray, 0, INFINITY, &t0);
            const bool b = intersect_polygon_rect(pg.normal, pg.origin, r, ax, ay, ray, 0, INFINITY, &t1);
            ASSERT_EQ(a, b) << ray.o.x << " " << ray.o.y << " " << ray.o.z;
            if (a) {
                EXPECT_EQ(t0, t1);
            }
        };
        for (int k = 0; k < 20000; ++k)
            check(Ray({u(rng), u(rng), u(rng)}, random_unit(rng)));
        // Straight down the plane normal through edge and corner coordinates and their
        // neighbours one ulp away.
        const float xs[] = {r.lo[0], r.hi[0], std::nextafter(r.lo[0], -INFINITY),
                            std::nextafter(r.lo[0], INFINITY), std::nextafter(r.hi[0], -INFINITY),
                            std::nextafter(r.hi[0], INFINITY), 0.5f * (r.lo[0] + r.hi[0])};
        const float ys[] = {r.lo[1], r.hi[1], std::nextafter(r.lo[1], -INFINITY),
                            std::nextafter(r.lo[1], INFINITY), std::nextafter(r.hi[1], -INFINITY),
                            std::nextafter(r.hi[1], INFINITY), 0.5f * (r.lo[1] + r.hi[1])};
        for (float x : xs)
            for (float y : ys) {
                Vec3f o = pg.origin + pg.normal * 2.0f, d = -pg.normal;
                o[ax] = x;
                o[ay] = y;
                d[ax] = d[ay] = 0;
                check(Ray(o, d));
            }
    }
    EXPECT_EQ(rects, 3);
}

TEST(Shape, RectangleUvAndCoplanarNeighbours) {
    Geometry g;
    append_rectangle(g, {0, 0, 0}, {2, 0, 0}, {0, 1, 0});
    append_rectangle(g, {2, 0, 0}, {2, 0, 0}, {0, 1, 0});
    auto s = make_intersector(Kind::kBvh, g);
    Hit h;
    ASSERT_TRUE(s->intersect(Ray({0.5f, 0.25f, 1}, {0, 0, -1}), &h));
    EXPECT_NEAR(h.uv.x, 0.25f, 1e-6f);
    EXPECT_NEAR(h.uv.y, 0.25f, 1e-6f);
    EXPECT_EQ(h.dpdu, Vec3f(2, 0, 0));
    // On the shared edge: exactly one of the two.
    ASSERT_TRUE(s->intersect(Ray({2, 0.5f, 1}, {0, 0, -1}), &h));
}

TEST(Shape, TriangleInterpolatesNormalsAndUvs) {
    Geometry g;
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.normals = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
    m.uvs = {{0, 0}, {2, 0}, {0, 4}};
    m.indices = {0, 1, 2};
    m.shape = 7;
    g.meshes.push_back(m);
    auto s = make_intersector(Kind::kBvh, g);
    Hit h;
    ASSERT_TRUE(s->intersect(Ray({0.25f, 0.5f, 3}, {0, 0, -1}), &h));
    EXPECT_FLOAT_EQ(h.t, 3);
    EXPECT_EQ(h.shape, 7);
    EXPECT_EQ(h.mesh, 0);
    EXPECT_NEAR(h.uv.x, 0.5f, 1e-6f);
    EXPECT_NEAR(h.uv.y, 2.0f, 1e-6f);
    EXPECT_NEAR(h.dpdu.x, 0.5f, 1e-6f);
    EXPECT_NEAR(h.dpdv.y, 0.25f, 1e-6f);
    EXPECT_EQ(h.ng, Vec3f(0, 0, 1));
    Vec3f ns = normalize(Vec3f{0.25f, 0.5f, 1});
    EXPECT_NEAR(dot(h.ns, ns), 1, 1e-6f);
    // Back side: same geometric normal (not flipped towards the ray).
    ASSERT_TRUE(s->intersect(Ray({0.25f, 0.5f, -3}, {0, 0, 1}), &h));
    EXPECT_EQ(h.ng, Vec3f(0, 0, 1));
}

// A mesh without uvs gets the default (0, 0), (1, 0), (0, 1) at every triangle: the same hit
// record, field for field, as a mesh that lists those uvs, on random triangles and barycentrics.
TEST(Shape, TriangleWithoutUvsIsTheDefaultUvs) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> x(-3, 3), b(0, 1);
    for (int n = 0; n < 2000; ++n) {
        TriangleMesh bare;
        bare.positions = {{x(rng), x(rng), x(rng)}, {x(rng), x(rng), x(rng)},
                          {x(rng), x(rng), x(rng)}};
        if (n % 2) bare.normals = {{x(rng), x(rng), x(rng)}, {0, 1, 0}, {x(rng), 1, x(rng)}};
        bare.indices = {0, 1, 2};
        TriangleMesh with_uvs = bare;
        with_uvs.uvs = {{0, 0}, {1, 0}, {0, 1}};
        float b1 = b(rng), b2 = b(rng);
        if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
        Hit h0, h1;
        surface_triangle(bare, 0, bare.positions.data(), b1, b2, &h0);
        surface_triangle(with_uvs, 0, with_uvs.positions.data(), b1, b2, &h1);
        for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(h0.p[k], h1.p[k]);
            ASSERT_EQ(h0.ng[k], h1.ng[k]);
            ASSERT_EQ(h0.ns[k], h1.ns[k]);
            ASSERT_EQ(h0.dpdu[k], h1.dpdu[k]);
            ASSERT_EQ(h0.dpdv[k], h1.dpdv[k]);
        }
        ASSERT_EQ(h0.uv.x, h1.uv.x);
        ASSERT_EQ(h0.uv.y, h1.uv.y);
    }
}

TEST(Shape, FlatBezierPatchIsExact) {
    Vec3f cp[16];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) cp[4 * r + c] = {float(c), float(r), 0};  // linear in u, v
    Geometry g;
    append_bezier_patch(g, cp, 3);
    auto s = make_intersector(Kind::kBvh, g);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.01f, 0.99f);
    for (int i = 0; i < 500; ++i) {
        float a = u(rng), b = u(rng);
        Hit h;
        ASSERT_TRUE(s->intersect(Ray({3 * a, 3 * b, 2}, {0, 0, -1}), &h));
        EXPECT_NEAR(h.t, 2, 1e-5f);
        EXPECT_NEAR(h.uv.x, a, 1e-4f);
        EXPECT_NEAR(h.uv.y, b, 1e-4f);
        EXPECT_EQ(h.shape, 3);
        EXPECT_EQ(h.kind, ShapeKind::kBezier);
    }
}

// The Utah teapot's 32 patches intersected exactly, checked against the surface itself and
// against a fine tessellation of it.
TEST(Shape, TeapotBezierPatches) {
    Geometry g;
    append_teapot(g);
    ASSERT_EQ(g.patches.size(), 32u);
    Geometry tess;
    {
        TriangleMesh m;
        const int n = 48;
        for (const BezierPatch& p : g.patches) {
            uint32_t base = uint32_t(m.positions.size());
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j)
                    m.positions.push_back(bezier_eval(p.cp, float(j) / n, float(i) / n));
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    uint32_t a = base + i * (n + 1) + j;
                    m.indices.insert(m.indices.end(), {a, a + 1, a + n + 2, a, a + n + 2, a + n + 1});
                }
        }
        tess.meshes.push_back(m);
    }
    auto exact = make_intersector(Kind::kBvh, g);
    auto approx = make_intersector(Kind::kBvh, tess);
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(0, 1);
    Bounds3f b = g.bounds();
    int both = 0, agree = 0;
    for (int i = 0; i < 4000; ++i) {
        Vec3f o = b.center() + random_unit(rng) * 8.0f;
        Vec3f target = b.lo + Vec3f{u(rng), u(rng), u(rng)} * b.diagonal();
        Ray r(o, normalize(target - o));
        Hit h, ht;
        bool he = exact->intersect(r, &h), ha = approx->intersect(r, &ht);
        if (he) {
            const BezierPatch& p = g.patches[h.primitive];
            EXPECT_LT(length(bezier_eval(p.cp, h.uv.x, h.uv.y) - h.p), 1e-3f);
            EXPECT_LT(length(r.at(h.t) - h.p), 2e-3f);
            EXPECT_GE(h.uv.x, 0); EXPECT_LE(h.uv.x, 1);
            EXPECT_GE(h.uv.y, 0); EXPECT_LE(h.uv.y, 1);
            expect_frame(h, 1e-2f);
        }
        if (he && ha) {
            ++both;
            if (std::fabs(h.t - ht.t) < 5e-3f) ++agree;
        }
    }
    EXPECT_GT(both, 1000);
    // The tessellation differs from the surface by its chordal error: near silhouettes a ray
    // may hit different sheets. Nearly all must agree.
    EXPECT_GT(agree, both * 98 / 100);
}

TEST(Shape, OffsetRayOriginMovesOffTheSurface) {
    for (float big : {1.0f, 1e5f}) {
        Vec3f p{big, -big, big * 0.5f};
        Vec3f n = normalize(Vec3f{1, 2, 3});
        Vec3f q = offset_ray_origin(p, n);
        EXPECT_GT(dot(q - p, n), 0);
        EXPECT_LT(length(q - p), big * 1e-4f + 1e-3f);
        Vec3f q2 = offset_ray_origin(p, -n);
        EXPECT_LT(dot(q2 - p, n), 0);
    }
    Vec3f z = offset_ray_origin({0, 0, 0}, {0, 0, 1});
    EXPECT_GT(z.z, 0);
}

TEST(Shape, BuildGeometryFromScene) {
    scene::Scene sc;
    scene::Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 2};
    sc.meshes.push_back(m);
    scene::Shape mesh;
    mesh.type = scene::ShapeType::kMesh;
    mesh.mesh = 0;
    mesh.world_from_object = translate({0, 0, -5});
    scene::Shape sphere;
    sphere.type = scene::ShapeType::kSphere;
    sphere.center = {3, 0, 0};
    sphere.radius = 0.5f;
    scene::Shape quad;
    quad.type = scene::ShapeType::kQuad;
    quad.center = {0, -2, 0};
    scene::Shape box;
    box.type = scene::ShapeType::kBox;
    box.world_from_object = translate({-3, 0, 0});
    sc.shapes = {mesh, sphere, quad, box};
    Geometry g = build_geometry(sc);
    EXPECT_EQ(g.meshes.size(), 2u);
    EXPECT_EQ(g.spheres.size(), 1u);
    EXPECT_EQ(g.polygons.size(), 1u);
    auto s = make_intersector(Kind::kBvh, g);
    Hit h;
    ASSERT_TRUE(s->intersect(Ray({0.2f, 0.2f, 5}, {0, 0, -1}), &h));
    EXPECT_EQ(h.shape, 0);
    EXPECT_FLOAT_EQ(h.t, 10);
    ASSERT_TRUE(s->intersect(Ray({3, 0, 5}, {0, 0, -1}), &h));
    EXPECT_EQ(h.shape, 1);
    ASSERT_TRUE(s->intersect(Ray({0.5f, 5, 0.5f}, {0, -1, 0}), &h));
    EXPECT_EQ(h.shape, 2);
    EXPECT_FLOAT_EQ(h.t, 7);
    EXPECT_NEAR(h.ng.y, 1, 1e-6f);  // u × v = (2,0,0) × (0,0,−2) = +y
    ASSERT_TRUE(s->intersect(Ray({-3, 0, 5}, {0, 0, -1}), &h));
    EXPECT_EQ(h.shape, 3);
    EXPECT_FLOAT_EQ(h.t, 4);
    EXPECT_NEAR(h.ng.z, 1, 1e-6f);
}

}  // namespace
}  // namespace candela::accel
