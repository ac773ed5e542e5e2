#include "candela/io/rgbe.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/excerpt.h"

namespace candela::io {

namespace {

constexpr int kMaxDimension = 1 << 24;  // as stb_image's; the pixel budget is the caller's
constexpr int kMinRleWidth = 8, kMaxRleWidth = 0x7fff;  // Radiance's MINELEN and MAXELEN

// One line of the header, without its '\n'; false at the end of the data (no '\n' left).
bool next_line(const unsigned char* data, size_t size, size_t* at, std::string_view* line) {
    if (*at >= size) return false;
    const void* nl = std::memchr(data + *at, '\n', size - *at);
    if (!nl) return false;
    const size_t end = size_t(static_cast<const unsigned char*>(nl) - data);
    *line = std::string_view(reinterpret_cast<const char*>(data) + *at, end - *at);
    *at = end + 1;
    return true;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    return s;
}

// "-Y" or "+Y" and so on, then a decimal count in [1, kMaxDimension].
bool axis(std::string_view* s, char* sign, char* letter, int* n) {
    *s = trim(*s);
    if (s->size() < 2 || ((*s)[0] != '-' && (*s)[0] != '+')) return false;
    *sign = (*s)[0];
    *letter = (*s)[1];
    s->remove_prefix(2);
    if (s->empty() || (s->front() != ' ' && s->front() != '\t')) return false;
    *s = trim(*s);
    int64_t v = 0;
    size_t digits = 0;
    while (digits < s->size() && (*s)[digits] >= '0' && (*s)[digits] <= '9') {
        v = v * 10 + ((*s)[digits] - '0');
        if (v > kMaxDimension) return false;
        ++digits;
    }
    if (digits == 0 || v < 1) return false;
    s->remove_prefix(digits);
    *n = int(v);
    return true;
}

// stb_image's conversion (stbi__hdr_convert with four channels), to the bit.
inline void convert(const unsigned char* rgbe, float* out) {
    if (rgbe[3] != 0) {
        const float f = float(std::ldexp(1.0, int(rgbe[3]) - (128 + 8)));
        out[0] = float(rgbe[0]) * f;
        out[1] = float(rgbe[1]) * f;
        out[2] = float(rgbe[2]) * f;
    } else {
        out[0] = out[1] = out[2] = 0;
    }
    out[3] = 1;
}

}  // namespace

bool is_rgbe(const unsigned char* data, size_t size) {
    return size >= 2 && data[0] == '#' && data[1] == '?';
}

RgbeHeader read_rgbe_header(const unsigned char* data, size_t size, const std::string& label) {
    auto fail = [&](const std::string& what) -> void {
        throw Error(label, 0, 0, "Radiance HDR: " + what);
    };
    size_t at = 0;
    std::string_view line;
    if (!is_rgbe(data, size) || !next_line(data, size, &at, &line))
        fail("not a Radiance picture (no \"#?\" header line)");
    for (;;) {
        if (!next_line(data, size, &at, &line))
            fail("the header does not end (no empty line before the resolution)");
        if (trim(line).empty()) break;
        if (line.rfind("FORMAT=", 0) == 0) {
            const std::string_view format = trim(line.substr(7));
            if (format != "32-bit_rle_rgbe")
                fail("unsupported FORMAT=" + excerpt(format) + " (Candela reads 32-bit_rle_rgbe)");
        }
    }
    if (!next_line(data, size, &at, &line)) fail("the resolution line is missing");
    RgbeHeader h;
    std::string_view s = line;
    char sign_y, letter_y, sign_x, letter_x;
    if (!axis(&s, &sign_y, &letter_y, &h.height) || !axis(&s, &sign_x, &letter_x, &h.width) ||
        !trim(s).empty())
        fail("malformed resolution line \"" + excerpt(trim(line)) +
             "\" (expected -Y height +X width, each from 1 to " + std::to_string(kMaxDimension) +
             ")");
    if (letter_y != 'Y' || letter_x != 'X' || sign_x != '+')
        fail("unsupported orientation \"" + excerpt(trim(line)) +
             "\" (Candela reads -Y H +X W and +Y H +X W)");
    h.bottom_up = sign_y == '+';
    h.pixel_offset = at;
    return h;
}

void decode_rgbe(const unsigned char* data, size_t size, const std::string& label,
                 const RgbeHeader& header, float* rgba) {
    const size_t w = size_t(header.width), h = size_t(header.height);
    const unsigned char* p = data + header.pixel_offset;
    const unsigned char* const end = data + size;
    std::vector<unsigned char> line(w * 4);  // one scanline as RGBE quadruples
    for (size_t y = 0; y < h; ++y) {
        auto fail = [&](const std::string& what) -> void {
            throw Error(label, 0, 0,
                        "Radiance HDR: scanline " + std::to_string(y) + " of " + std::to_string(h) +
                            ": " + what);
        };
        auto need = [&](size_t n) {
            if (size_t(end - p) < n) fail("the file ends early (truncated)");
        };
        if (w >= kMinRleWidth && w <= kMaxRleWidth && end - p >= 4 && p[0] == 2 && p[1] == 2 &&
            (p[2] & 0x80) == 0) {
            // New-style: four channels, each its own runs.
            const size_t len = size_t(p[2]) << 8 | p[3];
            if (len != w)
                fail("run-length encoded for " + std::to_string(len) + " pixels, not " +
                     std::to_string(w));
            p += 4;
            for (size_t c = 0; c < 4; ++c) {
                for (size_t x = 0; x < w;) {
                    need(1);
                    size_t n = *p++;
                    if (n > 128) {
                        n -= 128;
                        if (n > w - x)
                            fail("a run of " + std::to_string(n) + " goes past the end (" +
                                 std::to_string(w - x) + " pixels left)");
                        need(1);
                        const unsigned char v = *p++;
                        for (size_t k = 0; k < n; ++k) line[(x++) * 4 + c] = v;
                    } else {
                        if (n == 0) fail("a run of length 0");
                        if (n > w - x)
                            fail("a run of " + std::to_string(n) + " goes past the end (" +
                                 std::to_string(w - x) + " pixels left)");
                        need(n);
                        for (size_t k = 0; k < n; ++k) line[(x++) * 4 + c] = *p++;
                    }
                }
            }
        } else {
            // Flat pixels, with old-style runs of the previous pixel.
            int shift = 0;
            for (size_t x = 0; x < w;) {
                need(4);
                if (p[0] == 1 && p[1] == 1 && p[2] == 1) {
                    if (x == 0) fail("an old-style run with no pixel before it");
                    if (shift > 24) fail("more than four old-style runs in a row");
                    const uint64_t n = uint64_t(p[3]) << shift;
                    if (n > w - x)
                        fail("an old-style run of " + std::to_string(n) + " goes past the end (" +
                             std::to_string(w - x) + " pixels left)");
                    for (uint64_t k = 0; k < n; ++k, ++x)
                        std::memcpy(&line[x * 4], &line[(x - 1) * 4], 4);
                    shift += 8;
                } else {
                    std::memcpy(&line[x * 4], p, 4);
                    ++x;
                    shift = 0;
                }
                p += 4;
            }
        }
        float* row = rgba + (header.bottom_up ? h - 1 - y : y) * w * 4;
        for (size_t x = 0; x < w; ++x) convert(&line[x * 4], row + x * 4);
    }
}

}  // namespace candela::io
