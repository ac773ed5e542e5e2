#include "candela/film/film.h"

#include <gtest/gtest.h>

#include "candela/core/error.h"

namespace candela::film {
namespace {

TEST(Film, SrgbEncodeMatchesTheStandardCurve) {
    EXPECT_FLOAT_EQ(srgb_encode(0), 0);
    EXPECT_FLOAT_EQ(srgb_encode(1), 1);
    EXPECT_NEAR(srgb_encode(0.0031308f), 0.04045f, 1e-5);  // the knee of IEC 61966-2-1
    EXPECT_NEAR(srgb_encode(0.214041f), 0.5f, 1e-4);
    for (float x = 0.001f; x < 1; x *= 1.3f) EXPECT_NEAR(srgb_decode(srgb_encode(x)), x, 1e-5 + x * 1e-4);
}

TEST(Film, LinearQuantizationRoundsHalfToEvenLikeMesa) {
    Film f(3, 1);
    f.at(0, 0) = Vec3f(0.3f);          // 76.5 → 76
    f.at(1, 0) = Vec3f(1.5f / 255.f);  // 1.5 → 2
    f.at(2, 0) = Vec3f(2.0f);          // clamped
    std::vector<uint8_t> b = to_linear8(f);
    EXPECT_EQ(b[0], 76);
    EXPECT_EQ(b[3], 2);
    EXPECT_EQ(b[6], 255);
}

TEST(Film, ToneMapsAreMonotoneAndBounded) {
    for (ToneMap tm : {ToneMap::kReinhard, ToneMap::kAces, ToneMap::kFilmic}) {
        Film f(64, 1);
        for (int i = 0; i < 64; ++i) f.at(i, 0) = Vec3f(std::pow(1.2f, float(i)) * 0.01f);
        std::vector<uint8_t> b = to_srgb8(f, 1, tm);
        for (int i = 1; i < 64; ++i) EXPECT_GE(b[i * 3], b[(i - 1) * 3]);
        EXPECT_LE(b[63 * 3], 255);
    }
    EXPECT_THROW(parse_tonemap("gamma"), Error);
}

TEST(Film, RmseOfKnownDifference) {
    Film a(2, 2, Vec3f(0.5f)), b(2, 2, Vec3f(0.5f));
    b.at(1, 1) = Vec3f(0.9f);
    EXPECT_NEAR(rmse(a, b), std::sqrt(0.16 * 3 / 12), 1e-6);
}

TEST(Film, FractionWithinCountsPixelsWhoseEveryChannelIsClose) {
    std::vector<uint8_t> a = {10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10};
    std::vector<uint8_t> b = {11, 9, 10, 12, 10, 10, 10, 10, 10, 10, 10, 13};
    EXPECT_DOUBLE_EQ(fraction_within(a, b, 1), 0.5);  // pixels 0 and 2 are within 1
    EXPECT_DOUBLE_EQ(fraction_within(a, b, 3), 1.0);
    EXPECT_DOUBLE_EQ(fraction_within(a, b, 0), 0.25);
    EXPECT_DOUBLE_EQ(fraction_within(a, b, 1, 4), 1.0 / 3);  // as RGBA: only the middle pixel
    EXPECT_THROW(fraction_within(a, {1, 2, 3}, 1), Error);
}

}  // namespace
}  // namespace candela::film
