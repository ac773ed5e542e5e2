#include "candela/dist/frames.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "candela/core/error.h"

namespace candela::dist {
namespace {

TEST(FilmBytes, RoundTripKeepsEveryChannelBitForBit) {
    film::Film f(3, 2, Vec3f(0.25f, 1e-30f, -0.0f));
    f.rgb[4] = Vec3f(1.0f / 3.0f, 2.5f, 7.0f);
    f.depth.assign(6, INFINITY);
    f.depth[1] = 2.0f;
    f.spp.assign(6, 16.0f);
    const film::Film g = decode_film(encode_film(f));
    ASSERT_EQ(g.width, 3);
    ASSERT_EQ(g.height, 2);
    ASSERT_EQ(g.rgb.size(), 6u);
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(std::memcmp(&g.rgb[i], &f.rgb[i], sizeof(Vec3f)), 0) << i;
        EXPECT_EQ(g.depth[i], f.depth[i]) << i;
        EXPECT_EQ(g.spp[i], 16.0f);
    }
    EXPECT_TRUE(g.normal.empty());
    EXPECT_TRUE(g.albedo.empty());
}

TEST(FilmBytes, DamagedBytesAreAnErrorNotACrash) {
    std::vector<uint8_t> bytes = encode_film(film::Film(4, 4, Vec3f(1, 2, 3)));
    for (size_t cut : {size_t(0), size_t(5), size_t(9), bytes.size() - 1}) {
        const std::vector<uint8_t> part(bytes.begin(), bytes.begin() + long(cut));
        EXPECT_THROW(decode_film(part), Error) << cut;
    }
    std::vector<uint8_t> longer = bytes;
    longer.push_back(0);
    EXPECT_THROW(decode_film(longer), Error);
    std::vector<uint8_t> wrong = bytes;
    wrong[8] = 5;  // the rgb channel's pixel count, no longer 16
    EXPECT_THROW(decode_film(wrong), Error);
}

}  // namespace
}  // namespace candela::dist
