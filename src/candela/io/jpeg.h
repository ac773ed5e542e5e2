// JPEG decoding through libjpeg-turbo (Debian's libjpeg62-turbo, whose security fixes Debian
// releases), not through stb_image: Debian 12's stb_image (2022-09-08) reads past its Huffman
// size table on a crafted file (docs/fuzzing.md, F6).
//
// Every JPEG that stb_image would have decoded comes here: stb takes any input that starts with
// one or more 0xFF bytes and then 0xD8 (the SOI marker) for a JPEG. The image's size is checked
// against the pixel budget (io/image.h, check_image_size) from the frame header, before a pixel
// is allocated. libjpeg's fatal errors become candela::Error naming the file and the byte libjpeg
// had reached; its error manager returns to Candela's code through setjmp/longjmp in frames that
// own no C++ objects, so nothing is leaked or skipped. A progressive file is limited to
// kMaxJpegScans scans (libjpeg-turbo's advice against files built to decode slowly). Warnings
// (corrupt but decodable data, e.g. a truncated file, whose missing rows libjpeg fills with
// grey) go to candela::warn, once per file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace candela::io {

inline constexpr int kMaxJpegScans = 500;

// True when stb_image would read `data` as a JPEG: 0xFF, any further 0xFF bytes, then 0xD8.
bool is_jpeg(const unsigned char* data, size_t size);

// The image as 8-bit RGB, row 0 at the top. Grey images are expanded to RGB; CMYK and YCCK
// (Adobe's inverted CMYK, as stb_image read it) become R = C·K / 255 and so on. Throws
// candela::Error(label, ...) for a file libjpeg refuses, more than kMaxJpegScans scans, or an
// image over max_image_pixels().
std::vector<uint8_t> decode_jpeg(const unsigned char* data, size_t size, const std::string& label,
                                 int* width, int* height);

}  // namespace candela::io
