#include "candela/io/exr_header.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

#include "candela/core/error.h"
#include "candela/io/image.h"
#include "support/file_fixture.h"

namespace candela::io {
namespace {

namespace fs = std::filesystem;

std::string le32(uint32_t v) {
    return {char(v & 255), char(v >> 8 & 255), char(v >> 16 & 255), char(v >> 24 & 255)};
}
std::string ints(std::initializer_list<int32_t> v) {
    std::string s;
    for (int32_t x : v) s += le32(uint32_t(x));
    return s;
}

// An EXR file byte by byte: the preamble, then attributes and header ends as asked.
struct Exr {
    std::string b;
    explicit Exr(uint32_t flags = 0) : b(std::string("\x76\x2f\x31\x01", 4) + le32(2 | flags)) {}
    Exr& attr(const std::string& name, const std::string& type, const std::string& value) {
        b += name + '\0' + type + '\0' + le32(uint32_t(value.size())) + value;
        return *this;
    }
    Exr& window(int32_t w, int32_t h) {
        return attr("dataWindow", "box2i", ints({0, 0, w - 1, h - 1}));
    }
    Exr& end() {
        b += '\0';
        return *this;
    }
    Exr& bytes(size_t n) {
        b += std::string(n, '\0');
        return *this;
    }
};

std::string error_of(const std::string& file) {
    std::istringstream in(file);
    try {
        check_exr_header(in, file.size(), "t.exr");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

class ExrHeader : public candela::testing::FileFixture {};

TEST_F(ExrHeader, FilesOpenExrWroteAreAccepted) {
    film::Film f(7, 300);  // ZIP: 16 rows a chunk, 19 chunks
    const std::string path = (dir_ / "f.exr").string();
    write_exr(path, f);
    std::ifstream in(path, std::ios::binary);
    const ExrWindow w = check_exr_header(in, fs::file_size(path), path);
    EXPECT_EQ(w.width, 7);
    EXPECT_EQ(w.height, 300);
    // Its offset table cut off: the check, not OpenEXR, refuses it.
    std::ifstream whole(path, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(whole), {}};
    const size_t header_end = bytes.size() - 1;  // somewhere inside the chunks
    std::string cut = bytes.substr(0, header_end);
    EXPECT_EQ(error_of(cut), "");  // still room for 19 offsets
    // A hand-made scanline header with the same window and no data at all.
    const std::string e =
        error_of(Exr().attr("compression", "compression", "\x03").window(7, 300).end().b);
    EXPECT_NE(e.find("the offset tables need 19 chunks, 152 bytes, but 0 are left"),
              std::string::npos)
        << e;
    EXPECT_EQ(
        error_of(
            Exr().attr("compression", "compression", "\x03").window(7, 300).end().bytes(152).b),
        "");
}

// F5 (docs/fuzzing.md): 119 fuzzed bytes whose attribute declares 1,668,481,024 bytes; OpenEXR
// 3.1 allocated them before finding the file short. Refused before OpenEXR sees the file.
TEST_F(ExrHeader, FuzzedAttributeSizeRegression) {
    const unsigned char f5[] = {
        0x76, 0x2f, 0x31, 0x01, 0x02, 0x02, 0x00, 0x00, 0x80, 0x00, 0x6e, 0x00, 0x00, 0x00, 0x73,
        0x63, 0x72, 0x65, 0x65, 0x6e, 0x57, 0x69, 0x6e, 0x64, 0x6f, 0x77, 0x57, 0x69, 0x64, 0x74,
        0x68, 0x00, 0x66, 0x6c, 0x6f, 0x61, 0x74, 0x00, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80,
        0x3f, 0x00, 0x53, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x38,
        0x00, 0x00, 0x00, 0xbc, 0x20, 0x02, 0x08, 0x20, 0x82, 0x08, 0x20, 0x82, 0x08, 0x20, 0x82,
        0x08, 0x20, 0xbc, 0x00, 0x10, 0x61, 0xe0, 0x69, 0xa6, 0x59, 0x65, 0xa6, 0x9a, 0x69, 0x94,
        0xd3, 0xb8, 0x00, 0x02, 0x08, 0x20, 0x82, 0x08, 0x20, 0x82, 0x08, 0x20, 0x82, 0x08, 0x20,
        0x80, 0x66, 0x27, 0xb8, 0xa0, 0xde, 0x18, 0x20, 0x8a, 0x08, 0x61, 0x86, 0x18, 0x20};
    static_assert(sizeof f5 == 119);
    const std::string path = write("f5.exr", std::string(reinterpret_cast<const char*>(f5), 119));
    for (int reader = 0; reader < 2; ++reader) {
        const auto start = std::chrono::steady_clock::now();
        try {
            if (reader == 0)
                read_texture(path);
            else
                read_exr_channels(path);
            FAIL() << "read";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(path + ": cannot read EXR: attribute \"\\x80\""),
                      std::string::npos)
                << e.what();
            EXPECT_NE(std::string(e.what()).find("declares 1668481024 bytes, but 103 are left in "
                                                 "the file (at byte 12)"),
                      std::string::npos)
                << e.what();
        }
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                  1.0);
    }
}

TEST_F(ExrHeader, DataWindowOverTheBudgetOrEmpty) {
    std::string e = error_of(Exr().window(60000, 60000).end().b);
    EXPECT_NE(e.find("t.exr: image of 60000 x 60000 pixels"), std::string::npos) << e;
    e = error_of(Exr().attr("dataWindow", "box2i", ints({5, 5, 4, 9})).end().b);
    EXPECT_NE(e.find("image of 0 x 5 pixels is empty"), std::string::npos) << e;
    // Within the budget, but 2^20 single-row chunks need 8 MiB of offsets the file lacks.
    e = error_of(Exr().window(1, 1 << 20).end().bytes(64).b);
    EXPECT_NE(e.find("the offset tables need 1048576 chunks"), std::string::npos) << e;
    e = error_of(
        Exr()
            .attr("channels", "chlist", std::string("R\0", 2) + std::string(16, '\0') + '\0')
            .end()
            .b);
    EXPECT_NE(e.find("a header without dataWindow"), std::string::npos) << e;
}

TEST_F(ExrHeader, MalformedAttributesNameTheByte) {
    EXPECT_NE(error_of("\x76\x2f\x31\x02xxxx").find("not an EXR file"), std::string::npos);
    EXPECT_NE(error_of(std::string("\x76\x2f\x31\x01\x01\0\0\0", 8)).find("version 1, not 2"),
              std::string::npos);
    // A name with no \0 within 31 characters (255 with the long-names flag).
    const std::string long_name(40, 'n');
    std::string e = error_of(Exr().attr(long_name, "int", ints({1})).window(1, 1).end().bytes(8).b);
    EXPECT_NE(e.find("is longer than 31 characters (at byte 8)"), std::string::npos) << e;
    EXPECT_EQ(error_of(Exr(0x400).attr(long_name, "int", ints({1})).window(1, 1).end().bytes(8).b),
              "");
    // A size past the end, a negative size.
    Exr past;
    past.b += std::string("comments\0string\0", 16) + le32(1000) + "short";
    e = error_of(past.b);
    EXPECT_NE(
        e.find("\"comments\" (at byte 8, type \"string\") declares 1000 bytes, but 5 are left"),
        std::string::npos)
        << e;
    Exr negative;
    negative.b += std::string("x\0int\0", 6) + le32(uint32_t(-4));
    EXPECT_NE(error_of(negative.b).find("declares -4 bytes"), std::string::npos);
    // Values whose counts overrun their own size.
    e = error_of(
        Exr().attr("preview", "preview", ints({1000, 1000}) + "abcd").window(1, 1).end().b);
    EXPECT_NE(e.find("preview of 1000 x 1000 pixels in an attribute of 12 bytes"),
              std::string::npos)
        << e;
    e = error_of(Exr()
                     .attr("multiView", "stringvector", ints({2}) + "ab" + ints({50}) + "c")
                     .window(1, 1)
                     .end()
                     .b);
    EXPECT_NE(e.find("a string of attribute \"multiView\" runs past its 11 bytes"),
              std::string::npos)
        << e;
    e = error_of(Exr().attr("dataWindow", "box2i", ints({0, 0, 1})).end().b);
    EXPECT_NE(e.find("attribute \"dataWindow\" has 12 bytes, not 16"), std::string::npos) << e;
    e = error_of(Exr(0x200).window(64, 64).end().bytes(64).b);
    EXPECT_NE(e.find("a tiled part without a tile size"), std::string::npos) << e;
}

TEST_F(ExrHeader, TiledAndMultiPartOffsetTables) {
    const std::string tiles = le32(16) + le32(16) + '\0';
    // 64 × 64 in 16 × 16 tiles: 16 chunks at least.
    EXPECT_EQ(
        error_of(Exr(0x200).attr("tiles", "tiledesc", tiles).window(64, 64).end().bytes(128).b),
        "");
    std::string e =
        error_of(Exr(0x200).attr("tiles", "tiledesc", tiles).window(64, 64).end().bytes(127).b);
    EXPECT_NE(e.find("need 16 chunks"), std::string::npos) << e;
    // Two parts, each with chunkCount; the list ends with an empty header.
    auto two_parts = [&](int32_t count) {
        Exr x(0x1000);
        x.attr("type", "string", "scanlineimage")
            .attr("chunkCount", "int", ints({count}))
            .window(4, 4)
            .end();
        x.attr("type", "string", "tiledimage")
            .attr("tiles", "tiledesc", tiles)
            .attr("chunkCount", "int", ints({count}))
            .window(4, 4)
            .end();
        return x.end();
    };
    EXPECT_EQ(error_of(two_parts(4).bytes(64).b), "");
    e = error_of(two_parts(1 << 30).bytes(64).b);
    EXPECT_NE(e.find("need 2147483648 chunks"), std::string::npos) << e;
}

}  // namespace
}  // namespace candela::io
