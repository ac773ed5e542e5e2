#include "candela/io/png_chunks.h"

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/image.h"
#include "support/stb_bytes.h"

namespace candela::io {
namespace {

// A 16 × 8 RGB picture as stb_image_write encodes it: signature, IHDR, IDAT, IEND.
std::vector<unsigned char> small_png() {
    std::vector<unsigned char> px(16 * 8 * 3);
    for (size_t i = 0; i < px.size(); ++i) px[i] = static_cast<unsigned char>(i * 7);
    std::vector<unsigned char> out;
    stbi_write_png_to_func(candela::testing::append_bytes, &out, 16, 8, 3, px.data(), 16 * 3);
    return out;
}

void put_be32(std::vector<unsigned char>& b, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = static_cast<unsigned char>(v >> (24 - 8 * i));
}

// The file with a chunk of `type` inserted before IEND (the last 12 bytes), declaring `length`
// but holding only `have` bytes of data, and nothing after them.
std::vector<unsigned char> with_lying_chunk(const char* type, uint32_t length, size_t have) {
    std::vector<unsigned char> b = small_png();
    b.resize(b.size() - 12);  // IEND off
    const size_t at = b.size();
    b.resize(at + 8 + have, 0x55);
    put_be32(b, at, length);
    for (int i = 0; i < 4; ++i) b[at + 4 + i] = static_cast<unsigned char>(type[i]);
    return b;
}

std::string error_of(const std::vector<unsigned char>& b) {
    try {
        check_png_chunks(b.data(), b.size(), "lie.png");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

std::string decode_error_of(const std::vector<unsigned char>& b) {
    try {
        decode_image(b.data(), b.size(), "lie.png", false);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(PngChunks, AWellFormedFilePassesAndDecodes) {
    const std::vector<unsigned char> b = small_png();
    ASSERT_TRUE(is_png(b.data(), b.size()));
    EXPECT_EQ(error_of(b), "");
    const scene::Texture t = decode_image(b.data(), b.size(), "ok.png", true);
    EXPECT_EQ(t.width, 16);
    EXPECT_EQ(t.height, 8);
    // Bytes after IEND are not chunks: stb_image ignores them, and so does the walk.
    std::vector<unsigned char> trailing = b;
    trailing.insert(trailing.end(), {0xFF, 0xFF, 0xFF, 0xFF, 'I', 'D', 'A', 'T'});
    EXPECT_EQ(error_of(trailing), "");
}

TEST(PngChunks, AChunkLongerThanTheRestOfTheFileIsRefusedBeforeStbImage) {
    // F10's shape: an IDAT that claims 1,431,455,037 bytes with 3 of them present.
    const std::vector<unsigned char> b = with_lying_chunk("IDAT", 1431455037u, 3);
    const size_t at = small_png().size() - 12;
    const std::string expected = "chunk IDAT at byte " + std::to_string(at) +
                                 " claims 1431455037 bytes, the file has 3 left";
    const std::string e = error_of(b);
    EXPECT_NE(e.find("lie.png"), std::string::npos) << e;
    EXPECT_NE(e.find(expected), std::string::npos) << e;
    // decode_image walks the chunks first: its error is the walk's, not stb_image's.
    EXPECT_NE(decode_error_of(b).find(expected), std::string::npos) << decode_error_of(b);
    // The same for an ancillary chunk, and for a length exactly one byte too long.
    EXPECT_NE(error_of(with_lying_chunk("tEXt", 11, 10)).find("claims 11 bytes, the file has 10"),
              std::string::npos);
    // A chunk whose data is all there (its CRC cut off) is left to stb_image.
    EXPECT_EQ(error_of(with_lying_chunk("tEXt", 10, 10)), "");
}

TEST(PngChunks, ALengthOverPngsLimitIsRefused) {
    const std::string e = error_of(with_lying_chunk("IDAT", 0x80000000u, 4));
    EXPECT_NE(e.find("claims 2147483648 bytes, more than PNG's limit"), std::string::npos) << e;
    // Unprintable types are named by their codes.
    const std::string odd = error_of(with_lying_chunk("\x01\x02\x03\x04", 99, 1));
    EXPECT_NE(odd.find("chunk (1 2 3 4)"), std::string::npos) << odd;
}

TEST(PngChunks, FuzzFindingF10IsRefusedWithItsChunk) {
    const std::string path =
        CANDELA_SOURCE_DIR "/tests/fuzz/regressions/image/issue21-f10-png-idat-length.png";
    std::ifstream in(path, std::ios::binary);
    ASSERT_TRUE(in) << path;
    const std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), {});
    ASSERT_EQ(b.size(), 59102u);
    EXPECT_NE(decode_error_of(b).find("chunk IDAT at byte 57461 claims 1431455037 bytes"),
              std::string::npos)
        << decode_error_of(b);
}

}  // namespace
}  // namespace candela::io
