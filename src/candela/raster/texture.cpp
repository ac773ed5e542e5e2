#include "candela/raster/texture.h"

#include <cmath>

namespace candela::raster {

MipTexture build_mip_texture(const scene::Texture& t, bool mipmapped) {
    MipTexture out;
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
inline int wrap(int i, int n) {
    int r = i % n;
    return r < 0 ? r + n : r;
}
}  // namespace

Vec4f sample_bilinear(const MipLevel& level, Vec2f uv) {
    // GL 2.1 eq. 3.23–3.25: i0 = wrap(⌊u·w − ½⌋), α = frac(u·w − ½).
    float fu = uv.x * static_cast<float>(level.width) - 0.5f;
    float fv = uv.y * static_cast<float>(level.height) - 0.5f;
    if (!std::isfinite(fu) || !std::isfinite(fv)) return level.texels[0];
    float flu = std::floor(fu), flv = std::floor(fv);
    float a = fu - flu, b = fv - flv;
    // Reduce before converting so huge texcoords cannot overflow int.
    int i0 = wrap(static_cast<int>(std::fmod(flu, static_cast<float>(level.width))), level.width);
    int j0 = wrap(static_cast<int>(std::fmod(flv, static_cast<float>(level.height))), level.height);
    int i1 = i0 + 1 == level.width ? 0 : i0 + 1;
    int j1 = j0 + 1 == level.height ? 0 : j0 + 1;
    const Vec4f& t00 = level.at(i0, j0);
    const Vec4f& t10 = level.at(i1, j0);
    const Vec4f& t01 = level.at(i0, j1);
    const Vec4f& t11 = level.at(i1, j1);
    return (t00 * (1 - a) + t10 * a) * (1 - b) + (t01 * (1 - a) + t11 * a) * b;
}

Vec4f sample_texture(const MipTexture& t, Vec2f uv, float lod) {
    int q = static_cast<int>(t.levels.size()) - 1;
    if (q == 0 || !(lod > 0)) return sample_bilinear(t.levels[0], uv);
    if (lod >= static_cast<float>(q)) return sample_bilinear(t.levels[q], uv);
    // GL 2.1 §3.8.8, LINEAR_MIPMAP_LINEAR: levels ⌊λ⌋ and ⌊λ⌋+1 blended by frac(λ).
    int d = static_cast<int>(lod);
    float f = lod - static_cast<float>(d);
    Vec4f a = sample_bilinear(t.levels[d], uv);
    Vec4f b = sample_bilinear(t.levels[d + 1], uv);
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
