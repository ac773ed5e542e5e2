#include "candela/scene/loop_subdiv.h"

#include <gtest/gtest.h>

#include <string>

#include <cmath>
#include <map>

#include "candela/core/error.h"

namespace candela::scene {
namespace {

// A regular icosahedron of circumradius 1, counter-clockwise seen from outside.
Mesh icosahedron() {
    const float t = (1 + std::sqrt(5.0f)) / 2;
    Mesh m;
    for (Vec3f p : {Vec3f(-1, t, 0), Vec3f(1, t, 0), Vec3f(-1, -t, 0), Vec3f(1, -t, 0),
                    Vec3f(0, -1, t), Vec3f(0, 1, t), Vec3f(0, -1, -t), Vec3f(0, 1, -t),
                    Vec3f(t, 0, -1), Vec3f(t, 0, 1), Vec3f(-t, 0, -1), Vec3f(-t, 0, 1)})
        m.positions.push_back(normalize(p));
    m.indices = {0, 11, 5, 0, 5, 1,  0, 1, 7,  0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,
                 11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2,  3, 2, 6, 3, 6, 8,
                 3, 8, 9,  4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    return m;
}

// Directed edge counts: a closed, consistently wound mesh has every edge once each way.
bool watertight_and_oriented(const Mesh& m) {
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t f = 0; f < m.indices.size(); f += 3)
        for (int e = 0; e < 3; ++e) ++directed[{m.indices[f + e], m.indices[f + (e + 1) % 3]}];
    for (const auto& [e, n] : directed)
        if (n != 1 || directed.count({e.second, e.first}) == 0) return false;
    return true;
}

TEST(LoopSubdiv, IcosahedronFaceCountsWatertightnessAndEuler) {
    const Mesh ico = icosahedron();
    ASSERT_TRUE(watertight_and_oriented(ico));
    for (int levels = 0; levels <= 4; ++levels) {
        const Mesh m = loop_subdivide(ico, levels);
        const size_t f = 20 * (size_t(1) << (2 * levels));
        EXPECT_EQ(m.triangle_count(), f) << levels;
        // Euler: V − E + F = 2 for a sphere, E = 3F/2.
        EXPECT_EQ(int64_t(m.positions.size()) - int64_t(3 * f / 2) + int64_t(f), 2) << levels;
        EXPECT_TRUE(watertight_and_oriented(m)) << levels;
    }
}

// Loop's limit position of a control vertex does not depend on how far the mesh was refined:
// the original vertices (they keep their indices) land where the limit mask of the control mesh
// puts them, and the limit surface of the symmetric icosahedron is close to a sphere.
TEST(LoopSubdiv, ControlVerticesReachTheirLimitPositions) {
    const Mesh ico = icosahedron();
    const std::vector<Vec3f> limit0 = loop_limit_positions(ico);
    // Valence 5: β = 3/40, γ = 1/(5 + 3/(8β)) = 1/10; the ring of a unit icosahedron's vertex sums
    // to √5·v (each neighbour at angle acos(1/√5)), so the limit is (1/2 + √5/10)·v.
    const float expect = 0.5f + std::sqrt(5.0f) / 10;
    for (const Vec3f& p : limit0) EXPECT_NEAR(length(p), expect, 1e-5f);
    float previous_spread = 1e9f;
    for (int levels = 1; levels <= 4; ++levels) {
        const Mesh m = loop_subdivide(ico, levels);
        for (size_t v = 0; v < 12; ++v)
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.positions[v][c], limit0[v][c], 2e-5f);
        float lo = 1e9f, hi = 0;
        for (const Vec3f& p : m.positions) {
            lo = std::min(lo, length(p));
            hi = std::max(hi, length(p));
        }
        EXPECT_LT(hi - lo, 0.04f * hi) << levels;  // near a sphere (the limit is not one)
        if (levels > 2) {  // the spread settles towards that of the limit surface
            EXPECT_LT(std::fabs(hi - lo - previous_spread), 0.5f * previous_spread + 1e-4f);
        }
        previous_spread = hi - lo;
    }
}

// An open mesh: boundary vertices follow the cubic B-spline of the boundary (even ¾, ⅛; odd ½;
// limit ⅔, ⅙), the surface stays in its plane, and a corner's limit is the same at every level.
TEST(LoopSubdiv, BoundaryRulesOnAPlanarSquare) {
    Mesh sq;
    sq.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(1, 1, 0), Vec3f(0, 1, 0)};
    sq.indices = {0, 1, 2, 0, 2, 3};
    for (int levels = 0; levels <= 3; ++levels) {
        const Mesh m = loop_subdivide(sq, levels);
        EXPECT_EQ(m.triangle_count(), 2 * (size_t(1) << (2 * levels)));
        for (const Vec3f& p : m.positions) EXPECT_EQ(p.z, 0);
        // Corner 0: boundary neighbours (1,0) and (0,1) → ⅔·0 + ⅙·(1,0) + ⅙·(0,1).
        EXPECT_NEAR(m.positions[0].x, 1.0f / 6, 1e-6f) << levels;
        EXPECT_NEAR(m.positions[0].y, 1.0f / 6, 1e-6f) << levels;
    }
}

TEST(LoopSubdiv, NonManifoldEdgeIsAnError) {
    Mesh m;
    m.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(0, -1, 0),
                   Vec3f(0, 0, 1)};
    m.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    EXPECT_THROW(loop_subdivide(m, 1), Error);
}

TEST(LoopSubdiv, RefusesMoreThanTheTriangleLimit) {
    Mesh m;
    m.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
    m.indices = {0, 1, 2};
    EXPECT_THROW(loop_subdivide(m, 13), Error);  // 4^13 = 2^26 > 2^24
    EXPECT_THROW(loop_subdivide(m, 40), Error);
    EXPECT_EQ(loop_subdivide(m, 2).triangle_count(), 16u);
    // The limit is settable (the pbrt fuzz target lowers it), and is what the message names.
    ASSERT_EQ(max_loop_triangles(), kMaxLoopTriangles);
    set_max_loop_triangles(16);
    EXPECT_EQ(loop_subdivide(m, 2).triangle_count(), 16u);  // exactly the limit: allowed
    try {
        loop_subdivide(m, 3);
        ADD_FAILURE() << "64 triangles over a limit of 16";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("would make 64 triangles; the limit is 16"),
                  std::string::npos)
            << e.what();
    }
    set_max_loop_triangles(kMaxLoopTriangles);
}

}  // namespace
}  // namespace candela::scene
