// Image files: PNG (8-bit sRGB) and OpenEXR (linear float32 RGB), and texture reading (PNG/JPG/
// HDR via stb_image, EXR via OpenEXR). Writers refuse nothing silently: a failure throws
// candela::Error naming the path.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "candela/film/film.h"
#include "candela/scene/scene.h"

namespace candela::io {

// 8-bit RGB, row 0 at the top.
void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb8);
// R, G, B and, where the film has them, the AOVs as named channels: Z (depth), albedo.R/G/B,
// N.X/Y/Z (shading normal), spp (samples per pixel). float32, ZIP (lossless) at zlib level 1,
// compressed on thread_count() threads; the same bytes for any thread count.
void write_exr(const std::string& path, const film::Film& film);
// Every channel of an EXR file by name, row 0 at the top (tests, tools).
std::map<std::string, std::vector<float>> read_exr_channels(const std::string& path,
                                                            int* width = nullptr,
                                                            int* height = nullptr);

// Writes by extension (.png: sRGB after exposure/tone map; .exr: linear).
void write_image(const std::string& path, const film::Film& film, float exposure = 1,
                 film::ToneMap tm = film::ToneMap::kClamp);

// Reads an image into linear RGBA. 8-bit formats are sRGB-decoded unless `linear` is set;
// HDR and EXR are linear already.
scene::Texture read_texture(const std::string& path, bool linear = false);

// For tests: reads an 8-bit PNG back exactly (RGB).
std::vector<uint8_t> read_png8(const std::string& path, int* width, int* height);

}  // namespace candela::io
