#include "candela/core/math.h"

#include <gtest/gtest.h>

#include <random>

namespace candela {
namespace {

void expect_near(const Mat4& a, const Mat4& b, float eps) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(a(r, c), b(r, c), eps) << "row " << r << " col " << c;
}

TEST(Math, MatrixLayoutIsColumnMajorLikeGL) {
    Mat4 t = translate({1, 2, 3});
    // glTranslate puts the translation in elements 12..14 of the column-major array.
    const float* raw = &t.m[0][0];
    EXPECT_EQ(raw[12], 1);
    EXPECT_EQ(raw[13], 2);
    EXPECT_EQ(raw[14], 3);
    EXPECT_EQ(transform_point(t, {1, 1, 1}), Vec3f(2, 3, 4));
}

TEST(Math, RotateFollowsRightHandRule) {
    Vec3f p = transform_point(rotate(radians(90), {0, 0, 1}), {1, 0, 0});
    EXPECT_NEAR(p.x, 0, 1e-6);
    EXPECT_NEAR(p.y, 1, 1e-6);
}

TEST(Math, InverseOfRandomAffineMatrices) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-3, 3);
    for (int i = 0; i < 100; ++i) {
        Mat4 m = translate({u(rng), u(rng), u(rng)}) * rotate(u(rng), {u(rng), u(rng), u(rng) + 4}) *
                 scale({1 + std::abs(u(rng)), 1 + std::abs(u(rng)), 1 + std::abs(u(rng))});
        Mat4 inv;
        ASSERT_TRUE(invert(m, &inv));
        expect_near(m * inv, Mat4::identity(), 1e-4f);
    }
    Mat4 singular = scale({1, 0, 1});
    Mat4 out;
    EXPECT_FALSE(invert(singular, &out));
}

TEST(Math, LookAtMapsEyeToOriginAndCentreToMinusZ) {
    Mat4 v = look_at({3, 4, 5}, {0, 0, 0}, {0, 1, 0});
    Vec3f e = transform_point(v, {3, 4, 5});
    EXPECT_NEAR(length(e), 0, 1e-5);
    Vec3f c = transform_point(v, {0, 0, 0});
    EXPECT_NEAR(c.x, 0, 1e-5);
    EXPECT_NEAR(c.y, 0, 1e-5);
    EXPECT_NEAR(c.z, -std::sqrt(50.0f), 1e-5);
}

TEST(Math, PerspectiveMapsNearAndFarToMinusOneAndOne) {
    Mat4 p = perspective(radians(60), 1.5f, 1, 10);
    Vec4f n = p * Vec4f(0, 0, -1, 1);
    Vec4f f = p * Vec4f(0, 0, -10, 1);
    EXPECT_NEAR(n.z / n.w, -1, 1e-6);
    EXPECT_NEAR(f.z / f.w, 1, 1e-5);
    // The top of the frustum at the near plane maps to y = 1.
    Vec4f t = p * Vec4f(0, std::tan(radians(30)), -1, 1);
    EXPECT_NEAR(t.y / t.w, 1, 1e-5);
}

TEST(Math, NormalTransformKeepsNormalsPerpendicular) {
    Mat4 m = scale({1, 4, 1}) * rotate(radians(30), {1, 1, 0});
    Mat4 inv;
    ASSERT_TRUE(invert(m, &inv));
    Vec3f t{1, -1, 0};  // tangent of a surface with normal n
    Vec3f n = normalize(Vec3f{1, 1, 0.5f});
    t = t - n * dot(t, n);
    EXPECT_NEAR(dot(transform_normal(inv, n), transform_vector(m, t)), 0, 1e-5);
}

}  // namespace
}  // namespace candela
