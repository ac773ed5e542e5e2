#include "candela/io/image.h"

#include <ImfArray.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfThreading.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <span>

#include "candela/core/error.h"
#include "candela/core/excerpt.h"
#include "candela/core/parallel.h"
#include "candela/io/exr_header.h"
#include "candela/io/files.h"
#include "candela/io/jpeg.h"
#include "candela/io/png_chunks.h"
#include "candela/io/rgbe.h"

namespace candela::io {

namespace {
std::string extension(const std::string& path) {
    auto dot = path.find_last_of('.');
    if (dot == std::string::npos) return "";
    std::string e = path.substr(dot + 1);
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}
}  // namespace

// 8-bit RGB through stb_image_write with every row's filter fixed to Up and a short match search:
// the library's defaults (five filters tried per row, compression level 8) took about twice as
// long on a 1920 × 1080 render — serial time after a parallel render — for a file 9 % smaller.
// The settings are libstb's globals, set once, before the first write.
void write_png(const std::string& path, int w, int h, const std::vector<uint8_t>& rgb8) {
    if (w <= 0 || h <= 0 || rgb8.size() != size_t(w) * h * 3)
        throw Error(path + ": image data has the wrong size");
    static const bool configured = [] {
        stbi_write_force_png_filter = 2;       // Up: each byte minus the one above it
        stbi_write_png_compression_level = 2;  // shorter match search; the file grows ~9 %
        return true;
    }();
    (void)configured;
    if (!stbi_write_png(path.c_str(), w, h, 3, rgb8.data(), w * 3))
        throw Error(path + ": cannot write PNG (does the folder exist and is it writable?)");
}

// ZIP (lossless, 16 rows a block) at zlib level 1, the blocks compressed by OpenEXR's thread
// pool at the render's thread count: the default level 6 on one thread took 0.15 s of CPU for a
// 512 × 512 film with its AOVs — serial time after a parallel render, as long as a whole 1-spp
// pass of the Cornell box — level 1 takes 0.095 s, split over the threads, for a file 3 % larger.
// The blocks are written in order, so the file is the same bytes for any thread count.
void write_exr(const std::string& path, const film::Film& film) {
    try {
        Imf::Header header(film.width, film.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        header.zipCompressionLevel() = 1;
        const int threads = thread_count() > 1 ? thread_count() : 0;  // 0: this thread alone
        if (Imf::globalThreadCount() != threads) Imf::setGlobalThreadCount(threads);
        Imf::FrameBuffer fb;
        const size_t n = film.rgb.size();
        // A channel per float of a strided array of `n` pixels (Vec3f or float).
        auto add = [&](const char* name, const void* data, size_t offset, size_t stride) {
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            char* base = const_cast<char*>(static_cast<const char*>(data)) + offset;
            fb.insert(name, Imf::Slice(Imf::FLOAT, base, stride, stride * size_t(film.width)));
        };
        auto add3 = [&](std::span<const Vec3f> v, const char* x, const char* y, const char* z) {
            if (v.size() != n) return;
            add(x, v.data(), 0, sizeof(Vec3f));
            add(y, v.data(), sizeof(float), sizeof(Vec3f));
            add(z, v.data(), 2 * sizeof(float), sizeof(Vec3f));
        };
        add3(film.rgb, "R", "G", "B");
        if (film.depth.size() == n) add("Z", film.depth.data(), 0, sizeof(float));
        add3(film.albedo, "albedo.R", "albedo.G", "albedo.B");
        add3(film.normal, "N.X", "N.Y", "N.Z");
        if (film.spp.size() == n) add("spp", film.spp.data(), 0, sizeof(float));
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(film.height);
    } catch (const std::exception& e) {
        throw Error(path + ": cannot write EXR: " + e.what());
    }
}

namespace {
void check_exr_size(const std::string& path);
}  // namespace

std::map<std::string, std::vector<float>> read_exr_channels(const std::string& path, int* width,
                                                            int* height) {
    check_exr_size(path);
    std::map<std::string, std::vector<float>> out;
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
        Imf::FrameBuffer fb;
        for (auto it = file.header().channels().begin(); it != file.header().channels().end();
             ++it) {
            std::vector<float>& v = out[it.name()];
            v.assign(size_t(w) * h, 0.0f);
            // Slice::Make offsets the pointer by the data window's origin in integer arithmetic:
            // no out-of-range pointer is formed for a window far from 0 (fuzz finding F11).
            fb.insert(it.name(), Imf::Slice::Make(Imf::FLOAT, v.data(), dw, sizeof(float),
                                                  sizeof(float) * size_t(w)));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        if (width) *width = w;
        if (height) *height = h;
    } catch (const std::exception& e) {
        throw Error(path + ": cannot read EXR: " + e.what());
    }
    return out;
}

void write_image(const std::string& path, const film::Film& film, float exposure, film::ToneMap tm) {
    std::string ext = extension(path);
    if (ext == "png") {
        write_png(path, film.width, film.height, film::to_srgb8(film, exposure, tm));
    } else if (ext == "exr") {
        write_exr(path, film);
    } else {
        throw Error(path + ": unknown image format \"." + ext + "\" (expected .png or .exr)");
    }
}

namespace {

constexpr uint64_t kDefaultMaxImagePixels = uint64_t(1) << 28;

// 0: not set, the environment's (or the default) applies.
std::atomic<uint64_t> g_max_image_pixels{0};

uint64_t environment_max_image_pixels() {
    static const uint64_t value = [] {
        const char* env = std::getenv("CANDELA_MAX_IMAGE_PIXELS");
        if (!env || !*env) return kDefaultMaxImagePixels;
        char* end = nullptr;
        errno = 0;
        const unsigned long long v = std::strtoull(env, &end, 10);
        if (errno != 0 || *end != '\0' || v == 0 || env[0] == '-') {
            warn("CANDELA_MAX_IMAGE_PIXELS=" + excerpt(env) +
                 " is not a positive integer; the limit stays " +
                 std::to_string(kDefaultMaxImagePixels) + " pixels");
            return kDefaultMaxImagePixels;
        }
        return uint64_t(v);
    }();
    return value;
}

// Candela's own walk of the headers (io/exr_header.h), before OpenEXR allocates anything: the
// attribute sizes, the data window against the pixel budget and the offset tables against the
// file's size.
void check_exr_size(const std::string& path) {
    if (std::string p = file_problem(path); !p.empty())
        throw Error(path, 0, 0, "cannot read EXR: file " + p);
    std::ifstream in(path, std::ios::binary);
    std::error_code ec;
    const uintmax_t size = std::filesystem::file_size(path, ec);
    if (!in || ec) throw Error(path, 0, 0, "cannot read EXR: cannot open the file");
    check_exr_header(in, uint64_t(size), path);
}

}  // namespace

uint64_t max_image_pixels() {
    const uint64_t v = g_max_image_pixels.load(std::memory_order_relaxed);
    return v > 0 ? v : environment_max_image_pixels();
}

void set_max_image_pixels(uint64_t pixels) {
    g_max_image_pixels.store(pixels, std::memory_order_relaxed);
}

void check_image_size(const std::string& label, int64_t width, int64_t height) {
    const std::string size = std::to_string(width) + " x " + std::to_string(height);
    if (width < 1 || height < 1) throw Error(label, 0, 0, "image of " + size + " pixels is empty");
    const uint64_t limit = max_image_pixels();
    const uint64_t n = uint64_t(width) * uint64_t(height);  // each below 2^31: no overflow
    if (n > limit) {
        char gib[32];
        std::snprintf(gib, sizeof gib, "%.1f", double(n) * 16 / double(uint64_t(1) << 30));
        throw Error(label, 0, 0,
                    "image of " + size + " pixels (" + std::to_string(n) + " pixels, " + gib +
                        " GiB as a float RGBA texture) is larger than the limit of " +
                        std::to_string(limit) +
                        " pixels; the environment variable CANDELA_MAX_IMAGE_PIXELS sets it");
    }
}

namespace {
// t.width × t.height pixels of `channels` bytes (3: RGB, alpha 1; 4: RGBA) into t.rgba.
void texture_from_8bit(scene::Texture& t, const unsigned char* px, int channels, bool linear) {
    const size_t count = size_t(t.width) * size_t(t.height);
    t.rgba.resize(count * 4);
    float lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = linear ? i / 255.0f : film::srgb_decode(i / 255.0f);
    for (size_t i = 0; i < count; ++i) {
        for (int c = 0; c < 3; ++c) t.rgba[i * 4 + c] = lut[px[i * channels + c]];
        t.rgba[i * 4 + 3] = channels == 4 ? px[i * 4 + 3] / 255.0f : 1.0f;
    }
}

// What stb_image is allowed to decode: PNG chunks that fit the file (io/png_chunks.h, F10), a
// header it can read, and a size within the pixel budget. Throws candela::Error(label, ...).
void check_stb_header(const unsigned char* data, int size, const std::string& label, int* w,
                      int* h, int* comp) {
    check_png_chunks(data, size_t(size), label);
    if (!stbi_info_from_memory(data, size, w, h, comp))
        throw Error(label, 0, 0, std::string("cannot read image: ") + stbi_failure_reason());
    check_image_size(label, *w, *h);
}

}  // namespace

scene::Texture decode_image(const unsigned char* data, size_t size, const std::string& label,
                            bool linear) {
    scene::Texture t;
    t.path = label;
    if (is_rgbe(data, size)) {  // never stb_image's Radiance reader (CVE-2021-42715)
        const RgbeHeader header = read_rgbe_header(data, size, label);
        check_image_size(label, header.width, header.height);
        t.width = header.width;
        t.height = header.height;
        t.rgba.resize(size_t(t.width) * size_t(t.height) * 4);
        decode_rgbe(data, size, label, header, t.rgba.data());
        return t;
    }
    if (is_jpeg(data, size)) {  // never stb_image's JPEG reader (docs/fuzzing.md, F6)
        const std::vector<uint8_t> rgb = decode_jpeg(data, size, label, &t.width, &t.height);
        texture_from_8bit(t, rgb.data(), 3, linear);
        return t;
    }
    if (size > size_t(std::numeric_limits<int>::max()))
        throw Error(label, 0, 0, "cannot read image: the file is larger than 2 GiB");
    const int n = int(size);
    int w = 0, h = 0, comp = 0;
    check_stb_header(data, n, label, &w, &h, &comp);
    if (stbi_is_16_bit_from_memory(data, n)) {
        if (stbi_us* px = stbi_load_16_from_memory(data, n, &t.width, &t.height, &comp, 4)) {
            const size_t count = size_t(t.width) * size_t(t.height);
            t.rgba.resize(count * 4);
            for (size_t i = 0; i < count * 4; ++i) {
                const float v = px[i] / 65535.0f;
                t.rgba[i] = linear || i % 4 == 3 ? v : film::srgb_decode(v);
            }
            stbi_image_free(px);
            return t;
        }
    }
    unsigned char* px = stbi_load_from_memory(data, n, &t.width, &t.height, &comp, 4);
    if (!px) throw Error(label, 0, 0, std::string("cannot read image: ") + stbi_failure_reason());
    texture_from_8bit(t, px, 4, linear);
    stbi_image_free(px);
    return t;
}

scene::Texture read_texture(const std::string& path, bool linear) {
    if (extension(path) == "exr") {
        check_exr_size(path);
        scene::Texture t;
        t.path = path;
        try {
            Imf::InputFile file(path.c_str());
            Imath::Box2i dw = file.header().dataWindow();
            t.width = dw.max.x - dw.min.x + 1;
            t.height = dw.max.y - dw.min.y + 1;
            check_image_size(path, t.width, t.height);
            t.rgba.assign(size_t(t.width) * t.height * 4, 1.0f);
            Imf::FrameBuffer fb;
            const char* names[4] = {"R", "G", "B", "A"};
            for (int c = 0; c < 4; ++c)  // Slice::Make: see read_exr_channels (F11)
                fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, t.rgba.data() + c, dw,
                                                     4 * sizeof(float),
                                                     4 * sizeof(float) * size_t(t.width), 1, 1,
                                                     c == 3 ? 1.0 : 0.0));
            file.setFrameBuffer(fb);
            file.readPixels(dw.min.y, dw.max.y);
        } catch (const Error&) {
            throw;
        } catch (const std::exception& e) {
            throw Error(path, 0, 0, std::string("cannot read EXR: ") + e.what());
        }
        return t;
    }
    const std::vector<unsigned char> bytes = read_file_bytes(path, "image file");
    return decode_image(bytes.data(), bytes.size(), path, linear);
}

std::vector<uint8_t> read_png8(const std::string& path, int* w, int* h) {
    const std::vector<unsigned char> bytes = read_file_bytes(path, "image file");
    if (is_jpeg(bytes.data(), bytes.size()))
        return decode_jpeg(bytes.data(), bytes.size(), path, w, h);
    if (is_rgbe(bytes.data(), bytes.size()) ||
        bytes.size() > size_t(std::numeric_limits<int>::max()))
        throw Error(path, 0, 0, "cannot read image: not an 8-bit image");
    int n = 0;
    check_stb_header(bytes.data(), int(bytes.size()), path, w, h, &n);
    unsigned char* data = stbi_load_from_memory(bytes.data(), int(bytes.size()), w, h, &n, 3);
    if (!data) throw Error(path, 0, 0, std::string("cannot read image: ") + stbi_failure_reason());
    std::vector<uint8_t> out(data, data + size_t(*w) * *h * 3);
    stbi_image_free(data);
    return out;
}

}  // namespace candela::io
