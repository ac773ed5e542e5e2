// A check of an OpenEXR file's headers by Candela itself, before OpenEXR reads them: Debian 12's
// OpenEXR 3.1 allocates whatever an attribute's size field declares (a 119-byte file asked for
// 1.6 GB in OpaqueAttribute::readValueFrom; docs/fuzzing.md, F5), and the offset table of a
// part as its data window implies.
//
// The layout (OpenEXR's "OpenEXR File Layout"): the magic 76 2f 31 01; a 4-byte version field
// (version 2 in its low byte; flags 0x200 tiled, 0x400 long names, 0x800 deep data, 0x1000
// multi-part); then one header (or, multi-part, several, ended by an empty one), each a list of
// attributes — name \0, type name \0, int32 size (little-endian), `size` bytes of value — ended
// by an empty name; then each part's chunk offset table, 8 bytes a chunk. The check refuses, as
// candela::Error(label, ...) naming the byte:
//   - an attribute name or type name without its \0 within 31 bytes (255 with long names);
//   - an attribute size below 0 or beyond the end of the file;
//   - values whose own counts overrun their size (preview, stringvector, chlist) or that have the
//     wrong size (box2i, compression, tiledesc, int);
//   - a part without dataWindow, or whose data window is empty or over the pixel budget
//     (io/image.h, check_image_size);
//   - offset tables (chunkCount, or the least chunk count the data window, compression and tile
//     size imply) longer than what is left of the file.
// A file that passes may still be corrupt; OpenEXR reads it next, but can no longer be made to
// allocate more than the pixel budget and the file's own size imply.
#pragma once

#include <cstdint>
#include <istream>
#include <string>

namespace candela::io {

struct ExrWindow {
    int64_t width = 0, height = 0;  // the first part's data window
};

// `in` at the file's start; `file_size` its size in bytes.
ExrWindow check_exr_header(std::istream& in, uint64_t file_size, const std::string& label);

}  // namespace candela::io
