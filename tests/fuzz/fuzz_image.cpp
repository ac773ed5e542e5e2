// libFuzzer target: every image reader behind io::read_texture (image.h). An input that starts
// with the OpenEXR magic (76 2f 31 01) is written as fuzz.exr: Candela's header check
// (io/exr_header.h), then OpenEXR, both as a texture and channel by channel
// (read_exr_channels). Any other is written as fuzz.png and decoded as every texture is, by its
// bytes: JPEG by libjpeg-turbo (io/jpeg.h), Radiance HDR by io/rgbe.h, the rest (PNG, TGA, and
// stb's BMP, PSD, GIF, PIC, PNM) by stb_image.
#include <string_view>

#include "candela/io/image.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    candela::fuzz::use_fuzz_image_budget();
    std::string_view in = candela::fuzz::as_view(data, size);
    const bool exr = in.substr(0, 4) == std::string_view("\x76\x2f\x31\x01", 4);
    const std::string path = candela::fuzz::write_scratch(exr ? "fuzz.exr" : "fuzz.png", in);
    candela::fuzz::expect_loaded_or_error([&] { candela::io::read_texture(path); });
    if (exr) {
        candela::fuzz::expect_loaded_or_error([&] { candela::io::read_exr_channels(path); });
    } else {
        candela::fuzz::expect_loaded_or_error([&] { candela::io::read_texture(path, true); });
    }
    return 0;
}
