#include "candela/film/film.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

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

// The table of srgb8 gives the formula's bytes: every float within 4096 ULPs of each code's
// threshold (where a lookup could go wrong), a million others in [0, 2], and the odd values.
TEST(Film, Srgb8IsTheFormulaByteForByte) {
    const auto formula = [](float x) {
        return static_cast<uint8_t>(std::nearbyint(std::clamp(srgb_encode(x), 0.0f, 1.0f) * 255.0f));
    };
    int checked = 0;
    for (int k = 1; k < 256; ++k) {
        uint32_t below = 0, at = std::bit_cast<uint32_t>(1.0f);
        while (at - below > 1) {
            const uint32_t mid = below + (at - below) / 2;
            (formula(std::bit_cast<float>(mid)) >= k ? at : below) = mid;
        }
        for (uint32_t b = at > 4096 ? at - 4096 : 0; b <= at + 4096; ++b) {
            const float x = std::bit_cast<float>(b);
            ASSERT_EQ(srgb8(x), formula(x)) << "x = " << x << " near code " << k;
            ++checked;
        }
    }
    EXPECT_GT(checked, 255 * 8000);
    uint32_t state = 12345;
    for (int i = 0; i < 1000000; ++i) {
        state = state * 1664525u + 1013904223u;
        const float x = 2.0f * float(state >> 8) / float(1 << 24);
        ASSERT_EQ(srgb8(x), formula(x)) << "x = " << x;
    }
    for (float x : {0.0f, -0.0f, -1.0f, 1.0f, 0.5f, 0.0031308f, 1e-30f, 7.0f,
                    std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                    std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::denorm_min()})
        EXPECT_EQ(srgb8(x), formula(x)) << "x = " << x;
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
