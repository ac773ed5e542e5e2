// libFuzzer target: Mitsuba 3 XML through io::load_scene (mitsuba.h: pugixml, defaults, includes,
// refs, every plugin). The input is the scene, optionally followed by kIncludeSeparator and a
// second file written as inc.xml beside fuzz.xml, which the scene may <include>; a scratch OBJ
// and PLY (m.obj, m.ply) are there for shapes to name.
#include <string_view>

#include "candela/io/load.h"
#include "fuzz_support.h"

namespace {
constexpr std::string_view kIncludeSeparator = "\n<!--candela-fuzz-include-->\n";
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const bool meshes = [] {
        candela::fuzz::write_scratch("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        candela::fuzz::write_scratch(
            "m.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
        return true;
    }();
    (void)meshes;
    std::string_view in = candela::fuzz::as_view(data, size);
    std::string_view scene = in, inc;
    if (size_t at = in.find(kIncludeSeparator); at != std::string_view::npos) {
        scene = in.substr(0, at);
        inc = in.substr(at + kIncludeSeparator.size());
    }
    candela::fuzz::write_scratch("inc.xml", inc);
    const std::string path = candela::fuzz::write_scratch("fuzz.xml", scene);
    candela::fuzz::expect_loaded_or_error([&] { candela::io::load_scene(path); });
    return 0;
}
