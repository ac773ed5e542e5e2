// Image files: PNG (8-bit sRGB) and OpenEXR (linear float32 RGB), and texture reading (PNG, TGA,
// BMP, GIF, PSD, PIC, PNM via stb_image; JPEG via libjpeg-turbo, io/jpeg.h; Radiance HDR via
// io/rgbe.h; EXR via OpenEXR, after Candela's own check of its headers, io/exr_header.h).
// Writers refuse nothing silently: a failure throws candela::Error naming the path.
//
// Readers check the image's size from its header before decoding a pixel: an image of more than
// max_image_pixels() pixels is an error naming the file and its size, so that a 25-byte header
// claiming 65535 × 65535 pixels costs nothing (a texture is stored as float RGBA, 16 bytes a
// pixel, plus a third more for its mip-maps).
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

// The most pixels (width × height) an image read as a texture may have: 2^28 (16384 × 16384,
// 4 GiB as float RGBA) unless the environment variable CANDELA_MAX_IMAGE_PIXELS, read once,
// gives another positive integer, or set_max_image_pixels another value (0: back to that).
uint64_t max_image_pixels();
void set_max_image_pixels(uint64_t pixels);

// Throws candela::Error(label, ...) naming the size unless 1 ≤ width, height and
// width·height ≤ max_image_pixels().
void check_image_size(const std::string& label, int64_t width, int64_t height);

// Decodes an image held in memory (any format read_texture reads but EXR) into linear RGBA, as
// read_texture does; 16-bit PNGs keep their 16 bits. `label` names it in errors.
scene::Texture decode_image(const unsigned char* data, size_t size, const std::string& label,
                            bool linear = false);

// Reads an image into linear RGBA. 8-bit formats are sRGB-decoded unless `linear` is set;
// HDR and EXR are linear already. A path that is not a regular file, an image larger than
// max_image_pixels() or a file that does not decode throws candela::Error naming the path.
scene::Texture read_texture(const std::string& path, bool linear = false);

// For tests: reads an 8-bit PNG back exactly (RGB).
std::vector<uint8_t> read_png8(const std::string& path, int* width, int* height);

}  // namespace candela::io
