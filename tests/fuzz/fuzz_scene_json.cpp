// libFuzzer target: the Candela JSON scene reader (io/scene_json.h), from text. The scene's path
// is in an empty scratch folder, so the meshes and textures it names are not found (an error):
// the OBJ, glTF and image readers have targets of their own.
#include <string>

#include "candela/io/scene_json.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = candela::fuzz::scratch_dir() + "/scene.json";
    candela::fuzz::expect_loaded_or_error([&] {
        candela::io::parse_scene_json(std::string(candela::fuzz::as_view(data, size)), path);
    });
    return 0;
}
