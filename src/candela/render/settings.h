// What one render is asked for beyond the scene: the command line's overrides and the methods'
// options, typed and parsed once (by app/, with its error messages), never written into the
// Scene. A method reads the scene's own settings through resolve(), which applies the overrides
// to a copy; the Scene stays as the loader built it.
#pragma once

#include <cstdint>
#include <optional>

#include "candela/accel/intersector.h"
#include "candela/scene/scene.h"

namespace candela::render {

class Team;

// Arbitrary output values: one quantity shown as an image in place of the colour (`--aov`).
// normal, depth, primitive, uv, cost: the ray-traced methods (trace/aov.h); depth-tree: Whitted;
// wireframe: radiosity (its element mesh beside the shaded result); photons: photon mapping (the
// stored photons where the camera sees them).
enum class Aov { kNone, kNormal, kDepth, kPrimitive, kUv, kCost, kDepthTree, kWireframe, kPhotons };

// Radiosity's options for a render that solves (a baked solution is handed to the method
// instead, radiosity/radiosity_renderer.h).
struct RadiositySettings {
    int iterations = 0;            // progressive shots to stop after; 0 = until converged
    int adaptive_levels = 0;       // rounds of adaptive element subdivision; 0 = none
    float adaptive_threshold = 0;  // its threshold; 0 = the default (radiosity/adaptive.h)
};

struct Settings {
    // Overrides of the scene's settings; 0 / unset = the scene's.
    int width = 0, height = 0;
    int spp = 0;
    std::optional<uint64_t> seed;
    std::optional<scene::SamplerKind> sampler;
    std::optional<float> time_limit_s;  // path tracing: stop after the pass that crosses it
    std::optional<int> photons;  // photon mapping: photons for the global map, sppm: per pass (≥ 1)

    // Ray-traced methods: the acceleration structure (unset = the method's default) and an AOV.
    std::optional<accel::Kind> accel;
    Aov aov = Aov::kNone;
    RadiositySettings radiosity;

    bool progress = false;  // draw a progress bar on stderr
    // The processes this render is spread over (render/team.h; dist/ over MPI ranks), which
    // must outlive the sessions; null: this process does all the work. Methods that split
    // view-independent work by index ranges (photon tracing, radiosity's shooting) read it.
    Team* team = nullptr;
};

// The scene's render settings with `settings`' overrides applied: what every method reads.
// Width and height are at least 1, spp at least 1.
scene::RenderSettings resolve(const scene::Scene& scene, const Settings& settings);

}  // namespace candela::render
