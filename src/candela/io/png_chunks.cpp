#include "candela/io/png_chunks.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "candela/core/error.h"

namespace candela::io {

namespace {

constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};

uint32_t be32(const unsigned char* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

// The chunk type for a message: its four letters, or their codes when they are not letters.
std::string type_name(const unsigned char* p) {
    bool letters = true;
    for (int i = 0; i < 4; ++i)
        letters = letters && ((p[i] >= 'A' && p[i] <= 'Z') || (p[i] >= 'a' && p[i] <= 'z'));
    if (letters) return std::string(reinterpret_cast<const char*>(p), 4);
    char codes[24];
    std::snprintf(codes, sizeof codes, "(%u %u %u %u)", p[0], p[1], p[2], p[3]);
    return codes;
}

}  // namespace

bool is_png(const unsigned char* data, size_t size) {
    return size >= sizeof kSignature && std::memcmp(data, kSignature, sizeof kSignature) == 0;
}

void check_png_chunks(const unsigned char* data, size_t size, const std::string& label) {
    if (!is_png(data, size)) return;
    size_t at = sizeof kSignature;
    while (size - at >= 8) {  // a length and a type
        const uint32_t length = be32(data + at);
        const std::string type = type_name(data + at + 4);
        const size_t left = size - at - 8;  // after the length and the type
        if (length > 0x7FFFFFFFu)
            throw Error(label, 0, 0,
                        "cannot read PNG: chunk " + type + " at byte " + std::to_string(at) +
                            " claims " + std::to_string(length) +
                            " bytes, more than PNG's limit of 2^31 - 1");
        if (size_t(length) > left)
            throw Error(label, 0, 0,
                        "cannot read PNG: chunk " + type + " at byte " + std::to_string(at) +
                            " claims " + std::to_string(length) + " bytes, the file has " +
                            std::to_string(left) + " left");
        if (type == "IEND") return;
        at += 8 + size_t(length) + std::min<size_t>(4, left - length);  // data and CRC
    }
}

}  // namespace candela::io
