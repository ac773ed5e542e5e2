// The image a renderer produces: linear HDR RGB, float32, row 0 at the top. AOVs (depth, normal,
// albedo) are optional and empty unless a renderer fills them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "candela/core/huge_pages.h"
#include "candela/core/math.h"

namespace candela::film {

struct Film {
    int width = 0, height = 0;
    LargeVector<Vec3f> rgb;       // width·height (large buffers on huge pages, core/huge_pages.h)
    LargeVector<float> depth;     // eye-space distance along -z, +inf where nothing was hit
    std::vector<Vec3f> normal;    // world-space shading normal
    std::vector<Vec3f> albedo;    // first-hit reflectance (kd × texture)
    std::vector<float> spp;       // samples taken per pixel (the path tracer)

    Film() = default;
    Film(int w, int h, Vec3f fill = Vec3f{}) : width(w), height(h), rgb(size_t(w) * h, fill) {}
    Vec3f& at(int x, int y) { return rgb[size_t(y) * width + x]; }
    const Vec3f& at(int x, int y) const { return rgb[size_t(y) * width + x]; }
};

enum class ToneMap { kClamp, kReinhard, kAces, kFilmic };
// Throws candela::Error naming the accepted values for an unknown name.
ToneMap parse_tonemap(const std::string& name);

// Exposure, tone mapping, then the sRGB transfer function, to 8 bits (round to nearest).
std::vector<uint8_t> to_srgb8(const Film& film, float exposure = 1, ToneMap tm = ToneMap::kClamp);
// No encoding at all: c·255 rounded, clamped (what OpenGL writes to an 8-bit framebuffer).
std::vector<uint8_t> to_linear8(const Film& film);

float srgb_encode(float linear);
// The 8-bit code of srgb_encode(linear), rounded half to even as to_srgb8 does — by table, the
// same bytes as the formula.
uint8_t srgb8(float linear);
float srgb_decode(float encoded);

// Image metrics between two films of one size.
double rmse(const Film& a, const Film& b);
// The fraction of pixels of two 8-bit images (`channels` per pixel, same size) whose every
// channel differs by at most `levels` — the "≥ 99 % within 1/255" of the comparison tests.
double fraction_within(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int levels,
                       int channels = 3);

}  // namespace candela::film
