#include "candela/io/exr_header.h"

#include <cstdio>
#include <cstring>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/excerpt.h"
#include "candela/io/image.h"

namespace candela::io {

namespace {

// A name from the file as a message quotes it: at most ~80 characters, bytes outside printable
// ASCII as \xNN.
std::string quoted(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
        if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
            out += char(c);
        } else {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            out += buf;
        }
    }
    return excerpt(out);
}

constexpr uint32_t kTiled = 0x200, kLongNames = 0x400, kMultiPart = 0x1000;

// Reads `in` forward, never past `size`, and names the byte of whatever is wrong.
class Walker {
public:
    Walker(std::istream& in, uint64_t size, const std::string& label)
        : in_(in), size_(size), label_(label) {}

    uint64_t pos() const { return pos_; }
    uint64_t left() const { return size_ - pos_; }

    [[noreturn]] void fail(uint64_t at, const std::string& what) const {
        throw Error(label_, 0, 0,
                    "cannot read EXR: " + what + " (at byte " + std::to_string(at) + ")");
    }

    void read(void* dst, uint64_t n, const std::string& what) {
        if (n > left()) fail(pos_, "the file ends inside " + what);
        in_.read(static_cast<char*>(dst), std::streamsize(n));
        if (!in_) fail(pos_, "cannot read " + what);
        pos_ += n;
    }
    void skip(uint64_t n, const std::string& what) {
        if (n > left()) fail(pos_, "the file ends inside " + what);
        in_.seekg(std::streamoff(n), std::ios::cur);
        if (!in_) fail(pos_, "cannot read " + what);
        pos_ += n;
    }
    uint32_t u32(const std::string& what) {
        unsigned char b[4];
        read(b, 4, what);
        return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    }
    int32_t i32(const std::string& what) { return int32_t(u32(what)); }
    // A \0-terminated string of at most `max` characters.
    std::string text(size_t max, const std::string& what) {
        const uint64_t start = pos_;
        std::string s;
        for (;;) {
            char c;
            read(&c, 1, what);
            if (c == '\0') return s;
            if (s.size() == max)
                fail(start, what + " \"" + quoted(s) + "...\" is longer than " +
                                std::to_string(max) + " characters");
            s += c;
        }
    }

private:
    std::istream& in_;
    uint64_t size_;
    const std::string& label_;
    uint64_t pos_ = 0;
};

struct Part {
    bool has_window = false;
    int32_t window[4] = {};  // xmin, ymin, xmax, ymax
    int compression = 0;     // NO_COMPRESSION unless the header says otherwise
    bool tiles = false;
    uint32_t tile_x = 0, tile_y = 0;
    int64_t chunk_count = -1;  // the chunkCount attribute, where there is one
    std::string type;          // the "type" attribute of a multi-part file's part
};

// Scanlines per chunk for OpenEXR's compression codes (ImfCompression.h): NONE, RLE, ZIPS 1;
// ZIP, PXR24 16; PIZ, B44, B44A, DWAA 32; DWAB 256. An unknown code gets the largest, the
// least chunks, so the bound stays a bound; OpenEXR refuses the code itself.
uint64_t lines_per_chunk(int compression) {
    switch (compression) {
        case 0:
        case 1:
        case 2:
            return 1;
        case 3:
        case 5:
            return 16;
        case 4:
        case 6:
        case 7:
        case 8:
            return 32;
        default:
            return 256;
    }
}

void expect_size(Walker& w, uint64_t at, const std::string& attr, int32_t size, int32_t want) {
    if (size != want)
        w.fail(at, "attribute \"" + attr + "\" has " + std::to_string(size) + " bytes, not " +
                       std::to_string(want));
}

// One attribute's value, `size` bytes at w.pos(): the few that OpenEXR sizes allocations from
// are read and checked; the rest are skipped.
void read_value(Walker& w, Part& part, const std::string& name, const std::string& type,
                int32_t size, size_t max_name) {
    const uint64_t at = w.pos();
    const uint64_t end = at + uint64_t(size);
    const std::string what = "attribute \"" + quoted(name) + "\"";
    if (type == "box2i" && name == "dataWindow") {
        expect_size(w, at, name, size, 16);
        for (int32_t& v : part.window) v = w.i32(what);
        part.has_window = true;
    } else if (type == "compression" && name == "compression") {
        expect_size(w, at, name, size, 1);
        unsigned char c;
        w.read(&c, 1, what);
        part.compression = c;
    } else if (type == "tiledesc" && name == "tiles") {
        expect_size(w, at, name, size, 9);
        part.tile_x = w.u32(what);
        part.tile_y = w.u32(what);
        w.skip(1, what);
        part.tiles = true;
    } else if (type == "int" && name == "chunkCount") {
        expect_size(w, at, name, size, 4);
        part.chunk_count = w.i32(what);
        if (part.chunk_count < 0) w.fail(at, "chunkCount " + std::to_string(part.chunk_count));
    } else if (type == "string" && name == "type") {
        part.type.resize(size_t(size));
        w.read(part.type.data(), uint64_t(size), what);
    } else if (type == "preview") {  // width, height, then 4 bytes a pixel
        if (size < 8) w.fail(at, what + " of type preview has " + std::to_string(size) + " bytes");
        const uint64_t pw = w.u32(what), ph = w.u32(what);
        if (8 + 4 * pw * ph != uint64_t(size))
            w.fail(at, "preview of " + std::to_string(pw) + " x " + std::to_string(ph) +
                           " pixels in an attribute of " + std::to_string(size) + " bytes");
        w.skip(uint64_t(size) - 8, what);
    } else if (type == "stringvector") {  // int32 length, then the characters, repeated
        while (w.pos() < end) {
            const uint64_t s = w.pos();
            const int32_t n = end - w.pos() >= 4 ? w.i32(what) : -1;
            if (n < 0 || uint64_t(n) > end - w.pos())
                w.fail(s,
                       "a string of " + what + " runs past its " + std::to_string(size) + " bytes");
            w.skip(uint64_t(n), what);
        }
    } else if (type == "chlist") {  // name \0, 16 bytes of layout, repeated; ended by \0
        for (;;) {
            const uint64_t s = w.pos();
            const std::string channel = w.text(max_name, "a channel name of " + what);
            if (channel.empty()) break;
            if (w.pos() + 16 > end)
                w.fail(s, "channel \"" + quoted(channel) + "\" runs past " + what);
            w.skip(16, what);
        }
        if (w.pos() != end) w.fail(at, what + " does not end where its size says");
    } else {
        w.skip(uint64_t(size), what);
    }
}

// The fewest chunks a part's offset table can hold.
uint64_t least_chunks(const Part& p, bool tiled, int64_t width, int64_t height) {
    if (p.chunk_count >= 0) return uint64_t(p.chunk_count);
    if (tiled) {
        const uint64_t tx = p.tile_x, ty = p.tile_y;
        return ((uint64_t(width) + tx - 1) / tx) * ((uint64_t(height) + ty - 1) / ty);
    }
    const uint64_t lines = lines_per_chunk(p.compression);
    return (uint64_t(height) + lines - 1) / lines;
}

}  // namespace

ExrWindow check_exr_header(std::istream& in, uint64_t file_size, const std::string& label) {
    Walker w(in, file_size, label);
    unsigned char magic[4];
    if (file_size < 8) w.fail(0, "not an EXR file (shorter than its 8-byte preamble)");
    w.read(magic, 4, "the magic number");
    if (std::memcmp(magic, "\x76\x2f\x31\x01", 4) != 0)
        w.fail(0, "not an EXR file (no magic number 76 2f 31 01)");
    const uint32_t version = w.u32("the version field");
    if ((version & 0xff) != 2)
        w.fail(4, "file format version " + std::to_string(version & 0xff) + ", not 2");
    const bool multi_part = version & kMultiPart;
    const size_t max_name = version & kLongNames ? 255 : 31;

    std::vector<Part> parts;
    for (;;) {
        const uint64_t header_at = w.pos();
        Part part;
        for (;;) {
            const uint64_t at = w.pos();
            const std::string name = w.text(max_name, "an attribute name");
            if (name.empty()) break;
            const std::string type = w.text(max_name, "the type name of \"" + quoted(name) + "\"");
            const uint64_t size_at = w.pos();
            const int32_t size = w.i32("the size of \"" + quoted(name) + "\"");
            if (size < 0 || uint64_t(size) > w.left())
                w.fail(size_at, "attribute \"" + quoted(name) + "\" (at byte " +
                                    std::to_string(at) + ", type \"" + quoted(type) +
                                    "\") declares " + std::to_string(size) + " bytes, but " +
                                    std::to_string(w.left()) + " are left in the file");
            read_value(w, part, name, type, size, max_name);
        }
        if (!part.has_window) w.fail(header_at, "a header without dataWindow");
        parts.push_back(part);
        if (!multi_part) break;
        if (w.left() == 0) w.fail(w.pos(), "the file ends inside the list of headers");
        if (in.peek() == 0) {  // an empty header ends the list
            w.skip(1, "the end of the header list");
            break;
        }
    }

    uint64_t chunks = 0;
    ExrWindow first;
    for (const Part& p : parts) {
        const int64_t width = int64_t(p.window[2]) - p.window[0] + 1;
        const int64_t height = int64_t(p.window[3]) - p.window[1] + 1;
        check_image_size(label, width, height);
        if (first.width == 0) first = {width, height};
        const bool tiled =
            multi_part ? p.type.find("tile") != std::string::npos : (version & kTiled) != 0;
        if (tiled && (!p.tiles || p.tile_x == 0 || p.tile_y == 0))
            w.fail(0, "a tiled part without a tile size of at least 1 x 1");
        chunks += least_chunks(p, tiled, width, height);
    }
    if (chunks > w.left() / 8)
        w.fail(w.pos(), "the offset tables need " + std::to_string(chunks) + " chunks, " +
                            std::to_string(chunks * 8) + " bytes, but " + std::to_string(w.left()) +
                            " are left in the file");
    return first;
}

}  // namespace candela::io
