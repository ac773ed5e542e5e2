// libFuzzer target: every image reader behind io::read_texture (image.h). An input that starts
// with the OpenEXR magic (76 2f 31 01) is written as fuzz.exr and read by OpenEXR, both as a
// texture and channel by channel (read_exr_channels); any other is written as fuzz.png, and
// stb_image picks the decoder from the bytes, as it does for every texture: PNG, JPEG, TGA,
// Radiance HDR (and stb's BMP, PSD, GIF, PIC, PNM).
#include <string_view>

#include "candela/io/image.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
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
