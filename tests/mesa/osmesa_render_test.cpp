// Checks of the OSMesa harness itself, independent of Candela's rasterizer: a quad facing the
// camera under a directional light (constant colour, so Gouraud is exact) must come out as
// shading::light_point predicts, background pixels as the clear colour, and fog as fog_factor.
#include "mesa/osmesa_render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "candela/shading/lighting.h"

namespace candela::mesa {
namespace {

// A 2×2 quad at z = 0 facing +z, camera on +z: fills the middle of the image.
scene::Scene quad_scene() {
    scene::Scene s;
    s.camera.position = {0, 0, 4};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_y_deg = 45;
    s.background = {0.1f, 0.2f, 0.3f};
    scene::Material m;
    m.ka = {0.2f, 0.3f, 0.4f};
    m.kd = {0.6f, 0.5f, 0.4f};
    m.ks = {0.5f, 0.5f, 0.5f};
    m.ke = {0.05f, 0.0f, 0.1f};
    m.shininess = 20;
    s.materials.push_back(m);
    scene::Shape q;
    q.type = scene::ShapeType::kQuad;
    q.center = {0, 0, 0};
    q.u = {2, 0, 0};
    q.v = {0, 2, 0};
    s.shapes.push_back(q);
    scene::Light l;
    l.type = scene::LightType::kDirectional;
    l.direction = normalize(Vec3f{-0.3f, -0.4f, -1.0f});
    l.ambient = {0.1f, 0.1f, 0.1f};
    l.diffuse = {0.9f, 0.8f, 0.7f};
    l.specular = {1, 1, 1};
    s.lights.push_back(l);
    s.global_ambient = {0.2f, 0.2f, 0.2f};
    return s;
}

uint8_t to8(float v) {
    return static_cast<uint8_t>(std::nearbyint(std::clamp(v, 0.0f, 1.0f) * 255));
}

Vec3f expected_quad_colour(const scene::Scene& s) {
    shading::LightModel model;
    model.global_ambient = s.global_ambient;
    Mat4 eye_from_world = s.camera.eye_from_world();
    std::vector<shading::GLLight> lights;
    for (const scene::Light& l : s.lights)
        lights.push_back(shading::to_gl_light(l, eye_from_world));
    Vec3f p = transform_point(eye_from_world, {0, 0, 0});
    Vec4f c =
        shading::light_point(model, lights, shading::to_gl_material(s.materials[0]), p, {0, 0, 1});
    return clamp01(c.xyz());
}

void expect_pixel_near(const Image& img, int x, int y, Vec3f want, int tolerance) {
    const uint8_t* px = img.at(x, y);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(int(px[c]), int(to8(want[c])), tolerance)
            << "pixel (" << x << ", " << y << ") channel " << c;
}

TEST(OSMesaHarness, ReportsItsDriver) {
    Context ctx(8, 8);
    std::string r = ctx.renderer();
    EXPECT_FALSE(r.empty());
    std::printf("[ OSMesa   ] GL_RENDERER = %s; GL_VERSION = %s\n", r.c_str(),
                ctx.version().c_str());
}

TEST(OSMesaHarness, DirectionalLightOnQuadMatchesLightingEquation) {
    scene::Scene s = quad_scene();
    Image img = render(s, ShadeModel::kSmooth, 64, 48);
    ASSERT_EQ(img.width, 64);
    ASSERT_EQ(img.height, 48);
    expect_pixel_near(img, 32, 24, expected_quad_colour(s), 1);
    expect_pixel_near(img, 0, 0, s.background, 0);
    expect_pixel_near(img, 63, 47, s.background, 0);
}

TEST(OSMesaHarness, RowZeroIsTheTop) {
    // Only the top half of the view holds the quad: raise it above the camera's axis.
    scene::Scene s = quad_scene();
    s.shapes[0].center = {0, 1.5f, 0};
    Image img = render(s, ShadeModel::kSmooth, 64, 48);
    expect_pixel_near(img, 32, 6, expected_quad_colour(s), 1);
    expect_pixel_near(img, 32, 44, s.background, 0);
}

TEST(OSMesaHarness, LinearFogUsesEyeDepth) {
    scene::Scene s = quad_scene();
    s.fog.mode = scene::Fog::Mode::kLinear;
    s.fog.color = {0.9f, 0.9f, 0.9f};
    s.fog.start = 1;
    s.fog.end = 9;  // the quad sits at |z_eye| = 4: f = 5/8
    Image img = render(s, ShadeModel::kSmooth, 64, 48);
    float f = shading::fog_factor(s.fog, 4);
    Vec3f want = expected_quad_colour(s) * f + s.fog.color * (1 - f);
    expect_pixel_near(img, 32, 24, want, 1);
}

}  // namespace
}  // namespace candela::mesa
