// libFuzzer target: PLY meshes through io::parse_ply (ply.h: the header, ASCII and both binary
// byte orders, every scalar type, lists) and scene::repair_mesh, as add_ply_mesh runs it.
#include "candela/io/ply.h"
#include "candela/scene/mesh_ops.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    candela::fuzz::expect_loaded_or_error([&] {
        candela::scene::Mesh m = candela::io::parse_ply(candela::fuzz::as_view(data, size), "fuzz.ply");
        candela::scene::repair_mesh(m);
    });
    return 0;
}
