// Image files: an EXR with the film's AOVs as named channels reads back exactly (float32,
// lossless), so does a PNG (8-bit), and unreadable HDR/EXR textures give a candela::Error naming the file.
#include "candela/io/image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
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

namespace fs = std::filesystem;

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

// An EXR whose data window does not start at (0, 0) — OpenEXR allows any origin, negative or far
// away — reads into place: pixel (x, y) of the window is texel (x − min.x, y − min.y). The reader
// used to offset its pointer by the origin in size_t, out of range for a negative one (UBSan in the
// sanitizer build; fuzz finding F11). Origins: negative, positive, and 2^24 away (OpenEXR refuses windows much further out).
TEST_F(Image, ExrDataWindowsAnywhereReadIntoPlace) {
    for (const auto& origin : {Imath::V2i(-10, -3), Imath::V2i(7, 2), Imath::V2i(1 << 24, -(1 << 24))}) {
        const int w = 6, h = 4;
        const Imath::Box2i dw(origin, origin + Imath::V2i(w - 1, h - 1));
        Imf::Header header(Imath::Box2i({0, 0}, {w - 1, h - 1}), dw);  // display window at 0
        for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
        std::vector<float> px(size_t(w) * h * 3);
        for (size_t i = 0; i < px.size(); ++i) px[i] = 0.5f * float(i);
        const std::string path = (dir_ / "window.exr").string();
        {
            Imf::OutputFile out(path.c_str(), header);
            Imf::FrameBuffer fb;
            for (int c = 0; c < 3; ++c)
                fb.insert(c == 0 ? "R" : c == 1 ? "G" : "B",
                          Imf::Slice::Make(Imf::FLOAT, px.data() + c, dw, 3 * sizeof(float),
                                           3 * sizeof(float) * w));
            out.setFrameBuffer(fb);
            out.writePixels(h);
        }
        int cw = 0, ch = 0;
        const auto channels = read_exr_channels(path, &cw, &ch);
        ASSERT_EQ(cw, w);
        ASSERT_EQ(ch, h);
        const scene::Texture t = read_texture(path, true);
        ASSERT_EQ(t.width, w);
        ASSERT_EQ(t.height, h);
        for (size_t i = 0; i < size_t(w) * h; ++i) {
            EXPECT_EQ(channels.at("R")[i], px[3 * i]) << i;
            EXPECT_EQ(channels.at("B")[i], px[3 * i + 2]) << i;
            EXPECT_EQ(t.rgba[4 * i + 1], px[3 * i + 1]) << i;
            EXPECT_EQ(t.rgba[4 * i + 3], 1.0f) << i;  // no alpha channel: opaque
        }
    }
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

// The message of the candela::Error read_texture(path) throws ("" if none).
std::string texture_error(const std::string& path) {
    try {
        read_texture(path);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// A TGA header (18 bytes) of the given type, size and depth.
std::string tga_header(int type, int w, int h, int bpp) {
    std::string b(18, '\0');
    b[2] = char(type);
    b[12] = char(w & 255), b[13] = char(w >> 8);
    b[14] = char(h & 255), b[15] = char(h >> 8);
    b[16] = char(bpp);
    return b;
}

// The audit's two TGAs: 25 bytes that asked for one 6.3 GB allocation, 34 bytes (run-length
// encoded) that took 5.8 GB and 24 s and then rendered. Both are refused from the header, naming
// the file and the size, before a pixel is decoded.
TEST_F(Image, ImagesLargerThanThePixelLimitAreRefusedFromTheHeader) {
    const std::string flat =
        write("flat.tga", tga_header(2, 20000, 19700, 24) + std::string(7, '\x7f'));
    ASSERT_EQ(fs::file_size(flat), 25u);
    std::string rle_data;
    for (int i = 0; i < 4; ++i) rle_data += std::string("\xff\x10\x20\x30", 4);  // 4 runs of 128
    const std::string rle = write("rle.tga", tga_header(10, 19000, 19000, 24) + rle_data);
    ASSERT_EQ(fs::file_size(rle), 34u);
    const auto start = std::chrono::steady_clock::now();
    for (const auto& [path, size] : {std::pair{flat, std::string("20000 x 19700")},
                                     std::pair{rle, std::string("19000 x 19000")}}) {
        const std::string e = texture_error(path);
        EXPECT_NE(e.find(path + ": image of " + size + " pixels"), std::string::npos) << e;
        EXPECT_NE(e.find("larger than the limit of " + std::to_string(max_image_pixels())),
                  std::string::npos)
            << e;
        EXPECT_NE(e.find("CANDELA_MAX_IMAGE_PIXELS"), std::string::npos) << e;
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
}

// The limit is settable (and CANDELA_MAX_IMAGE_PIXELS sets it for a whole run); it applies to
// every reader: stb_image's formats, Radiance HDR and EXR.
TEST_F(Image, ThePixelLimitIsSettableAndCoversEveryFormat) {
    film::Film f(20, 10, Vec3f(0.25f));
    const std::string png = (dir_ / "a.png").string(), exr = (dir_ / "a.exr").string();
    write_image(png, f);
    write_image(exr, f);
    std::string hdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 10 +X 20\n";
    for (int i = 0; i < 200; ++i) hdr += std::string("\x80\x80\x80\x80", 4);
    const std::string hdr_path = write("a.hdr", hdr);
    for (const std::string& p : {png, exr, hdr_path}) EXPECT_EQ(texture_error(p), "") << p;
    set_max_image_pixels(199);
    for (const std::string& p : {png, exr, hdr_path})
        EXPECT_NE(texture_error(p).find("image of 20 x 10 pixels (200 pixels"), std::string::npos)
            << texture_error(p);
    EXPECT_THROW(read_exr_channels(exr), Error);
    set_max_image_pixels(200);
    for (const std::string& p : {png, exr, hdr_path}) EXPECT_EQ(texture_error(p), "") << p;
    set_max_image_pixels(0);  // back to the default
    EXPECT_GE(max_image_pixels(), 200u);
}

// A folder or a device is "not a regular file", not "not found", and is never read.
TEST_F(Image, FoldersAndDevicesAreNotRegularFiles) {
    EXPECT_NE(texture_error(dir_.string()).find("image file is not a regular file (a directory)"),
              std::string::npos)
        << texture_error(dir_.string());
    if (fs::exists("/dev/zero")) {
        EXPECT_NE(texture_error("/dev/zero").find("is not a regular file (a character device)"),
                  std::string::npos)
            << texture_error("/dev/zero");
    }
    EXPECT_NE(texture_error((dir_ / "absent.png").string()).find("image file not found"),
              std::string::npos);
}

}  // namespace
}  // namespace candela::io
