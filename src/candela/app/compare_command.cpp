// `candela compare`: one scene by several methods side by side, each against one reference, on
// one sheet (app/sheet.h) and in a JSON report. docs/compare.md describes every figure.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "candela/app/commands.h"
#include "candela/app/methods.h"
#include "candela/app/output_file.h"
#include "candela/app/sheet.h"
#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/film/flip.h"
#include "candela/film/metrics.h"
#include "candela/io/image.h"
#include "candela/io/load.h"

#ifndef CANDELA_FONT_DIR
#define CANDELA_FONT_DIR "/usr/share/fonts/truetype/dejavu"
#endif

namespace candela::app {

namespace fs = std::filesystem;

const char* const kCompareDefaultMethods = "flat,gouraud,phong,raycast,whitted,radiosity,path";

namespace {

std::vector<std::string> split_methods(const std::string& list) {
    std::vector<std::string> out;
    std::set<std::string> seen;
    size_t i = 0;
    while (i <= list.size()) {
        const size_t j = std::min(list.find(',', i), list.size());
        std::string name = list.substr(i, j - i);
        name.erase(0, name.find_first_not_of(" \t"));
        name.erase(name.find_last_not_of(" \t") + 1);
        if (name.empty())
            throw Error("--methods \"" + list +
                        "\": expected names separated by commas, e.g. "
                        "flat,phong,path");
        if (!seen.insert(name).second)
            throw Error("--methods \"" + list + "\": \"" + name + "\" is listed twice");
        make_method(name);  // unknown names fail here, before anything is rendered
        out.push_back(name);
        i = j + 1;
    }
    return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// prepare + every pass of one frame, timed together.
film::Film render_timed(const std::string& name, const scene::Scene& scene,
                        const render::Settings& settings, double* seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<render::Session> session = make_method(name)->prepare(scene, settings);
    film::Frame frame;
    const render::View view = render::scene_view(scene, settings);
    render::render_frame(*session, view, frame, false,
                         render::resolve(scene, settings).path.time_limit_s, name);
    film::Film film = frame.take_image();
    *seconds = seconds_since(t0);
    return film;
}

film::Film read_reference_exr(const std::string& path) {
    int w = 0, h = 0;
    const auto channels = io::read_exr_channels(path, &w, &h);
    for (const char* c : {"R", "G", "B"})
        if (!channels.count(c))
            throw Error(path + ": the reference EXR has no \"" + c +
                        "\" channel (expected R, G, B)");
    film::Film film(w, h);
    const auto &r = channels.at("R"), &g = channels.at("G"), &b = channels.at("B");
    for (size_t i = 0; i < film.rgb.size(); ++i) film.rgb[i] = Vec3f(r[i], g[i], b[i]);
    return film;
}

std::vector<uint8_t> magma8(const std::vector<float>& error) {
    std::vector<uint8_t> out(error.size() * 3);
    for (size_t i = 0; i < error.size(); ++i) {
        const Vec3f c = film::magma(error[i]);
        for (int k = 0; k < 3; ++k) out[3 * i + k] = uint8_t(std::lround(c[k] * 255));
    }
    return out;
}

std::string format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

std::string format_time(double s) {
    return s < 0.1  ? format("%.0f ms", s * 1000)
           : s < 10 ? format("%.2f s", s)
                    : format("%.1f s", s);
}

// "+0.012" with a true minus sign for negative values.
std::string signed3(double v) {
    const std::string s = format("%+.3f", v);
    return s[0] == '-' ? "\u2212" + s.substr(1) : s;
}

// Its folder made as needed; a folder, a file that is not a regular one, or (unless --force) a
// read-only file refused (app/output_file.h).
void check_output_folder(const fs::path& p, const char* option, bool force) {
    try {
        prepare_output(p, force, std::string(option) + " file");
    } catch (const Error& e) {
        throw Error(std::string(option) + " " + e.what());
    }
}

struct Result {
    std::string name;
    double time_s = 0;
    film::Film film;
    std::vector<uint8_t> srgb8;
    film::FlipMaps flip;
    std::array<double, 3> mean_diff{};
    double rel_mse = 0;
};

}  // namespace

int compare_command(const CompareArgs& args) {
    const fs::path out = args.output;
    if (out.extension() != ".png")
        throw Error("-o " + out.string() + ": the sheet is a .png image");
    check_output_folder(out, "-o", args.force);
    if (!args.report.empty()) check_output_folder(args.report, "--report", args.force);
    if (!args.reference.empty() && args.reference_spp > 0)
        throw Error("--reference and --reference-spp: give one (an EXR, or the path tracer's spp)");
    const std::vector<std::string> names =
        split_methods(args.methods.empty() ? kCompareDefaultMethods : args.methods);
    // --images: every file it will hold, checked before any render.
    std::vector<fs::path> image_files;
    if (!args.images.empty()) {
        const fs::path dir = args.images;
        for (const char* f : {"reference.exr", "reference.png"}) image_files.push_back(dir / f);
        for (const std::string& n : names)
            for (const char* suffix : {".exr", ".png", "-flip.png"})
                image_files.push_back(dir / (n + suffix));
        for (const fs::path& f : image_files) check_output_folder(f, "--images", args.force);
    }

    render::Settings settings;
    if (!args.resolution.empty())
        parse_resolution(args.resolution, &settings.width, &settings.height);
    settings.spp = args.spp;
    if (args.seed) settings.seed = *args.seed;

    // The fonts first: a missing one is an error before minutes of rendering.
    const std::string font_dir = CANDELA_FONT_DIR;
    const Font regular = Font::load(args.font.empty() ? font_dir + "/DejaVuSans.ttf" : args.font);
    const Font bold = Font::load(args.font.empty() ? font_dir + "/DejaVuSans-Bold.ttf" : args.font);

    const scene::Scene scene = io::load_scene(args.scene, method_names());
    const float exposure = args.exposure > 0 ? args.exposure : scene.settings.exposure;
    const std::string tonemap_name = args.tonemap.empty() ? scene.settings.tonemap : args.tonemap;
    const film::ToneMap tm = film::parse_tonemap(tonemap_name);
    set_thread_count(args.threads);

    // The reference: a linear EXR (its size is the comparison's unless --res says otherwise, and
    // then they must agree), or the path tracer at reference_spp with the next seed, so that its
    // samples are not the ones of the path tracer under test.
    film::Film reference;
    nlohmann::json reference_json;
    double reference_time = 0;
    std::string reference_caption;
    if (!args.reference.empty()) {
        reference = read_reference_exr(args.reference);
        if (settings.width == 0) {
            settings.width = reference.width;
            settings.height = reference.height;
        } else if (settings.width != reference.width || settings.height != reference.height) {
            throw Error(args.reference + ": the reference is " + std::to_string(reference.width) +
                        "x" + std::to_string(reference.height) + ", --res asks for " +
                        std::to_string(settings.width) + "x" + std::to_string(settings.height));
        }
        reference_json = {{"kind", "exr"}, {"file", args.reference}};
        reference_caption = fs::path(args.reference).filename().string();
    }
    const scene::RenderSettings resolved = render::resolve(scene, settings);
    const render::View view = render::scene_view(scene, settings);
    if (args.reference.empty()) {
        render::Settings ref_settings = settings;
        ref_settings.spp = args.reference_spp > 0 ? args.reference_spp : kCompareReferenceSpp;
        ref_settings.seed = resolved.seed + 1;
        std::fprintf(stderr, "compare: reference (path, %d spp)\n", ref_settings.spp);
        reference = render_timed("path", scene, ref_settings, &reference_time);
        reference_json = {{"kind", "path"},
                          {"spp", ref_settings.spp},
                          {"seed", *ref_settings.seed},
                          {"time_s", reference_time}};
        reference_caption =
            "path, " + std::to_string(ref_settings.spp) + " spp, " + format_time(reference_time);
    }
    const std::vector<uint8_t> reference8 = film::to_srgb8(reference, exposure, tm);
    const std::vector<Vec3f> reference_unit = film::unit_rgb(reference8);

    std::vector<Result> results;
    for (const std::string& name : names) {
        std::fprintf(stderr, "compare: %s\n", name.c_str());
        Result r;
        r.name = name;
        r.film = render_timed(name, scene, settings, &r.time_s);
        if (r.film.width != view.width || r.film.height != view.height)
            throw Error(name + ": rendered " + std::to_string(r.film.width) + "x" +
                        std::to_string(r.film.height) + " instead of " +
                        std::to_string(view.width) + "x" + std::to_string(view.height));
        r.srgb8 = film::to_srgb8(r.film, exposure, tm);
        r.flip = film::ldr_flip(reference_unit, film::unit_rgb(r.srgb8), view.width, view.height);
        r.mean_diff = film::mean_difference(r.film, reference);
        r.rel_mse = film::rel_mse(r.film, reference);
        results.push_back(std::move(r));
    }

    // The sheet.
    SheetLayout layout;
    layout.title = fs::path(args.scene).filename().string() + " \u2014 " +
                   std::to_string(view.width) + "\u00d7" + std::to_string(view.height) + ", " +
                   std::to_string(resolved.spp) + " spp, seed " + std::to_string(resolved.seed);
    layout.subtitle = {
        "Every method renders the same camera and resolution; exposure " + format("%g", exposure) +
            ", " + tonemap_name + " tone map; time = prepare + render (wall clock).",
        "Under each render: its LDR-FLIP error map against the reference (Andersson et al. 2020, " +
            format("%.0f", film::kFlipPixelsPerDegree) + " pixels per degree), mean FLIP,",
        "relMSE = mean (x \u2212 r)\u00b2 / (r\u00b2 + 0.01) and the mean difference x \u2212 r "
        "per channel R G B, both on linear values.",
    };
    layout.image_width = view.width;
    layout.image_height = view.height;
    layout.scale_label = "LDR-FLIP error";
    layout.scale_notes = {"0 = identical,", "black vs. white \u2248 0.97"};
    layout.cells.push_back({"reference", reference_caption, reference8, {}, {}});
    for (const Result& r : results) {
        layout.cells.push_back(
            {r.name,
             format_time(r.time_s),
             r.srgb8,
             magma8(r.flip.flip),
             {"FLIP " + format("%.3f", r.flip.mean()) + "   relMSE " + format("%.3g", r.rel_mse),
              "\u0394 " + signed3(r.mean_diff[0]) + " " + signed3(r.mean_diff[1]) + " " +
                  signed3(r.mean_diff[2])}});
    }
    layout.columns = int(layout.cells.size()) <= 5 ? 5 : int((layout.cells.size() + 1) / 2);
    const Canvas sheet = compose_sheet(layout, regular, bold);
    // Every file written atomically (app/output_file.h): an existing one is replaced only by a
    // complete one, keeping its mode.
    auto png = [&](const fs::path& path, int w, int h, const std::vector<uint8_t>& rgb) {
        write_atomically(path, [&](const std::string& tmp) { io::write_png(tmp, w, h, rgb); });
    };
    auto exr = [&](const fs::path& path, const film::Film& film) {
        write_atomically(path, [&](const std::string& tmp) { io::write_exr(tmp, film); });
    };
    png(out, sheet.width, sheet.height, sheet.rgb);

    // Each render, linear and displayed, and its error map.
    if (!args.images.empty()) {
        const fs::path dir = args.images;
        exr(dir / "reference.exr", reference);
        png(dir / "reference.png", view.width, view.height, reference8);
        for (const Result& r : results) {
            exr(dir / (r.name + ".exr"), r.film);
            png(dir / (r.name + ".png"), view.width, view.height, r.srgb8);
            png(dir / (r.name + "-flip.png"), view.width, view.height, magma8(r.flip.flip));
        }
    }

    if (!args.report.empty()) {
        nlohmann::json report = {
            {"scene", args.scene},
            {"width", view.width},
            {"height", view.height},
            {"spp", resolved.spp},
            {"seed", resolved.seed},
            {"exposure", exposure},
            {"tonemap", tonemap_name},
            {"reference", reference_json},
            {"metrics",
             {{"rel_mse_epsilon", film::kRelMseEpsilon},
              {"flip",
               "LDR-FLIP (Andersson et al. 2020) of the 8-bit sRGB images after exposure "
               "and tone mapping"},
              {"flip_pixels_per_degree", film::kFlipPixelsPerDegree}}},
            {"order", names},
        };
        nlohmann::json methods = nlohmann::json::object();
        for (const Result& r : results)
            methods[r.name] = {{"time_s", r.time_s},
                               {"mean_diff", r.mean_diff},
                               {"rel_mse", r.rel_mse},
                               {"flip_mean", r.flip.mean()}};
        report["methods"] = methods;
        const std::string text = report.dump(2) + "\n";
        const std::vector<uint8_t> bytes(text.begin(), text.end());
        write_atomically(args.report, [&](const std::string& tmp) { write_bytes(tmp, bytes); });
    }

    std::printf("%-10s %9s %9s %11s\n", "method", "time_s", "flip", "rel_mse");
    for (const Result& r : results)
        std::printf("%-10s %9.3f %9.4f %11.4g\n", r.name.c_str(), r.time_s, r.flip.mean(),
                    r.rel_mse);
    std::printf("%s\n", out.string().c_str());
    if (!args.report.empty()) std::printf("%s\n", args.report.c_str());
    return 0;
}

}  // namespace candela::app
