// `candela`: render a scene with any method, compare the methods, or describe a scene.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>
#include <string>

#include "candela/app/commands.h"
#include "candela/core/error.h"
#include "candela/app/methods.h"
#include "candela/dist/team.h"

namespace {

void print_warning(const std::string& message) {
    std::fprintf(stderr, "candela: warning: %s\n", message.c_str());
}

std::string method_list() {
    std::string s;
    for (const candela::app::MethodInfo& r : candela::app::methods())
        s += "\n  " + r.name + std::string(10 - std::min<size_t>(9, r.name.size()), ' ') + r.description;
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    candela::set_warning_sink(print_warning);
    // Started by mpirun or srun: this process is one rank of a render (docs/distributed.md).
    std::unique_ptr<candela::dist::ProcessTeam> team;
    try {
        team = candela::dist::join(&argc, &argv);
    } catch (const candela::Error& e) {
        std::fprintf(stderr, "candela: error: %s\n", e.what());
        return 2;
    }
    CLI::App cli{"Candela: every way of solving the lighting problem, on one scene description"};
    cli.require_subcommand(1);
    cli.set_version_flag("--version", "candela 0.1.0");

    candela::app::RenderArgs r;
    CLI::App* render = cli.add_subcommand("render", "Render a scene (.json or a bare .obj) to PNG or EXR");
    render->add_option("scene", r.scene, "Scene file (.json, .pbrt, .xml) or model (.obj, .ply, .gltf, .glb)")->required();
    render->add_option("-m,--method", r.method, "Rendering method:" + method_list());
    render->add_option("-o,--output", r.output, "Output image (.png sRGB, .exr linear)");
    render->add_option("--res", r.resolution, "Resolution WxH, e.g. 1280x720");
    render->add_option("--spp", r.spp, "Samples per pixel")->check(CLI::Range(1, 1 << 20));
    render->add_option("--threads", r.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    render->add_option("--exposure", r.exposure, "Exposure multiplier before tone mapping")
        ->check(CLI::PositiveNumber);
    render->add_option("--tonemap", r.tonemap, "clamp (default, as OpenGL), reinhard, aces, filmic");
    render->add_option("--accel", r.accel,
                       "Ray-traced methods: bvh (default), grid, octree, embree, brute");
    render->add_option("--aov", r.aov,
                       "Ray-traced methods: show normal, depth, primitive, uv or cost instead; "
                       "radiosity: wireframe (the element mesh beside the shaded result)");

    render->add_option("--solution", r.solution,
                       "radiosity: display this baked solution (candela bake) without solving");
    render->add_option("--sampler", r.sampler, "Path tracing: independent or sobol (default)");
    render->add_option("--photons", r.photons,
                       "Photon mapping: photons emitted for the global map (default: the scene's "
                       "render.photon.photons)")
        ->check(CLI::Range(1, 100000000));
    render->add_option("--time-limit", r.time_limit,
                       "Path tracing: stop after the pass of samples that crosses S seconds")
        ->check(CLI::NonNegativeNumber);
    render->add_option("--seed", r.seed,
                       "Ray-traced methods: the random seed (default: the scene's render.seed)");
    render->add_option("--iterations", r.iterations,
                       "radiosity: progressive shots, e.g. 1,2,24,100 writes OUT-iter-N per value");
    render->add_option("--adaptive", r.adaptive,
                       "radiosity: rounds of adaptive element subdivision where radiosity changes fast")
        ->check(CLI::Range(0, 16));
    render->add_option("--adaptive-threshold", r.adaptive_threshold,
                       "radiosity: split where neighbours differ by more than T of the brightest (0.1)")
        ->check(CLI::PositiveNumber);

    render->add_option("--checkpoint", r.checkpoint,
                       "Progressive methods (path, photon): save the render's film here every "
                       "--checkpoint-every minutes and when it stops, for --resume");
    render
        ->add_option("--checkpoint-every", r.checkpoint_every,
                     "Minutes between checkpoints (default 10; 0: after every pass)")
        ->check(CLI::NonNegativeNumber);
    render->add_option("--resume", r.resume,
                       "Continue the render this checkpoint holds (the same scene, method, "
                       "settings and seed); the result equals an uninterrupted render");
    render->add_flag("--lenient", r.lenient,
                     "pbrt and Mitsuba scenes: skip what Candela cannot honour, one warning per kind");
    render->add_flag("--force", r.force, "Replace read-only output files (keeping their mode)");
    render->add_option("--max-memory", r.max_memory,
                       "Refuse a render estimated to need more memory than SIZE, e.g. 4G, 512M "
                       "(default: 75 % of the machine's memory)");

    render->add_option("--orbit", r.orbit,
                       "A turntable: N frames around the camera's look_at (about its up axis) "
                       "from one prepared session, OUT-0000.png, OUT-0001.png, ...")
        ->check(CLI::Range(1, 100000));
    render->add_flag("--rank-times", r.rank_times,
                     "Under mpirun or srun: every rank prints its seconds rendering and in "
                     "MPI calls");
    render->add_option("--camera-path", r.camera_path,
                       "A JSON array of cameras (the scene format's camera syntax; keys left out "
                       "keep the scene camera's): one frame each from one prepared session, "
                       "OUT-0000.png, OUT-0001.png, ...");

    candela::app::ViewArgs v;
    CLI::App* view = cli.add_subcommand(
        "view", "Show a scene in a window: turn it with the mouse, switch methods with 1-8");
    view->add_option("scene", v.scene, "Scene file (.json) or model (.obj, .gltf, .glb)")->required();
    view->add_option("-m,--method", v.method, "The first method shown:" + method_list());
    view->add_option("--res", v.resolution, "Window and image size WxH, e.g. 640x480");
    view->add_option("--spp", v.spp, "Samples per pixel of a still picture (ray-traced methods)")
        ->check(CLI::Range(1, 1 << 20));
    view->add_option("--threads", v.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    view->add_option("--trackball", v.trackball,
                     "bell (default: sphere and hyperbolic sheet) or arcball (sphere and rim)")
        ->check(CLI::IsMember({"bell", "arcball"}));
    std::vector<std::string> shot;
    view->add_option("--screenshot-after", shot,
                     "FRAMES FILE: write what the window shows after FRAMES frames as PNG (the "
                     "panel too when it is open), then exit")
        ->expected(2)
        ->type_name("FRAMES FILE");
    view->add_option("--frames", v.frames, "Exit after N frames")->check(CLI::PositiveNumber);
    view->add_flag("--panel", v.panel, "Start with the panel shown (Tab or F1 toggles it)");
    view->add_option("--benchmark-frames", v.benchmark_frames,
                     "Turn the camera 1 degree every frame for N frames, print the frame times, "
                     "exit")
        ->check(CLI::PositiveNumber);
    view->add_option("--preview-budget", v.preview_budget_ms,
                     "Milliseconds: a moving ray-traced frame that would take longer is rendered "
                     "at reduced resolution (default 50; 0: always full)")
        ->check(CLI::Range(0.0, 1e6));

    candela::app::BakeArgs b;
    CLI::App* bake = cli.add_subcommand("bake", "Solve a scene's radiosity once and write the solution");
    bake->add_option("scene", b.scene, "Scene file (.json) or model (.obj, .gltf, .glb)")->required();
    bake->add_option("-o,--output", b.output, "Solution file (see docs/radiosity.md)");
    bake->add_option("--solver", b.solver, "progressive (default), jacobi, gauss-seidel, hierarchical");
    bake->add_option("--form-factors", b.form_factors, "hemicube (default), raycast, analytic");
    bake->add_option("--patch-size", b.patch_size, "Patch size, world units")->check(CLI::PositiveNumber);
    bake->add_option("--element-size", b.element_size, "Element size, world units")
        ->check(CLI::PositiveNumber);
    bake->add_option("--hemicube", b.hemicube, "Hemicube resolution")->check(CLI::Range(2, 4096));
    bake->add_option("--threshold", b.threshold, "Stop below this unshot fraction of the emitted power")
        ->check(CLI::PositiveNumber);
    bake->add_option("--max-iterations", b.max_iterations, "Shots or sweeps at most")
        ->check(CLI::Range(1, 1 << 30));
    bake->add_option("--adaptive", b.adaptive,
                     "Rounds of adaptive element subdivision where radiosity changes fast")
        ->check(CLI::Range(0, 16));
    bake->add_option("--adaptive-threshold", b.adaptive_threshold,
                     "Adaptive: split where neighbours differ by more than T of the brightest (0.1)")
        ->check(CLI::PositiveNumber);
    bake->add_option("--min-element-size", b.min_element_size,
                     "Adaptive: split no element into pieces shorter than this, world units")
        ->check(CLI::PositiveNumber);
    bake->add_option("--threads", b.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    bake->add_option("--lightmap", b.lightmap,
                     "Also write a light map into this folder: lightmap.exr, lightmap.png, scene.gltf + .bin "
                     "(from the radiosity solution, or from the path tracer with --lightmap-source path)");
    CLI::Option* tpu = bake->add_option("--texels-per-unit", b.texels_per_unit,
                                        "Light-map density, texels per world unit")
                           ->check(CLI::PositiveNumber);
    bake->add_option("--lightmap-size", b.lightmap_size, "Light-map atlas side in texels (default 1024)")
        ->check(CLI::Range(16, 16384))
        ->excludes(tpu);
    bake->add_option("--lightmap-source", b.lightmap_source,
                     "What the light map stores: radiosity (default; the solve's display field) or "
                     "path (the path tracer's estimate per texel, no radiosity solve)")
        ->check(CLI::IsMember({"radiosity", "path"}));
    bake->add_option("--lightmap-spp", b.lightmap_spp,
                     "--lightmap-source path: path samples per texel (default 64)")
        ->check(CLI::Range(1, 1 << 20));

    bake->add_flag("--force", b.force, "Replace read-only output files (keeping their mode)");
    bake->add_option("--max-memory", b.max_memory,
                     "Refuse a solve estimated to need more (e.g. 4G; default 75 % of memory)");

    candela::app::CompareArgs c;
    CLI::App* compare = cli.add_subcommand(
        "compare", "Render a scene by several methods onto one sheet, with errors against a reference");
    compare->add_option("scene", c.scene, "Scene file (.json) or model (.obj, .gltf, .glb)")->required();
    compare->add_option("--methods", c.methods,
                        std::string("Comma-separated methods (default: ") +
                            candela::app::kCompareDefaultMethods + "; photon on request)");
    CLI::Option* ref = compare->add_option(
        "--reference", c.reference, "Reference image: a linear EXR (default: the path tracer)");
    compare->add_option("--reference-spp", c.reference_spp,
                        "The path-traced reference's samples per pixel (default " +
                            std::to_string(candela::app::kCompareReferenceSpp) + ")")
        ->check(CLI::Range(1, 1 << 20))
        ->excludes(ref);
    compare->add_option("--res", c.resolution, "Resolution WxH of every image, e.g. 160x120");
    compare->add_option("--spp", c.spp, "Samples per pixel of every method")->check(CLI::Range(1, 1 << 20));
    compare->add_option("--seed", c.seed, "Random seed of the methods (the reference uses seed + 1)");
    compare->add_option("-o,--output", c.output, "The sheet (.png)")->required();
    compare->add_option("--report", c.report, "Write the figures as JSON");
    compare->add_option("--images", c.images,
                        "Write every render (EXR, PNG) and error map (-flip.png) into this folder");
    compare->add_flag("--force", c.force, "Replace read-only output files (keeping their mode)");
    compare->add_option("--font", c.font, "TrueType font for the sheet (default: DejaVu Sans)");
    compare->add_option("--threads", c.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    compare->add_option("--exposure", c.exposure, "Exposure multiplier before tone mapping")
        ->check(CLI::PositiveNumber);
    compare->add_option("--tonemap", c.tonemap, "clamp (default, as OpenGL), reinhard, aces, filmic");

    std::string info_scene;
    CLI::App* info = cli.add_subcommand("info", "Describe a scene: counts, bounds, lights, materials");
    info->add_option("scene", info_scene, "Scene file (.json) or model (.obj, .gltf, .glb)")->required();

    candela::app::ConvertArgs cv;
    CLI::App* convert = cli.add_subcommand(
        "convert", "Write a scene (.json, .pbrt, .xml, .obj, .ply, .gltf, .glb) as Candela JSON");
    convert->add_option("scene", cv.scene, "Scene file or model")->required();
    convert->add_option("-o,--output", cv.output,
                        "The JSON scene to write; meshes go to STEM.meshes/ beside it")
        ->required();
    convert->add_flag("--force", cv.force, "Replace read-only output files (keeping their mode)");
    convert->add_flag("--lenient", cv.lenient,
                      "pbrt and Mitsuba scenes: skip what Candela cannot honour, one warning per kind");

    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = cli.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        if (render->parsed()) return candela::app::render_command(r, team.get());
        if (team && team->size() > 1)  // every rank would do the same work and write the same file
            throw candela::Error("only `candela render` runs across MPI ranks; run `candela " +
                                 cli.get_subcommands().front()->get_name() +
                                 "` as one process");
        if (view->parsed()) {
            if (!shot.empty()) {
                char* end = nullptr;
                const long n = std::strtol(shot[0].c_str(), &end, 10);
                if (end == shot[0].c_str() || *end || n < 1 || n > (1L << 30))
                    throw candela::Error("--screenshot-after: FRAMES must be a whole number >= 1, "
                                         "not \"" + shot[0] + "\"");
                v.screenshot_frames = int(n);
                v.screenshot_file = shot[1];
            }
            return candela::app::view_command(v);
        }
        if (info->parsed()) return candela::app::info_command(info_scene);
        if (convert->parsed()) return candela::app::convert_command(cv);
        if (bake->parsed()) return candela::app::bake_command(b);
        if (compare->parsed()) return candela::app::compare_command(c);
    } catch (const std::exception& e) {
        // One rank's error ends the job: the others may be waiting for it in a collective call.
        if (team && team->size() > 1) {
            std::fprintf(stderr, "candela: error: rank %d of %d: %s\n", team->rank(), team->size(),
                         e.what());
            std::fflush(stderr);
            team->abort(2);
        }
        std::fprintf(stderr, "candela: error: %s\n", e.what());
        return 2;
    }
    return 0;
}
