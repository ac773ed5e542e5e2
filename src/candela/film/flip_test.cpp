#include "candela/film/flip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "candela/core/error.h"

namespace candela::film {
namespace {

std::vector<Vec3f> uniform(int w, int h, Vec3f c) { return std::vector<Vec3f>(size_t(w) * h, c); }

std::vector<Vec3f> random_image(int w, int h, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    std::vector<Vec3f> img(size_t(w) * h);
    for (Vec3f& p : img) p = Vec3f(u(rng), u(rng), u(rng));
    return img;
}

// The colour term for two uniform colours, written from the paper's equations with textbook
// constants (IEC 61966-2-1 sRGB matrix to 7 digits, the D65 white 0.95047, 1, 1.08883, CIE's
// L*a*b* with ε = 216/24389, κ = 24389/27), independently of flip.cpp: on a uniform image every
// filter (normalized) leaves the colour as it is and the feature detectors (weights summing to
// 0) see nothing, so FLIP is the redistributed HyAB^0.7 of the two Hunt-adjusted colours.
struct Lab {
    double L, a, b;
};
Lab hunt_lab_of_srgb(Vec3f s) {
    double lin[3];
    for (int c = 0; c < 3; ++c) {
        const double v = s[c];
        lin[c] = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    }
    const double X = 0.4124564 * lin[0] + 0.3575761 * lin[1] + 0.1804375 * lin[2];
    const double Y = 0.2126729 * lin[0] + 0.7151522 * lin[1] + 0.0721750 * lin[2];
    const double Z = 0.0193339 * lin[0] + 0.1191920 * lin[1] + 0.9503041 * lin[2];
    auto f = [](double t) {
        const double e = 216.0 / 24389, k = 24389.0 / 27;
        return t > e ? std::cbrt(t) : (k * t + 16) / 116;
    };
    const double fx = f(X / 0.95047), fy = f(Y / 1.0), fz = f(Z / 1.08883);
    const double L = 116 * fy - 16;
    return {L, 0.01 * L * 500 * (fx - fy), 0.01 * L * 200 * (fy - fz)};
}
double hyab(Lab p, Lab q) { return std::abs(p.L - q.L) + std::hypot(p.a - q.a, p.b - q.b); }
double expected_uniform_flip(Vec3f ref, Vec3f test) {
    const double cmax =
        std::pow(hyab(hunt_lab_of_srgb({0, 1, 0}), hunt_lab_of_srgb({0, 0, 1})), 0.7);
    const double e = std::pow(hyab(hunt_lab_of_srgb(ref), hunt_lab_of_srgb(test)), 0.7);
    const double pc = 0.4, pt = 0.95;
    return e < pc * cmax ? pt / (pc * cmax) * e
                         : pt + (e - pc * cmax) / (cmax - pc * cmax) * (1 - pt);
}

TEST(Flip, IdenticalImagesAreZero) {
    const std::vector<Vec3f> img = random_image(37, 23, 1);
    const FlipMaps m = ldr_flip(img, img, 37, 23);
    for (size_t i = 0; i < m.flip.size(); ++i) {
        ASSERT_EQ(m.flip[i], 0.0f) << i;
        ASSERT_EQ(m.feature[i], 0.0f) << i;
    }
    EXPECT_EQ(m.mean(), 0.0);
}

TEST(Flip, AConstantColourShiftIsTheHuntAdjustedHyAbDifference) {
    const Vec3f pairs[][2] = {
        {{0, 0, 0}, {1, 1, 1}},  // black against white: ΔE ≈ 0.967
        {{0.5f, 0.5f, 0.5f}, {0.55f, 0.5f, 0.5f}},
        {{0.2f, 0.4f, 0.6f}, {0.25f, 0.4f, 0.55f}},
        {{0.9f, 0.1f, 0.1f}, {0.1f, 0.9f, 0.1f}},
        {{0.3f, 0.3f, 0.3f}, {0.3f, 0.3f, 0.3f}},
    };
    for (const auto& p : pairs) {
        const FlipMaps m = ldr_flip(uniform(24, 20, p[0]), uniform(24, 20, p[1]), 24, 20);
        const double expected = expected_uniform_flip(p[0], p[1]);
        for (size_t i = 0; i < m.flip.size(); ++i) {
            ASSERT_NEAR(m.feature[i], 0, 1e-3) << i;
            ASSERT_NEAR(m.flip[i], expected, 2e-3) << p[0].x << " " << p[1].x << " pixel " << i;
        }
    }
    // The paper's scale: black against white is near the top of it, just above p_t = 0.95.
    EXPECT_NEAR(expected_uniform_flip({0, 0, 0}, {1, 1, 1}), 0.967, 0.002);
}

TEST(Flip, IsSymmetricAndBounded) {
    const std::vector<Vec3f> a = random_image(31, 19, 2), b = random_image(31, 19, 3);
    const FlipMaps ab = ldr_flip(a, b, 31, 19), ba = ldr_flip(b, a, 31, 19);
    for (size_t i = 0; i < ab.flip.size(); ++i) {
        ASSERT_FLOAT_EQ(ab.flip[i], ba.flip[i]);
        ASSERT_GE(ab.flip[i], 0.0f);
        ASSERT_LE(ab.flip[i], 1.0f);
    }
    EXPECT_GT(ab.mean(), 0.1);  // unrelated noise images differ visibly
}

// The contrast sensitivity filters: a black-and-white checkerboard of 1-pixel squares (33 cycles
// per degree at 67 pixels per degree, beyond what the eye resolves) looks like the grey of the
// same mean linear intensity; 16-pixel squares (2 cycles per degree, near the eye's peak
// sensitivity) do not.
TEST(Flip, ContrastSensitivityHidesDetailTooFineToSee) {
    const int w = 64, h = 64;
    const float grey = 0.735357f;  // sRGB encoding of linear 0.5
    auto checker = [&](int square) {
        std::vector<Vec3f> img(size_t(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                img[size_t(y) * w + x] = Vec3f(((x / square + y / square) & 1) ? 1.0f : 0.0f);
        return img;
    };
    const double fine = ldr_flip(uniform(w, h, Vec3f(grey)), checker(1), w, h).mean();
    const double coarse = ldr_flip(uniform(w, h, Vec3f(grey)), checker(16), w, h).mean();
    EXPECT_LT(fine, 0.05);
    EXPECT_GT(coarse, 0.5);
    // At fewer pixels per degree (the images seen larger) the fine checker is visible.
    EXPECT_GT(ldr_flip(uniform(w, h, Vec3f(grey)), checker(1), w, h, 8.0f).mean(), 0.3);
}

// The feature term raises the error where edges or points differ: a faint line on a uniform
// field. FLIP = ΔE_c^(1 − ΔF) ≥ ΔE_c, strictly where a feature differs.
TEST(Flip, FeatureDifferencesAmplifyTheColourError) {
    const int w = 48, h = 32;
    std::vector<Vec3f> ref = uniform(w, h, Vec3f(0.5f)), test = ref;
    for (int y = 0; y < h; ++y) test[size_t(y) * w + 24] = Vec3f(0.56f);
    const FlipMaps m = ldr_flip(ref, test, w, h);
    for (size_t i = 0; i < m.flip.size(); ++i) {
        ASSERT_GE(m.flip[i] + 1e-6f, m.colour[i]) << i;
        ASSERT_NEAR(m.flip[i], std::pow(m.colour[i], 1 - m.feature[i]), 1e-5) << i;
    }
    const size_t on_line = size_t(16) * w + 24, far = size_t(16) * w + 2;
    EXPECT_GT(m.feature[on_line], 0.05f);
    EXPECT_GT(m.flip[on_line], m.colour[on_line] * 1.05f);
    EXPECT_NEAR(m.feature[far], 0.0f, 1e-3);
}

TEST(Flip, MismatchedImagesAreAnError) {
    EXPECT_THROW(ldr_flip(uniform(4, 4, Vec3f(0)), uniform(4, 3, Vec3f(0)), 4, 4), Error);
    EXPECT_THROW(ldr_flip({}, {}, 0, 0), Error);
}

TEST(Flip, MagmaRunsFromBlackToPaleYellowWithRisingLightness) {
    EXPECT_NEAR(magma(0).x, 0.001462f, 1e-6);
    EXPECT_NEAR(magma(1).z, 0.749504f, 1e-6);
    EXPECT_NEAR(magma(128 / 255.0f).x, 0.716387f, 1e-5);  // a node of the table
    float previous = -1;
    for (int i = 0; i <= 100; ++i) {
        const Vec3f c = magma(i / 100.0f);
        const float luma = 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
        EXPECT_GT(luma, previous) << i;
        previous = luma;
    }
}

}  // namespace
}  // namespace candela::film
