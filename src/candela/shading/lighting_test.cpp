// The OpenGL 2.1 §2.14.1 lighting equation, term by term, against values computed by hand.
#include "candela/shading/lighting.h"

#include <gtest/gtest.h>

#include <cmath>

namespace candela::shading {
namespace {

constexpr float kEps = 1e-5f;

void expect_rgb(Vec3f got, Vec3f want, float eps = kEps) {
    EXPECT_NEAR(got.x, want.x, eps);
    EXPECT_NEAR(got.y, want.y, eps);
    EXPECT_NEAR(got.z, want.z, eps);
}

// A material with only one term switched on.
GLMaterial only(Vec3f GLMaterial::*term, Vec3f value) {
    GLMaterial m;
    m.ambient = m.diffuse = m.specular = m.emission = Vec3f{};
    m.*term = value;
    return m;
}

LightModel dark_model() {
    LightModel lm;
    lm.global_ambient = {};
    return lm;
}

TEST(Lighting, EmissionPlusGlobalAmbientWithoutLights) {
    LightModel lm;
    lm.global_ambient = {0.2f, 0.4f, 0.6f};
    GLMaterial m;
    m.ambient = {0.5f, 0.5f, 1.0f};
    m.emission = {0.1f, 0, 0};
    m.alpha = 0.25f;
    Vec4f c = light_point(lm, {}, m, {0, 0, 0}, {0, 0, 1});
    expect_rgb(c.xyz(), {0.1f + 0.1f, 0.2f, 0.6f});
    EXPECT_FLOAT_EQ(c.w, 0.25f);  // alpha is the material's diffuse alpha
}

TEST(Lighting, DiffuseIsLambertCosine) {
    GLLight L;
    L.diffuse = {1, 0.5f, 0.25f};
    L.position = {1, 0, 1, 0};  // directional, 45° off the normal
    GLMaterial m = only(&GLMaterial::diffuse, {0.5f, 0.5f, 0.5f});
    Vec3f c = light_contribution(dark_model(), L, m, {0, 0, 0}, {0, 0, 1});
    float cos45 = std::sqrt(0.5f);
    expect_rgb(c, Vec3f{0.5f, 0.25f, 0.125f} * cos45);
}

TEST(Lighting, UnnormalizedNormalScalesTheDotProducts) {
    // Without GL_NORMALIZE the normal's length is not corrected (GL 2.1 §2.11.3).
    GLLight L;
    L.position = {0, 0, 1, 0};
    GLMaterial m = only(&GLMaterial::diffuse, {0.25f, 0.25f, 0.25f});
    Vec3f c = light_contribution(dark_model(), L, m, {0, 0, 0}, {0, 0, 2});
    expect_rgb(c, Vec3f(0.5f));
}

TEST(Lighting, BlinnPhongHalfVectorWithInfiniteViewer) {
    GLLight L;
    L.position = {1, 0, 1, 0};
    GLMaterial m = only(&GLMaterial::specular, {1, 1, 1});
    m.shininess = 10;
    Vec3f c = light_contribution(dark_model(), L, m, {0, 0, 0}, {0, 0, 1});
    // ĥ = normalize(VP + (0,0,1)) lies at 22.5° from n.
    expect_rgb(c, Vec3f(std::pow(std::cos(radians(22.5f)), 10.0f)));
}

TEST(Lighting, PhongReflectionVectorTerm) {
    LightModel lm = dark_model();
    lm.highlight = scene::Highlight::kPhong;
    GLLight L;
    L.position = {1, 0, 1, 0};
    GLMaterial m = only(&GLMaterial::specular, {1, 1, 1});
    m.shininess = 10;
    Vec3f c = light_contribution(lm, L, m, {0, 0, 0}, {0, 0, 1});
    // R = 2(n·l)n − l is 45° on the other side of n; R·V = cos 45°.
    expect_rgb(c, Vec3f(std::pow(std::sqrt(0.5f), 10.0f)));
}

TEST(Lighting, NoHighlightOnTheUnlitSide) {
    GLLight L;
    L.position = {0.2f, 0, -1, 0};  // below the surface
    L.ambient = {0.5f, 0.5f, 0.5f};
    GLMaterial m;
    m.ambient = {1, 1, 1};
    m.diffuse = {1, 1, 1};
    m.specular = {1, 1, 1};
    m.shininess = 0;  // (n·h)^0 = 1 would light it, were f_i not 0
    Vec3f c = light_contribution(dark_model(), L, m, {0, 0, 0}, {0, 0, 1});
    expect_rgb(c, Vec3f(0.5f));  // the light's ambient term only
}

TEST(Lighting, ZeroShininessGivesConstantHighlightOnTheLitSide) {
    GLLight L;
    L.position = {0, 1, 0.01f, 0};  // grazing, but lit
    GLMaterial m = only(&GLMaterial::specular, {0.5f, 0.5f, 0.5f});
    m.shininess = 0;
    expect_rgb(light_contribution(dark_model(), L, m, {0, 0, 0}, {0, 0, 1}), Vec3f(0.5f));
}

TEST(Lighting, AttenuationAppliesToPositionalLightsIncludingAmbient) {
    GLLight L;
    L.position = {0, 0, 2, 1};
    L.kc = 1;
    L.kl = 0.5f;
    L.kq = 0.25f;  // d = 2: 1 + 1 + 1 = 3
    L.ambient = {0.3f, 0.3f, 0.3f};
    L.diffuse = {0.6f, 0.6f, 0.6f};
    GLMaterial m;
    m.ambient = {1, 1, 1};
    m.diffuse = {1, 1, 1};
    m.specular = {};
    Vec3f c = light_contribution(dark_model(), L, m, {0, 0, 0}, {0, 0, 1});
    expect_rgb(c, Vec3f((0.3f + 0.6f) / 3.0f));
    // A directional light ignores the constants.
    L.position = {0, 0, 1, 0};
    expect_rgb(light_contribution(dark_model(), L, m, {0, 0, 0}, {0, 0, 1}), Vec3f(0.9f));
}

TEST(Lighting, HomogeneousLightPositionIsDividedByW) {
    GLLight L;
    L.position = {0, 0, 4, 2};  // the point (0,0,2)
    L.kq = 1;
    L.kc = 0;
    GLMaterial m = only(&GLMaterial::diffuse, {1, 1, 1});
    expect_rgb(light_contribution(dark_model(), L, m, {0, 0, 0}, {0, 0, 1}), Vec3f(0.25f));
}

TEST(Lighting, SpotConeAndExponent) {
    GLLight L;
    L.position = {0, 0, 1, 1};
    L.spot_direction = {0, 0, -3};  // not unit length: GL normalizes it
    L.spot_cutoff_deg = 30;
    L.spot_exponent = 2;
    GLMaterial m = only(&GLMaterial::ambient, {1, 1, 1});
    L.ambient = {1, 1, 1};
    // At (0.5,0,0) the angle to the axis is atan(0.5) = 26.57° < 30°: spot = cos²(26.57°) = 0.8.
    expect_rgb(light_contribution(dark_model(), L, m, {0.5f, 0, 0}, {0, 0, 1}), Vec3f(0.8f));
    // At (1,0,0) it is 45°: outside the cone.
    expect_rgb(light_contribution(dark_model(), L, m, {1, 0, 0}, {0, 0, 1}), Vec3f(0));
    // Cutoff 180 means no spot at all, even behind the light.
    L.spot_cutoff_deg = 180;
    expect_rgb(light_contribution(dark_model(), L, m, {0, 0, 5}, {0, 0, 1}), Vec3f(1));
}

TEST(Lighting, LocalViewerUsesTheDirectionToTheEye) {
    GLLight L;
    L.position = {0, 0, 1, 0};
    GLMaterial m = only(&GLMaterial::specular, {1, 1, 1});
    m.shininess = 8;
    Vec3f p{3, 0, -3}, n{0, 0, 1};
    LightModel lm = dark_model();
    expect_rgb(light_contribution(lm, L, m, p, n), Vec3f(1));  // infinite viewer: ĥ = n
    lm.local_viewer = true;
    // V = normalize(eye − p) is 45° from n, so ĥ is 22.5° from n.
    expect_rgb(light_contribution(lm, L, m, p, n), Vec3f(std::pow(std::cos(radians(22.5f)), 8.0f)));
}

TEST(Lighting, SumsOverLightsPlusEmissionAndAmbient) {
    LightModel lm;
    lm.global_ambient = {0.1f, 0.1f, 0.1f};
    GLMaterial m;  // GL defaults: ambient 0.2, diffuse 0.8
    GLLight a, b;
    a.position = {0, 0, 1, 0};
    b.position = {1, 0, 0, 0};  // perpendicular: contributes nothing
    b.ambient = {0.5f, 0, 0};
    GLLight lights[2] = {a, b};
    Vec4f c = light_point(lm, lights, m, {0, 0, 0}, {0, 0, 1});
    expect_rgb(c.xyz(), Vec3f(0.02f + 0.8f) + Vec3f(0.1f, 0, 0));
}

TEST(Lighting, ColorMaterialReplacesTheChosenProperty) {
    GLMaterial m;
    Vec4f c{0.1f, 0.2f, 0.3f, 0.5f};
    expect_rgb(apply_color_material(m, ColorMaterial::kAmbient, c).ambient, c.xyz());
    expect_rgb(apply_color_material(m, ColorMaterial::kAmbient, c).diffuse, m.diffuse);
    GLMaterial d = apply_color_material(m, ColorMaterial::kDiffuse, c);
    expect_rgb(d.diffuse, c.xyz());
    EXPECT_FLOAT_EQ(d.alpha, 0.5f);
    expect_rgb(apply_color_material(m, ColorMaterial::kSpecular, c).specular, c.xyz());
    expect_rgb(apply_color_material(m, ColorMaterial::kEmission, c).emission, c.xyz());
    GLMaterial ad = apply_color_material(m, ColorMaterial::kAmbientAndDiffuse, c);
    expect_rgb(ad.ambient, c.xyz());
    expect_rgb(ad.diffuse, c.xyz());
}

TEST(Lighting, SceneLightsAreMovedIntoTheEyeFrame) {
    Mat4 view = look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
    scene::Light sun;
    sun.type = scene::LightType::kDirectional;
    sun.direction = {0, -1, 0};  // shining down
    GLLight g = to_gl_light(sun, view);
    EXPECT_EQ(g.position.w, 0);
    expect_rgb(g.position.xyz(), {0, 1, 0});
    scene::Light spot;
    spot.type = scene::LightType::kSpot;
    spot.position = {0, 0, 2};
    spot.spot_direction = {0, 0, -1};
    spot.spot_cutoff_deg = 20;
    g = to_gl_light(spot, view);
    EXPECT_EQ(g.position.w, 1);
    expect_rgb(g.position.xyz(), {0, 0, -3});
    expect_rgb(g.spot_direction, {0, 0, -1});
    EXPECT_EQ(g.spot_cutoff_deg, 20);
}

// An area light lights the side of u × v only, with a small Lambertian emitter's cosine lobe:
// a white surface facing it at emission angle θ gets I·cosθ; behind its plane nothing. A
// two-sided one lights all round, as a point light.
TEST(Lighting, AreaLightsLightTheirFrontSideWithACosineLobe) {
    scene::Light l;
    l.type = scene::LightType::kArea;
    l.position = {0, 2, 0};
    l.u = {1, 0, 0};
    l.v = {0, 0, 1};  // u × v = −y: the front faces down
    l.diffuse = Vec3f(1);
    l.specular = Vec3f(0);
    const GLMaterial white = only(&GLMaterial::diffuse, Vec3f(1));
    const LightModel lm = dark_model();
    // Below, 60° off the light's axis, the receiver facing the light.
    const Vec3f below = Vec3f(0, 2, 0) + normalize(Vec3f(std::sqrt(3.0f), -1, 0)) * 2.0f;
    const Vec3f to_light = normalize(l.position - below);
    const GLLight g = to_gl_light(l, Mat4::identity());
    expect_rgb(light_contribution(lm, g, white, below, to_light), Vec3f(0.5f));  // cos 60°
    const Vec3f above{0.5f, 3, 0};
    const Vec3f up_n = normalize(l.position - above);
    expect_rgb(light_contribution(lm, g, white, above, up_n), Vec3f(0));
    l.two_sided = true;
    expect_rgb(light_contribution(lm, to_gl_light(l, Mat4::identity()), white, above, up_n),
               Vec3f(1));
}

TEST(Lighting, FogFactorsFollowGL) {
    scene::Fog f;
    f.mode = scene::Fog::Mode::kLinear;
    f.start = 2;
    f.end = 10;
    EXPECT_FLOAT_EQ(fog_factor(f, 6), 0.5f);
    EXPECT_FLOAT_EQ(fog_factor(f, 1), 1);   // clamped
    EXPECT_FLOAT_EQ(fog_factor(f, 20), 0);  // clamped
    f.mode = scene::Fog::Mode::kExp;
    f.density = 0.5f;
    EXPECT_NEAR(fog_factor(f, 3), std::exp(-1.5f), 1e-6);
    f.mode = scene::Fog::Mode::kExp2;
    EXPECT_NEAR(fog_factor(f, 3), std::exp(-2.25f), 1e-6);
    f.mode = scene::Fog::Mode::kNone;
    EXPECT_EQ(fog_factor(f, 100), 1);
}

}  // namespace
}  // namespace candela::shading
