// libFuzzer target: pbrt-v4 scenes through io::load_pbrt (pbrt.h: the tokenizer, parameter lists,
// every directive, shapes, materials, textures, lights). The input is the scene, optionally
// followed by kPlySeparator and a PLY file, written as fuzz.ply beside fuzz.pbrt: the seeds'
// plymesh shapes name "fuzz.ply" (tests/fuzz/seeds/pbrt). `Include "fuzz.pbrt"` includes itself,
// which the loader's depth limit stops.
#include <string_view>

#include "candela/io/pbrt.h"
#include "candela/scene/loop_subdiv.h"
#include "fuzz_support.h"

namespace {
constexpr std::string_view kPlySeparator = "\n#candela-fuzz-ply\n";
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // 2^18 triangles of loopsubdiv per shape: more is legitimate work, too slow under ASan (F13).
    candela::scene::set_max_loop_triangles(size_t(1) << 18);
    std::string_view in = candela::fuzz::as_view(data, size);
    std::string_view scene = in, ply;
    if (size_t at = in.find(kPlySeparator); at != std::string_view::npos) {
        scene = in.substr(0, at);
        ply = in.substr(at + kPlySeparator.size());
    }
    candela::fuzz::write_scratch("fuzz.ply", ply);
    const std::string path = candela::fuzz::write_scratch("fuzz.pbrt", scene);
    candela::fuzz::expect_loaded_or_error([&] { candela::io::load_pbrt(path); });
    return 0;
}
