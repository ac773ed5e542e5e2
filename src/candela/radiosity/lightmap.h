// Light maps from a radiosity solution — what games do with radiosity: the view-independent
// diffuse illumination baked into a texture over a second UV set, so that any real-time viewer
// shows it with one texture lookup.
//
//  * Charts. Every shape of the scene is tessellated as radiosity meshes it (scene::tessellate).
//    A mesh that carries a light-map UV set (scene::Mesh::uvs1, glTF TEXCOORD_1) is one chart
//    laid out as its author did; every other shape is cut into charts by a flood fill over
//    edge-adjacent triangles whose normals lie within ~25° of the chart's first triangle (the
//    display's welding angle, display.h), each chart projected orthographically onto the plane of
//    that normal, its u axis along the edge direction that gives the smallest bounding
//    rectangle (walls land as axis-aligned rectangles; the projection distorts density by at
//    most 1/cos 25°).
//  * Packing. Chart rectangles, scaled by one density (texels per world unit), are placed by a
//    shelf packer (tallest first, rows left to right; Igarashi & Cosgrove 2001 use the same
//    for texture atlases), `gutter` texels apart and from the border. Given an atlas size
//    instead, the density is the largest that fits (bisection).
//  * Rasterization. Every chart triangle is drawn in texel space. A texel is covered when its
//    centre lies within √2/2 of the triangle (so every texel the triangle touches, edge texels
//    included, gets a sample); its sample point is the closest point of the triangle to the
//    centre, moved 0.1 % towards the triangle's centroid, so that no sample lies off its
//    surface — behind a neighbouring wall — where it would pick up that wall's light (the leak
//    of naive light-map baking at inner corners).
//  * What is stored: the outgoing radiance B at the sample (radiance units, what the display
//    shows and what ke means), from the nodal-averaged, Gouraud-interpolated field of the
//    display mesh (DisplayField below) — the light map reproduces `candela render -m radiosity`
//    on its surfaces. Diffuse surfaces only; the albedo is already in B.
//  * Or, with bake_lightmap_path (lightmap_path.cpp), the same B estimated by the path tracer at
//    each texel's sample point (trace::DiffuseRadiance: the point shaded as a Lambertian path
//    vertex of the shape's material kd and ke, texture ignored as the radiosity solve ignores
//    it) — no radiosity solve, every bounce of the path tracer's light transport, noise instead
//    of the mesh's interpolation error.
//  * Dilation. Empty texels next to covered (or already filled) ones copy the value of a filled
//    neighbour (4-neighbours first, then diagonals), `dilate` passes, so bilinear filtering at a
//    chart's edge never reads the black gutter.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "candela/accel/intersector.h"
#include "candela/film/film.h"
#include "candela/radiosity/display.h"
#include "candela/scene/scene.h"

namespace candela::radiosity {

struct LightmapOptions {
    float texels_per_unit = 0;  // density; 0 = the largest that fits `size` × `size`
    int size = 1024;            // atlas width and height when texels_per_unit = 0
    int gutter = 4;             // empty texels between charts and from the border (≥ 2)
    int dilate = -1;            // dilation passes; < 0 = gutter
    int max_size = 16384;       // the largest atlas side texels_per_unit may produce
};

// One chart: triangles in world space with their atlas coordinates.
struct Chart {
    int shape = -1;                 // the scene shape it covers
    bool from_uvs1 = false;         // laid out by the mesh's own light-map UVs
    std::vector<Vec3f> positions;   // world space, one per corner (3 per triangle, unshared)
    std::vector<Vec3f> normals;     // per triangle, unit (front side)
    std::vector<Vec2f> param;       // per corner: chart coordinates, world units (before packing)
    std::vector<Vec2f> uvs;         // per corner: atlas coordinates in [0,1]², row 0 at the top
    int x = 0, y = 0, w = 0, h = 0; // the texel rectangle it was packed into
    size_t triangle_count() const { return normals.size(); }
};

// The interpolated radiance of a display mesh at any point of its surfaces: the display triangle
// under the point (same side, normals within the welding angle) found in a hash grid, its
// vertex radiance interpolated barycentrically.
class DisplayField {
public:
    explicit DisplayField(const DisplayMesh& mesh);
    // B at p on a surface of normal n; *found = false (and B of the nearest compatible
    // triangle, or 0) when no triangle lies within the tolerance.
    Vec3f at(Vec3f p, Vec3f n, bool* found = nullptr) const;

private:
    const DisplayMesh& mesh_;
    std::vector<Vec3f> face_normal_;
    std::vector<uint32_t> cell_start_, cell_items_;
    Vec3f lo_;
    float inv_cell_ = 1, tol_ = 0;
    int nx_ = 1, ny_ = 1, nz_ = 1;
};

struct Lightmap {
    film::Film image;                 // B per texel (dilated)
    std::vector<int32_t> chart;       // per texel: the chart covering it, -1 = none
    std::vector<int32_t> owner;       // per texel after dilation: the chart its value came from
    std::vector<int32_t> triangle;    // per covered texel: the chart triangle sampled
    std::vector<Vec3f> position;      // per covered texel: world-space sample point
    std::vector<Vec3f> normal;        // per covered texel
    std::vector<Chart> charts;
    float texels_per_unit = 0;
    int gutter = 0;
    int covered = 0;                  // texels covered by a chart
    int unmatched = 0;                // covered texels no display triangle was found for
    int width() const { return image.width; }
    int height() const { return image.height; }
};

// The charts of a scene (atlas coordinates not yet assigned).
std::vector<Chart> make_charts(const scene::Scene& scene);

// Packs charts into one atlas (sets Chart::x, y, w, h and uvs); returns its width and height and
// the density used. Throws candela::Error when they cannot fit (an atlas over max_size).
void pack_charts(std::vector<Chart>& charts, const LightmapOptions& options, int* width,
                 int* height, float* texels_per_unit);

// Rasterizes the charts (chart, triangle, position, normal per texel); no radiance yet.
Lightmap rasterize_charts(std::vector<Chart> charts, int width, int height, float texels_per_unit,
                          int gutter);

// Fills empty texels from filled neighbours, `passes` times (Lightmap::owner records whence).
void dilate(Lightmap& map, int passes);

// Charts, packing and rasterization of a scene's light map: the texels and their sample points,
// no radiance yet (what both bakes below start from).
Lightmap layout_lightmap(const scene::Scene& scene, const LightmapOptions& options = {});

// The whole bake: charts, packing, rasterization, B from the display mesh, dilation.
Lightmap bake_lightmap(const scene::Scene& scene, const DisplayMesh& display,
                       const LightmapOptions& options = {});

struct PathLightmapOptions {
    int spp = 64;                          // path samples per texel
    accel::Kind accel = accel::Kind::kBvh;
    bool progress = false;                 // a progress bar on stderr
};

// The bake from the path tracer: the same layout and dilation as bake_lightmap, each covered
// texel's B = trace::DiffuseRadiance at its sample point and normal, with the chart's shape's
// material (kd, ke; textures ignored), the scene's settings.path (max_depth, roulette, sampler)
// and render seed, keyed by the texel index: bit-identical for any thread count. Texels run in
// parallel by rows; after cancel() (Ctrl-C) the rows not started stay black.
Lightmap bake_lightmap_path(const scene::Scene& scene, const LightmapOptions& options = {},
                            const PathLightmapOptions& path = {});

// Bilinear lookup of the atlas at uv (texel centres at (i + ½)/W), clamped at the border.
Vec3f sample_bilinear(const film::Film& image, Vec2f uv);

}  // namespace candela::radiosity
