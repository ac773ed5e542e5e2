#include "candela/renderer.h"

#include "candela/core/error.h"
#include "candela/radiosity/radiosity_renderer.h"
#include "candela/raster/renderer.h"
#include "candela/trace/path.h"
#include "candela/trace/raycast.h"
#include "candela/trace/whitted.h"

namespace candela {

namespace {

struct Entry {
    const char* name;
    const char* description;
    std::unique_ptr<Renderer> (*make)();
};

// The one registry: every method `candela render -m NAME` accepts. Later methods add a line here.
const Entry kRenderers[] = {
    {"flat", "rasterizer, one OpenGL lighting computation per polygon", raster::make_flat_renderer},
    {"gouraud", "rasterizer, OpenGL lighting per vertex, colours interpolated",
     raster::make_gouraud_renderer},
    {"phong", "rasterizer, normals interpolated, OpenGL lighting per pixel",
     raster::make_phong_renderer},
    {"raycast", "primary rays only (no recursion), OpenGL lighting at each hit",
     trace::make_raycast_renderer},
    {"whitted", "Whitted ray tracing: shadows, reflection, refraction, distribution effects",
     trace::make_whitted_renderer},
    {"path", "Monte Carlo path tracing: physical BSDFs, next-event estimation, MIS",
     trace::make_path_renderer},
    {"radiosity", "diffuse global illumination by radiosity, Gouraud-displayed from any view",
     radiosity::make_radiosity_renderer},
};

}  // namespace

std::unique_ptr<Renderer> make_renderer(const std::string& name) {
    for (const Entry& e : kRenderers)
        if (name == e.name) return e.make();
    std::string known;
    for (const Entry& e : kRenderers) known += std::string(known.empty() ? "" : ", ") + e.name;
    throw Error("unknown method \"" + name + "\" (available: " + known + ")");
}

std::vector<RendererInfo> renderers() {
    std::vector<RendererInfo> out;
    for (const Entry& e : kRenderers) out.push_back({e.name, e.description});
    return out;
}

}  // namespace candela
