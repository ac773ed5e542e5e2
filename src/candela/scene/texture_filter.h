// Texture filtering: the one texel-centre convention and the one wrap function every lookup
// shares, and the lookup of a scene::Texture under its sampler.
//
// Texel i of an n-texel axis covers [i, i + 1) in texel units; its centre is (i + ½)/n in texture
// units. A coordinate u (texture units) lies between texels ⌊u·n − ½⌋ and ⌊u·n − ½⌋ + 1, the second
// weighted frac(u·n − ½) (GL 2.1 eq. 3.23–3.25); the nearest texel is ⌊u·n⌋ (eq. 3.22). Either
// index then goes through wrap_texel, under the axis's wrap mode. The users differ only where
// they mean to:
//   * trace/ (texture_lookup, trace/local.h) samples a scene::Texture as stored (row 0 at the
//     top, so v is flipped) under its sampler: texture_lookup below.
//   * raster/ (raster/texture.cpp) samples a mip pyramid in GL order (row 0 at the bottom) under
//     the same wrap modes, and blends the four texels in GL's form, bilinear_blend.
//   * radiosity/ (sample_bilinear of a light map, radiosity/lightmap.h) clamps at the border, as
//     a light-map atlas with gutters wants, and blends with bilinear_blend.
// The scene-texture lookup interpolates with lerp (a + (b − a)·t), the GL-form users with
// a·(1 − t) + b·t: the two round differently, and each keeps its own so that every image stays
// bit for bit what it was.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::scene {

// One axis of a bilinear lookup: x = u·n in texel units; `lower` = ⌊x − ½⌋ (as a float) is the
// first texel, t = frac(x − ½) the weight of the second.
struct TexelSpan {
    float lower = 0, t = 0;
};
inline TexelSpan texel_span(float x) {
    const float f = x - 0.5f;
    const float fl = std::floor(f);
    return {fl, f - fl};
}

// GL_REPEAT of a texel index into [0, n).
inline int wrap_repeat(int i, int n) {
    const int r = i % n;
    return r < 0 ? r + n : r;
}
inline int wrap_repeat(long i, int n) { return int(((i % n) + n) % n); }

// The texel index along an n-texel axis of the floored texel coordinate `fl` (⌊u·n − ½⌋ for a
// linear filter, ⌊u·n⌋ for nearest; a float, so that huge texcoords reduce before they become
// integers) plus k (0, or 1 for a linear filter's second texel), under wrap mode w (GL 2.1
// §3.8.7). Returns −1 outside the texture under kClamp (GL_CLAMP: the border colour).
// kMirroredRepeat mirrors texel indices with period 2n (texel i of the mirrored copy is
// 2n − 1 − i): the mirror of the coordinate about the texture's edge, which falls exactly between
// two texel centres, so the filter sees GL's mirrored coordinate clamped to the edge.
inline int wrap_texel(float fl, int k, int n, TextureWrap w) {
    switch (w) {
        case TextureWrap::kRepeat:
            return wrap_repeat(int(std::fmod(fl, float(n))) + k, n);
        case TextureWrap::kClampToEdge: {
            const float c = std::clamp(fl, -1.0f, float(n));
            return std::clamp(int(c) + k, 0, n - 1);
        }
        case TextureWrap::kMirroredRepeat: {
            const int m = 2 * n;
            const int i = wrap_repeat(int(std::fmod(fl, float(m))) + k, m);
            return i < n ? i : m - 1 - i;
        }
        case TextureWrap::kClamp: {
            const float c = std::clamp(fl, -2.0f, float(n) + 1);
            const int i = int(c) + k;
            return i < 0 || i >= n ? -1 : i;
        }
    }
    return 0;
}

// Whether a filter reads the 2×2 neighbourhood (GL_LINEAR and the mip-map filters built on it).
inline bool is_linear(TextureFilter f) {
    return f == TextureFilter::kLinear || f == TextureFilter::kLinearMipmapNearest ||
           f == TextureFilter::kLinearMipmapLinear;
}

// The four texels blended in GL's form, (t00·(1 − a) + t10·a)·(1 − b) + (t01·(1 − a) + t11·a)·b.
template <class T>
inline T bilinear_blend(const T& t00, const T& t10, const T& t01, const T& t11, float a, float b) {
    return (t00 * (1 - a) + t10 * a) * (1 - b) + (t01 * (1 - a) + t11 * a) * b;
}

// A scene texture's colour at texcoord uv ((0,0) the bottom-left corner; row 0 of scene::Texture
// is the top, so the row coordinate is (1 − v)·height) under its sampler: its wrap modes, and
// its magnification filter, nearest or bilinear — the ray tracers have no footprint to minify
// over, and read the full-resolution image (scene/scene.h, TextureSampler). Returns 1 for an
// empty or malformed texture and the first texel for a non-finite texcoord; a GL_CLAMP border
// is black.
inline Vec3f texture_lookup(const Texture& t, Vec2f uv) {
    if (t.width <= 0 || t.height <= 0 || t.rgba.size() < size_t(t.width) * t.height * 4)
        return Vec3f(1);
    const float x = uv.x * float(t.width), y = (1 - uv.y) * float(t.height);
    auto texel = [&](int i, int j) {
        if (i < 0 || j < 0) return Vec3f(0);
        const float* p = &t.rgba[(size_t(j) * t.width + size_t(i)) * 4];
        return Vec3f{p[0], p[1], p[2]};
    };
    if (!std::isfinite(x) || !std::isfinite(y)) return texel(0, 0);
    const TextureSampler& s = t.sampler;
    if (!is_linear(s.mag_filter))
        return texel(wrap_texel(std::floor(x), 0, t.width, s.wrap_s),
                     wrap_texel(std::floor(y), 0, t.height, s.wrap_t));
    const TexelSpan sx = texel_span(x), sy = texel_span(y);
    const int i0 = wrap_texel(sx.lower, 0, t.width, s.wrap_s);
    const int i1 = wrap_texel(sx.lower, 1, t.width, s.wrap_s);
    const int j0 = wrap_texel(sy.lower, 0, t.height, s.wrap_t);
    const int j1 = wrap_texel(sy.lower, 1, t.height, s.wrap_t);
    return lerp(lerp(texel(i0, j0), texel(i1, j0), sx.t), lerp(texel(i0, j1), texel(i1, j1), sx.t),
                sy.t);
}

}  // namespace candela::scene
