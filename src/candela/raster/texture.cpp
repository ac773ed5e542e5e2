#include "candela/raster/texture.h"

#include <algorithm>
#include <cmath>

#include "candela/scene/texture_filter.h"

namespace candela::raster {

MipTexture build_mip_texture(const scene::Texture& t, bool mipmapped) {
    MipTexture out;
    out.min_filter = t.sampler.min_filter;
    out.mag_filter = t.sampler.mag_filter;
    out.wrap_s = t.sampler.wrap_s;
    out.wrap_t = t.sampler.wrap_t;
    if (t.width <= 0 || t.height <= 0 || t.rgba.size() < size_t(t.width) * t.height * 4) return out;
    MipLevel base;
    base.width = t.width;
    base.height = t.height;
    base.texels.resize(size_t(t.width) * t.height);
    for (int y = 0; y < t.height; ++y) {
        const float* row = &t.rgba[size_t(t.height - 1 - y) * t.width * 4];
        for (int x = 0; x < t.width; ++x)
            base.texels[size_t(y) * t.width + x] =
                Vec4f(row[4 * x], row[4 * x + 1], row[4 * x + 2], row[4 * x + 3]);
    }
    out.levels.push_back(std::move(base));
    if (!mipmapped) return out;
    while (out.levels.back().width > 1 || out.levels.back().height > 1) {
        const MipLevel& src = out.levels.back();
        MipLevel dst;
        dst.width = std::max(1, src.width / 2);
        dst.height = std::max(1, src.height / 2);
        dst.texels.resize(size_t(dst.width) * dst.height);
        int sx = src.width > 1 ? 2 : 1, sy = src.height > 1 ? 2 : 1;
        float inv = 1.0f / static_cast<float>(sx * sy);
        for (int y = 0; y < dst.height; ++y) {
            for (int x = 0; x < dst.width; ++x) {
                Vec4f sum{};
                for (int j = 0; j < sy; ++j)
                    for (int i = 0; i < sx; ++i) sum = sum + src.at(x * sx + i, y * sy + j);
                dst.texels[size_t(y) * dst.width + x] = sum * inv;
            }
        }
        out.levels.push_back(std::move(dst));
    }
    return out;
}

namespace {
using scene::wrap_repeat;
}  // namespace

Vec4f sample_bilinear(const MipLevel& level, Vec2f uv) {
    // GL 2.1 eq. 3.23–3.25: i0 = wrap(⌊u·w − ½⌋), α = frac(u·w − ½) (scene/texture_filter.h).
    // Unlike scene::texture_lookup, the level is in GL order (row 0 at the bottom, one level of a
    // mip pyramid) and the blend is GL's form.
    const scene::TexelSpan su = scene::texel_span(uv.x * static_cast<float>(level.width));
    const scene::TexelSpan sv = scene::texel_span(uv.y * static_cast<float>(level.height));
    if (!std::isfinite(su.lower) || !std::isfinite(sv.lower)) return level.texels[0];
    // Reduce before converting so huge texcoords cannot overflow int.
    int i0 = wrap_repeat(static_cast<int>(std::fmod(su.lower, static_cast<float>(level.width))),
                         level.width);
    int j0 = wrap_repeat(static_cast<int>(std::fmod(sv.lower, static_cast<float>(level.height))),
                         level.height);
    int i1 = i0 + 1 == level.width ? 0 : i0 + 1;
    int j1 = j0 + 1 == level.height ? 0 : j0 + 1;
    return scene::bilinear_blend(level.at(i0, j0), level.at(i1, j0), level.at(i0, j1),
                                 level.at(i1, j1), su.t, sv.t);
}

namespace {

// GL 2.1 §3.8.7: GL_CLAMP clamps the coordinate to [0, 1] before filtering (so its border blends
// in over the outer half-texel); every other mode is taken on texel indices, scene::wrap_texel.
inline float wrap_coord(float u, TextureWrap w) {
    return w == TextureWrap::kClamp ? std::clamp(u, 0.0f, 1.0f) : u;
}

using scene::is_linear;
using scene::wrap_texel;

}  // namespace

Vec4f sample_level(const MipTexture& t, int level_index, TextureFilter filter, Vec2f uv) {
    const MipLevel& level = t.levels[level_index];
    float u = wrap_coord(uv.x, t.wrap_s), v = wrap_coord(uv.y, t.wrap_t);
    float fu = u * static_cast<float>(level.width), fv = v * static_cast<float>(level.height);
    if (!std::isfinite(fu) || !std::isfinite(fv)) return level.texels[0];
    auto fetch = [&](int i, int j) { return i < 0 || j < 0 ? t.border : level.at(i, j); };
    if (!is_linear(filter)) {
        // GL 2.1 eq. 3.22: i = ⌊u·w⌋ (u = 1 under clamping gives the last texel).
        float flu = std::floor(fu), flv = std::floor(fv);
        if (t.wrap_s == TextureWrap::kClamp) flu = std::min(flu, float(level.width - 1));
        if (t.wrap_t == TextureWrap::kClamp) flv = std::min(flv, float(level.height - 1));
        return fetch(wrap_texel(flu, 0, level.width, t.wrap_s),
                     wrap_texel(flv, 0, level.height, t.wrap_t));
    }
    if (t.wrap_s == TextureWrap::kRepeat && t.wrap_t == TextureWrap::kRepeat)
        return sample_bilinear(level, {u, v});
    // GL 2.1 eq. 3.23–3.25: i0 = ⌊u·w − ½⌋, α = frac(u·w − ½).
    const scene::TexelSpan su = scene::texel_span(fu), sv = scene::texel_span(fv);
    int i0 = wrap_texel(su.lower, 0, level.width, t.wrap_s);
    int i1 = wrap_texel(su.lower, 1, level.width, t.wrap_s);
    int j0 = wrap_texel(sv.lower, 0, level.height, t.wrap_t);
    int j1 = wrap_texel(sv.lower, 1, level.height, t.wrap_t);
    return scene::bilinear_blend(fetch(i0, j0), fetch(i1, j0), fetch(i0, j1), fetch(i1, j1), su.t,
                                 sv.t);
}

Vec4f sample_texture(const MipTexture& t, Vec2f uv, float lod) {
    const TextureFilter min = t.min_filter;
    // GL 2.1 §3.8.9: c = 0.5 when magnifying with GL_LINEAR and minifying with GL_NEAREST_MIPMAP_*.
    const bool nearest_mip =
        min == TextureFilter::kNearestMipmapNearest || min == TextureFilter::kNearestMipmapLinear;
    const float c = t.mag_filter == TextureFilter::kLinear && nearest_mip ? 0.5f : 0.0f;
    if (!(lod > c)) return sample_level(t, 0, t.mag_filter, uv);
    int q = static_cast<int>(t.levels.size()) - 1;
    if (min == TextureFilter::kNearest || min == TextureFilter::kLinear || q == 0)
        return sample_level(t, 0, min, uv);
    if (min == TextureFilter::kNearestMipmapNearest || min == TextureFilter::kLinearMipmapNearest) {
        // GL 2.1 eq. 3.27: d = ⌈λ + ½⌉ − 1 for λ > ½, else 0.
        int d = lod <= 0.5f ? 0 : static_cast<int>(std::ceil(std::min(lod, 1e6f) + 0.5f)) - 1;
        return sample_level(t, std::min(d, q), min, uv);
    }
    if (lod >= static_cast<float>(q)) return sample_level(t, q, min, uv);
    // GL 2.1 §3.8.8, *_MIPMAP_LINEAR: levels ⌊λ⌋ and ⌊λ⌋+1 blended by frac(λ).
    int d = static_cast<int>(lod);
    float f = lod - static_cast<float>(d);
    Vec4f a = sample_level(t, d, min, uv);
    Vec4f b = sample_level(t, d + 1, min, uv);
    return a * (1 - f) + b * f;
}

float texture_lod(const MipTexture& t, float dudx, float dvdx, float dudy, float dvdy) {
    float w = static_cast<float>(t.levels[0].width), h = static_cast<float>(t.levels[0].height);
    float px = (dudx * w) * (dudx * w) + (dvdx * h) * (dvdx * h);
    float py = (dudy * w) * (dudy * w) + (dvdy * h) * (dvdy * h);
    float rho2 = std::max(px, py);
    return rho2 > 0 ? 0.5f * std::log2(rho2) : -INFINITY;
}

}  // namespace candela::raster
