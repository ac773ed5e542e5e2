// The rasterizer's render target: an RGBA colour buffer and a float depth buffer, one value per
// sample, in GL window coordinates (row 0 at the BOTTOM, y up). Sample s of pixel (x, y) sits at
// (x, y) + offset[s], offsets in [0,1)² given in 1/256 pixel units (the 24.8 subpixel grid), so one
// pixel with spp = 1 samples its centre (x + 0.5, y + 0.5) exactly as GL does.
// Depth is the window depth in [0,1] (glDepthRange(0,1)), cleared to 1; the test is GL_LESS.
#pragma once

#include <cstdint>
#include <vector>

#include "candela/core/math.h"
#include "candela/film/film.h"

namespace candela::raster {

constexpr int kSubpixelBits = 8;  // 24.8 fixed-point window coordinates
constexpr int kSubpixelOne = 1 << kSubpixelBits;
constexpr int kMaxSamples = 64;  // spp is clamped to [1, kMaxSamples]

// Sample offsets inside a pixel, in 1/256 pixel units: a regular n×n grid when spp = n², otherwise
// an n-rooks ("rotated grid") pattern x_i = (i + ½)/N, y_i = ((k·i mod N) + ½)/N with k ≈ √N
// coprime to N, which gives N distinct rows and columns (Akeley 1993, RealityEngine).
// Deterministic.
struct SampleOffset {
    int32_t x, y;
};
std::vector<SampleOffset> sample_pattern(int spp);

struct Framebuffer {
    int width = 0, height = 0, spp = 1;
    std::vector<SampleOffset> offsets;  // spp entries
    std::vector<Vec4f> color;           // ((y·width + x)·spp + s), y up
    std::vector<float> depth;           // same layout, window depth in [0,1]

    Framebuffer() = default;
    // Colour starts as `clear_color`, depth as 1.
    Framebuffer(int w, int h, int samples_per_pixel, Vec4f clear_color = {0, 0, 0, 0});
    size_t index(int x, int y, int s) const { return (size_t(y) * width + x) * spp + s; }
    void clear(Vec4f c, float d = 1.0f);
};

// Box-filter resolve into a Film (row 0 at the top: flipped), parallel over rows. Colours are
// written as they are.
film::Film resolve(const Framebuffer& fb);
// The same into an existing film, reusing its storage when the size matches (rgb only).
void resolve(const Framebuffer& fb, film::Film& film);

}  // namespace candela::raster
