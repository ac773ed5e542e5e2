#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include <filesystem>

#include "candela/app/commands.h"
#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/io/image.h"
#include "candela/io/load.h"
#include "candela/app/methods.h"
#include "candela/io/radiosity_solution.h"
#include "candela/radiosity/radiosity_renderer.h"

namespace candela::app {

namespace fs = std::filesystem;

namespace {

extern "C" void on_interrupt(int) { request_cancel(); }

// Writes next to the target and renames, so an existing image is replaced only by a complete one.
void write_atomically(const fs::path& out, const film::Film& film, float exposure, film::ToneMap tm) {
    fs::path tmp = out;
    tmp += ".partial" + out.extension().string();
    io::write_image(tmp.string(), film, exposure, tm);
    std::error_code ec;
    fs::rename(tmp, out, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw Error(out.string() + ": cannot write: " + ec.message());
    }
}

}  // namespace

int render_command(const RenderArgs& args) {
    const scene::Scene scene = io::load_scene(args.scene, method_names());
    const std::string method_name = args.method.empty() ? scene.settings.method : args.method;
    std::unique_ptr<render::Method> method = make_method(method_name);  // unknown names fail here

    // The command line's overrides, typed: they go into the settings, never into the scene.
    render::Settings settings;
    if (!args.resolution.empty()) parse_resolution(args.resolution, &settings.width, &settings.height);
    settings.spp = args.spp;
    if (!args.sampler.empty()) settings.sampler = parse_sampler(args.sampler);
    if (args.time_limit >= 0) settings.time_limit_s = args.time_limit;
    if (args.seed) settings.seed = *args.seed;
    if (args.photons > 0) settings.photons = args.photons;
    if (!args.accel.empty()) settings.accel = parse_accel(args.accel);
    settings.aov = parse_aov(args.aov);
    settings.progress = Progress::stderr_is_terminal();
    settings.radiosity.adaptive_levels = args.adaptive;
    settings.radiosity.adaptive_threshold = args.adaptive_threshold;
    const std::vector<int> counts = parse_iterations(args.iterations);
    const float exposure = args.exposure > 0 ? args.exposure : scene.settings.exposure;
    const film::ToneMap tm =
        film::parse_tonemap(args.tonemap.empty() ? scene.settings.tonemap : args.tonemap);

    fs::path out = args.output;
    if (out.empty()) {
        out = fs::path("out") / (fs::path(args.scene).stem().string() + "-" + method_name + ".png");
        fs::create_directories(out.parent_path());
    }
    std::string ext = out.extension().string();
    if (ext != ".png" && ext != ".exr")
        throw Error(out.string() + ": unknown image format \"" + ext + "\" (expected .png or .exr)");
    std::error_code ec;
    if (fs::exists(out, ec) && fs::equivalent(out, args.scene, ec))
        throw Error(out.string() + ": refusing to overwrite the scene file with the image");
    if (!out.parent_path().empty() && !fs::is_directory(out.parent_path()))
        throw Error(out.string() + ": the folder " + out.parent_path().string() + " does not exist");

    if (!args.solution.empty()) {
        if (method_name != "radiosity")
            throw Error("--solution: only the radiosity method displays a baked solution");
        if (args.adaptive > 0)
            throw Error("--adaptive: a baked --solution is displayed as it is (bake it with --adaptive)");
        // The file is read here, in app/, and handed to the method as data.
        method = radiosity::make_radiosity_method(
            std::make_shared<const radiosity::SolutionFile>(radiosity::read_solution(args.solution)));
    }

    set_thread_count(args.threads);
    clear_cancel();
    auto previous = std::signal(SIGINT, on_interrupt);
    const render::View view = render::scene_view(scene, settings);
    const float time_limit = render::resolve(scene, settings).path.time_limit_s;
    // A session with one view (and, for --iterations, one solve per count).
    auto render_once = [&](const render::Settings& s) {
        std::unique_ptr<render::Session> session = method->prepare(scene, s);
        film::Frame frame;
        render::render_frame(*session, view, frame, s.progress, time_limit, method_name);
        return frame.take_image();
    };
    if (counts.empty()) {
        write_atomically(out, render_once(settings), exposure, tm);
        std::printf("%s\n", out.string().c_str());
    }
    for (int n : counts) {
        if (cancelled()) break;
        render::Settings each_settings = settings;
        each_settings.radiosity.iterations = n;
        const film::Film film = render_once(each_settings);
        fs::path each = out.parent_path() /
                        (out.stem().string() + "-iter-" + std::to_string(n) + out.extension().string());
        write_atomically(each, film, exposure, tm);
        std::printf("%s\n", each.string().c_str());
    }
    std::signal(SIGINT, previous);
    if (cancelled()) {
        std::fprintf(stderr, "candela: interrupted; wrote the part rendered so far\n");
        return 130;
    }
    return 0;
}

}  // namespace candela::app
