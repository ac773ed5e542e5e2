#include "candela/io/image.h"

#include <ImfArray.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cstring>
#include <fstream>

#include "candela/core/error.h"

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

void write_png(const std::string& path, int w, int h, const std::vector<uint8_t>& rgb8) {
    if (rgb8.size() != size_t(w) * h * 3) throw Error(path + ": image data has the wrong size");
    if (!stbi_write_png(path.c_str(), w, h, 3, rgb8.data(), w * 3))
        throw Error(path + ": cannot write PNG (does the folder exist and is it writable?)");
}

void write_exr(const std::string& path, const film::Film& film) {
    try {
        Imf::Header header(film.width, film.height);
        const char* names[3] = {"R", "G", "B"};
        for (const char* n : names) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
        bool has_depth = film.depth.size() == film.rgb.size();
        if (has_depth) header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
        Imf::OutputFile file(path.c_str(), header);
        Imf::FrameBuffer fb;
        char* base = reinterpret_cast<char*>(const_cast<Vec3f*>(film.rgb.data()));
        for (int c = 0; c < 3; ++c)
            fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), sizeof(Vec3f),
                                           sizeof(Vec3f) * film.width));
        if (has_depth)
            fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(film.depth.data())),
                                      sizeof(float), sizeof(float) * film.width));
        file.setFrameBuffer(fb);
        file.writePixels(film.height);
    } catch (const std::exception& e) {
        throw Error(path + ": cannot write EXR: " + e.what());
    }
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

scene::Texture read_texture(const std::string& path, bool linear) {
    scene::Texture t;
    t.path = path;
    std::string ext = extension(path);
    if (ext == "exr") {
        try {
            Imf::InputFile file(path.c_str());
            Imath::Box2i dw = file.header().dataWindow();
            t.width = dw.max.x - dw.min.x + 1;
            t.height = dw.max.y - dw.min.y + 1;
            t.rgba.assign(size_t(t.width) * t.height * 4, 1.0f);
            Imf::FrameBuffer fb;
            char* base = reinterpret_cast<char*>(t.rgba.data()) -
                         (size_t(dw.min.x) + size_t(dw.min.y) * t.width) * 4 * sizeof(float);
            const char* names[4] = {"R", "G", "B", "A"};
            for (int c = 0; c < 4; ++c)
                fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), 4 * sizeof(float),
                                               4 * sizeof(float) * t.width, 1, 1, c == 3 ? 1.0 : 0.0));
            file.setFrameBuffer(fb);
            file.readPixels(dw.min.y, dw.max.y);
        } catch (const std::exception& e) {
            throw Error(path + ": cannot read EXR: " + e.what());
        }
        return t;
    }
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw Error(path + ": cannot open image file");
    int n = 0;
    if (stbi_is_hdr(path.c_str())) {
        float* data = stbi_loadf(path.c_str(), &t.width, &t.height, &n, 4);
        if (!data) throw Error(path + ": cannot read image: " + stbi_failure_reason());
        t.rgba.assign(data, data + size_t(t.width) * t.height * 4);
        stbi_image_free(data);
        return t;
    }
    unsigned char* data = stbi_load(path.c_str(), &t.width, &t.height, &n, 4);
    if (!data) throw Error(path + ": cannot read image: " + stbi_failure_reason());
    size_t count = size_t(t.width) * t.height;
    t.rgba.resize(count * 4);
    float lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = linear ? i / 255.0f : film::srgb_decode(i / 255.0f);
    for (size_t i = 0; i < count; ++i) {
        for (int c = 0; c < 3; ++c) t.rgba[i * 4 + c] = lut[data[i * 4 + c]];
        t.rgba[i * 4 + 3] = data[i * 4 + 3] / 255.0f;
    }
    stbi_image_free(data);
    return t;
}

std::vector<uint8_t> read_png8(const std::string& path, int* w, int* h) {
    int n = 0;
    unsigned char* data = stbi_load(path.c_str(), w, h, &n, 3);
    if (!data) throw Error(path + ": cannot read image: " + stbi_failure_reason());
    std::vector<uint8_t> out(data, data + size_t(*w) * *h * 3);
    stbi_image_free(data);
    return out;
}

}  // namespace candela::io
