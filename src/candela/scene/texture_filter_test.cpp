// The scene-texture lookup under every sampler (wrap mode per axis, nearest and linear), against
// hand-computed texels and against GL 2.1 §3.8.7–3.8.8 written out literally: the wrapped
// coordinate first (fraction, mirror or clamp), then the texels, clamped to the edge.
#include "candela/scene/texture_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace candela::scene {
namespace {

using W = TextureWrap;

// A w×h texture whose texel (i, j) (column i, row j from the top, as stored) has R = i + 10·j.
Texture index_texture(int w, int h) {
    Texture t;
    t.width = w;
    t.height = h;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) t.rgba.insert(t.rgba.end(), {float(i + 10 * j), 0, 0, 1});
    return t;
}

Texture with(Texture t, W s, W tt, TextureFilter mag) {
    t.sampler.wrap_s = s;
    t.sampler.wrap_t = tt;
    t.sampler.mag_filter = mag;
    return t;
}

TEST(TextureLookup, HandComputedTexelsForEveryWrapMode) {
    const Texture base = index_texture(4, 2);
    const auto N = TextureFilter::kNearest, L = TextureFilter::kLinear;
    auto r = [](const Texture& t, float u, float v) { return texture_lookup(t, {u, v}).x; };
    // Nearest. u = 1.3: x = 5.2 → texel 5, which repeats to 1, clamps to 3, mirrors to 2 (the
    // mirrored copy runs 3, 2, 1, 0). v = 0.8: row (1 − 0.8)·2 = 0.4 → row 0.
    EXPECT_EQ(r(with(base, W::kRepeat, W::kRepeat, N), 1.3f, 0.8f), 1);
    EXPECT_EQ(r(with(base, W::kClampToEdge, W::kRepeat, N), 1.3f, 0.8f), 3);
    EXPECT_EQ(r(with(base, W::kMirroredRepeat, W::kRepeat, N), 1.3f, 0.8f), 2);
    // Along t: v = −0.3 → row 2.6 → repeat 0, clamp 1, mirror 1 (rows 1, 0 in the copy: 2 → 1).
    EXPECT_EQ(r(with(base, W::kRepeat, W::kRepeat, N), 0.1f, -0.3f), 0);
    EXPECT_EQ(r(with(base, W::kRepeat, W::kClampToEdge, N), 0.1f, -0.3f), 10);
    EXPECT_EQ(r(with(base, W::kRepeat, W::kMirroredRepeat, N), 0.1f, -0.3f), 10);
    // v = 1.2 → row −0.4 → texel −1: repeat row 1, clamp row 0, mirror row 0.
    EXPECT_EQ(r(with(base, W::kRepeat, W::kRepeat, N), 0.1f, 1.2f), 10);
    EXPECT_EQ(r(with(base, W::kRepeat, W::kClampToEdge, N), 0.1f, 1.2f), 0);
    EXPECT_EQ(r(with(base, W::kRepeat, W::kMirroredRepeat, N), 0.1f, 1.2f), 0);
    // Linear. u = 1.0: x − ½ = 3.5 → texels 3 and 4 (½ each): repeat 3, 0 → 1.5; clamp 3, 3 → 3;
    // mirror 3, 3 → 3. v = 0.75 → row 0.5 − ½ = 0: row 0 alone.
    EXPECT_FLOAT_EQ(r(with(base, W::kRepeat, W::kRepeat, L), 1.0f, 0.75f), 1.5f);
    EXPECT_FLOAT_EQ(r(with(base, W::kClampToEdge, W::kRepeat, L), 1.0f, 0.75f), 3);
    EXPECT_FLOAT_EQ(r(with(base, W::kMirroredRepeat, W::kRepeat, L), 1.0f, 0.75f), 3);
    // u = 1.6 mirrors to 0.4: x − ½ = 1.1 → texels 1 and 2, 0.1 of the second: 1.1.
    EXPECT_NEAR(r(with(base, W::kMirroredRepeat, W::kRepeat, L), 1.6f, 0.75f), 1.1f, 1e-5f);
    // u = −0.2 under clamp-to-edge: the first column; v = 0.5: rows 0 and 1 half and half: 5.
    EXPECT_FLOAT_EQ(r(with(base, W::kClampToEdge, W::kClampToEdge, L), -0.2f, 0.5f), 5);
    // v = 0 under repeat: halfway between the bottom row (1) and, wrapped, the top (0): 5 + i.
    EXPECT_FLOAT_EQ(r(with(base, W::kClampToEdge, W::kRepeat, L), 0.125f, 0.0f), 5);
    EXPECT_FLOAT_EQ(r(with(base, W::kClampToEdge, W::kClampToEdge, L), 0.125f, 0.0f), 10);
}

// GL 2.1 §3.8.7 as written: the wrapped coordinate u' (REPEAT: frac u; MIRRORED_REPEAT: frac u
// where ⌊u⌋ is even, 1 − frac u where odd; CLAMP_TO_EDGE: u), then i = ⌊u'·n⌋ (nearest) or
// i0 = ⌊u'·n − ½⌋, i1 = i0 + 1, α = frac(u'·n − ½) (linear), every index then wrapped (REPEAT) or
// clamped to [0, n − 1] (the other two).
struct GlAxis {
    int i0, i1;
    float a;
};
GlAxis gl_axis(float u, int n, W w, bool linear) {
    float c = u;
    if (w == W::kRepeat) c = u - std::floor(u);
    if (w == W::kMirroredRepeat) {
        const float f = u - std::floor(u);
        c = std::fmod(std::floor(u), 2.0f) == 0 ? f : 1 - f;
    }
    auto fix = [&](long i) {
        if (w == W::kRepeat) return int(((i % n) + n) % n);
        return int(std::clamp<long>(i, 0, n - 1));
    };
    if (!linear) return {fix(long(std::floor(c * n))), 0, 0};
    const float x = c * n - 0.5f;
    const long i0 = long(std::floor(x));
    return {fix(i0), fix(i0 + 1), x - std::floor(x)};
}

TEST(TextureLookup, AgreesWithGlCoordinateWrappingEverywhere) {
    const Texture base = index_texture(5, 3);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> coord(-3, 3);
    const W modes[] = {W::kRepeat, W::kClampToEdge, W::kMirroredRepeat};
    int checked = 0;
    for (W ws : modes)
        for (W wt : modes)
            for (bool linear : {false, true}) {
                const Texture t =
                    with(base, ws, wt, linear ? TextureFilter::kLinear : TextureFilter::kNearest);
                for (int k = 0; k < 400; ++k) {
                    const Vec2f uv{coord(rng), coord(rng)};
                    // The row axis of a scene texture runs down from the top: 1 − v.
                    const GlAxis s = gl_axis(uv.x, 5, ws, linear),
                                 r = gl_axis(1 - uv.y, 3, wt, linear);
                    auto at = [](int i, int j) { return float(i + 10 * j); };
                    float want = at(s.i0, r.i0);
                    if (linear)
                        want = (at(s.i0, r.i0) * (1 - s.a) + at(s.i1, r.i0) * s.a) * (1 - r.a) +
                               (at(s.i0, r.i1) * (1 - s.a) + at(s.i1, r.i1) * s.a) * r.a;
                    // Nearest texels exactly; blends to rounding (the two orders of operations
                    // differ, and a mirrored weight is 1 − α of the other's).
                    const float got = texture_lookup(t, uv).x;
                    ASSERT_NEAR(got, want, linear ? 2e-4f : 0.0f)
                        << "u " << uv.x << " v " << uv.y << " modes " << int(ws) << int(wt)
                        << " linear " << linear;
                    ++checked;
                }
            }
    EXPECT_EQ(checked, 9 * 2 * 400);
}

// The repeat default stays the lookup it was: texel 0 is at uv (½/w, 1 − ½/h), and a texcoord
// and the same texcoord shifted by whole periods read the same value, bit for bit.
TEST(TextureLookup, RepeatIsPeriodicAndNonFiniteIsSafe) {
    const Texture t = index_texture(4, 2);
    EXPECT_EQ(texture_lookup(t, {0.125f, 0.75f}).x, 0);
    EXPECT_NEAR(texture_lookup(t, {0.3f, 0.6f}).x, texture_lookup(t, {2.3f, -1.4f}).x, 1e-5f);
    EXPECT_EQ(texture_lookup(t, {NAN, 0.5f}).x, 0);  // the first texel, not a crash
    for (W w : {W::kRepeat, W::kClampToEdge, W::kMirroredRepeat}) {
        const float far = texture_lookup(with(t, w, w, TextureFilter::kLinear), {1e30f, -1e30f}).x;
        EXPECT_TRUE(far >= 0 && far <= 13) << far;  // a texel blend, not garbage
    }
    Texture empty;
    EXPECT_EQ(texture_lookup(empty, {0.5f, 0.5f}), Vec3f(1));
}

// The affine texcoord map (KHR_texture_transform's carrier): identity leaves uv as it is, others
// are a·u + b·v + c, d·u + e·v + f.
TEST(UvTransformTest, AppliesTheAffineMap) {
    UvTransform id;
    EXPECT_TRUE(id.identity());
    EXPECT_EQ(id.apply({0.3f, -7}).x, 0.3f);
    EXPECT_EQ(id.apply({0.3f, -7}).y, -7.0f);
    UvTransform m{2, 1, 0.5f, -1, 3, 0.25f};
    EXPECT_FALSE(m.identity());
    const Vec2f r = m.apply({0.5f, 0.25f});
    EXPECT_FLOAT_EQ(r.x, 2 * 0.5f + 0.25f + 0.5f);
    EXPECT_FLOAT_EQ(r.y, -0.5f + 0.75f + 0.25f);
}

}  // namespace
}  // namespace candela::scene
