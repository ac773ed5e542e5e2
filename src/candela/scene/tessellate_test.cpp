#include "candela/scene/tessellate.h"

#include <gtest/gtest.h>

namespace candela::scene {
namespace {

// Every triangle's geometric normal (counter-clockwise winding) must point away from `inside`
// and agree with its vertex normals.
void expect_outward(const Mesh& m, Vec3f inside) {
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec3f a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
              c = m.positions[m.indices[3 * t + 2]];
        Vec3f ng = cross(b - a, c - a);
        ASSERT_GT(length(ng), 0) << "degenerate triangle " << t;
        Vec3f centroid = (a + b + c) / 3;
        EXPECT_GT(dot(ng, centroid - inside), 0) << "triangle " << t << " faces inwards";
        for (int k = 0; k < 3; ++k) EXPECT_GT(dot(m.normals[m.indices[3 * t + k]], ng), 0);
    }
}

TEST(Tessellate, SphereIsClosedOutwardAndOnTheSurface) {
    Scene s;
    Shape sh;
    sh.type = ShapeType::kSphere;
    sh.center = {1, 2, 3};
    sh.radius = 2;
    Mesh m = tessellate(s, sh, {16, 8});
    EXPECT_EQ(m.triangle_count(), size_t(2 * 16 * 8 - 2 * 16));
    for (Vec3f p : m.positions) EXPECT_NEAR(length(p - sh.center), 2, 1e-5);
    expect_outward(m, sh.center);
    for (Vec2f uv : m.uvs) {
        EXPECT_GE(uv.x, 0);
        EXPECT_LE(uv.x, 1);
        EXPECT_GE(uv.y, 0);
        EXPECT_LE(uv.y, 1);
    }
}

TEST(Tessellate, BoxHasSixOutwardFaces) {
    Scene s;
    Shape sh;
    sh.type = ShapeType::kBox;
    sh.box_min = {-1, 0, -2};
    sh.box_max = {1, 3, 2};
    Mesh m = tessellate(s, sh);
    EXPECT_EQ(m.triangle_count(), 12u);
    expect_outward(m, {0, 1.5f, 0});
}

TEST(Tessellate, QuadNormalIsUCrossV) {
    Scene s;
    Shape sh;
    sh.type = ShapeType::kQuad;
    sh.u = {2, 0, 0};
    sh.v = {0, 0, -2};
    Mesh m = tessellate(s, sh);
    ASSERT_EQ(m.triangle_count(), 2u);
    for (Vec3f n : m.normals) EXPECT_EQ(n, Vec3f(0, 1, 0));
    expect_outward(m, {0, -1, 0});
}

TEST(Tessellate, TransformMovesPointsAndKeepsNormalsPerpendicular) {
    Scene s;
    Shape sh;
    sh.type = ShapeType::kBox;
    sh.world_from_object = translate({5, 0, 0}) * scale({2, 1, 1}) * rotate(radians(45), {0, 1, 0});
    Mesh m = tessellate(s, sh);
    expect_outward(m, {5, 0, 0});
    // A mirror keeps faces outward too (the winding is restored).
    sh.world_from_object = scale({-1, 1, 1});
    expect_outward(tessellate(s, sh), {0, 0, 0});
}

}  // namespace
}  // namespace candela::scene
