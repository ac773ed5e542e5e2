// Where physics says two methods must agree, they do (DESIGN.md "Validation"): on a purely
// diffuse scene, converged radiosity and the path tracer solve the same rendering equation, so the
// mean radiance they show from one camera agrees to within radiosity's discretisation error and
// the path tracer's noise (issue "Radiosity": within 2 % mean on the diffuse Cornell box), for
// each way of computing the form factors.
#include <gtest/gtest.h>

#include "candela/film/film.h"
#include "candela/io/load.h"
#include "candela/radiosity/display.h"
#include "candela/radiosity/form_factor.h"
#include "candela/radiosity/radiosity_renderer.h"
#include "candela/app/methods.h"
#include "support/film_mean.h"
#include "support/test_scenes.h"

namespace candela {
namespace {

constexpr int kSize = 24;

// The mean over the pixels that see neither the light (radiance 17 against the walls' < 1) nor
// its edge: the light's few pixels would otherwise decide the mean, and how a rasterizer and a
// path tracer cover a light's outline is a matter of pixel filtering, not of light transport.
Vec3f mean_off_light(const film::Film& a, const film::Film& b, int* counted) {
    auto bright = [&](int x, int y) {
        if (x < 0 || y < 0 || x >= a.width || y >= a.height) return false;
        return max_component(a.at(x, y)) > 1.5f || max_component(b.at(x, y)) > 1.5f;
    };
    Vec3f s;
    *counted = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            bool near = false;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) near = near || bright(x + dx, y + dy);
            if (near) continue;
            s += a.at(x, y);
            ++*counted;
        }
    return *counted > 0 ? s / float(*counted) : s;
}

// The diffuse Cornell box with one emitter (tests/support/test_scenes.h), with enough bounces
// that the path tracer's truncation is far below 0.1 % (the box's albedo is below 0.8, so
// 0.8^40 ≈ 1e-4), as converged radiosity has every bounce.
const scene::Scene& cornell_box() {
    static const scene::Scene scene = [] {
        scene::Scene s = testing::cornell_box_one_emitter(40);
        s.settings.whitted.max_depth = 40;
        return s;
    }();
    return scene;
}

// The path-traced reference, rendered once for both tests.
const film::Film& path_traced() {
    static const film::Film film = [] {
        render::Settings ro;
        ro.width = ro.height = kSize;
        ro.spp = 512;
        return app::make_method("path")->render(cornell_box(), ro);
    }();
    return film;
}

void expect_radiosity_matches_path_tracing(radiosity::FormFactorMethod method) {
    const scene::Scene& scene = cornell_box();
    // Patches of 0.25 m, 2 × 2 elements each: the mean is 1.2–1.5 % below the path tracer's
    // (substructuring shoots each patch's mean radiosity; patches of 0.5 m give 2–2.5 %), the
    // same with elements of 0.06 m; in direct light alone (kd × 0.02) ray-cast radiosity
    // agrees to 0.1 %.
    radiosity::BakeOptions bo;
    bo.mesh.patch_size = 0.25f;
    bo.mesh.element_size = 0.125f;
    bo.solve.form_factors.method = method;
    bo.solve.form_factors.hemicube_resolution = 64;
    // The hemicube sees the light from 2 × 2 points of it (one point, its centre, would make
    // it a point source: hard shadows, 1.7 % less direct light on this scene's mean). The
    // resolution changes the mean by under 0.1 %.
    bo.solve.form_factors.points = method == radiosity::FormFactorMethod::kHemicube ? 2 : 1;
    bo.solve.threshold = 1e-4f;
    const radiosity::BakeResult r = radiosity::bake(scene, bo);
    ASSERT_LT(r.residual, 1e-3f);
    const film::Film rad = radiosity::render_display(r.file.display, scene, kSize, kSize, 4);
    const film::Film& path = path_traced();

    int n = 0, m = 0;
    const Vec3f a = mean_off_light(rad, path, &n), b = mean_off_light(path, rad, &m);
    ASSERT_EQ(n, m);
    EXPECT_GT(n, kSize * kSize * 9 / 10);
    for (int c = 0; c < 3; ++c) {
        SCOPED_TRACE(c);
        EXPECT_GT(b[c], 0.01f);
        EXPECT_NEAR(a[c] / b[c], 1.0f, 0.02f) << "radiosity " << a[c] << ", path " << b[c];
    }
}

TEST(MethodsAgree, RadiosityMatchesPathTracingOnTheDiffuseCornellBoxWithHemicubeFormFactors) {
    expect_radiosity_matches_path_tracing(radiosity::FormFactorMethod::kHemicube);
}

TEST(MethodsAgree, RadiosityMatchesPathTracingOnTheDiffuseCornellBoxWithRayCastFormFactors) {
    expect_radiosity_matches_path_tracing(radiosity::FormFactorMethod::kRayCast);
}

// McGuire's Cornell box exactly as the OBJ gives it — its own emissive quad the only light, no
// lid, no stand-in (scenes/cornell-mcguire.json) — by the path tracer and by radiosity: one
// emission convention (front faces; the lamp's back faces the ceiling 1 cm above it), one answer.
// The image means agree within 2 % and the means of each block of a 4 × 4 grid over the image
// within 6 %, the light's own pixels and their neighbours left out as above. Radiosity needs
// the floor under the boxes out of its mesh for this (radiosity/buried.h: with it in, the bottom
// row was 5–12 % dark however fine the mesh) and ray-cast form factors (the hemicube's 2 × 2
// points on the lamp make four hard shadows where the penumbra is: 10 % in the darkest block).
TEST(MethodsAgree, McGuireCornellBoxAsItIsPathAndRadiosityAgree) {
    constexpr int kRes = 64, kGrid = 4;
    scene::Scene scene = io::load_scene(CANDELA_SOURCE_DIR "/scenes/cornell-mcguire.json");
    scene.settings.path.max_depth = 40;  // albedo < 0.8: truncation below 1e-4
    render::Settings ro;
    ro.width = ro.height = kRes;
    ro.spp = 256;
    const film::Film path = app::make_method("path")->render(scene, ro);
    radiosity::BakeOptions bo;
    bo.mesh.patch_size = 0.25f;
    bo.mesh.element_size = 0.06f;
    bo.solve.form_factors.method = radiosity::FormFactorMethod::kRayCast;
    bo.solve.threshold = 1e-4f;
    const radiosity::BakeResult r = radiosity::bake(scene, bo);
    ASSERT_LT(r.residual, 1e-3f);
    const film::Film rad = radiosity::render_display(r.file.display, scene, kRes, kRes, 4);

    int n = 0, m = 0;
    const Vec3f a = mean_off_light(rad, path, &n), b = mean_off_light(path, rad, &m);
    ASSERT_EQ(n, m);
    EXPECT_GT(n, kRes * kRes * 9 / 10);
    for (int c = 0; c < 3; ++c) {
        EXPECT_GT(b[c], 0.01f) << c;
        EXPECT_NEAR(a[c] / b[c], 1.0f, 0.02f) << "channel " << c << ": radiosity " << a[c]
                                               << ", path " << b[c];
    }
    // Block by block, over the pixels mean_off_light counts (luminance).
    auto bright = [&](int x, int y) {
        if (x < 0 || y < 0 || x >= kRes || y >= kRes) return false;
        return max_component(rad.at(x, y)) > 1.5f || max_component(path.at(x, y)) > 1.5f;
    };
    const int side = kRes / kGrid;
    for (int by = 0; by < kGrid; ++by)
        for (int bx = 0; bx < kGrid; ++bx) {
            double sr = 0, sp = 0;
            int count = 0;
            for (int y = by * side; y < (by + 1) * side; ++y)
                for (int x = bx * side; x < (bx + 1) * side; ++x) {
                    bool near = false;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) near = near || bright(x + dx, y + dy);
                    if (near) continue;
                    sr += luminance(rad.at(x, y));
                    sp += luminance(path.at(x, y));
                    ++count;
                }
            if (count < side * side / 2) continue;  // mostly light: nothing left to compare
            EXPECT_NEAR(sr / sp, 1.0, 0.06) << "block (" << bx << ", " << by << "): radiosity "
                                            << sr / count << ", path " << sp / count;
        }
}

// The bare OBJ renders the light its JSON twin does: `candela render CornellBox-Original.obj
// -m path` (its own emitter, no default light; generated normals that keep the boxes boxes) and
// scenes/cornell-mcguire.json given the bare model's camera agree to 2 % in every channel.
TEST(MethodsAgree, BareObjAndItsJsonSceneRenderTheSameLight) {
    scene::Scene bare = io::load_scene(CANDELA_SOURCE_DIR
                                       "/assets/cornell-box/mcguire/CornellBox-Original.obj");
    scene::Scene json = io::load_scene(CANDELA_SOURCE_DIR "/scenes/cornell-mcguire.json");
    json.camera = bare.camera;
    render::Settings ro;
    ro.width = ro.height = 48;
    ro.spp = 64;
    const Vec3f a = testing::film_mean(app::make_method("path")->render(bare, ro));
    const Vec3f b = testing::film_mean(app::make_method("path")->render(json, ro));
    for (int c = 0; c < 3; ++c) {
        EXPECT_GT(b[c], 0.005f) << c;
        EXPECT_NEAR(a[c] / b[c], 1.0f, 0.02f) << "channel " << c << ": bare " << a[c]
                                               << ", json " << b[c];
    }
}

}  // namespace
}  // namespace candela
