// Bilinear texture filtering: the one texel-centre convention every lookup shares, and the
// repeating lookup of a scene::Texture.
//
// Texel i of an n-texel axis covers [i, i + 1) in texel units; its centre is (i + ½)/n in texture
// units. A coordinate u (texture units) lies between texels ⌊u·n − ½⌋ and ⌊u·n − ½⌋ + 1, the second
// weighted frac(u·n − ½) (GL 2.1 eq. 3.23–3.25). The users differ only where they mean to:
//   * trace/ (texture_lookup, trace/local.h) samples a scene::Texture as stored (row 0 at the
//     top, so v is flipped) with GL_REPEAT: bilinear_repeat below.
//   * raster/ (raster/texture.cpp) samples a mip pyramid in GL order (row 0 at the bottom) under
//     any GL wrap mode, and blends the four texels in GL's form, bilinear_blend.
//   * radiosity/ (sample_bilinear of a light map, radiosity/lightmap.h) clamps at the border, as
//     a light-map atlas with gutters wants, and blends with bilinear_blend.
// The repeating scene-texture lookup interpolates with lerp (a + (b − a)·t), the GL-form users
// with a·(1 − t) + b·t: the two round differently, and each keeps its own so that every image
// stays bit for bit what it was.
#pragma once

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

// The four texels blended in GL's form, (t00·(1 − a) + t10·a)·(1 − b) + (t01·(1 − a) + t11·a)·b.
template <class T>
inline T bilinear_blend(const T& t00, const T& t10, const T& t01, const T& t11, float a, float b) {
    return (t00 * (1 - a) + t10 * a) * (1 - b) + (t01 * (1 - a) + t11 * a) * b;
}

// GL_LINEAR with GL_REPEAT on a scene texture (no mip-maps); texcoord (0,0) is the bottom-left
// corner (row 0 of scene::Texture is at the top). Returns 1 for an empty or malformed texture.
inline Vec3f bilinear_repeat(const Texture& t, Vec2f uv) {
    if (t.width <= 0 || t.height <= 0 || t.rgba.size() < size_t(t.width) * t.height * 4)
        return Vec3f(1);
    const TexelSpan sx = texel_span(uv.x * float(t.width));
    const TexelSpan sy = texel_span((1 - uv.y) * float(t.height));
    auto texel = [&](long i, long j) {
        const float* p =
            &t.rgba[(size_t(wrap_repeat(j, t.height)) * t.width + wrap_repeat(i, t.width)) * 4];
        return Vec3f{p[0], p[1], p[2]};
    };
    const long i0 = long(sx.lower), j0 = long(sy.lower);
    return lerp(lerp(texel(i0, j0), texel(i0 + 1, j0), sx.t),
                lerp(texel(i0, j0 + 1), texel(i0 + 1, j0 + 1), sx.t), sy.t);
}

}  // namespace candela::scene
