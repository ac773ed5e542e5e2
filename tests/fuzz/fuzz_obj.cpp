// libFuzzer target: Wavefront OBJ + MTL through io::load_scene (obj.h: read, validate, repair,
// add the materials, frame a camera, light the model). The input is the OBJ, optionally followed
// by kMtlSeparator and the MTL, which is written as fuzz.mtl beside fuzz.obj: the seeds say
// `mtllib fuzz.mtl` (tests/fuzz/seed-corpus.sh).
#include <string_view>

#include "candela/io/load.h"
#include "fuzz_support.h"

namespace {
constexpr std::string_view kMtlSeparator = "\n#candela-fuzz-mtl\n";
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string_view in = candela::fuzz::as_view(data, size);
    std::string_view obj = in, mtl;
    if (size_t at = in.find(kMtlSeparator); at != std::string_view::npos) {
        obj = in.substr(0, at);
        mtl = in.substr(at + kMtlSeparator.size());
    }
    candela::fuzz::write_scratch("fuzz.mtl", mtl);
    const std::string path = candela::fuzz::write_scratch("fuzz.obj", obj);
    candela::fuzz::expect_loaded_or_error([&] { candela::io::load_scene(path); });
    return 0;
}
