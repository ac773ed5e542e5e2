#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <vector>

#include "candela/app/commands.h"
#include "candela/app/memory_budget.h"
#include "candela/app/methods.h"
#include "candela/app/output_file.h"
#include "candela/app/stop_signals.h"
#include "candela/app/trackball.h"
#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/dist/frame.h"
#include "candela/dist/frames.h"
#include "candela/io/image.h"
#include "candela/io/load.h"
#include "candela/io/radiosity_solution.h"
#include "candela/io/scene_json.h"
#include "candela/radiosity/radiosity_renderer.h"
#include "candela/render/checkpoint.h"
#include "candela/render/memory.h"

namespace candela::app {

namespace fs = std::filesystem;

namespace {

void write_image_atomically(const fs::path& out, const film::Film& film, float exposure,
                            film::ToneMap tm) {
    write_atomically(out,
                     [&](const std::string& tmp) { io::write_image(tmp, film, exposure, tm); });
}

void write_checkpoint(const fs::path& path, const std::string& identity, const film::Frame& frame) {
    const std::vector<uint8_t> bytes = render::encode_checkpoint(identity, frame);
    write_atomically(path, [&](const std::string& tmp) { write_bytes(tmp, bytes); });
}

// Whether a frame over MPI ranks splits its tiles: not for an AOV picture, which some methods
// normalise over the whole image (cost, depth-tree).
bool split_tiles(const render::Settings& settings) { return settings.aov == render::Aov::kNone; }

// The radius of the path tracer's (and photon mapping's) reconstruction filter, in pixels: a
// filter wider than a pixel changes how the tiles are shared out (dist/frame.h).
float pixel_filter_radius(const scene::Scene& scene, const render::Settings& settings) {
    const float r = render::resolve(scene, settings).path.filter_radius;
    return r > 0 ? r : 0.5f;
}

// --rank-times: what this rank spent, on stderr (one line per rank, in no particular order).
// `prepare_s`: the seconds of the method's prepare (which, for photon mapping and radiosity,
// includes their exchanges of photons and form factors).
void report_rank_times(const RenderArgs& args, const render::Team& team, double prepare_s,
                       const dist::FrameTimes& times) {
    if (!args.rank_times) return;
    std::fprintf(stderr,
                 "candela: rank %d of %d: prepare %.3f s, rendering %.3f s (%.3f s CPU), in MPI "
                 "%.3f s (agreeing after passes %.3f s, gathering %.3f s)\n",
                 team.rank(), team.size(), prepare_s, times.render_s, times.render_cpu_s,
                 times.agree_s + times.gather_s, times.agree_s, times.gather_s);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int render_command(const RenderArgs& args, render::Team* team) {
    // Under MPI only rank 0 draws, writes and reports; every rank renders its share.
    const bool root = !team || team->rank() == 0;
    const scene::Scene scene = io::load_scene(args.scene, method_names(), {args.lenient});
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
    settings.progress = root && Progress::stderr_is_terminal();
    settings.team = team;
    settings.radiosity.adaptive_levels = args.adaptive;
    settings.radiosity.adaptive_threshold = args.adaptive_threshold;
    const std::vector<int> counts = parse_iterations(args.iterations);
    const float exposure = args.exposure > 0 ? args.exposure : scene.settings.exposure;
    const film::ToneMap tm =
        film::parse_tonemap(args.tonemap.empty() ? scene.settings.tonemap : args.tonemap);
    const std::optional<uint64_t> max_memory =
        args.max_memory.empty() ? std::nullopt : std::optional(parse_size(args.max_memory));

    fs::path out = args.output;
    if (out.empty())
        out = fs::path("out") / (fs::path(args.scene).stem().string() + "-" + method_name + ".png");
    if (fs::is_directory(out))
        throw Error(out.string() + ": is a folder; -o names the image file (e.g. " +
                    (out / "image.png").string() + ")");
    std::string ext = out.extension().string();
    if (ext != ".png" && ext != ".exr")
        throw Error(out.string() + ": unknown image format \"" + ext + "\" (expected .png or .exr)");
    std::error_code ec;
    if (fs::exists(out, ec) && fs::equivalent(out, args.scene, ec))
        throw Error(out.string() + ": refusing to overwrite the scene file with the image");

    // Checkpoints: progressive methods only, one view.
    const render::Footprint footprint = method_footprint(method_name);
    const bool checkpointing = !args.checkpoint.empty() || !args.resume.empty();
    if (checkpointing && team)
        throw Error(std::string(args.resume.empty() ? "--checkpoint" : "--resume") +
                    ": not in a render spread over MPI ranks (docs/distributed.md)");
    if (checkpointing) {
        const char* option = args.resume.empty() ? "--checkpoint" : "--resume";
        if (footprint.frame != render::Footprint::Frame::kProgressive ||
            settings.aov != render::Aov::kNone)
            throw Error(std::string(option) + ": only the progressive methods (path, photon) " +
                        "continue a render; -m " + method_name +
                        (settings.aov != render::Aov::kNone ? " --aov " + args.aov : "") +
                        " renders in one pass");
        if (!counts.empty()) throw Error(std::string(option) + ": not with --iterations");
    }
    const fs::path checkpoint = args.checkpoint;
    if (!checkpoint.empty()) {
        if (fs::exists(checkpoint, ec) && fs::equivalent(checkpoint, args.scene, ec))
            throw Error(checkpoint.string() +
                        ": refusing to overwrite the scene with a checkpoint");
        if (checkpoint == out) throw Error(checkpoint.string() + ": the checkpoint is the image");
        prepare_output(checkpoint, args.force, "checkpoint");
    }
    if (root) prepare_output(out, args.force, "image");

    if (!args.solution.empty()) {
        if (method_name != "radiosity")
            throw Error("--solution: only the radiosity method displays a baked solution");
        if (args.adaptive > 0)
            throw Error("--adaptive: a baked --solution is displayed as it is (bake it with --adaptive)");
        // The file is read here, in app/, and handed to the method as data.
        method = radiosity::make_radiosity_method(
            std::make_shared<const radiosity::SolutionFile>(radiosity::read_solution(args.solution)));
    }

    const render::View view = render::scene_view(scene, settings);
    // Before anything large is allocated: the frame and the acceleration structure must fit.
    check_memory_budget(
        render::estimate_memory(scene, settings, view, footprint, ext == ".exr"), max_memory,
        args.scene + " by " + method_name + " at " + std::to_string(view.width) + "x" +
            std::to_string(view.height) + ", " + std::to_string(view.spp) + " spp");

    // The identity a checkpoint carries: the scene's data, the method and the settings.
    std::string identity;
    film::Frame frame;
    if (checkpointing) {
        const std::vector<uint8_t> scene_bytes = read_bytes(args.scene);
        identity = render::render_identity(
            method_name, scene, settings,
            render::scene_digest(scene, std::string(scene_bytes.begin(), scene_bytes.end())));
    }
    if (!args.resume.empty()) {
        render::Checkpoint c = render::decode_checkpoint(read_bytes(args.resume), args.resume);
        render::check_identity(c.identity, identity, args.resume);
        frame = std::move(c.frame);
    }

    set_thread_count(args.threads);
    const StopSignals stop;
    const float time_limit = render::resolve(scene, settings).path.time_limit_s;
    if (args.orbit > 0 || !args.camera_path.empty()) {
        // A turntable or a camera path: one prepared session, one view per frame, each
        // rendered as a one-shot render of its camera would be (the session contract makes them
        // the same bits).
        const char* what = args.orbit > 0 ? "--orbit" : "--camera-path";
        if (checkpointing || !counts.empty())
            throw Error(std::string(what) + ": not with --checkpoint, --resume or --iterations");
        if (args.orbit > 0 && !args.camera_path.empty())
            throw Error("--orbit and --camera-path: one or the other");
        std::vector<scene::Camera> cameras;
        if (args.orbit > 0)
            for (int i = 0; i < args.orbit; ++i)
                cameras.push_back(orbit_camera(view.camera, i, args.orbit));
        else
            cameras = io::read_camera_path_json(args.camera_path, scene.camera);
        const int n = static_cast<int>(cameras.size());
        std::unique_ptr<render::Session> session = method->prepare(scene, settings);
        auto render_one = [&](int i) {
            render::View each = view;
            each.camera = cameras[size_t(i)];
            render::render_frame(*session, each, frame, settings.progress, time_limit,
                                 method_name + " " + std::to_string(i + 1) + "/" +
                                     std::to_string(n));
            return frame.take_image();
        };
        auto write_one = [&](int i, film::Film image) {
            char suffix[32];
            std::snprintf(suffix, sizeof suffix, "-%04d", i);
            const fs::path each_out = out.parent_path() /
                                      (out.stem().string() + suffix + out.extension().string());
            prepare_output(each_out, args.force, "image");
            write_image_atomically(each_out, image, exposure, tm);
            std::printf("%s\n", each_out.string().c_str());
        };
        if (team) {
            // Whole frames to ranks (dist/frames.h); rank 0 writes them in order.
            const double waiting = dist::render_frames(*team, n, render_one, write_one);
            if (args.rank_times)
                std::fprintf(stderr, "candela: rank %d of %d: %.3f s waiting for frames\n",
                             team->rank(), team->size(), waiting);
            return stop.exit_status();
        }
        for (int i = 0; i < n && !cancelled(); ++i) write_one(i, render_one(i));
        return stop.exit_status();
    }
    if (counts.empty()) {
        const auto t_prepare = std::chrono::steady_clock::now();
        std::unique_ptr<render::Session> session = method->prepare(scene, settings);
        const double prepare_s = seconds_since(t_prepare);
        render::FrameLoop loop;
        loop.progress = settings.progress;
        loop.time_limit_s = time_limit;
        loop.label = method_name;
        loop.resume = !args.resume.empty();
        auto last_save = std::chrono::steady_clock::now();
        if (!checkpoint.empty())
            loop.after_pass = [&](const film::Frame& f) {
                const auto now = std::chrono::steady_clock::now();
                if (std::chrono::duration<double>(now - last_save).count() <
                    args.checkpoint_every * 60.0)
                    return;
                write_checkpoint(checkpoint, identity, f);
                last_save = now;
            };
        if (team) {
            const dist::FrameTimes times =
                dist::render_frame(*team, *session, view, frame, loop, split_tiles(settings),
                                   pixel_filter_radius(scene, settings));
            report_rank_times(args, *team, prepare_s, times);
        } else {
            render::render_frame(*session, view, frame, loop);
        }
        if (!root) return stop.exit_status();
        // The checkpoint of where the render stopped (or ended), then the image.
        const int samples = frame.samples;
        if (!checkpoint.empty()) write_checkpoint(checkpoint, identity, frame);
        write_image_atomically(out, frame.take_image(), exposure, tm);
        std::printf("%s\n", out.string().c_str());
        if (stop.received()) {
            std::fprintf(
                stderr, "candela: stopped by %s after %d of %d samples per pixel; wrote %s%s\n",
                stop.name(), samples, std::max(1, view.spp), out.string().c_str(),
                checkpoint.empty() ? ""
                                   : ("; continue with --resume " + checkpoint.string()).c_str());
        }
        return stop.exit_status();
    }
    // Radiosity's --iterations: one solve and one image per count.
    for (int n : counts) {
        if (team ? dist::cancelled_anywhere(*team) : cancelled()) break;
        render::Settings each_settings = settings;
        each_settings.radiosity.iterations = n;
        const auto t_prepare = std::chrono::steady_clock::now();
        std::unique_ptr<render::Session> session = method->prepare(scene, each_settings);
        const double prepare_s = seconds_since(t_prepare);
        if (team) {
            render::FrameLoop loop;
            loop.progress = settings.progress;
            loop.time_limit_s = time_limit;
            loop.label = method_name;
            report_rank_times(args, *team, prepare_s,
                              dist::render_frame(*team, *session, view, frame, loop,
                                                 split_tiles(settings),
                                                 pixel_filter_radius(scene, settings)));
            if (!root) continue;
        } else {
            render::render_frame(*session, view, frame, settings.progress, time_limit, method_name);
        }
        fs::path each = out.parent_path() /
                        (out.stem().string() + "-iter-" + std::to_string(n) + out.extension().string());
        write_image_atomically(each, frame.take_image(), exposure, tm);
        std::printf("%s\n", each.string().c_str());
    }
    if (stop.received() && root)
        std::fprintf(stderr, "candela: stopped by %s; wrote the images finished so far\n",
                     stop.name());
    return stop.exit_status();
}

}  // namespace candela::app
