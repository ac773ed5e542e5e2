// What a render will allocate, estimated before it allocates anything: the frame (a method's
// framebuffer, the film and its AOVs, the image writer's buffer) and the view-independent data
// (the acceleration structure or the tessellated meshes, photon maps), in bytes. The CLI refuses
// a render whose estimate exceeds its memory limit (`--max-memory`, README "Command line") with
// a message that gives the estimate, instead of dying in std::bad_alloc or by the OOM killer.
// The figures are upper estimates of the large buffers, per pixel and per triangle, read off the
// code (film/frame.h, film/splat.h, raster/framebuffer.h, accel/bvh.h); small per-scene tables
// are left out.
#pragma once

#include <cstdint>
#include <string>

#include "candela/render/session.h"
#include "candela/render/settings.h"
#include "candela/scene/scene.h"

namespace candela::render {

// A method's own view-independent data, where the per-triangle figures below do not describe it
// (radiosity's mesh and form factors, radiosity/memory.h), with a line saying what it is.
struct SceneEstimate {
    uint64_t bytes = 0;
    std::string detail;
};
using SceneEstimator = SceneEstimate (*)(const scene::Scene& scene, const Settings& settings);

// How a method stores a frame and its scene.
struct Footprint {
    enum class Frame {
        kRaster,       // a multisample colour + depth buffer (16 + 4 bytes a sample), resolved
        kOnePass,      // the ray tracers: the film's colour, depth and normal
        kProgressive,  // filtered sums and weights, the pass's copy of them, AOVs, the image
    };
    Frame frame = Frame::kOnePass;
    bool accel = false;        // builds an acceleration structure over the scene
    bool photon_maps = false;  // stores photon maps
    SceneEstimator estimate_scene = nullptr;  // adds the method's own data, when set
};

struct MemoryEstimate {
    uint64_t pixels = 0;
    uint64_t frame_bytes = 0;  // everything per pixel, the writer's buffer included
    uint64_t scene_bytes = 0;  // acceleration structure / tessellation, photon maps
    std::string scene_detail;  // the method's own estimate's line (SceneEstimate::detail)
    uint64_t total() const { return frame_bytes + scene_bytes; }
};

// The estimate for one frame of `view` (its size and spp) of `scene` by a method of `footprint`
// with `settings`, written to a `.png` (8-bit) or `.exr` (`exr`).
MemoryEstimate estimate_memory(const scene::Scene& scene, const Settings& settings,
                               const View& view, const Footprint& footprint, bool exr);

// "1.5 GiB", "512 MiB", "3 KiB", "12 bytes".
std::string format_bytes(uint64_t bytes);

}  // namespace candela::render
