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
#include "candela/renderer.h"

namespace candela::app {

namespace fs = std::filesystem;

namespace {

extern "C" void on_interrupt(int) { request_cancel(); }

void parse_resolution(const std::string& s, int* w, int* h) {
    int pw = 0, ph = 0;
    char x = 0, extra = 0;
    if (std::sscanf(s.c_str(), "%d%c%d%c", &pw, &x, &ph, &extra) != 3 || (x != 'x' && x != 'X'))
        throw Error("--res \"" + s + "\": expected WIDTHxHEIGHT, e.g. 1280x720");
    if (pw < 1 || ph < 1 || pw > 32768 || ph > 32768)
        throw Error("--res \"" + s + "\": width and height must be in [1, 32768]");
    *w = pw;
    *h = ph;
}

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
    scene::Scene scene = io::load_scene(args.scene);
    RenderOptions opt;
    opt.method = args.method.empty() ? scene.settings.method : args.method;
    std::unique_ptr<Renderer> renderer = make_renderer(opt.method);  // unknown names fail here
    if (!args.resolution.empty()) parse_resolution(args.resolution, &opt.width, &opt.height);
    opt.spp = args.spp;
    if (!args.sampler.empty()) {
        if (args.sampler != "independent" && args.sampler != "sobol")
            throw Error("--sampler \"" + args.sampler + "\": expected independent or sobol");
        scene.settings.path.sampler = args.sampler == "sobol" ? scene::SamplerKind::kSobol
                                                              : scene::SamplerKind::kIndependent;
    }
    if (args.time_limit >= 0) scene.settings.path.time_limit_s = args.time_limit;
    if (args.seed) scene.settings.seed = *args.seed;
    opt.accel = args.accel;
    opt.aov = args.aov;
    opt.progress = Progress::stderr_is_terminal();
    float exposure = args.exposure > 0 ? args.exposure : scene.settings.exposure;
    film::ToneMap tm = film::parse_tonemap(args.tonemap.empty() ? scene.settings.tonemap : args.tonemap);

    fs::path out = args.output;
    if (out.empty()) {
        out = fs::path("out") / (fs::path(args.scene).stem().string() + "-" + opt.method + ".png");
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

    set_thread_count(args.threads);
    clear_cancel();
    auto previous = std::signal(SIGINT, on_interrupt);
    opt.solution = args.solution;
    if (!args.solution.empty() && args.adaptive > 0)
        throw Error("--adaptive: a baked --solution is displayed as it is (bake it with --adaptive)");
    opt.adaptive_levels = args.adaptive;
    opt.adaptive_threshold = args.adaptive_threshold;
    // --iterations 1,2,24,100: one image per count, OUT-iter-N.ext (radiosity's classic sequence).
    std::vector<int> counts;
    for (size_t i = 0; i < args.iterations.size();) {
        size_t j = args.iterations.find(',', i);
        std::string item = args.iterations.substr(i, j == std::string::npos ? j : j - i);
        char* end = nullptr;
        long n = std::strtol(item.c_str(), &end, 10);
        if (item.empty() || *end != 0 || n < 1 || n > (1 << 30))
            throw Error("--iterations \"" + args.iterations + "\": expected counts like 1,2,24,100");
        counts.push_back(static_cast<int>(n));
        i = j == std::string::npos ? args.iterations.size() : j + 1;
    }
    film::Film film;
    if (counts.empty()) {
        film = renderer->render(scene, opt);
        write_atomically(out, film, exposure, tm);
        std::printf("%s\n", out.string().c_str());
    }
    for (int n : counts) {
        if (cancelled()) break;
        opt.iterations = n;
        film = renderer->render(scene, opt);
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
