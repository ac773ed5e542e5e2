#include "candela/io/jpeg.h"

#include <csetjmp>
#include <cstdio>
#include <cstring>
// jpeglib.h needs FILE and size_t declared first.
#include <jerror.h>
#include <jpeglib.h>

#include "candela/core/error.h"
#include "candela/io/image.h"

namespace candela::io {

namespace {

// libjpeg calls error_exit on a fatal error and must not return to it; it jumps back to the
// setjmp of the stage that called into libjpeg (start or read_pixels below). Those stages and
// the callbacks hold only trivially destructible objects, so the jump skips no destructor.
struct JpegErrors {
    jpeg_error_mgr mgr;  // first: libjpeg's cinfo->err points here
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
    char warning[JMSG_LENGTH_MAX];
    long warnings;
};

struct Decoder {
    jpeg_decompress_struct cinfo;
    JpegErrors errors;
    jpeg_progress_mgr progress;
    bool created;
};

JpegErrors& errors_of(j_common_ptr cinfo) { return *reinterpret_cast<JpegErrors*>(cinfo->err); }

[[noreturn]] void on_error(j_common_ptr cinfo) {
    JpegErrors& e = errors_of(cinfo);
    (*cinfo->err->format_message)(cinfo, e.message);
    std::longjmp(e.jump, 1);
}

// msg_level < 0: a warning (corrupt data libjpeg works around); ≥ 0: trace output, dropped.
void on_message(j_common_ptr cinfo, int msg_level) {
    if (msg_level >= 0) return;
    JpegErrors& e = errors_of(cinfo);
    if (e.warnings++ == 0) (*cinfo->err->format_message)(cinfo, e.warning);
}

void on_progress(j_common_ptr cinfo) {
    const auto* d = reinterpret_cast<j_decompress_ptr>(cinfo);
    if (d->input_scan_number <= kMaxJpegScans) return;
    JpegErrors& e = errors_of(cinfo);
    std::snprintf(e.message, sizeof e.message,
                  "more than %d progressive scans (a file built to decode slowly?)", kMaxJpegScans);
    std::longjmp(e.jump, 1);
}

// Stage 1: the headers, up to the first scan; the output colour space chosen.
bool start(Decoder& d, const unsigned char* data, size_t size) {
    if (setjmp(d.errors.jump)) return false;
    jpeg_create_decompress(&d.cinfo);
    d.created = true;
    d.progress.progress_monitor = on_progress;
    d.cinfo.progress = &d.progress;
    jpeg_mem_src(&d.cinfo, data, static_cast<unsigned long>(size));
    jpeg_read_header(&d.cinfo, TRUE);
    const J_COLOR_SPACE cs = d.cinfo.jpeg_color_space;
    d.cinfo.out_color_space = cs == JCS_CMYK || cs == JCS_YCCK ? JCS_CMYK : JCS_RGB;
    jpeg_calc_output_dimensions(&d.cinfo);
    return true;
}

// Stage 2: every scanline into `out`, output_components bytes a pixel.
bool read_pixels(Decoder& d, unsigned char* out) {
    if (setjmp(d.errors.jump)) return false;
    jpeg_start_decompress(&d.cinfo);
    const size_t row_bytes = size_t(d.cinfo.output_width) * size_t(d.cinfo.output_components);
    while (d.cinfo.output_scanline < d.cinfo.output_height) {
        JSAMPROW row = out + size_t(d.cinfo.output_scanline) * row_bytes;
        jpeg_read_scanlines(&d.cinfo, &row, 1);
    }
    jpeg_finish_decompress(&d.cinfo);
    return true;
}

// Where libjpeg had got to in the file, for messages.
size_t byte_offset(const Decoder& d, size_t size) {
    if (!d.created || d.cinfo.src == nullptr) return 0;
    return size - d.cinfo.src->bytes_in_buffer;
}

// Frees libjpeg's memory however the decoding ends.
struct DestroyOnExit {
    Decoder& d;
    ~DestroyOnExit() {
        if (d.created) jpeg_destroy_decompress(&d.cinfo);
    }
};

}  // namespace

bool is_jpeg(const unsigned char* data, size_t size) {
    if (size < 2 || data[0] != 0xFF) return false;
    size_t i = 1;
    while (i < size && data[i] == 0xFF) ++i;
    return i < size && data[i] == 0xD8;
}

std::vector<uint8_t> decode_jpeg(const unsigned char* data, size_t size, const std::string& label,
                                 int* width, int* height) {
    Decoder d;
    std::memset(&d, 0, sizeof d);
    d.cinfo.err = jpeg_std_error(&d.errors.mgr);
    d.errors.mgr.error_exit = on_error;
    d.errors.mgr.emit_message = on_message;
    DestroyOnExit destroy{d};
    auto fail = [&]() -> Error {
        return Error(label, 0, 0,
                     "cannot read JPEG (at byte " + std::to_string(byte_offset(d, size)) +
                         "): " + d.errors.message);
    };
    if (!start(d, data, size)) throw fail();
    const int w = int(d.cinfo.output_width), h = int(d.cinfo.output_height);
    check_image_size(label, w, h);
    const int channels = d.cinfo.output_components;  // 3 (RGB) or 4 (CMYK)
    std::vector<uint8_t> px(size_t(w) * size_t(h) * size_t(channels));
    if (!read_pixels(d, px.data())) throw fail();
    if (d.errors.warnings > 0)
        warn(label + ": damaged JPEG data, decoded as far as it goes (" + d.errors.warning +
             (d.errors.warnings > 1 ? "; " + std::to_string(d.errors.warnings - 1) + " more" : "") +
             ")");
    if (channels == 4) {  // Adobe's CMYK stores 255 − ink: R = C·K / 255 (stb_image's rule)
        const size_t n = size_t(w) * size_t(h);
        for (size_t i = 0; i < n; ++i) {
            const unsigned k = px[i * 4 + 3];
            for (int c = 0; c < 3; ++c) px[i * 3 + c] = uint8_t((px[i * 4 + c] * k + 127) / 255);
        }
        px.resize(n * 3);
    }
    *width = w;
    *height = h;
    return px;
}

}  // namespace candela::io
