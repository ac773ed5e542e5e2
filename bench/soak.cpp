// Soak test: every example scene (scenes/*.json, *.pbrt) by every method of the registry
// (app/methods.h), round after round in one process, through the session API
// (render/session.h): each round loads every scene again, prepares a session per method and
// renders the scene's view at a small size with few samples. It prints the process's resident
// memory (VmRSS of /proc/self/status) at the start, after the first round, every tenth round and
// at the end, and fails (exit 1) when the end exceeds the first round's by more than
// --max-growth-mib: memory that grows round after round is a leak, or a cache without bound.
// The first round's figure is the baseline, not the start's, because the first round fills the
// allocator's arenas, TBB's worker pool and the tessellation caches once.
//   candela_soak [--rounds 100] [--res 24x18] [--spp 1] [--photons 2000] [--radiosity-shots 8]
//                [--max-growth-mib 16] [--scenes DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "candela/app/methods.h"
#include "candela/core/error.h"
#include "candela/film/frame.h"
#include "candela/io/load.h"
#include "candela/render/session.h"

namespace {

namespace fs = std::filesystem;
using namespace candela;

// VmRSS in KiB, 0 when unknown.
long rss_kib() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
    return 0;
}

double mib(long kib) { return double(kib) / 1024.0; }

struct Options {
    int rounds = 100, width = 24, height = 18, spp = 1, photons = 2000, radiosity_shots = 8;
    double max_growth_mib = 16;
    std::string scenes = CANDELA_SOURCE_DIR "/scenes";
};

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "candela_soak: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--rounds") {
            o.rounds = std::atoi(value().c_str());
        } else if (a == "--res") {
            if (std::sscanf(value().c_str(), "%dx%d", &o.width, &o.height) != 2) std::exit(2);
        } else if (a == "--spp") {
            o.spp = std::atoi(value().c_str());
        } else if (a == "--photons") {
            o.photons = std::atoi(value().c_str());
        } else if (a == "--radiosity-shots") {
            o.radiosity_shots = std::atoi(value().c_str());
        } else if (a == "--max-growth-mib") {
            o.max_growth_mib = std::atof(value().c_str());
        } else if (a == "--scenes") {
            o.scenes = value();
        } else {
            std::fprintf(stderr, "candela_soak: unknown option %s (see bench/soak.cpp)\n",
                         a.c_str());
            std::exit(2);
        }
    }
    if (o.rounds < 1 || o.width < 1 || o.height < 1 || o.spp < 1) std::exit(2);
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse(argc, argv);
    std::vector<std::string> scenes;
    for (const auto& e : fs::directory_iterator(o.scenes))
        if (e.path().extension() == ".json" || e.path().extension() == ".pbrt")
            scenes.push_back(e.path().string());
    std::sort(scenes.begin(), scenes.end());
    const std::vector<std::string> methods = app::method_names();
    render::Settings settings;
    settings.width = o.width;
    settings.height = o.height;
    settings.spp = o.spp;
    settings.photons = o.photons;
    settings.radiosity.iterations = o.radiosity_shots;

    const long start = rss_kib();
    std::printf("soak: %zu scenes x %zu methods, %d rounds, %dx%d, %d spp; RSS at start %.1f MiB\n",
                scenes.size(), methods.size(), o.rounds, o.width, o.height, o.spp, mib(start));
    // Scene–method pairs that throw candela::Error in the first round (a method that refuses a
    // scene's features) are reported once and left out of later rounds; any other error, or a
    // pair that throws only later, fails the run.
    std::set<std::pair<std::string, std::string>> refused;
    long after_first = 0, peak = start;
    int renders = 0, failures = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int round = 1; round <= o.rounds; ++round) {
        for (const std::string& path : scenes) {
            scene::Scene scene;
            try {
                scene = io::load_scene(path, methods);
            } catch (const Error& e) {
                std::printf("soak: round %d: %s does not load: %s\n", round, path.c_str(), e.what());
                ++failures;
                continue;
            }
            for (const std::string& m : methods) {
                if (refused.count({path, m})) continue;
                try {
                    const std::unique_ptr<render::Method> method = app::make_method(m);
                    const std::unique_ptr<render::Session> session = method->prepare(scene, settings);
                    const render::View view = render::scene_view(scene, settings);
                    film::Frame frame;
                    render::render_frame(*session, view, frame);
                    ++renders;
                } catch (const Error& e) {
                    if (round == 1) {
                        refused.insert({path, m});
                        std::printf("soak: %s -m %s refused (left out): %s\n",
                                    fs::path(path).filename().c_str(), m.c_str(), e.what());
                    } else {
                        std::printf("soak: round %d: %s -m %s: %s\n", round, path.c_str(),
                                    m.c_str(), e.what());
                        ++failures;
                    }
                }
            }
        }
        const long now = rss_kib();
        peak = std::max(peak, now);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (round == 1) after_first = now;
        if (round == 1 || round % 10 == 0 || round == o.rounds)
            std::printf("soak: round %d: RSS %.1f MiB (%+.1f MiB since round 1), %d renders, %.0f s\n",
                        round, mib(now), mib(now - after_first), renders, s);
        std::fflush(stdout);
    }
    const long end = rss_kib();
    const double growth = mib(end - after_first);
    std::printf("soak: RSS start %.1f MiB, after round 1 %.1f MiB, end %.1f MiB, peak %.1f MiB; "
                "growth after round 1 %+.1f MiB (limit %.1f); %d renders, %zu pairs refused, %d "
                "failures\n",
                mib(start), mib(after_first), mib(end), mib(peak), growth, o.max_growth_mib,
                renders, refused.size(), failures);
    if (growth > o.max_growth_mib) {
        std::printf("soak: FAIL: RSS grew by %.1f MiB over %d rounds\n", growth, o.rounds - 1);
        return 1;
    }
    return failures ? 1 : 0;
}
