#include "candela/app/methods.h"

#include <cstdio>
#include <cstdlib>

#include "candela/core/error.h"
#include "candela/photon/photon.h"
#include "candela/photon/sppm.h"
#include "candela/radiosity/memory.h"
#include "candela/radiosity/radiosity_renderer.h"
#include "candela/raster/renderer.h"
#include "candela/trace/path.h"
#include "candela/trace/raycast.h"
#include "candela/trace/whitted.h"

namespace candela::app {

namespace {

using Frame = render::Footprint::Frame;

struct Entry {
    const char* name;
    const char* description;
    std::unique_ptr<render::Method> (*make)();
    render::Footprint footprint;  // what its frames and prepared scene hold (render/memory.h)
};

const Entry kMethods[] = {
    {"flat",
     "rasterizer, one OpenGL lighting computation per polygon",
     [] { return raster::make_raster_method(raster::Shading::kFlat); },
     {Frame::kRaster}},
    {"gouraud",
     "rasterizer, OpenGL lighting per vertex, colours interpolated",
     [] { return raster::make_raster_method(raster::Shading::kGouraud); },
     {Frame::kRaster}},
    {"phong",
     "rasterizer, normals interpolated, OpenGL lighting per pixel",
     [] { return raster::make_raster_method(raster::Shading::kPhong); },
     {Frame::kRaster}},
    {"raycast",
     "primary rays only (no recursion), OpenGL lighting at each hit",
     [] { return trace::make_raycast_method(); },
     {Frame::kOnePass, true}},
    {"whitted",
     "Whitted ray tracing: shadows, reflection, refraction, distribution effects",
     [] { return trace::make_whitted_method(); },
     {Frame::kOnePass, true}},
    {"path",
     "Monte Carlo path tracing: physical BSDFs, next-event estimation, MIS",
     [] { return trace::make_path_method(); },
     {Frame::kProgressive, true}},
    {"photon",
     "photon mapping: global and caustic photon maps, final gathering",
     [] { return photon::make_photon_method(); },
     {Frame::kProgressive, true, true}},
    {"sppm",
     "stochastic progressive photon mapping: consistent, radii shrinking pass by pass",
     [] { return photon::make_sppm_method(); },
     {Frame::kProgressive, true, true}},
    {"radiosity",
     "diffuse global illumination by radiosity, Gouraud-displayed from any view",
     [] { return radiosity::make_radiosity_method(); },
     {Frame::kRaster, false, false, radiosity::estimate_render_memory}},
};

std::string known_names() {
    std::string known;
    for (const Entry& e : kMethods) known += std::string(known.empty() ? "" : ", ") + e.name;
    return known;
}

}  // namespace

const std::vector<MethodInfo>& methods() {
    static const std::vector<MethodInfo> kInfo = [] {
        std::vector<MethodInfo> out;
        for (const Entry& e : kMethods) out.push_back({e.name, e.description});
        return out;
    }();
    return kInfo;
}

std::vector<std::string> method_names() {
    std::vector<std::string> out;
    for (const Entry& e : kMethods) out.push_back(e.name);
    return out;
}

render::Footprint method_footprint(const std::string& name) {
    for (const Entry& e : kMethods)
        if (name == e.name) return e.footprint;
    throw Error("unknown method \"" + name + "\" (available: " + known_names() + ")");
}

std::unique_ptr<render::Method> make_method(const std::string& name) {
    for (const Entry& e : kMethods)
        if (name == e.name) return e.make();
    throw Error("unknown method \"" + name + "\" (available: " + known_names() + ")");
}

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

render::Aov parse_aov(const std::string& name) {
    using render::Aov;
    if (name == "none" || name.empty()) return Aov::kNone;
    if (name == "normal") return Aov::kNormal;
    if (name == "depth") return Aov::kDepth;
    if (name == "primitive") return Aov::kPrimitive;
    if (name == "uv") return Aov::kUv;
    if (name == "cost") return Aov::kCost;
    if (name == "depth-tree") return Aov::kDepthTree;
    if (name == "wireframe") return Aov::kWireframe;
    if (name == "photons") return Aov::kPhotons;
    throw Error("--aov \"" + name +
                "\": expected normal, depth, primitive, uv, cost, depth-tree, wireframe or photons");
}

scene::SamplerKind parse_sampler(const std::string& name) {
    if (name == "sobol") return scene::SamplerKind::kSobol;
    if (name == "independent") return scene::SamplerKind::kIndependent;
    throw Error("--sampler \"" + name + "\": expected independent or sobol");
}

accel::Kind parse_accel(const std::string& name) {
    try {
        return accel::parse_kind(name);
    } catch (const Error& e) {
        throw Error(std::string("--accel: ") + e.what());
    }
}

std::vector<int> parse_iterations(const std::string& list) {
    std::vector<int> counts;
    for (size_t i = 0; i < list.size();) {
        const size_t j = list.find(',', i);
        const std::string item = list.substr(i, j == std::string::npos ? j : j - i);
        char* end = nullptr;
        const long n = std::strtol(item.c_str(), &end, 10);
        if (item.empty() || *end != 0 || n < 1 || n > (1 << 30))
            throw Error("--iterations \"" + list + "\": expected counts like 1,2,24,100");
        counts.push_back(static_cast<int>(n));
        i = j == std::string::npos ? list.size() : j + 1;
    }
    return counts;
}

}  // namespace candela::app
