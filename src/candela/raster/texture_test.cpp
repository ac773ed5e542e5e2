#include "candela/raster/texture.h"

#include <gtest/gtest.h>

#include <random>

#include "candela/scene/texture_filter.h"

namespace candela::raster {
namespace {

// A scene texture from rows top to bottom, grey values.
scene::Texture grey_texture(int w, int h, const std::vector<float>& rows_top_down) {
    scene::Texture t;
    t.width = w;
    t.height = h;
    for (float v : rows_top_down) t.rgba.insert(t.rgba.end(), {v, v, v, 1});
    return t;
}

TEST(RasterTexture, BilinearAtTexelCentresAndBetween) {
    // Top row 0, 1; bottom row 2, 3. Texcoord (0,0) is the bottom-left corner.
    MipTexture t = build_mip_texture(grey_texture(2, 2, {0, 1, 2, 3}), false);
    ASSERT_EQ(t.levels.size(), 1u);
    EXPECT_FLOAT_EQ(sample_bilinear(t.levels[0], {0.25f, 0.25f}).x, 2);  // bottom-left texel
    EXPECT_FLOAT_EQ(sample_bilinear(t.levels[0], {0.75f, 0.75f}).x, 1);  // top-right
    EXPECT_FLOAT_EQ(sample_bilinear(t.levels[0], {0.25f, 0.75f}).x, 0);  // top-left
    EXPECT_FLOAT_EQ(sample_bilinear(t.levels[0], {0.5f, 0.5f}).x, 1.5f);
    // GL_REPEAT: u = 0 is halfway between the last and the first column.
    EXPECT_FLOAT_EQ(sample_bilinear(t.levels[0], {0.0f, 0.25f}).x, 2.5f);
    EXPECT_FLOAT_EQ(sample_bilinear(t.levels[0], {1.25f, -0.75f}).x, 2);
    // A quarter of the way from the bottom-left centre to the bottom-right centre.
    EXPECT_FLOAT_EQ(sample_bilinear(t.levels[0], {0.375f, 0.25f}).x, 2.25f);
}

// One wrap function (scene::wrap_texel) behind both lookups: the rasterizer's level 0, built from
// a scene texture with its sampler, reads the texels the ray tracers' scene::texture_lookup reads,
// under every wrap mode on each axis and both magnification filters (the two blend in different
// orders, so linear agrees to rounding).
TEST(RasterTexture, SamplerWrapAndFilterAgreeWithTheSceneLookup) {
    std::vector<float> rows;
    for (int k = 0; k < 15; ++k) rows.push_back(float((k * 7) % 15));
    const scene::Texture base = grey_texture(5, 3, rows);
    using W = scene::TextureWrap;
    const W modes[] = {W::kRepeat, W::kClampToEdge, W::kMirroredRepeat};
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> coord(-2.5f, 2.5f);
    for (W ws : modes)
        for (W wt : modes)
            for (TextureFilter f : {TextureFilter::kNearest, TextureFilter::kLinear}) {
                scene::Texture t = base;
                t.sampler.wrap_s = ws;
                t.sampler.wrap_t = wt;
                t.sampler.mag_filter = f;
                const MipTexture mip = build_mip_texture(t, false);
                EXPECT_EQ(mip.wrap_s, ws);
                EXPECT_EQ(mip.wrap_t, wt);
                EXPECT_EQ(mip.mag_filter, f);
                for (int k = 0; k < 300; ++k) {
                    const Vec2f uv{coord(rng), coord(rng)};
                    const float want = scene::texture_lookup(t, uv).x;
                    const float got = sample_texture(mip, uv, -1).x;  // λ ≤ 0: magnification
                    ASSERT_NEAR(got, want, f == TextureFilter::kLinear ? 1e-4f : 0.0f)
                        << uv.x << "," << uv.y << " modes " << int(ws) << int(wt);
                }
            }
}

TEST(RasterTexture, BoxFilteredPyramid) {
    std::vector<float> v(16);
    for (int i = 0; i < 16; ++i) v[i] = static_cast<float>(i);
    MipTexture t = build_mip_texture(grey_texture(4, 4, v), true);
    ASSERT_EQ(t.levels.size(), 3u);
    EXPECT_EQ(t.levels[1].width, 2);
    EXPECT_EQ(t.levels[2].width, 1);
    // Level 1, bottom-left texel: the bottom two rows (12,13 and 8,9) of the left half.
    EXPECT_FLOAT_EQ(t.levels[1].at(0, 0).x, (12 + 13 + 8 + 9) / 4.0f);
    EXPECT_FLOAT_EQ(t.levels[1].at(1, 1).x, (2 + 3 + 6 + 7) / 4.0f);
    EXPECT_FLOAT_EQ(t.levels[2].at(0, 0).x, 7.5f);
    // Non-square: 4×1 → 2×1 → 1×1.
    MipTexture s = build_mip_texture(grey_texture(4, 1, {0, 2, 4, 8}), true);
    ASSERT_EQ(s.levels.size(), 3u);
    EXPECT_FLOAT_EQ(s.levels[1].at(1, 0).x, 6);
    EXPECT_FLOAT_EQ(s.levels[2].at(0, 0).x, 3.5f);
}

TEST(RasterTexture, LevelOfDetailAndTrilinear) {
    std::vector<float> v(16);
    for (int i = 0; i < 16; ++i) v[i] = static_cast<float>(i % 2);  // columns 0,1,0,1
    MipTexture t = build_mip_texture(grey_texture(4, 4, v), true);
    // One texel per pixel: λ = 0; two: λ = 1; the larger axis wins (GL eq. 3.19).
    EXPECT_NEAR(texture_lod(t, 0.25f, 0, 0, 0.25f), 0.0f, 1e-6f);
    EXPECT_NEAR(texture_lod(t, 0.5f, 0, 0, 0.125f), 1.0f, 1e-6f);
    EXPECT_NEAR(texture_lod(t, 0, 1.0f, 0.1f, 0), 2.0f, 1e-6f);
    Vec2f uv{0.125f, 0.125f};  // the centre of texel (0, 0), value 0; level 1 is all 0.5
    EXPECT_FLOAT_EQ(sample_texture(t, uv, -1).x, 0);
    EXPECT_FLOAT_EQ(sample_texture(t, uv, 0).x, 0);
    EXPECT_FLOAT_EQ(sample_texture(t, uv, 1).x, 0.5f);
    EXPECT_FLOAT_EQ(sample_texture(t, uv, 0.5f).x, 0.25f);
    EXPECT_FLOAT_EQ(sample_texture(t, uv, 7).x, 0.5f);
    MipTexture flat = build_mip_texture(grey_texture(4, 4, v), false);
    EXPECT_FLOAT_EQ(sample_texture(flat, uv, 1).x, 0);  // no mip-maps: GL_LINEAR on level 0
}

}  // namespace
}  // namespace candela::raster
