// The small-scene intersector against brute force, bit for bit: random small triangle soups with
// adversarial triangles (duplicates, coplanar overlaps, zero area), closed meshes with shared
// edges and vertices, other shapes beside the triangles; rays through vertices and edges,
// axis-parallel, short and random ones.
#include "candela/accel/small.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "candela/accel/intersector.h"
#include "candela/accel/structures.h"
#include "support/test_geometry.h"
#include "support/test_rays.h"
#include "support/test_random.h"

namespace candela::accel {
namespace {

Vec3f unit(std::mt19937& rng) { return testing::random_unit(rng); }

// `count` random triangles plus duplicates, a coplanar overlapping pair, a zero-area one and a
// shared-edge quad; with_others adds vertex normals, a rectangle, a sphere and a plane.
Geometry small_soup(uint32_t seed, int count, bool with_others) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1, 1);
    TriangleMesh m;
    for (int i = 0; i < count; ++i) {
        const Vec3f c{u(rng), u(rng), u(rng)};
        const float s = (i % 4 == 0) ? 0.8f : 0.3f;
        for (int k = 0; k < 3; ++k) m.positions.push_back(c + Vec3f{u(rng), u(rng), u(rng)} * s);
    }
    auto add = [&](Vec3f a, Vec3f b, Vec3f c) {
        m.positions.push_back(a);
        m.positions.push_back(b);
        m.positions.push_back(c);
    };
    add({-0.5f, -0.5f, 0.3f}, {0.5f, -0.5f, 0.3f}, {0, 0.5f, 0.3f});
    add({-0.5f, -0.5f, 0.3f}, {0.5f, -0.5f, 0.3f}, {0, 0.5f, 0.3f});     // duplicate
    add({-0.3f, -0.6f, 0.3f}, {0.7f, -0.4f, 0.3f}, {0.1f, 0.6f, 0.3f});  // coplanar, overlapping
    add({0, 0, 0}, {0.5f, 0.5f, 0.5f}, {1, 1, 1});                       // collinear
    add({-1, -1, -0.9f}, {1, -1, -0.9f}, {1, 1, -0.9f});                 // a quad, shared edge
    add({-1, -1, -0.9f}, {1, 1, -0.9f}, {-1, 1, -0.9f});
    for (uint32_t i = 0; i < m.positions.size(); ++i) m.indices.push_back(i);
    if (with_others)  // vertex normals too, a few of them zero
        for (uint32_t i = 0; i < m.positions.size(); ++i)
            m.normals.push_back(i % 7 == 0 ? Vec3f{} : unit(rng));
    m.shape = 0;
    Geometry g;
    g.meshes.push_back(std::move(m));
    if (with_others) {
        append_rectangle(g, {-0.3f, 0.95f, -0.3f}, {0.6f, 0, 0}, {0, 0, 0.5f}, 1);
        append_rectangle(g, {0.1f, -0.9f, -0.8f}, {0.5f, 0, 0.1f}, {0, 0.4f, 0.05f}, 1);  // tilted
        testing::append_concave_pentagon(g, 1);
        append_sphere(g, {0.2f, -0.2f, 0.1f}, 0.25f, {}, 2);
        append_plane(g, {0, -1.5f, 0}, {0.1f, 1, 0}, 3);
    }
    return g;
}

// A closed box, each face split into 2×2 quads: vertices shared within a face, duplicated
// bit-exactly along the box's edges (48 triangles).
Geometry closed_box(float offset) {
    TriangleMesh m;
    const int n = 2;
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f}) {
            const uint32_t base = uint32_t(m.positions.size());
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j) {
                    Vec3f p;
                    p[axis] = side;
                    p[(axis + 1) % 3] = -1 + 2.0f * float(i) / n;
                    p[(axis + 2) % 3] = -1 + 2.0f * float(j) / n;
                    m.positions.push_back(p + Vec3f(offset));
                }
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const uint32_t a = base + uint32_t(i * (n + 1) + j), b = a + n + 1, c = b + 1,
                                   d = a + 1;
                    m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
                }
        }
    m.shape = 0;
    Geometry g;
    g.meshes.push_back(std::move(m));
    return g;
}

// The shared random rays (tests/support/test_rays.h), and more at the polygons.
std::vector<Ray> rays_for(const Geometry& g, uint32_t seed, int count) {
    std::vector<Ray> rays = testing::random_rays(g, seed, count);
    std::mt19937 rng(seed + 1);
    std::uniform_real_distribution<float> u(0, 1);
    const Bounds3f bounds = g.bounds();
    const Vec3f c = bounds.center(), e = bounds.diagonal();
    // Through the polygons' vertices and edge midpoints, and along their edges.
    for (int i = 0; i < count / 4 && !g.polygon_vertices.empty(); ++i) {
        const Polygon& pg = g.polygons[size_t(rng()) % g.polygons.size()];
        const uint32_t k = uint32_t(rng()) % pg.count;
        const Vec3f a = g.polygon_vertices[pg.first + k];
        const Vec3f b = g.polygon_vertices[pg.first + (k + 1) % pg.count];
        const Vec3f target = i % 3 == 0 ? a : i % 3 == 1 ? (a + b) * 0.5f : a + (b - a) * u(rng);
        Ray r;
        if (i % 5 == 4) {
            r.d = b - a;
            r.o = a - r.d * (0.5f + u(rng));
        } else {
            r.o = c + unit(rng) * length(e);
            r.d = target - r.o;
        }
        rays.push_back(r);
    }
    return rays;
}

bool same(Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// The same triangle, or an exact copy of it (the same vertices in the same order): the small
// intersector keeps only the first of such copies, whose record is the others' but for the id.
bool same_triangle(const Geometry& g, const Hit& a, const Hit& b) {
    if (a.primitive == b.primitive) return true;
    if (a.kind != ShapeKind::kTriangle || a.mesh != b.mesh || a.mesh < 0) return false;
    const TriangleMesh& m = g.meshes[size_t(a.mesh)];
    for (uint32_t k = 0; k < 3; ++k)
        if (!same(m.positions[m.indices[3 * a.primitive + k]],
                  m.positions[m.indices[3 * b.primitive + k]]))
            return false;
    return true;
}

// Every field of every hit equal, and occluded() equal to brute force's at several distances.
// Each lane width this processor has.
std::vector<int> widths() {
    std::vector<int> w{8};
    if (__builtin_cpu_supports("avx512f")) w.push_back(16);
    return w;
}

void expect_bit_for_bit(const Geometry& g, const std::vector<Ray>& rays) {
    for (int lanes : widths()) {
        SCOPED_TRACE(lanes);
        auto brute = make_intersector(Kind::kBrute, g);
        auto small = make_small_intersector(Geometry(g), lanes);
        int mismatches = 0;
        for (size_t i = 0; i < rays.size() && mismatches < 10; ++i) {
            const Ray& r = rays[i];
            Hit a, b;
            const bool ha = brute->intersect(r, &a), hb = small->intersect(r, &b);
            bool ok = ha == hb && a.prims_tested == b.prims_tested;
            if (ok && ha)
                ok = a.t == b.t && a.kind == b.kind && same_triangle(g, a, b) &&
                     a.shape == b.shape && a.mesh == b.mesh && same(a.p, b.p) && same(a.ng, b.ng) &&
                     same(a.ns, b.ns) && a.uv.x == b.uv.x && a.uv.y == b.uv.y &&
                     same(a.dpdu, b.dpdu) && same(a.dpdv, b.dpdv);
            for (float t_max : {r.t_max, ha ? a.t : 1.0f, ha ? a.t * 0.5f : 2.0f,
                                ha ? std::nextafter(a.t, INFINITY) : 0.5f})
                ok = ok && brute->occluded(r, t_max) == small->occluded(r, t_max);
            if (!ok) {
                ++mismatches;
                ADD_FAILURE() << "ray " << i << " o=(" << r.o.x << "," << r.o.y << "," << r.o.z
                              << ") d=(" << r.d.x << "," << r.d.y << "," << r.d.z << "): brute "
                              << ha << " t=" << a.t << " kind " << int(a.kind) << " prim "
                              << a.primitive << " vs small " << hb << " t=" << b.t << " kind "
                              << int(b.kind) << " prim " << b.primitive;
            }
        }
        EXPECT_EQ(mismatches, 0);
    }
}

TEST(Accel, SmallIntersectorIsBruteForceBitForBit) {
    if (!small_intersector_available()) GTEST_SKIP() << "no AVX2";
    // Block counts from one partial block to several full ones, at either width.
    for (int count : {1, 10, 24, 50}) {
        SCOPED_TRACE(count);
        for (bool others : {false, true}) {
            const Geometry g = small_soup(uint32_t(count) * 7 + others, count, others);
            expect_bit_for_bit(g, rays_for(g, uint32_t(count) + 100, 40000));
        }
    }
}

TEST(Accel, SmallIntersectorIsWatertightAndBruteForceOnAClosedMesh) {
    if (!small_intersector_available()) GTEST_SKIP() << "no AVX2";
    for (float offset : {0.0f, 1000.0f}) {
        SCOPED_TRACE(offset);
        const Geometry g = closed_box(offset);
        expect_bit_for_bit(g, rays_for(g, 3, 40000));
        // From inside, through every vertex and edge midpoint: something is always hit.
        for (int lanes : widths()) {
            auto small = make_small_intersector(Geometry(g), lanes);
            const TriangleMesh& m = g.meshes[0];
            std::mt19937 rng(1);
            std::uniform_real_distribution<float> u(-0.9f, 0.9f);
            int misses = 0;
            for (size_t t = 0; t < m.triangle_count(); ++t) {
                const Vec3f v0 = m.positions[m.indices[3 * t]],
                            v1 = m.positions[m.indices[3 * t + 1]],
                            v2 = m.positions[m.indices[3 * t + 2]];
                for (Vec3f target :
                     {v0, v1, v2, (v0 + v1) * 0.5f, (v1 + v2) * 0.5f, (v0 + v2) * 0.5f}) {
                    const Vec3f o = Vec3f{u(rng), u(rng), u(rng)} + Vec3f(offset);
                    const Ray r(o, target - o);
                    Hit h;
                    if (!small->intersect(r, &h) || !small->occluded(r, 2.0f)) ++misses;
                }
            }
            EXPECT_EQ(misses, 0) << lanes << " lanes";
        }
    }
}

// make_intersector(kBvh) picks it between the direct intersector's 8 primitives and
// kSmallScenePrimitives, where at most 8 are not triangles; otherwise the BVH.
TEST(Accel, SmallScenesTakeTheSmallIntersector) {
    if (!small_intersector_available()) GTEST_SKIP() << "no AVX2";
    EXPECT_EQ(make_intersector(Kind::kBvh, small_soup(1, 20, true))->kind(), Kind::kBrute);
    EXPECT_EQ(make_intersector(Kind::kBvh, small_soup(1, 200, true))->kind(), Kind::kBvh);
    Geometry spheres;  // few primitives, but not triangles: the BVH
    for (int i = 0; i < 20; ++i) append_sphere(spheres, {float(i), 0, 0}, 0.4f, {}, 0);
    EXPECT_EQ(make_intersector(Kind::kBvh, spheres)->kind(), Kind::kBvh);
}

}  // namespace
}  // namespace candela::accel
