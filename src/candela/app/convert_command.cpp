// `candela convert SCENE -o out.json`: any scene Candela reads, written as Candela JSON
// (io::scene_to_json) with its meshes as PLY files beside it; every file written atomically.
#include <cstdio>
#include <filesystem>

#include "candela/app/commands.h"
#include "candela/app/methods.h"
#include "candela/app/output_file.h"
#include "candela/core/error.h"
#include "candela/io/load.h"
#include "candela/io/scene_json.h"

namespace candela::app {

namespace fs = std::filesystem;

int convert_command(const ConvertArgs& args) {
    const fs::path out(args.output);
    if (out.extension() != ".json")
        throw Error("convert: the output must be a .json file, not \"" + args.output + "\"");
    std::error_code ec;
    if (fs::exists(args.scene, ec) && fs::exists(out, ec) && fs::equivalent(args.scene, out, ec))
        throw Error("convert: the output \"" + args.output + "\" is the scene file itself");
    const scene::Scene scene = io::load_scene(args.scene, method_names(), {args.lenient});
    const io::JsonExport e = io::scene_to_json(scene, args.output);
    // Checked before anything is written, so that a refused file leaves the others untouched.
    prepare_output(out, args.force, "scene");
    for (const auto& [name, bytes] : e.files) prepare_output(out.parent_path() / name, args.force, "mesh");
    for (const auto& [name, bytes] : e.files)
        write_atomically(out.parent_path() / name,
                         [&](const std::string& tmp) { write_bytes(tmp, bytes); });
    const std::vector<uint8_t> text(e.json.begin(), e.json.end());
    write_atomically(out, [&](const std::string& tmp) { write_bytes(tmp, text); });
    std::printf("%s\n", args.output.c_str());
    return 0;
}

}  // namespace candela::app
