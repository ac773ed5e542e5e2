// libFuzzer target: glTF 2.0 through io::load_scene (gltf.h). An input that starts with the GLB
// magic "glTF" is written as fuzz.glb, any other as fuzz.gltf (JSON); external buffers and images
// are not there, so the seeds carry theirs as data: URIs (tests/fuzz/seeds/gltf).
#include <string_view>

#include "candela/io/load.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    candela::fuzz::use_fuzz_image_budget();
    std::string_view in = candela::fuzz::as_view(data, size);
    const bool glb = in.substr(0, 4) == "glTF";
    const std::string path = candela::fuzz::write_scratch(glb ? "fuzz.glb" : "fuzz.gltf", in);
    candela::fuzz::expect_loaded_or_error([&] { candela::io::load_scene(path); });
    return 0;
}
