#include "candela/film/metrics.h"

#include <gtest/gtest.h>

#include <random>

#include "candela/core/error.h"

namespace candela::film {
namespace {

TEST(Metrics, MeanDifferenceOfAConstantShiftIsTheShift) {
    Film ref(5, 3), img(5, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            ref.at(x, y) = Vec3f(0.1f * x, 0.2f * y, 0.5f);
            img.at(x, y) = ref.at(x, y) + Vec3f(0.25f, -0.125f, 0);
        }
    const std::array<double, 3> d = mean_difference(img, ref);
    EXPECT_NEAR(d[0], 0.25, 1e-6);
    EXPECT_NEAR(d[1], -0.125, 1e-6);
    EXPECT_NEAR(d[2], 0, 1e-7);
}

// By hand: two pixels. Pixel 0: r = (1, 0, 0.5), x = (2, 0.1, 0.5); pixel 1: r = 0, x = 0.1.
//   (1)²/(1 + ε) + 0.1²/ε + 0 + 3 · 0.1²/ε, over 6 values; ε = 0.01: (1/1.01 + 1 + 3)/6.
TEST(Metrics, RelMseMatchesAHandComputation) {
    Film ref(2, 1), img(2, 1);
    ref.at(0, 0) = Vec3f(1, 0, 0.5f);
    img.at(0, 0) = Vec3f(2, 0.1f, 0.5f);
    ref.at(1, 0) = Vec3f(0);
    img.at(1, 0) = Vec3f(0.1f);
    const double eps = 0.01;
    const double d = 0.1f;  // the float 0.1, as the films hold it
    const double expected = (1 / 1.01 + d * d / eps + 3 * d * d / eps) / 6;
    EXPECT_NEAR(rel_mse(img, ref), expected, 1e-9);
    EXPECT_EQ(rel_mse(ref, ref), 0.0);
    // A larger ε weighs the black pixel's error less.
    EXPECT_LT(rel_mse(img, ref, 1.0), rel_mse(img, ref, 0.01));
}

// Against a brute-force double loop over random images, channel by channel.
TEST(Metrics, RelMseAndMeansMatchBruteForceOnRandomImages) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0, 2);
    Film ref(17, 9), img(17, 9);
    for (size_t i = 0; i < ref.rgb.size(); ++i) {
        ref.rgb[i] = Vec3f(u(rng), u(rng), u(rng));
        img.rgb[i] = Vec3f(u(rng), u(rng), u(rng));
    }
    double rel = 0, mean[3] = {0, 0, 0};
    for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 17; ++x)
            for (int c = 0; c < 3; ++c) {
                const double a = img.at(x, y)[c], r = ref.at(x, y)[c];
                rel += (a - r) * (a - r) / (r * r + 0.01) / (17 * 9 * 3);
                mean[c] += (a - r) / (17 * 9);
            }
    EXPECT_NEAR(rel_mse(img, ref), rel, 1e-9 * rel);
    const std::array<double, 3> d = mean_difference(img, ref);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(d[c], mean[c], 1e-12);
}

TEST(Metrics, DifferentSizesAreAnError) {
    EXPECT_THROW(rel_mse(Film(2, 2), Film(2, 3)), Error);
    EXPECT_THROW(mean_difference(Film(0, 0), Film(0, 0)), Error);
    EXPECT_THROW(rel_mse(Film(1, 1), Film(1, 1), 0), Error);
}

}  // namespace
}  // namespace candela::film
