#include "candela/io/jpeg.h"

#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/image.h"
#include "support/stb_bytes.h"

// jpeglib.h needs FILE and size_t declared first (<cstdio>, <cstdlib> above).
#include <jpeglib.h>

namespace candela::io {
namespace {

// A smooth w × h RGB (or grey) picture, as stb_image_write encodes it (baseline JPEG).
std::vector<unsigned char> encode_jpeg(int w, int h, int comp, std::vector<uint8_t>* pixels) {
    std::vector<uint8_t> px(size_t(w) * h * comp);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < comp; ++c)
                px[(size_t(y) * w + x) * comp + c] = uint8_t(40 + 3 * x + 2 * y + 50 * c);
    std::vector<unsigned char> out;
    stbi_write_jpg_to_func(candela::testing::append_bytes, &out, w, h, comp, px.data(), 95);
    if (pixels) *pixels = px;
    return out;
}

// libjpeg's own encoder, for the files stb_image_write cannot make (it writes every JPEG as
// 3-component baseline YCbCr, even from grey input): true grey, CMYK and YCCK with Adobe's
// APP14 marker, and progressive files with a given scan script. libjpeg's fatal errors jump
// back to compress()'s setjmp; that frame and libjpeg's hold no C++ objects with destructors.
struct Encoding {
    const uint8_t* pixels;
    int width, height, components;
    J_COLOR_SPACE in_space, file_space;
    int quality;
    const std::vector<jpeg_scan_info>* script;  // nullptr: baseline
};

struct Encoder {
    jpeg_compress_struct cinfo;
    jpeg_error_mgr mgr;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
    unsigned char* buffer;
    unsigned long size;
    bool created;
};

[[noreturn]] void on_encode_error(j_common_ptr cinfo) {
    Encoder* e = reinterpret_cast<Encoder*>(cinfo);  // cinfo is Encoder's first member
    (*cinfo->err->format_message)(cinfo, e->message);
    std::longjmp(e->jump, 1);
}

bool compress(Encoder& e, const Encoding& in) {
    if (setjmp(e.jump)) return false;
    jpeg_create_compress(&e.cinfo);
    e.created = true;
    jpeg_mem_dest(&e.cinfo, &e.buffer, &e.size);
    e.cinfo.image_width = JDIMENSION(in.width);
    e.cinfo.image_height = JDIMENSION(in.height);
    e.cinfo.input_components = in.components;
    e.cinfo.in_color_space = in.in_space;
    jpeg_set_defaults(&e.cinfo);
    jpeg_set_colorspace(&e.cinfo, in.file_space);
    e.cinfo.write_Adobe_marker = in.file_space == JCS_CMYK || in.file_space == JCS_YCCK;
    jpeg_set_quality(&e.cinfo, in.quality, TRUE);
    if (in.script) {
        e.cinfo.scan_info = in.script->data();
        e.cinfo.num_scans = int(in.script->size());
    }
    jpeg_start_compress(&e.cinfo, TRUE);
    const size_t row_bytes = size_t(in.width) * size_t(in.components);
    while (e.cinfo.next_scanline < e.cinfo.image_height) {
        JSAMPROW row = const_cast<uint8_t*>(in.pixels) + e.cinfo.next_scanline * row_bytes;
        jpeg_write_scanlines(&e.cinfo, &row, 1);
    }
    jpeg_finish_compress(&e.cinfo);
    return true;
}

std::vector<unsigned char> libjpeg_encode(const Encoding& in) {
    Encoder e;
    std::memset(&e, 0, sizeof e);
    e.cinfo.err = jpeg_std_error(&e.mgr);
    e.mgr.error_exit = on_encode_error;
    const bool ok = compress(e, in);
    if (e.created) jpeg_destroy_compress(&e.cinfo);
    std::vector<unsigned char> out;
    if (ok) out.assign(e.buffer, e.buffer + e.size);
    std::free(e.buffer);  // jpeg_mem_dest's buffer is malloc'd and the caller's to free
    EXPECT_TRUE(ok) << "libjpeg refused to encode: " << e.message;
    return out;
}

// What libjpeg reads from a file's headers: its colour space, component count and Adobe's
// APP14 transform (0: CMYK as is, 2: YCCK), so a test knows which decoding path it exercises.
struct Header {
    J_COLOR_SPACE space = JCS_UNKNOWN;
    int components = 0;
    bool adobe = false;
    int adobe_transform = -1;
    bool progressive = false;
};

Header read_header(const std::vector<unsigned char>& file) {
    if (file.empty()) return {};
    jpeg_decompress_struct d;
    jpeg_error_mgr mgr;
    d.err = jpeg_std_error(&mgr);  // the files here are the tests' own: an error is exit()
    jpeg_create_decompress(&d);
    jpeg_mem_src(&d, file.data(), static_cast<unsigned long>(file.size()));
    jpeg_read_header(&d, TRUE);
    Header h;
    h.space = d.jpeg_color_space;
    h.components = d.num_components;
    h.adobe = d.saw_Adobe_marker;
    h.adobe_transform = d.Adobe_transform;
    h.progressive = d.progressive_mode;
    jpeg_destroy_decompress(&d);
    return h;
}

std::string error_of(const std::vector<unsigned char>& b, const std::string& label) {
    int w = 0, h = 0;
    try {
        decode_jpeg(b.data(), b.size(), label, &w, &h);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// The byte offset of marker 0xFF `m` (SOF0 = 0xC0, ...), or npos.
size_t marker(const std::vector<unsigned char>& b, unsigned char m) {
    for (size_t i = 0; i + 1 < b.size(); ++i)
        if (b[i] == 0xFF && b[i + 1] == m) return i;
    return std::string::npos;
}

std::vector<std::string> g_warnings;

TEST(Jpeg, DetectsWhatStbImageTookForAJpeg) {
    const unsigned char soi[] = {0xFF, 0xD8, 0xFF}, filled[] = {0xFF, 0xFF, 0xFF, 0xD8},
                        png[] = {0x89, 'P', 'N', 'G'}, ff[] = {0xFF, 0xFF};
    EXPECT_TRUE(is_jpeg(soi, sizeof soi));
    EXPECT_TRUE(is_jpeg(filled, sizeof filled));  // stb skips 0xFF fill bytes before a marker
    EXPECT_FALSE(is_jpeg(png, sizeof png));
    EXPECT_FALSE(is_jpeg(ff, sizeof ff));
    EXPECT_FALSE(is_jpeg(soi, 1));
    // libjpeg itself wants the SOI first: the fill bytes are an error, not a decode.
    const std::vector<unsigned char> v(std::begin(filled), std::end(filled));
    EXPECT_NE(error_of(v, "fill.jpg").find("fill.jpg: cannot read JPEG"), std::string::npos);
}

// libjpeg-turbo and stb_image both decode a valid baseline file; their IDCTs and upsampling
// differ by a few levels at most, and both stay near the encoded picture.
TEST(Jpeg, DecodesAsStbImageDidAndNearTheEncodedPicture) {
    for (int comp : {3, 1}) {
        std::vector<uint8_t> original;
        const std::vector<unsigned char> file = encode_jpeg(37, 23, comp, &original);
        int w = 0, h = 0;
        const std::vector<uint8_t> rgb = decode_jpeg(file.data(), file.size(), "a.jpg", &w, &h);
        ASSERT_EQ(w, 37);
        ASSERT_EQ(h, 23);
        ASSERT_EQ(rgb.size(), size_t(w) * h * 3);
        int sw = 0, sh = 0, n = 0;
        unsigned char* stb = stbi_load_from_memory(file.data(), int(file.size()), &sw, &sh, &n, 3);
        ASSERT_NE(stb, nullptr);
        int worst_stb = 0, worst_original = 0;
        for (size_t i = 0; i < rgb.size(); ++i) {
            worst_stb = std::max(worst_stb, std::abs(int(rgb[i]) - int(stb[i])));
            const size_t p = i / 3, c = comp == 3 ? i % 3 : 0;
            worst_original =
                std::max(worst_original, std::abs(int(rgb[i]) - int(original[p * comp + c])));
        }
        stbi_image_free(stb);
        EXPECT_LE(worst_stb, 4) << comp << " components";
        EXPECT_LE(worst_original, 16) << comp << " components";
        if (comp == 1) {
            for (size_t p = 0; p < size_t(w) * h; ++p)
                ASSERT_TRUE(rgb[p * 3] == rgb[p * 3 + 1] && rgb[p * 3] == rgb[p * 3 + 2]) << p;
        }
    }
}

TEST(Jpeg, TexturesAndRead8BitGoThroughLibjpeg) {
    const std::vector<unsigned char> file = encode_jpeg(8, 4, 3, nullptr);
    int w = 0, h = 0;
    const std::vector<uint8_t> rgb = decode_jpeg(file.data(), file.size(), "t.jpg", &w, &h);
    const scene::Texture t = decode_image(file.data(), file.size(), "t.jpg", /*linear=*/true);
    ASSERT_EQ(t.width, 8);
    ASSERT_EQ(t.height, 4);
    for (size_t p = 0; p < 32; ++p) {
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(t.rgba[p * 4 + c], rgb[p * 3 + c] / 255.0f);
        EXPECT_EQ(t.rgba[p * 4 + 3], 1.0f);
    }
}

// The pixel budget is checked from the frame header, before a pixel is allocated.
TEST(Jpeg, HeaderOverThePixelBudgetIsRefused) {
    std::vector<unsigned char> file = encode_jpeg(16, 16, 3, nullptr);
    const size_t sof = marker(file, 0xC0);
    ASSERT_NE(sof, std::string::npos);
    // SOF0: FF C0, length (2), precision (1), height (2), width (2).
    file[sof + 5] = 0xEA, file[sof + 6] = 0x60;  // 60000
    file[sof + 7] = 0xEA, file[sof + 8] = 0x60;
    const std::string e = error_of(file, "big.jpg");
    EXPECT_NE(e.find("big.jpg: image of 60000 x 60000 pixels"), std::string::npos) << e;
    EXPECT_NE(e.find("larger than the limit"), std::string::npos) << e;

    const std::vector<unsigned char> small = encode_jpeg(37, 23, 3, nullptr);
    set_max_image_pixels(37 * 23 - 1);
    const std::string e2 = error_of(small, "small.jpg");
    set_max_image_pixels(0);
    EXPECT_NE(e2.find("image of 37 x 23 pixels"), std::string::npos) << e2;
    EXPECT_EQ(error_of(small, "small.jpg"), "");
}

TEST(Jpeg, BrokenFilesThrowNamingTheFileAndTheByte) {
    const std::vector<unsigned char> file = encode_jpeg(16, 16, 3, nullptr);
    // Cut inside the headers: nothing to decode.
    const std::vector<unsigned char> cut(file.begin(), file.begin() + 40);
    const std::string e = error_of(cut, "cut.jpg");
    EXPECT_NE(e.find("cut.jpg: cannot read JPEG (at byte "), std::string::npos) << e;
    // A frame with 5 components is not one libjpeg (or anyone) converts to RGB.
    std::vector<unsigned char> bad = file;
    const size_t sof = marker(bad, 0xC0);
    bad[sof + 9] = 0;  // zero components
    EXPECT_NE(error_of(bad, "bad.jpg").find("bad.jpg: cannot read JPEG"), std::string::npos);
}

// A file cut inside its entropy-coded data decodes (libjpeg fills the rest with grey) and says
// so once, through candela::warn.
TEST(Jpeg, TruncatedScanDecodesWithOneWarning) {
    const std::vector<unsigned char> file = encode_jpeg(64, 64, 3, nullptr);
    const size_t sos = marker(file, 0xDA);
    ASSERT_NE(sos, std::string::npos);
    const std::vector<unsigned char> cut(file.begin(), file.begin() + (sos + file.size()) / 2);
    g_warnings.clear();
    set_warning_sink([](const std::string& m) { g_warnings.push_back(m); });
    int w = 0, h = 0;
    EXPECT_NO_THROW(decode_jpeg(cut.data(), cut.size(), "short.jpg", &w, &h));
    set_warning_sink(nullptr);
    EXPECT_EQ(w, 64);
    ASSERT_EQ(g_warnings.size(), 1u);
    EXPECT_NE(g_warnings[0].find("short.jpg: damaged JPEG data"), std::string::npos)
        << g_warnings[0];
}

// The largest |a − b| over two equally long byte arrays.
int worst_difference(const uint8_t* a, const uint8_t* b, size_t n) {
    int worst = 0;
    for (size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(int(a[i]) - int(b[i])));
    return worst;
}

// The number of scans in a file: its SOS markers (0xFF 0xDA; entropy-coded data stuffs every
// 0xFF it holds as 0xFF 0x00, so the pair occurs only as a marker), and the offset just past
// the n-th (1-based) scan's header.
int count_scans(const std::vector<unsigned char>& b, int nth, size_t* past_nth_header) {
    int n = 0;
    for (size_t i = 0; i + 3 < b.size(); ++i)
        if (b[i] == 0xFF && b[i + 1] == 0xDA && ++n == nth && past_nth_header)
            *past_nth_header = i + 2 + (size_t(b[i + 2]) << 8 | b[i + 3]);
    return n;
}

std::vector<uint8_t> decode_stb(const std::vector<unsigned char>& file, int* w, int* h) {
    int n = 0;
    unsigned char* p = stbi_load_from_memory(file.data(), int(file.size()), w, h, &n, 3);
    if (!p) return {};
    std::vector<uint8_t> v(p, p + size_t(*w) * size_t(*h) * 3);
    stbi_image_free(p);
    return v;
}

TEST(Jpeg, OneComponentGreyFileDecodesToEqualRgb) {
    // stb_image_write writes grey as 3-component YCbCr, so the other tests never reach
    // libjpeg's grey-to-RGB conversion; this file has one component.
    const int w = 37, h = 23;
    std::vector<uint8_t> grey(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) grey[size_t(y) * w + x] = uint8_t(30 + 5 * x + 2 * y);
    const std::vector<unsigned char> file =
        libjpeg_encode({grey.data(), w, h, 1, JCS_GRAYSCALE, JCS_GRAYSCALE, 95, nullptr});
    ASSERT_FALSE(file.empty());
    const Header hd = read_header(file);
    ASSERT_EQ(hd.components, 1);
    ASSERT_EQ(hd.space, JCS_GRAYSCALE);
    int dw = 0, dh = 0;
    const std::vector<uint8_t> rgb = decode_jpeg(file.data(), file.size(), "grey.jpg", &dw, &dh);
    ASSERT_EQ(dw, w);
    ASSERT_EQ(dh, h);
    ASSERT_EQ(rgb.size(), size_t(w) * h * 3);  // 3 bytes a pixel, not libjpeg's 1
    std::vector<uint8_t> red(grey.size());
    for (size_t p = 0; p < grey.size(); ++p) {
        ASSERT_TRUE(rgb[p * 3] == rgb[p * 3 + 1] && rgb[p * 3] == rgb[p * 3 + 2]) << p;
        red[p] = rgb[p * 3];
    }
    // Measured: 0 levels from stb_image's decoding of the file, 1 from the encoded picture
    // (quality 95, a smooth ramp); 2 allows for another IDCT without hiding a wrong picture.
    int sw = 0, sh = 0;
    const std::vector<uint8_t> stb = decode_stb(file, &sw, &sh);
    ASSERT_EQ(stb.size(), rgb.size());
    EXPECT_LE(worst_difference(rgb.data(), stb.data(), rgb.size()), 2);
    EXPECT_LE(worst_difference(red.data(), grey.data(), grey.size()), 2);
}

// A smooth CMYK picture (the bytes as an Adobe file stores them: 255 − ink), K well away
// from 255 everywhere so that dropping K, or reading the bytes as ink, changes every channel.
std::vector<uint8_t> cmyk_picture(int w, int h) {
    std::vector<uint8_t> px(size_t(w) * h * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t* p = &px[(size_t(y) * w + x) * 4];
            p[0] = uint8_t(30 + 5 * x);
            p[1] = uint8_t(200 - 4 * y);
            p[2] = uint8_t(120 + 2 * x + 2 * y);
            p[3] = uint8_t(80 + 3 * x + 2 * y);
        }
    return px;
}

// libjpeg writes CMYK as 4 components with Adobe transform 0 and YCCK (CMY turned into YCbCr,
// Cb and Cr at half resolution, K as is) with transform 2; Candela asks libjpeg for CMYK from
// both and makes R = C·K / 255 (G from M, B from Y). Tolerances, measured at quality 95 / 100:
//   against the rule applied to the encoded picture: CMYK 1 / 0 levels, YCCK 4 / 2 (the YCC
//   round trip and the subsampled chroma); allowed 2 and 6;
//   against stb_image's decoding of the same file (its CMYK and YCCK paths, the rule Candela
//   keeps): CMYK 0 / 0, YCCK 2 / 2 (another YCC conversion and chroma upsampling); allowed 1
//   and 3. stb's rounding of C·K / 255 and Candela's are both exact, so CMYK agrees exactly.
// The wrong rules are far outside these: reading the bytes as ink, (255 − C)(255 − K) / 255,
// is 189 levels or more off somewhere; dropping K (R = C) 137 or more; taking M for R, or
// never converting, fails the comparisons too (and decode_jpeg's 3-byte pixel size).
TEST(Jpeg, AdobeCmykAndYcckBecomeRgbByTheInvertedRule) {
    const int w = 32, h = 24;
    const std::vector<uint8_t> cmyk = cmyk_picture(w, h);
    for (const J_COLOR_SPACE space : {JCS_CMYK, JCS_YCCK})
        for (const int q : {95, 100}) {
            const char* name = space == JCS_CMYK ? "cmyk.jpg" : "ycck.jpg";
            SCOPED_TRACE(std::string(name) + " quality " + std::to_string(q));
            const std::vector<unsigned char> file =
                libjpeg_encode({cmyk.data(), w, h, 4, JCS_CMYK, space, q, nullptr});
            ASSERT_FALSE(file.empty());
            const Header hd = read_header(file);
            ASSERT_EQ(hd.components, 4) << name;
            ASSERT_EQ(hd.space, space) << name;
            ASSERT_TRUE(hd.adobe) << name;
            ASSERT_EQ(hd.adobe_transform, space == JCS_CMYK ? 0 : 2) << name;
            int dw = 0, dh = 0;
            const std::vector<uint8_t> rgb = decode_jpeg(file.data(), file.size(), name, &dw, &dh);
            ASSERT_EQ(dw, w);
            ASSERT_EQ(dh, h);
            ASSERT_EQ(rgb.size(), size_t(w) * h * 3);
            std::vector<uint8_t> want(rgb.size()), as_ink(rgb.size()), no_k(rgb.size());
            for (size_t p = 0; p < size_t(w) * h; ++p)
                for (int c = 0; c < 3; ++c) {
                    const unsigned v = cmyk[p * 4 + c], k = cmyk[p * 4 + 3];
                    want[p * 3 + c] = uint8_t((v * k + 127) / 255);
                    as_ink[p * 3 + c] = uint8_t(((255 - v) * (255 - k) + 127) / 255);
                    no_k[p * 3 + c] = uint8_t(v);
                }
            int sw = 0, sh = 0;
            const std::vector<uint8_t> stb = decode_stb(file, &sw, &sh);
            ASSERT_EQ(stb.size(), rgb.size());
            const size_t n = rgb.size();
            EXPECT_LE(worst_difference(rgb.data(), want.data(), n), space == JCS_CMYK ? 2 : 6);
            EXPECT_LE(worst_difference(rgb.data(), stb.data(), n), space == JCS_CMYK ? 1 : 3);
            EXPECT_GT(worst_difference(rgb.data(), as_ink.data(), n), 100);
            EXPECT_GT(worst_difference(rgb.data(), no_k.data(), n), 100);
        }
}

// A valid progressive script for one grey component with exactly `scans` scans, 64 to 704:
// the DC coefficient and each of the 63 AC coefficients (a band of its own) is sent in p
// passes of successive approximation, the first with Al = p − 1 and each later one refining
// by a bit (Ah = Al + 1) down to Al = 0, so that every coefficient ends complete. libjpeg's
// encoder allows Al up to 10 for 8-bit data (jcmaster.c, MAX_AH_AL), so p ≤ 11; the first
// scan is DC's, which every AC scan must follow.
std::vector<jpeg_scan_info> grey_script(int scans) {
    std::vector<jpeg_scan_info> script;
    int passes[64];
    for (int g = 0; g < 64; ++g) passes[g] = scans / 64 + (g < scans % 64 ? 1 : 0);
    for (int round = 0; round < 11; ++round)
        for (int g = 0; g < 64; ++g) {
            const int p = passes[g];
            if (p <= round) continue;
            jpeg_scan_info s{};
            s.comps_in_scan = 1;
            s.component_index[0] = 0;
            s.Ss = g;
            s.Se = g;
            s.Ah = round == 0 ? 0 : p - round;
            s.Al = p - round - 1;
            script.push_back(s);
        }
    return script;
}

std::vector<uint8_t> grey_detail(int w, int h) {
    std::vector<uint8_t> px(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            px[size_t(y) * w + x] = uint8_t(60 + 6 * x + 3 * y + ((x * 7 + y * 13) % 11) * 9);
    return px;
}

// kMaxJpegScans (500) scans of a legitimate progressive file: decoded, without a warning.
TEST(Jpeg, ProgressiveFileAtTheScanCapDecodesAsItsBaseline) {
    const int w = 16, h = 16;
    const std::vector<uint8_t> grey = grey_detail(w, h);
    const std::vector<jpeg_scan_info> script = grey_script(kMaxJpegScans);
    ASSERT_EQ(int(script.size()), kMaxJpegScans);
    const std::vector<unsigned char> baseline =
        libjpeg_encode({grey.data(), w, h, 1, JCS_GRAYSCALE, JCS_GRAYSCALE, 95, nullptr});
    const std::vector<unsigned char> progressive =
        libjpeg_encode({grey.data(), w, h, 1, JCS_GRAYSCALE, JCS_GRAYSCALE, 95, &script});
    ASSERT_FALSE(progressive.empty());
    ASSERT_TRUE(read_header(progressive).progressive);
    ASSERT_EQ(count_scans(progressive, 0, nullptr), kMaxJpegScans);
    g_warnings.clear();
    set_warning_sink([](const std::string& m) { g_warnings.push_back(m); });
    int bw = 0, bh = 0, pw = 0, ph = 0;
    const std::vector<uint8_t> b = decode_jpeg(baseline.data(), baseline.size(), "b.jpg", &bw, &bh);
    std::vector<uint8_t> p;
    EXPECT_NO_THROW(p = decode_jpeg(progressive.data(), progressive.size(), "p.jpg", &pw, &ph));
    set_warning_sink(nullptr);
    EXPECT_TRUE(g_warnings.empty()) << g_warnings[0];
    ASSERT_EQ(pw, w);
    ASSERT_EQ(ph, h);
    ASSERT_EQ(p.size(), size_t(w) * h * 3);
    ASSERT_EQ(p.size(), b.size());
    // Progressive coding is lossless over the quantized DCT coefficients: with every one refined
    // to Al = 0 the decoder holds the baseline file's coefficients, and libjpeg's block
    // smoothing acts only on incomplete ones, so the pixels are the baseline's exactly
    // (measured: equal; both 5 levels from the encoded picture, which has fine detail).
    EXPECT_EQ(p, b);
    std::vector<uint8_t> red(grey.size());
    for (size_t i = 0; i < grey.size(); ++i) red[i] = p[i * 3];
    EXPECT_LE(worst_difference(red.data(), grey.data(), grey.size()), 8);
}

// 501 scans, one over the cap, and 704, the most grey_script makes. With the test above this
// pins the cap at exactly 500: a lower one refuses that file, a higher one (or none) decodes
// these, and counting with ≥ refuses the 500.
TEST(Jpeg, ProgressiveFileOverTheScanCapIsRefused) {
    static_assert(kMaxJpegScans == 500, "the message below says 500");
    const int w = 16, h = 16;
    const std::vector<uint8_t> grey = grey_detail(w, h);
    for (const int scans : {kMaxJpegScans + 1, 704}) {
        const std::vector<jpeg_scan_info> script = grey_script(scans);
        ASSERT_EQ(int(script.size()), scans);
        const std::vector<unsigned char> file =
            libjpeg_encode({grey.data(), w, h, 1, JCS_GRAYSCALE, JCS_GRAYSCALE, 95, &script});
        ASSERT_FALSE(file.empty());
        size_t past = 0;
        ASSERT_EQ(count_scans(file, kMaxJpegScans + 1, &past), scans);
        const std::string e = error_of(file, "many.jpg");
        EXPECT_NE(e.find("many.jpg: cannot read JPEG"), std::string::npos) << e;
        EXPECT_NE(e.find("more than 500 progressive scans"), std::string::npos) << e;
        // Refused as soon as the 501st scan's header is read, before its data (measured:
        // 0.13 ms for either file).
        EXPECT_NE(e.find("(at byte " + std::to_string(past) + ")"), std::string::npos) << e;
    }
}

// F6 (docs/fuzzing.md): 408 fuzzed bytes on which stb_image's Huffman table builder read past
// stbi_uc[257] (UBSan, stbi__build_huffman). libjpeg-turbo refuses it with an Error.
TEST(Jpeg, FuzzedHuffmanTableRegression) {
    const std::string path = std::string(CANDELA_SOURCE_DIR) +
                             "/tests/fuzz/regressions/image/"
                             "crash-8ae5a99575943c92a3a8c59167fc771e422fcb58";
    std::ifstream in(path, std::ios::binary);
    ASSERT_TRUE(in) << path;
    const std::vector<unsigned char> b{std::istreambuf_iterator<char>(in), {}};
    ASSERT_EQ(b.size(), 408u);
    ASSERT_TRUE(is_jpeg(b.data(), b.size()));
    try {
        read_texture(path);
        FAIL() << "decoded";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": cannot read JPEG (at byte "),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace candela::io
