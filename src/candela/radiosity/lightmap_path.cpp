// Light maps baked by the path tracer (lightmap.h, bake_lightmap_path): the layout of
// bake_lightmap, each covered texel's outgoing radiance estimated by trace::DiffuseRadiance at its
// sample point, then the same dilation.
#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/accel/geometry.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/radiosity/lightmap.h"
#include "candela/trace/path.h"

namespace candela::radiosity {

namespace {

// The scene's own surface under a texel's sample point. Charts are tessellations, so on a curved
// analytic shape (a sphere, a quadric) the sample lies on a chord — inside a convex shape, where
// every ray it sends would start in the shape's shadow. A ray from h = a tenth of the triangle's
// longest edge e above the sample back along −n finds the surface (the sagitta of a chord, e²/8r
// on a circle of radius r, is below e/10 for e < 0.8 r; the default sphere has e ≈ 0.14 r); a hit
// on the chart's own shape, its geometric normal within the chart angle of n, gives the point
// and that normal (on n's side). Anything else (planar charts, where the sample is already on
// the surface, or another surface in between) keeps the sample.
void on_surface(const accel::Intersector& accel, const Chart& chart, int triangle, Vec3f* p,
                Vec3f* n) {
    const Vec3f* P = &chart.positions[3 * size_t(triangle)];
    const float e = std::sqrt(std::max({dot(P[1] - P[0], P[1] - P[0]), dot(P[2] - P[1], P[2] - P[1]),
                                        dot(P[0] - P[2], P[0] - P[2])}));
    const float h = 0.1f * e;
    if (!(h > 0)) return;
    accel::Hit hit;
    if (!accel.intersect(accel::Ray(*p + *n * h, -*n, 0, 2 * h), &hit)) return;
    if (hit.shape != chart.shape) return;
    const Vec3f ng = dot(hit.ng, *n) < 0 ? -hit.ng : hit.ng;
    if (!(dot(ng, *n) > 0.9f)) return;  // lightmap.cpp's chart angle
    *p = hit.p;
    *n = ng;
}

}  // namespace

Lightmap bake_lightmap_path(const scene::Scene& scene, const LightmapOptions& options,
                            const PathLightmapOptions& path) {
    Lightmap map = layout_lightmap(scene, options);
    const int W = map.width(), H = map.height();
    const auto accel = accel::make_intersector(path.accel, accel::build_geometry(scene));
    const trace::DiffuseRadiance estimator(scene, *accel);
    const uint64_t seed = scene.settings.seed;
    const int spp = std::max(1, path.spp);
    // The diffuse face of each chart's material (as radiosity reads it: kd and ke, no texture).
    const scene::Material default_material;
    std::vector<const scene::Material*> material(map.charts.size(), &default_material);
    for (size_t c = 0; c < map.charts.size(); ++c) {
        const int s = map.charts[c].shape;
        if (s < 0 || s >= int(scene.shapes.size())) continue;
        const int m = scene.shapes[size_t(s)].material;
        if (m >= 0 && m < int(scene.materials.size())) material[c] = &scene.materials[size_t(m)];
    }
    Progress progress("light map", map.covered, path.progress);
    parallel_for(H, [&](int64_t y) {
        if (cancelled()) return;
        int done = 0;
        for (int x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            if (map.chart[i] < 0) continue;
            const size_t c = size_t(map.chart[i]);
            Vec3f p = map.position[i], n = map.normal[i];
            on_surface(*accel, map.charts[c], map.triangle[i], &p, &n);
            const scene::Material& m = *material[c];
            map.image.rgb[i] = estimator.estimate(p, n, m.kd, m.ke, spp, seed, uint64_t(i));
            ++done;
        }
        progress.advance(done);
    });
    progress.finish();
    map.unmatched = 0;
    dilate(map, options.dilate >= 0 ? options.dilate : map.gutter);
    return map;
}

}  // namespace candela::radiosity
