// `candela bake SCENE -o FILE`: solve the scene's radiosity once and write the view-independent
// solution (io/radiosity_solution.h, docs/radiosity.md) for `candela render -m radiosity
// --solution FILE` to display from any camera. With `--lightmap DIR` it also bakes the solution
// into a light map and a glTF of the scene that uses it (radiosity/lightmap.h,
// io/lightmap_files.h); the .rad file is then written only when -o names it. With
// `--lightmap-source path` the light map comes from the path tracer instead
// (radiosity::bake_lightmap_path, `--lightmap-spp N` samples per texel) and nothing is solved.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "candela/app/commands.h"
#include "candela/app/memory_budget.h"
#include "candela/app/methods.h"
#include "candela/app/output_file.h"
#include "candela/app/stop_signals.h"
#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/io/lightmap_files.h"
#include "candela/io/load.h"
#include "candela/io/radiosity_solution.h"
#include "candela/radiosity/lightmap.h"
#include "candela/radiosity/memory.h"
#include "candela/radiosity/radiosity_renderer.h"

namespace candela::app {

namespace fs = std::filesystem;

int bake_command(const BakeArgs& args) {
    scene::Scene scene = io::load_scene(args.scene, method_names());
    radiosity::BakeOptions o;
    if (!args.solver.empty()) o.solve.solver = radiosity::parse_solver(args.solver);
    if (!args.form_factors.empty())
        o.solve.form_factors.method = radiosity::parse_form_factor_method(args.form_factors);
    o.mesh.patch_size = args.patch_size;
    o.mesh.element_size = args.element_size;
    o.mesh.adaptive_levels = args.adaptive;
    if (args.adaptive_threshold > 0) o.mesh.adaptive_threshold = args.adaptive_threshold;
    o.mesh.min_element_size = args.min_element_size;
    if (args.hemicube > 0) o.solve.form_factors.hemicube_resolution = args.hemicube;
    if (args.threshold > 0) o.solve.threshold = args.threshold;
    o.solve.max_iterations = args.max_iterations;
    o.solve.progress = Progress::stderr_is_terminal();

    const bool from_path = args.lightmap_source == "path";
    if (!args.lightmap_source.empty() && args.lightmap.empty())
        throw Error("--lightmap-source needs --lightmap DIR");
    if (args.lightmap_spp > 0 && !from_path)
        throw Error("--lightmap-spp applies to --lightmap-source path");
    if (from_path && !args.output.empty())
        throw Error("--lightmap-source path solves no radiosity, so there is no solution for -o");
    const bool want_rad = !from_path && (!args.output.empty() || args.lightmap.empty());
    if (!args.lightmap.empty()) {
        std::error_code ec;
        for (const char* name : {"lightmap.exr", "lightmap.png", "scene.gltf", "scene.bin"}) {
            fs::path f = fs::path(args.lightmap) / name;
            if (fs::exists(f, ec) && fs::equivalent(f, args.scene, ec))
                throw Error(f.string() + ": refusing to overwrite the scene file with the light map");
        }
        // The folder is made as needed (prepare_output makes the parents of a file in it).
        if (fs::exists(args.lightmap, ec) && !fs::is_directory(args.lightmap, ec))
            throw Error(args.lightmap +
                        ": not a folder (--lightmap names the folder to write into)");
        for (const char* name : {"lightmap.exr", "lightmap.png", "scene.gltf", "scene.bin"})
            prepare_output(fs::path(args.lightmap) / name, args.force, "light map");
    }
    fs::path out = args.output;
    if (out.empty() && want_rad)
        out = fs::path("out") / (fs::path(args.scene).stem().string() + ".rad");
    std::error_code ec;
    if (fs::exists(out, ec) && fs::equivalent(out, args.scene, ec))
        throw Error(out.string() + ": refusing to overwrite the scene file with the solution");
    if (want_rad) prepare_output(out, args.force, "solution");

    set_thread_count(args.threads);
    if (!from_path) {  // the mesh and form factors, estimated before meshing (radiosity/memory.h)
        const radiosity::MemoryNeed need = radiosity::estimate_memory(scene, o);
        render::MemoryEstimate e;
        e.scene_bytes = need.total();
        e.scene_detail = "radiosity: " + need.describe();
        check_memory_budget(
            e, args.max_memory.empty() ? std::nullopt : std::optional(parse_size(args.max_memory)),
            args.scene);
    }
    const StopSignals stop;
    radiosity::LightmapOptions lo;
    lo.texels_per_unit = args.texels_per_unit;
    if (args.lightmap_size > 0) lo.size = args.lightmap_size;
    radiosity::Lightmap map;
    if (from_path) {
        radiosity::PathLightmapOptions po;
        if (args.lightmap_spp > 0) po.spp = args.lightmap_spp;
        po.progress = Progress::stderr_is_terminal();
        const auto start = std::chrono::steady_clock::now();
        map = radiosity::bake_lightmap_path(scene, lo, po);
        if (cancelled()) {
            std::fprintf(stderr, "candela: stopped by %s; no light map written\n", stop.name());
            return stop.exit_status();
        }
        std::fprintf(stderr, "candela: light map path traced, %d samples per texel, %.2f s\n",
                     po.spp,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    } else {
        radiosity::BakeResult r = radiosity::bake(scene, o);
        if (cancelled()) {
            std::fprintf(stderr, "candela: stopped by %s; no solution written\n", stop.name());
            return stop.exit_status();
        }
        std::fprintf(stderr,
                     "candela: %d patches, %d elements, %d iterations, residual %.2g; form factors "
                     "%.2f s, solve %.2f s\n",
                     r.patches, r.elements, r.iterations, r.residual, r.form_factor_seconds,
                     r.solve_seconds);
        if (!r.adaptive_split.empty()) {
            std::string rounds;
            for (int n : r.adaptive_split) {
                if (!rounds.empty()) rounds += ", ";
                rounds += std::to_string(n);
            }
            std::fprintf(stderr, "candela: adaptive subdivision split %s elements in %zu rounds\n",
                         rounds.c_str(), r.adaptive_split.size());
        }
        if (want_rad)
            write_atomically(
                out, [&](const std::string& tmp) { radiosity::write_solution(tmp, r.file); });
        if (!args.lightmap.empty()) map = radiosity::bake_lightmap(scene, r.file.display, lo);
    }
    if (!args.lightmap.empty()) {
        io::write_lightmap(args.lightmap, map, write_atomically);
        std::fprintf(stderr,
                     "candela: light map %d×%d, %zu charts, %.4g texels per unit, %d texels "
                     "covered%s\n",
                     map.width(), map.height(), map.charts.size(), map.texels_per_unit,
                     map.covered,
                     map.unmatched ? (", " + std::to_string(map.unmatched) +
                                      " without a display triangle").c_str()
                                   : "");
    }
    if (want_rad) std::printf("%s\n", out.string().c_str());
    if (!args.lightmap.empty()) std::printf("%s\n", (fs::path(args.lightmap) / "scene.gltf").string().c_str());
    return 0;
}

}  // namespace candela::app
