// The renderers' common interface and the one name → factory registry behind `candela render -m`.
// A renderer runs once per image (coarse-grained), so a virtual interface is fine here; per-hit
// types (shapes, lights, materials) are plain structs dispatched with switch.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "candela/film/film.h"
#include "candela/scene/scene.h"

namespace candela {

struct RenderOptions {
    std::string method;          // the registry name this render was asked for
    int width = 0, height = 0;   // 0 = the scene's settings
    int spp = 0;                 // 0 = the scene's settings
    bool progress = false;       // draw a progress bar on stderr
    // Ray-traced methods: the acceleration structure (`--accel`, empty = the renderer's default)
    // and an AOV to show instead of the colour (`--aov`, empty = none). Others ignore them.
    std::string accel;
    std::string aov;
    // Radiosity: a solution baked by `candela bake` to display instead of solving (empty =
    // solve), and the number of progressive shots to stop after (0 = until converged).
    std::string solution;
    int iterations = 0;
    // Radiosity: rounds of adaptive element subdivision (0 = none) and its threshold (relative
    // luminance difference between neighbours; 0 = the default), radiosity/adaptive.h.
    int adaptive_levels = 0;
    float adaptive_threshold = 0;
};

class Renderer {
public:
    virtual ~Renderer() = default;
    // Renders the scene. Honours cancelled() (core/progress.h) between tiles, returning the part
    // finished so far.
    virtual film::Film render(const scene::Scene& scene, const RenderOptions& options) = 0;
};

struct RendererInfo {
    std::string name;
    std::string description;
};

// Throws candela::Error listing the known names when `name` is unknown.
std::unique_ptr<Renderer> make_renderer(const std::string& name);
std::vector<RendererInfo> renderers();

}  // namespace candela
