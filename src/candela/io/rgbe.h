// Radiance RGBE pictures (.hdr, .pic): Ward's format as Radiance writes and reads it (Ward,
// "Real Pixels", Graphics Gems II, 1991; Radiance's src/common/color.c and header.c), read by
// Candela itself rather than by stb_image, whose reader loops forever on a truncated file
// (CVE-2021-42715, unfixed in Debian 12's libstb).
//
// A file is a text header — a first line "#?" + a program name (RADIANCE, RGBE, ...), variable
// lines such as FORMAT=32-bit_rle_rgbe or EXPOSURE=, ended by an empty line — then the
// resolution line "-Y H +X W" (top to bottom) or "+Y H +X W" (bottom to top), then H scanlines
// of W pixels. A scanline is either
//   - new-style run-length encoded (W in [8, 32767]): the bytes 2, 2, W >> 8, W & 255, then the
//     R, G, B and E bytes of its W pixels, one channel after the other, each as runs: a count
//     n > 128 repeats the next byte n − 128 times, a count 1 ≤ n ≤ 128 copies the next n bytes;
//   - flat RGBE pixels, where a pixel 1, 1, 1, n (old-style run-length encoding) repeats the
//     previous pixel n << s times, s growing by 8 for each run that directly follows another.
// Every count is checked against what is left of the scanline and of the file: a truncated or
// corrupt file is a candela::Error naming the scanline, never a loop or a read past the end.
#pragma once

#include <cstddef>
#include <string>

namespace candela::io {

// True when `data` starts with the "#?" of a Radiance header.
bool is_rgbe(const unsigned char* data, size_t size);

struct RgbeHeader {
    int width = 0, height = 0;
    bool bottom_up = false;   // "+Y": the first scanline is the bottom row
    size_t pixel_offset = 0;  // where the first scanline starts
};

// Reads the header and the resolution line only. Throws candela::Error(label, ...) when the
// header is malformed, the FORMAT is not 32-bit_rle_rgbe, or the orientation is not ±Y H +X W.
RgbeHeader read_rgbe_header(const unsigned char* data, size_t size, const std::string& label);

// Decodes the pixels into `rgba` (width·height·4 floats, row 0 at the top, alpha 1): a pixel
// (r, g, b, e) is (r, g, b)·2^(e − 136), and 0 where e = 0 — the values stb_image gives, to the
// bit. Throws candela::Error(label, ...) on a truncated or corrupt scanline.
void decode_rgbe(const unsigned char* data, size_t size, const std::string& label,
                 const RgbeHeader& header, float* rgba);

}  // namespace candela::io
