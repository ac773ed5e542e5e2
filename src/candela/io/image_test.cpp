// Image files: an EXR with the film's AOVs as named channels reads back exactly (float32,
// lossless), so does a PNG (8-bit), and unreadable HDR/EXR textures give a candela::Error naming the file.
#include "candela/io/image.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include <string>
#include <utility>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "support/file_fixture.h"

namespace candela::io {
namespace {

class Image : public candela::testing::FileFixture {};

TEST_F(Image, ExrAovChannelsRoundTrip) {
    film::Film f(5, 3);
    const size_t n = 15;
    f.depth.resize(n);
    f.albedo.resize(n);
    f.normal.resize(n);
    f.spp.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const float v = float(i);
        f.rgb[i] = {v, v + 0.25f, -v * 1e-3f};  // negative and fractional values survive
        f.depth[i] = i == 4 ? INFINITY : 0.5f * v;
        f.albedo[i] = {0.1f * v, 0.2f, 0.3f};
        f.normal[i] = {1, -v, 0.5f};
        f.spp[i] = float(1 << (i % 5));
    }
    const std::string path = (dir_ / "aov.exr").string();
    write_image(path, f);
    int w = 0, h = 0;
    const auto ch = read_exr_channels(path, &w, &h);
    EXPECT_EQ(w, 5);
    EXPECT_EQ(h, 3);
    for (const char* name : {"R", "G", "B", "Z", "albedo.R", "albedo.G", "albedo.B", "N.X", "N.Y",
                             "N.Z", "spp"})
        ASSERT_EQ(ch.count(name), 1u) << name;
    EXPECT_EQ(ch.size(), 11u);
    for (size_t i = 0; i < n; ++i) {
        EXPECT_EQ(ch.at("R")[i], f.rgb[i].x);
        EXPECT_EQ(ch.at("G")[i], f.rgb[i].y);
        EXPECT_EQ(ch.at("B")[i], f.rgb[i].z);
        EXPECT_EQ(ch.at("Z")[i], f.depth[i]);
        EXPECT_EQ(ch.at("albedo.R")[i], f.albedo[i].x);
        EXPECT_EQ(ch.at("albedo.B")[i], f.albedo[i].z);
        EXPECT_EQ(ch.at("N.Y")[i], f.normal[i].y);
        EXPECT_EQ(ch.at("N.Z")[i], f.normal[i].z);
        EXPECT_EQ(ch.at("spp")[i], f.spp[i]);
    }
    // A film without AOVs writes colour only.
    film::Film plain(2, 2, Vec3f(1));
    write_image(path, plain);
    EXPECT_EQ(read_exr_channels(path).size(), 3u);
}

// The EXR is ZIP-compressed (lossless) and, its blocks compressed on the render's threads, the same
// bytes for any thread count; a noisy film of many 16-row blocks reads back exactly.
TEST_F(Image, ExrIsZipAndTheSameBytesForAnyThreadCount) {
    film::Film f(97, 131);
    f.depth.resize(f.rgb.size());
    f.spp.assign(f.rgb.size(), 16.0f);
    uint32_t x = 7;
    auto next = [&] { return float((x = x * 1664525u + 1013904223u) >> 8) * 0x1p-24f; };
    for (size_t i = 0; i < f.rgb.size(); ++i) {
        f.rgb[i] = {next(), next() * 3, next() * 1e-3f};
        f.depth[i] = 1 + next();
    }
    auto bytes = [](const std::string& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    std::vector<std::string> files;
    for (int threads : {1, 2, 3}) {
        set_thread_count(threads);
        const std::string path = (dir_ / ("t" + std::to_string(threads) + ".exr")).string();
        write_image(path, f);
        files.push_back(bytes(path));
        // The header's attribute: name, type, size 1, value 3 (ZIP_COMPRESSION).
        const std::string zip("compression\0compression\0\1\0\0\0\3", 29);
        EXPECT_NE(files.back().find(zip), std::string::npos);
        const auto ch = read_exr_channels(path);
        for (size_t i = 0; i < f.rgb.size(); ++i) {
            ASSERT_EQ(ch.at("R")[i], f.rgb[i].x);
            ASSERT_EQ(ch.at("G")[i], f.rgb[i].y);
            ASSERT_EQ(ch.at("B")[i], f.rgb[i].z);
            ASSERT_EQ(ch.at("Z")[i], f.depth[i]);
            ASSERT_EQ(ch.at("spp")[i], 16.0f);
        }
    }
    set_thread_count(0);
    EXPECT_EQ(files[0], files[1]);
    EXPECT_EQ(files[0], files[2]);
    EXPECT_LT(files[0].size(), f.rgb.size() * 5 * sizeof(float));  // compressed
}

// The PNG writer (stb_image_write, Up filter) reads back byte for byte with stb_image, at sizes with one row
// and one column too; write_image's PNG is the film's sRGB encoding.
TEST_F(Image, PngRoundTripsExactly) {
    for (auto [w, h] : {std::pair{37, 23}, std::pair{1, 9}, std::pair{64, 1}}) {
        std::vector<uint8_t> rgb(size_t(w) * h * 3);
        uint32_t x = 12345;
        for (uint8_t& b : rgb) {
            x = x * 1664525u + 1013904223u;
            b = uint8_t(x >> 24);
        }
        const std::string path = (dir_ / "rgb.png").string();
        write_png(path, w, h, rgb);
        int rw = 0, rh = 0;
        EXPECT_EQ(read_png8(path, &rw, &rh), rgb);
        EXPECT_EQ(rw, w);
        EXPECT_EQ(rh, h);
    }
    film::Film f(3, 2, Vec3f(0.25f));
    f.at(1, 1) = {2, -1, 0.5f};
    const std::string path = (dir_ / "film.png").string();
    write_image(path, f);
    int rw = 0, rh = 0;
    EXPECT_EQ(read_png8(path, &rw, &rh), film::to_srgb8(f, 1, film::ToneMap::kClamp));
    EXPECT_THROW(write_png(path, 2, 2, std::vector<uint8_t>(5)), Error);
    EXPECT_THROW(write_png((dir_ / "no" / "such" / "dir.png").string(), 1, 1, {1, 2, 3}), Error);
}

TEST_F(Image, BadHdrAndExrAreErrors) {
    const std::string hdr = write("bad.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\nno size line\n");
    try {
        read_texture(hdr);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.hdr"), std::string::npos) << e.what();
    }
    const std::string exr = write("bad.exr", "v/1\x01 not really");
    EXPECT_THROW(read_texture(exr), Error);
    EXPECT_THROW(read_exr_channels(exr), Error);
    EXPECT_THROW(read_texture((dir_ / "missing.hdr").string()), Error);
}

}  // namespace
}  // namespace candela::io
