// The `candela` command line's subcommands. Each returns the process exit status:
// 0 success, 2 bad input (candela::Error), 130 stopped by SIGINT and 143 by SIGTERM (the finished
// passes are still written, app/stop_signals.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace candela::render {
class Team;
}

namespace candela::app {

struct RenderArgs {
    std::string scene;
    std::string method;      // empty: the scene's
    std::string output;      // empty: out/<scene stem>-<method>.png
    std::string resolution;  // "WxH", empty: the scene's
    int spp = 0;
    int threads = 0;
    float exposure = -1;     // < 0: the scene's
    std::string tonemap;     // empty: the scene's
    std::string accel;       // ray-traced methods: bvh, grid, octree, embree, brute
    std::string aov;         // ray-traced methods: normal, depth, primitive, uv, cost
    std::string solution;    // radiosity: a solution from `candela bake` to display
    std::string iterations;  // radiosity: "1,2,24,100" = one image after each many shots
    int adaptive = 0;              // radiosity: rounds of adaptive subdivision (0 = none)
    float adaptive_threshold = 0;  // radiosity: its threshold; 0 = default
    std::string sampler;     // path: independent, sobol; empty: the scene's
    float time_limit = -1;   // path: seconds, stop after the pass that crosses it; < 0: scene's
    std::optional<uint64_t> seed;  // ray tracers' random seed; unset: the scene's render.seed
    int photons = 0;         // photon: photons for the global map; 0: the scene's render.photon
    std::string checkpoint;  // progressive methods: save the frame here (render/checkpoint.h)
    double checkpoint_every = 10;  // minutes between checkpoints (0: after every pass)
    std::string resume;            // progressive methods: continue the render this checkpoint holds
    bool force = false;            // replace read-only output files
    std::string max_memory;        // "4G", "512M"; empty: 75 % of the machine's memory
    int orbit = 0;                 // > 0: a turntable of this many frames about look_at, OUT-0000.png ...
    std::string camera_path;       // a JSON array of cameras: one frame each, OUT-0000.png ...
    bool lenient = false;          // .pbrt, .xml: what Candela cannot honour is a warning, not an error
    bool rank_times = false;       // under MPI: every rank prints its seconds rendering and in MPI
};

struct BakeArgs {
    std::string scene;
    std::string output;        // empty: out/<scene stem>.rad
    std::string solver;        // progressive (default), jacobi, gauss-seidel, hierarchical
    std::string form_factors;  // hemicube (default), raycast, analytic
    float patch_size = 0;      // world units; 0 = the renderer's default
    float element_size = 0;
    int hemicube = 0;          // hemicube resolution; 0 = default
    float threshold = 0;       // unshot / change fraction; 0 = default
    int max_iterations = 0;
    int adaptive = 0;              // rounds of adaptive subdivision (radiosity/adaptive.h); 0 = none
    float adaptive_threshold = 0;  // relative luminance difference; 0 = default (0.1)
    float min_element_size = 0;    // adaptive: no element split below this; 0 = no limit
    int threads = 0;
    std::string lightmap;      // a folder: also bake a light map (lightmap.exr/.png, scene.gltf/.bin)
    float texels_per_unit = 0; // light-map density; 0 = fit lightmap_size
    int lightmap_size = 0;     // light-map atlas side; 0 = 1024
    std::string lightmap_source;  // radiosity (default) or path (no radiosity solve)
    int lightmap_spp = 0;         // path: samples per texel; 0 = 64
    bool force = false;           // replace a read-only solution file
    std::string max_memory;       // --max-memory SIZE; empty: 75 % of the machine's memory
};

struct CompareArgs {
    std::string scene;
    std::string methods;     // comma-separated; empty: kCompareDefaultMethods
    std::string reference;   // a linear EXR; empty: the path tracer at reference_spp
    int reference_spp = 0;   // 0: kCompareReferenceSpp
    std::string resolution;  // "WxH", empty: the scene's (or the reference EXR's)
    int spp = 0;             // every method's; 0: the scene's
    std::optional<uint64_t> seed;
    std::string output;      // the sheet, .png
    std::string report;      // JSON; empty: none
    std::string images;      // a folder for every render (EXR, PNG) and error map; empty: none
    std::string font;        // a TrueType file for the sheet's text; empty: DejaVu Sans
    int threads = 0;
    float exposure = -1;     // < 0: the scene's
    std::string tonemap;     // empty: the scene's
    bool force = false;      // replace read-only output files
};
extern const char* const kCompareDefaultMethods;
inline constexpr int kCompareReferenceSpp = 256;

struct ViewArgs {
    std::string scene;
    std::string method;      // empty: the scene's
    std::string resolution;  // "WxH", empty: the scene's
    int spp = 0;             // the still picture's samples per pixel; 0: the scene's
    int threads = 0;
    std::string trackball = "bell";  // bell or arcball (app/trackball.h)
    int screenshot_frames = 0;       // > 0: write the picture shown after this many frames, exit
    std::string screenshot_file;
    long frames = 0;                 // > 0: exit after this many frames
    bool panel = false;              // start with the panel shown (Tab / F1 toggles it)
    int benchmark_frames = 0;        // > 0: turn the camera 1° every frame, print frame times, exit
    double preview_budget_ms = 50;   // a moving ray-traced frame longer than this is reduced; 0: never
};
// The methods the keys 1-8 of `candela view` select, in order.
extern const char* const kViewKeyMethods[8];

struct ConvertArgs {
    std::string scene;
    std::string output;    // a .json file; meshes go to <stem>.meshes/ beside it
    bool force = false;    // replace read-only output files
    bool lenient = false;  // .pbrt, .xml: what Candela cannot honour is a warning, not an error
};

// `team`: the MPI ranks this process is one of (dist/team.h; docs/distributed.md), or null for
// a render by this process alone.
int render_command(const RenderArgs& args, render::Team* team = nullptr);
int convert_command(const ConvertArgs& args);
// Throws candela::Error (exit 2) without a display, or when built without SDL2.
int view_command(const ViewArgs& args);
int compare_command(const CompareArgs& args);
int info_command(const std::string& scene_path);
int bake_command(const BakeArgs& args);

}  // namespace candela::app
