#include "candela/raster/framebuffer.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "candela/core/parallel.h"

namespace candela::raster {

std::vector<SampleOffset> sample_pattern(int spp) {
    int n = std::clamp(spp, 1, kMaxSamples);
    std::vector<SampleOffset> out;
    out.reserve(n);
    int root = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
    auto to_fixed = [](double f) { return static_cast<int32_t>(std::lround(f * kSubpixelOne)); };
    if (root * root == n) {
        for (int j = 0; j < root; ++j)
            for (int i = 0; i < root; ++i)
                out.push_back({to_fixed((i + 0.5) / root), to_fixed((j + 0.5) / root)});
        return out;
    }
    int k = std::max(1, root);
    while (std::gcd(k, n) != 1) ++k;
    for (int i = 0; i < n; ++i)
        out.push_back({to_fixed((i + 0.5) / n), to_fixed(((k * i) % n + 0.5) / n)});
    return out;
}

Framebuffer::Framebuffer(int w, int h, int samples_per_pixel, Vec4f clear_color)
    : width(w),
      height(h),
      spp(std::clamp(samples_per_pixel, 1, kMaxSamples)),
      offsets(sample_pattern(spp)),
      color(size_t(w) * h * spp, clear_color),
      depth(size_t(w) * h * spp, 1.0f) {}

void Framebuffer::clear(Vec4f c, float d) {
    std::fill(color.begin(), color.end(), c);
    std::fill(depth.begin(), depth.end(), d);
}

film::Film resolve(const Framebuffer& fb) {
    film::Film film;
    resolve(fb, film);
    return film;
}

void resolve(const Framebuffer& fb, film::Film& film) {
    film.width = fb.width;
    film.height = fb.height;
    film.rgb.resize(size_t(fb.width) * fb.height);
    float inv = 1.0f / static_cast<float>(fb.spp);
    parallel_for(fb.height, [&](int64_t row) {
        int y = static_cast<int>(row);
        for (int x = 0; x < fb.width; ++x) {
            Vec3f sum{};
            const Vec4f* c = &fb.color[fb.index(x, y, 0)];
            for (int s = 0; s < fb.spp; ++s) sum += c[s].xyz();
            film.at(x, fb.height - 1 - y) = fb.spp == 1 ? sum : sum * inv;
        }
    });
}

}  // namespace candela::raster
