// The Radiance RGBE reader: the same floats as stb_image on valid files (the Poly Haven maps, and
// files stb_image_write writes), every truncation and corruption an error naming the scanline —
// never stb's endless loop (CVE-2021-42715) — and the old run-length encoding and orientations
// stb does not read.
#include "candela/io/rgbe.h"

#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/image.h"
#include "support/stb_bytes.h"

namespace candela::io {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

Bytes file_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), {});
}

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

// The HDR maps of the repository's assets/ and of the shared folder beside it.
std::vector<fs::path> sample_maps() {
    std::vector<fs::path> out;
    for (const char* dir :
         {CANDELA_SOURCE_DIR "/assets/hdri", CANDELA_SOURCE_DIR "/../shared/assets/hdri"}) {
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir, ec))
            if (e.path().extension() == ".hdr") out.push_back(e.path());
    }
    return out;
}

std::vector<float> decode(const Bytes& b, int* w = nullptr, int* h = nullptr) {
    const RgbeHeader header = read_rgbe_header(b.data(), b.size(), "test.hdr");
    std::vector<float> rgba(size_t(header.width) * size_t(header.height) * 4);
    decode_rgbe(b.data(), b.size(), "test.hdr", header, rgba.data());
    if (w) *w = header.width;
    if (h) *h = header.height;
    return rgba;
}

std::vector<float> stb_decode(const Bytes& b, int* w, int* h) {
    int n;
    float* px = stbi_loadf_from_memory(b.data(), int(b.size()), w, h, &n, 4);
    EXPECT_NE(px, nullptr) << stbi_failure_reason();
    if (!px) return {};
    std::vector<float> out(px, px + size_t(*w) * size_t(*h) * 4);
    stbi_image_free(px);
    return out;
}

// The message of the candela::Error decoding `b` throws ("" if none).
std::string error_of(const Bytes& b) {
    try {
        decode(b);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

Bytes header(int w, int h, const std::string& orientation = "-Y") {
    return text("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n" + orientation + " " + std::to_string(h) +
                " +X " + std::to_string(w) + "\n");
}

void append(Bytes& b, std::initializer_list<int> v) {
    for (int x : v) b.push_back(static_cast<unsigned char>(x));
}

TEST(Rgbe, MatchesStbImageOnTheSampleMapsToTheBit) {
    const std::vector<fs::path> maps = sample_maps();
    if (maps.empty()) GTEST_SKIP() << "no .hdr in assets/hdri";
    for (const fs::path& p : maps) {
        const Bytes b = file_bytes(p);
        int w, h, sw, sh;
        const std::vector<float> mine = decode(b, &w, &h);
        const std::vector<float> theirs = stb_decode(b, &sw, &sh);
        ASSERT_EQ(w, sw) << p;
        ASSERT_EQ(h, sh) << p;
        ASSERT_EQ(mine.size(), theirs.size());
        EXPECT_EQ(std::memcmp(mine.data(), theirs.data(), mine.size() * sizeof(float)), 0) << p;
        // And through read_texture, as an environment map reads it.
        const scene::Texture t = read_texture(p.string());
        EXPECT_EQ(t.width, w);
        EXPECT_EQ(t.rgba, mine);
    }
}

// stb_image_write's files: new-style RLE for widths 8 to 32767 (runs and literals both, from a
// picture with flat and noisy rows), flat pixels below.
TEST(Rgbe, MatchesStbImageOnWhatStbImageWriteWrites) {
    for (int w : {1, 5, 7, 8, 9, 130, 300}) {
        const int h = 4;
        std::vector<float> rgb(size_t(w) * h * 3);
        uint32_t x = 12345;
        for (size_t i = 0; i < rgb.size(); ++i) {
            x = x * 1664525u + 1013904223u;
            const size_t row = i / (size_t(w) * 3);
            rgb[i] = row % 2 ? 0.5f : float(x >> 8) * 0x1p-20f;  // odd rows flat: long runs
        }
        Bytes out;
        stbi_write_hdr_to_func(candela::testing::append_bytes, &out, w, h, 3, rgb.data());
        int mw, mh, sw, sh;
        const std::vector<float> mine = decode(out, &mw, &mh);
        const std::vector<float> theirs = stb_decode(out, &sw, &sh);
        ASSERT_EQ(mw, sw);
        ASSERT_EQ(mh, sh);
        EXPECT_EQ(mine, theirs) << "width " << w;
    }
}

// A file cut anywhere is an error — the header's, the resolution line's or a scanline's — and
// quickly: stb_image reads zero-length runs forever from a file cut inside a scanline.
TEST(Rgbe, EveryTruncationIsAnErrorNeverALoop) {
    const std::vector<fs::path> maps = sample_maps();
    if (maps.empty()) GTEST_SKIP() << "no .hdr in assets/hdri";
    const Bytes full = file_bytes(maps[0]);
    const auto start = std::chrono::steady_clock::now();
    std::vector<size_t> cuts = {0, 1, 2, 5, 11, 40, 100, 118, 119, 120, 121, 122, 123, 200};
    for (int k = 1; k < 64; ++k) cuts.push_back(full.size() * size_t(k) / 64);
    cuts.push_back(full.size() - 1);
    for (size_t cut : cuts) {
        const Bytes b(full.begin(), full.begin() + std::ptrdiff_t(cut));
        const std::string e = error_of(b);
        EXPECT_NE(e, "") << "cut at " << cut;
        EXPECT_NE(e.find("test.hdr: Radiance HDR: "), std::string::npos) << e;
    }
    const Bytes late(full.begin(), full.begin() + std::ptrdiff_t(full.size() / 2));
    EXPECT_NE(error_of(late).find("the file ends early (truncated)"), std::string::npos)
        << error_of(late);
    EXPECT_NE(error_of(late).find("scanline "), std::string::npos);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(Rgbe, CorruptRunsAreErrors) {
    // A zero-length run: the count stb_image turns into an endless loop at the end of a file.
    Bytes zero = header(8, 1);
    append(zero, {2, 2, 0, 8, 0});
    EXPECT_NE(error_of(zero).find("scanline 0 of 1: a run of length 0"), std::string::npos)
        << error_of(zero);
    // A run past the end of the scanline.
    Bytes past = header(8, 1);
    append(past, {2, 2, 0, 8, 128 + 9, 7});
    EXPECT_NE(error_of(past).find("a run of 9 goes past the end (8 pixels left)"),
              std::string::npos)
        << error_of(past);
    Bytes copy_past = header(8, 1);
    append(copy_past, {2, 2, 0, 8, 9, 1, 2, 3, 4, 5, 6, 7, 8, 9});
    EXPECT_NE(error_of(copy_past).find("goes past the end"), std::string::npos);
    // A scanline encoded for another width.
    Bytes width = header(8, 1);
    append(width, {2, 2, 0, 9});
    EXPECT_NE(error_of(width).find("run-length encoded for 9 pixels, not 8"), std::string::npos);
    // An old-style run before any pixel, and one past the end.
    Bytes orphan = header(3, 1);
    append(orphan, {1, 1, 1, 2});
    EXPECT_NE(error_of(orphan).find("no pixel before it"), std::string::npos);
    Bytes long_run = header(3, 1);
    append(long_run, {128, 0, 0, 129, 1, 1, 1, 5});
    EXPECT_NE(error_of(long_run).find("an old-style run of 5 goes past the end"),
              std::string::npos);
}

TEST(Rgbe, MalformedHeadersAreErrors) {
    auto err = [](const std::string& s) { return error_of(text(s)); };
    EXPECT_NE(err("P6\n").find("not a Radiance picture"), std::string::npos);
    EXPECT_NE(err("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n").find("does not end"), std::string::npos);
    EXPECT_NE(err("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n").find("unsupported FORMAT"),
              std::string::npos);
    EXPECT_NE(err("#?RADIANCE\n\n").find("resolution line is missing"), std::string::npos);
    EXPECT_NE(err("#?RADIANCE\n\n-Y 0 +X 4\n").find("malformed resolution line"),
              std::string::npos);
    EXPECT_NE(err("#?RADIANCE\n\n-Y 99999999999 +X 4\n").find("malformed"), std::string::npos);
    EXPECT_NE(err("#?RADIANCE\n\n-Y 2 +X\n").find("malformed"), std::string::npos);
    EXPECT_NE(err("#?RADIANCE\n\n+X 2 -Y 2\n").find("unsupported orientation"), std::string::npos);
    EXPECT_NE(err("#?RADIANCE\n\n-Y 2 -X 2\n").find("unsupported orientation"), std::string::npos);
    // A hostile header line is quoted in part only.
    EXPECT_LT(err("#?RADIANCE\nFORMAT=" + std::string(100000, 'x') + "\n\n").size(), 300u);
}

// What stb_image does not read: flat pixels with old-style runs (a pixel 1, 1, 1, n repeats the
// one before n << 8k times, k the number of runs directly before), and bottom-up files (+Y).
TEST(Rgbe, OldStyleRunsAndBottomUpFiles) {
    Bytes b = header(300, 1);
    append(b, {128, 64, 32, 130});  // (2, 1, 0.5)
    append(b, {1, 1, 1, 43});       // 43 more
    append(b, {1, 1, 1, 1});        // and 1 << 8 = 256 more: 300 in all
    int w, h;
    std::vector<float> px = decode(b, &w, &h);
    ASSERT_EQ(w, 300);
    for (int x = 0; x < 300; ++x) {
        EXPECT_EQ(px[size_t(x) * 4 + 0], 2.0f) << x;
        EXPECT_EQ(px[size_t(x) * 4 + 1], 1.0f);
        EXPECT_EQ(px[size_t(x) * 4 + 2], 0.5f);
        EXPECT_EQ(px[size_t(x) * 4 + 3], 1.0f);
    }
    Bytes up = header(1, 2, "+Y");
    append(up, {128, 0, 0, 129});  // the bottom row: red 1
    append(up, {0, 128, 0, 129});  // the top row: green 1
    px = decode(up, &w, &h);
    ASSERT_EQ(h, 2);
    EXPECT_EQ(px[1], 1.0f);  // row 0 (top) is green
    EXPECT_EQ(px[4], 1.0f);  // row 1 (bottom) is red
    EXPECT_EQ(px[0], 0.0f);
}

// The pixel budget is checked on the header, before anything is allocated: a 60-byte file that
// claims 100000 × 100000 pixels is refused at once.
TEST(Rgbe, HugeHeaderIsRefusedBeforeDecoding) {
    const Bytes b = header(100000, 100000);
    try {
        decode_image(b.data(), b.size(), "huge.hdr");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("huge.hdr: image of 100000 x 100000 pixels"), std::string::npos) << m;
        EXPECT_NE(
            m.find("larger than the limit of " + std::to_string(max_image_pixels()) + " pixels"),
            std::string::npos)
            << m;
    }
}

}  // namespace
}  // namespace candela::io
