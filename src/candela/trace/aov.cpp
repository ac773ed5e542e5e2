#include "candela/trace/aov.h"

#include <algorithm>
#include <cmath>

#include "candela/core/error.h"

namespace candela::trace {

void hit_aov(Aov aov, Vec3f ns, Vec2f uv, int shape, uint32_t primitive, Vec3f* rgb) {
    switch (aov) {
        case Aov::kNormal: *rgb = ns * 0.5f + Vec3f(0.5f); break;
        case Aov::kPrimitive: *rgb = id_color(uint32_t(shape + 1), primitive); break;
        case Aov::kUv: *rgb = {uv.x - std::floor(uv.x), uv.y - std::floor(uv.y), 0}; break;
        default: break;  // none, or an AOV over the whole image (finish_image_aov)
    }
}

Vec3f id_color(uint32_t a, uint32_t b) {
    // Wang's integer hash.
    uint32_t h = a * 0x9E3779B9u ^ (b + 0x7F4A7C15u);
    h = (h ^ 61) ^ (h >> 16);
    h *= 9;
    h ^= h >> 4;
    h *= 0x27d4eb2d;
    h ^= h >> 15;
    return {0.2f + 0.8f * float(h & 255) / 255.0f, 0.2f + 0.8f * float((h >> 8) & 255) / 255.0f,
            0.2f + 0.8f * float((h >> 16) & 255) / 255.0f};
}

Vec3f heat(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    const Vec3f stops[] = {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}, {1, 1, 1}};
    float s = x * 5;
    int i = std::min(int(s), 4);
    return lerp(stops[i], stops[i + 1], s - float(i));
}

void finish_image_aov(Aov aov, std::span<const uint32_t> cost, film::Film& film) {
    if (aov == Aov::kDepth) {
        float dmax = 0;
        for (float d : film.depth)
            if (std::isfinite(d)) dmax = std::max(dmax, d);
        for (size_t i = 0; i < film.rgb.size(); ++i)
            film.rgb[i] = std::isfinite(film.depth[i]) && dmax > 0 ? Vec3f(film.depth[i] / dmax)
                                                                   : Vec3f(0.0f);
    } else if (aov == Aov::kCost) {
        uint32_t cmax = 1;
        for (uint32_t c : cost) cmax = std::max(cmax, c);
        for (size_t i = 0; i < film.rgb.size(); ++i) film.rgb[i] = heat(float(cost[i]) / float(cmax));
    }
}

}  // namespace candela::trace
