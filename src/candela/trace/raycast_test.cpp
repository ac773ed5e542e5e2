// Ray casting against closed-form lighting and the AOVs.
#include <gtest/gtest.h>

#include <cmath>

#include "candela/core/error.h"
#include "candela/io/load.h"
#include "candela/raster/renderer.h"
#include "candela/shading/lighting.h"
#include "candela/trace/local.h"
#include "candela/trace/raycast.h"
#include "candela/app/methods.h"

namespace candela::trace {
namespace {

scene::Scene sphere_scene() {
    scene::Scene s;
    s.settings.width = 64;
    s.settings.height = 48;
    s.camera.position = {0, 0, 5};
    s.camera.look_at = {0, 0, 0};
    scene::Material m;
    m.kd = {0.5f, 0.25f, 1};
    m.ka = {0, 0, 0};
    m.ks = {0.5f, 0.5f, 0.5f};
    m.shininess = 20;
    s.materials.push_back(m);
    scene::Shape sph;
    sph.type = scene::ShapeType::kSphere;
    sph.radius = 1;
    s.shapes.push_back(sph);
    scene::Light l;
    l.type = scene::LightType::kPoint;
    l.position = {2, 3, 4};
    s.lights.push_back(l);
    s.global_ambient = {0.1f, 0.1f, 0.1f};
    s.background = {0.1f, 0.2f, 0.3f};
    return s;
}

// LocalShading shades in world space for a rigid camera: the same colours as GL's eye-space
// evaluation (lights through the model-view, viewer at the origin or along +z) to rounding, for
// every light kind, both viewer conventions and both highlight models; eye space when the view
// matrix is not rigid.
TEST(Raycast, WorldSpaceShadingEqualsTheEyeSpaceEquation) {
    scene::Scene s = sphere_scene();
    s.camera.position = {1.5f, 2, 4};
    s.camera.look_at = {0.2f, -0.1f, 0};
    scene::Light spot;
    spot.type = scene::LightType::kSpot;
    spot.position = {-2, 2, 1};
    spot.spot_direction = {1, -1, -0.5f};
    spot.spot_cutoff_deg = 40;
    spot.spot_exponent = 8;
    spot.kl = 0.2f;
    spot.ambient = {0.05f, 0.05f, 0.05f};
    s.lights.push_back(spot);
    scene::Light sun;
    sun.type = scene::LightType::kDirectional;
    sun.direction = {-0.3f, -1, -0.2f};
    s.lights.push_back(sun);
    const Mat4 eye = s.camera.eye_from_world();
    for (bool local_viewer : {false, true}) {
        for (scene::Highlight hl : {scene::Highlight::kBlinnPhong, scene::Highlight::kPhong}) {
            s.settings.local_viewer = local_viewer;
            s.settings.highlight = hl;
            const LocalShading ls(s, eye);
            EXPECT_TRUE(ls.world_frame);
            std::vector<shading::GLLight> gl;
            for (const scene::Light& l : s.lights) gl.push_back(shading::to_gl_light(l, eye));
            shading::LightModel model;
            model.global_ambient = s.global_ambient;
            model.local_viewer = local_viewer;
            model.highlight = hl;
            const shading::GLMaterial m = shading::to_gl_material(s.materials[0]);
            for (int i = 0; i < 200; ++i) {
                // Points on the unit sphere facing every way.
                const float a = 0.37f * float(i), b = std::acos(1 - 2 * (float(i) + 0.5f) / 200);
                const Vec3f n{std::sin(b) * std::cos(a), std::cos(b), std::sin(b) * std::sin(a)};
                accel::Hit hit;
                hit.p = n;
                hit.ng = hit.ns = n;
                hit.shape = 0;
                const SurfacePoint sp = surface_point(ls, hit, -n);
                const Vec3f got = local_unshadowed(ls, sp);
                const Vec3f want =
                    shading::light_point(model, gl, m, transform_point(eye, n),
                                         normalize(transform_normal(ls.world_from_eye, n)))
                        .xyz();
                EXPECT_NEAR(got.x, want.x, 2e-5f) << i;
                EXPECT_NEAR(got.y, want.y, 2e-5f) << i;
                EXPECT_NEAR(got.z, want.z, 2e-5f) << i;
            }
        }
    }
    EXPECT_FALSE(LocalShading(s, scale({1, 2, 1}) * eye).world_frame);
}

TEST(Raycast, CentrePixelMatchesTheLightingEquation) {
    scene::Scene s = sphere_scene();
    s.settings.width = 63;  // an odd size puts a pixel centre on the optical axis
    s.settings.height = 47;
    film::Film f = make_raycast_method()->render(s, {});
    ASSERT_EQ(f.width, 63);
    const Vec3f c = f.at(31, 23);
    // The hit is (0, 0, 1) with normal +z; in eye space (0, 0, −4), normal +z.
    Mat4 eye = s.camera.eye_from_world();
    shading::GLLight gl = shading::to_gl_light(s.lights[0], eye);
    shading::LightModel model;
    model.global_ambient = s.global_ambient;
    Vec4f e = shading::clamp_color(shading::light_point(
        model, std::span<const shading::GLLight>(&gl, 1), shading::to_gl_material(s.materials[0]),
        {0, 0, -4}, {0, 0, 1}));
    EXPECT_NEAR(c.x, e.x, 1e-4f);
    EXPECT_NEAR(c.y, e.y, 1e-4f);
    EXPECT_NEAR(c.z, e.z, 1e-4f);
    EXPECT_NEAR(f.depth[23 * 63 + 31], 4, 1e-4f);
    EXPECT_EQ(f.at(0, 0), s.background);
    EXPECT_TRUE(std::isinf(f.depth[0]));
}

TEST(Raycast, EveryStructureRendersTheSameImage) {
    scene::Scene s = sphere_scene();
    scene::Shape box;
    box.type = scene::ShapeType::kBox;
    box.world_from_object = translate({1.5f, -0.5f, -1}) * scale(Vec3f(0.5f));
    s.shapes.push_back(box);
    film::Film ref = make_raycast_method({accel::Kind::kBrute, Aov::kNone})->render(s, {});
    for (accel::Kind k : {accel::Kind::kBvh, accel::Kind::kGrid, accel::Kind::kOctree}) {
        film::Film f = make_raycast_method({k, Aov::kNone})->render(s, {});
        ASSERT_EQ(f.rgb.size(), ref.rgb.size());
        for (size_t i = 0; i < f.rgb.size(); ++i) ASSERT_EQ(f.rgb[i], ref.rgb[i]) << i;
    }
}

TEST(Raycast, Aovs) {
    scene::Scene s = sphere_scene();
    for (Aov a : {Aov::kNormal, Aov::kDepth, Aov::kPrimitive, Aov::kUv, Aov::kCost}) {
        film::Film f = make_raycast_method({accel::Kind::kBvh, a})->render(s, {});
        ASSERT_EQ(f.rgb.size(), size_t(64 * 48));
        const Vec3f c = f.at(32, 24);
        EXPECT_TRUE(is_finite(c));
        EXPECT_GT(max_component(c), 0.0f) << int(a);
        if (a == Aov::kNormal) {
            EXPECT_NEAR(c.z, 1.0f, 0.05f);
        }
    }
    EXPECT_EQ(app::parse_aov("cost"), Aov::kCost);
    EXPECT_THROW(app::parse_aov("albedo"), Error);
}

// With no shadows, ray casting a mesh is the rasterizer's Phong shading by another route: both
// interpolate the vertex normals at the same surface point and call the same lighting code.
TEST(Raycast, MatchesRasterizedPhongShadingOfTheSameMeshes) {
    for (const char* name : {"bunny.json", "shading.json", "cornell-box.json"}) {
        SCOPED_TRACE(name);
        scene::Scene s = io::load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/" + name);
        render::Settings opt;
        opt.width = 160;
        opt.height = 120;
        opt.spp = 1;
        film::Film ray = make_raycast_method()->render(s, opt);
        film::Film ras = raster::render_scene(s, raster::Shading::kPhong, opt);
        EXPECT_GE(film::fraction_within(film::to_linear8(ray), film::to_linear8(ras), 1), 0.99);
    }
}

}  // namespace
}  // namespace candela::trace
