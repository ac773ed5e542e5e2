// A walk over a PNG file's chunks by Candela itself, before stb_image decodes it: stb_image
// (Debian 12's 2.27) grows its buffer for the compressed data to an IDAT chunk's declared length
// before it reads the chunk, so a 59 KB file whose last IDAT claims 1.4 GB asked for a 2 GiB
// allocation (docs/fuzzing.md, F10). The layout (PNG specification, 5.3): the 8-byte signature,
// then chunks of a 4-byte big-endian length (at most 2^31 − 1), a 4-byte type, `length` bytes of
// data and a 4-byte CRC, up to IEND. The check refuses, as candela::Error(label, ...) naming the
// chunk and its byte, a length over 2^31 − 1 or beyond the end of the file; stb_image fails on
// every such file anyway (it reads past the end), only after the allocation. Other damage (a bad
// CRC, a missing IEND) is left to stb_image.
#pragma once

#include <cstddef>
#include <string>

namespace candela::io {

// True when `data` starts with PNG's signature.
bool is_png(const unsigned char* data, size_t size);

// Throws candela::Error(label, ...) for a chunk that claims more bytes than the file has left.
void check_png_chunks(const unsigned char* data, size_t size, const std::string& label);

}  // namespace candela::io
