// Light maps baked by the path tracer (lightmap.h, bake_lightmap_path): the furnace (every texel
// B = E/(1 − ρ)), the diffuse Cornell box against the radiosity bake of the same layout (the two
// methods solve the same equation, tests/methods_agree_test.cpp), the layout shared with the
// radiosity bake, samples on the real surface of curved shapes, and bit-identical maps at 1 and 2
// threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "candela/core/parallel.h"
#include "candela/io/load.h"
#include "candela/radiosity/lightmap.h"
#include "candela/radiosity/radiosity_renderer.h"
#include "support/test_scenes.h"

namespace candela::radiosity {
namespace {

using testing::furnace_scene;

// The diffuse Cornell box with one emitter, as tests/methods_agree_test.cpp renders it, with
// enough bounces that the path tracer's truncation is negligible (albedo < 0.8: 0.8^40 ≈ 1e-4).
const scene::Scene& cornell_box() {
    static const scene::Scene scene = testing::cornell_box_one_emitter(40);
    return scene;
}

bool emissive(const scene::Scene& s, const Chart& c) {
    const int m = s.shapes[size_t(c.shape)].material;
    return m >= 0 && max_component(s.materials[size_t(m)].ke) > 0;
}

TEST(LightmapPath, FurnaceEveryTexelIsEOverOneMinusRho) {
    const float rho = 0.6f, e = 1.0f;
    scene::Scene scene = furnace_scene(rho, e);
    // Every bounce counts: max_depth 64 (truncation 0.6^64), roulette from bounce 8 on.
    scene.settings.path.max_depth = 64;
    scene.settings.path.roulette_depth = 8;
    LightmapOptions o;
    o.size = 48;
    PathLightmapOptions po;
    po.spp = 256;
    const Lightmap map = bake_lightmap_path(scene, o, po);
    EXPECT_EQ(map.charts.size(), 6u);
    ASSERT_GT(map.covered, 6 * 40);
    const float expect = e / (1 - rho);
    double sum = 0, sum2 = 0, worst = 0;
    for (size_t i = 0; i < map.chart.size(); ++i) {
        if (map.chart[i] < 0) continue;
        for (int k = 0; k < 3; ++k) {
            const double rel = map.image.rgb[i][k] / expect - 1;
            worst = std::max(worst, std::fabs(rel));
            sum += map.image.rgb[i][k];
            sum2 += rel * rel;
        }
    }
    std::printf("furnace: %d texels, mean %.5f, rms %.3f %%, worst texel %.3f %%\n", map.covered,
                sum / (3.0 * map.covered), 100 * std::sqrt(sum2 / (3.0 * map.covered)), 100 * worst);
    EXPECT_NEAR(sum / (3.0 * map.covered), expect, 0.005 * expect) << "mean over texels";
    EXPECT_LT(worst, 0.04) << "every texel within 4 % (256 samples: rms 0.7 %)";
}

TEST(LightmapPath, CornellAgreesWithTheRadiosityBake) {
    const scene::Scene& scene = cornell_box();
    // Radiosity as tests/methods_agree_test.cpp solves it (1.2–1.5 % below the path tracer).
    BakeOptions bo;
    bo.mesh.patch_size = 0.25f;
    bo.mesh.element_size = 0.125f;
    bo.solve.form_factors.hemicube_resolution = 64;
    bo.solve.form_factors.points = 2;
    bo.solve.threshold = 1e-4f;
    const BakeResult r = bake(scene, bo);
    LightmapOptions o;
    o.size = 64;
    const Lightmap rad = bake_lightmap(scene, r.file.display, o);
    PathLightmapOptions po;
    po.spp = 64;
    const Lightmap path = bake_lightmap_path(scene, o, po);
    // The same layout: charts, texels, sample points.
    ASSERT_EQ(rad.width(), path.width());
    ASSERT_EQ(rad.height(), path.height());
    ASSERT_EQ(rad.chart, path.chart);
    ASSERT_EQ(rad.position, path.position);
    EXPECT_EQ(rad.owner, path.owner);
    // Mean B over the covered texels of the non-emissive charts (the light's texels hold its
    // emission in both and would decide the mean), and per large chart.
    Vec3f sum_r, sum_p;
    int n = 0;
    std::vector<Vec3f> chart_r(rad.charts.size()), chart_p(rad.charts.size());
    std::vector<int> chart_n(rad.charts.size(), 0);
    for (size_t i = 0; i < rad.chart.size(); ++i) {
        const int c = rad.chart[i];
        if (c < 0 || emissive(scene, rad.charts[size_t(c)])) continue;
        sum_r += rad.image.rgb[i];
        sum_p += path.image.rgb[i];
        chart_r[size_t(c)] += rad.image.rgb[i];
        chart_p[size_t(c)] += path.image.rgb[i];
        ++chart_n[size_t(c)];
        ++n;
    }
    ASSERT_GT(n, rad.covered / 2);
    for (size_t c = 0; c < rad.charts.size(); ++c)
        if (chart_n[c] > 0)
            std::printf("chart %zu: %d texels, radiosity %.4f path %.4f (%.2f %%)\n", c,
                        chart_n[c], chart_r[c].y / chart_n[c], chart_p[c].y / chart_n[c],
                        100 * (chart_p[c].y / chart_r[c].y - 1));
    std::printf("mean over %d texels: radiosity %.5f, path %.5f (green)\n", n, sum_r.y / n,
                sum_p.y / n);
    for (int k = 0; k < 3; ++k) {
        SCOPED_TRACE(k);
        EXPECT_GT(sum_p[k] / n, 0.01f);
        EXPECT_NEAR(sum_p[k] / sum_r[k], 1.0f, 0.03f)
            << "path " << sum_p[k] / n << ", radiosity " << sum_r[k] / n;
    }
}

// A tessellated sphere's texels lie on chords, inside the analytic sphere the path tracer
// intersects; the bake moves each sample onto the real surface, so that a sphere of kd ½ under a
// sun of I = 1 straight above (max_depth 1: direct light only, the bounce escapes into the black
// background) has B = kd·I·max(0, cosθ) in every texel, θ the angle between the sample's radial
// direction and the sun — exactly, since delta lights need no sampling. (Left on the chords, every
// texel would be in the sphere's own shadow: 0.)
TEST(LightmapPath, CurvedSurfacesAreShadedOnTheRealSurface) {
    scene::Scene s;
    scene::Material m;
    m.kd = Vec3f(0.5f);
    s.materials.push_back(m);
    scene::Shape sphere;
    sphere.type = scene::ShapeType::kSphere;
    sphere.radius = 1;
    sphere.material = 0;
    s.shapes.push_back(sphere);
    scene::Light sun;
    sun.type = scene::LightType::kDirectional;
    sun.direction = {0, -1, 0};
    sun.diffuse = Vec3f(1);
    s.lights.push_back(sun);
    s.settings.path.max_depth = 1;
    LightmapOptions o;
    o.size = 128;
    PathLightmapOptions po;
    po.spp = 2;
    const Lightmap map = bake_lightmap_path(s, o, po);
    ASSERT_GT(map.covered, 1000);
    int lit = 0;
    for (size_t i = 0; i < map.chart.size(); ++i) {
        if (map.chart[i] < 0) continue;
        const float want = 0.5f * std::max(0.0f, normalize(map.position[i]).y);
        ASSERT_NEAR(map.image.rgb[i].x, want, 0.01f) << "texel " << i;
        lit += want > 0.05f;
    }
    EXPECT_GT(lit, map.covered / 3);
}

TEST(LightmapPath, BitIdenticalAtOneAndTwoThreads) {
    const scene::Scene& scene = cornell_box();
    LightmapOptions o;
    o.size = 64;
    PathLightmapOptions po;
    po.spp = 2;
    set_thread_count(1);
    const Lightmap a = bake_lightmap_path(scene, o, po);
    set_thread_count(2);
    const Lightmap b = bake_lightmap_path(scene, o, po);
    set_thread_count(0);
    ASSERT_EQ(a.image.rgb.size(), b.image.rgb.size());
    float lit = 0;
    for (size_t i = 0; i < a.image.rgb.size(); ++i) {
        ASSERT_EQ(a.image.rgb[i], b.image.rgb[i]) << i;
        lit += max_component(a.image.rgb[i]);
    }
    EXPECT_GT(lit, 0);
}

}  // namespace
}  // namespace candela::radiosity
