#include "candela/render/memory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "candela/film/tiles.h"

namespace candela::render {

namespace {

// Bytes per pixel of a progressive frame (film/frame.h, film/splat.h): Σ f·L and Σ f (16), the
// pass's copy of them (16), the first-hit AOVs depth, normal, albedo (28), the image's rgb and
// spp (16).
constexpr uint64_t kProgressivePerPixel = 16 + 16 + 28 + 16;
// A one-pass ray tracer's film: rgb, depth, normal.
constexpr uint64_t kOnePassPerPixel = 12 + 4 + 12;
// The rasterizer: an RGBA float colour and a depth per sample (raster/framebuffer.h), and the
// resolved film's rgb and depth.
constexpr uint64_t kRasterPerSample = 16 + 4;
constexpr uint64_t kRasterFilmPerPixel = 12 + 4;
// The PNG writer: the 8-bit image, stb's filtered rows and the deflated stream (≤ the input).
constexpr uint64_t kPngPerPixel = 3 + 3 + 4;
// An acceleration structure per triangle (accel/bvh.h): the world-space index triple (12), the
// leaf blocks (Triangle4, 48 bytes a triangle when full; counted half full), the build's
// references and bounds (48), the nodes (16); per vertex the world-space position, normal, uv.
constexpr uint64_t kAccelPerTriangle = 12 + 96 + 48 + 16;
constexpr uint64_t kAccelPerVertex = 12 + 12 + 8;
// The rasterizer's tessellated copy and its vertex stage per vertex, indices and bins per
// triangle.
constexpr uint64_t kRasterPerVertex = 96;
constexpr uint64_t kRasterPerTriangle = 12 + 8;
// A photon (36 bytes, photon/photon_map.h) and its kd-tree index, about three stored per emitted
// photon (one per diffuse bounce).
constexpr uint64_t kPhotonBytes = 3 * (36 + 8);

}  // namespace

MemoryEstimate estimate_memory(const scene::Scene& scene, const Settings& settings,
                               const View& view, const Footprint& footprint, bool exr) {
    MemoryEstimate e;
    uint64_t width = uint64_t(std::max(1, view.width));
    if (settings.aov == Aov::kWireframe) width *= 2;  // the mesh beside the shaded result
    e.pixels = width * uint64_t(std::max(1, view.height));
    const scene::RenderSettings r = resolve(scene, settings);
    uint64_t per_pixel = exr ? 0 : kPngPerPixel;
    switch (footprint.frame) {
        case Footprint::Frame::kRaster: {
            const uint64_t spp = uint64_t(std::clamp(view.spp, 1, 64));
            per_pixel += kRasterPerSample * spp + kRasterFilmPerPixel;
            break;
        }
        case Footprint::Frame::kOnePass:
            per_pixel += kOnePassPerPixel;
            break;
        case Footprint::Frame::kProgressive: {
            per_pixel += kProgressivePerPixel;
            // A filter wider than a pixel: each tile's buffer with its apron (film/splat.h).
            const float radius = r.path.filter_radius > 0 ? r.path.filter_radius : 0.5f;
            const int apron = std::max(0, int(std::ceil(radius - 0.5f)));
            if (apron > 0) {
                const double side = double(film::kTile + 2 * apron) / film::kTile;
                e.frame_bytes += uint64_t(double(e.pixels) * side * side * 16.0);
            }
            break;
        }
    }
    e.frame_bytes += e.pixels * per_pixel;

    uint64_t triangles = 0, vertices = 0;
    for (const scene::Shape& s : scene.shapes) {
        if (s.type != scene::ShapeType::kMesh || s.mesh < 0 ||
            size_t(s.mesh) >= scene.meshes.size())
            continue;
        triangles += scene.meshes[size_t(s.mesh)].triangle_count();
        vertices += scene.meshes[size_t(s.mesh)].positions.size();
    }
    if (footprint.accel)
        e.scene_bytes += triangles * kAccelPerTriangle + vertices * kAccelPerVertex;
    else
        e.scene_bytes += triangles * kRasterPerTriangle + vertices * kRasterPerVertex;
    if (footprint.photon_maps)
        e.scene_bytes += (uint64_t(std::max(0, r.photon.photons)) +
                          uint64_t(std::max(0, r.photon.caustic_photons))) *
                         kPhotonBytes;
    if (footprint.estimate_scene) {
        const SceneEstimate own = footprint.estimate_scene(scene, settings);
        e.scene_bytes += own.bytes;
        e.scene_detail = own.detail;
    }
    return e;
}

std::string format_bytes(uint64_t bytes) {
    const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB"};
    if (bytes < 1024) return std::to_string(bytes) + " bytes";
    double v = double(bytes) / 1024;
    int u = 0;
    while (v >= 1024 && u < 4) {
        v /= 1024;
        ++u;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, v < 10 ? "%.2f %s" : "%.1f %s", v, units[u]);
    return buf;
}

}  // namespace candela::render
