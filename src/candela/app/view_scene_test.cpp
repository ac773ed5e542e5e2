// The viewer's edits (app/view_scene.h): each reaches the picture, equals a one-shot render of
// the edited scene, and undoing it gives the first picture back bit for bit.
#include "candela/app/view_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "candela/app/methods.h"
#include "candela/film/film.h"
#include "candela/io/load.h"

namespace candela::app {
namespace {

const std::string kScene = std::string(CANDELA_SOURCE_DIR) + "/tests/viewer/marked.json";

render::Settings small() {
    render::Settings s;
    s.width = 64;
    s.height = 48;
    s.spp = 1;
    return s;
}

std::vector<uint8_t> picture(ViewScene& vs, const std::string& method) {
    const render::View view = render::scene_view(vs.scene(), vs.settings());
    film::Frame frame;
    vs.session(method).render(view, 0, view.spp, frame, nullptr);
    return film::to_srgb8(frame.image());
}

std::vector<uint8_t> one_shot(const scene::Scene& scene, const std::string& method) {
    return film::to_srgb8(make_method(method)->render(scene, small()));
}

TEST(ViewScene, AMaterialEditReachesEveryMethodAndEqualsAOneShotRenderOfTheEditedScene) {
    ViewScene vs(io::load_scene(kScene), small());
    for (const std::string method : {"phong", "path"}) {
        const auto before = picture(vs, method);
        EXPECT_TRUE(vs.prepared(method));
        scene::Material grey = vs.scene().materials[0];
        const scene::Material original = grey;
        grey.kd = {0.1f, 0.6f, 0.1f};  // green
        const int64_t v = vs.version();
        vs.set_material(0, grey);
        EXPECT_GT(vs.version(), v);
        EXPECT_FALSE(vs.prepared(method)) << "an edit must drop the sessions of the old scene";
        const auto after = picture(vs, method);
        EXPECT_FALSE(after == before) << method;
        EXPECT_TRUE(after == one_shot(vs.scene(), method)) << method;
        vs.set_material(0, original);
        EXPECT_TRUE(picture(vs, method) == before) << method;
    }
}

TEST(ViewScene, TheLightsIntensityAndFogChangeThePictureAndComeBack) {
    ViewScene vs(io::load_scene(kScene), small());
    const auto before = picture(vs, "phong");
    scene::Light l = vs.scene().lights[0];
    const scene::Light original = l;
    l.diffuse = l.diffuse * 0.25f;
    vs.set_light(0, l);
    const auto dim = picture(vs, "phong");
    long sum_before = 0, sum_dim = 0;
    for (size_t i = 0; i < before.size(); ++i) {
        sum_before += before[i];
        sum_dim += dim[i];
    }
    EXPECT_LT(sum_dim, sum_before) << "a quarter of the intensity must darken the picture";
    vs.set_light(0, original);
    EXPECT_TRUE(picture(vs, "phong") == before);

    // The scene has no fog: on, a linear fog in the background colour from 2.5 to 10 units.
    EXPECT_FALSE(vs.fog());
    vs.set_fog(true, 2.5f, 10);
    EXPECT_TRUE(vs.fog());
    EXPECT_EQ(vs.scene().fog.mode, scene::Fog::Mode::kLinear);
    const auto fogged = picture(vs, "phong");
    EXPECT_FALSE(fogged == before);
    EXPECT_TRUE(fogged == one_shot(vs.scene(), "phong"));
    vs.set_fog(false, 2.5f, 10);
    EXPECT_TRUE(picture(vs, "phong") == before);
}

TEST(ViewScene, TurningALightKeepsItsDistanceToThePivotAndTurnsItsAreaShapeWithIt) {
    scene::Scene s = io::load_scene(kScene);
    ViewScene vs(s, small());
    const Vec3f pivot{0, 0, 0};
    const Vec3f p0 = vs.scene().lights[0].position;  // (1, 3, 6)
    const Quat quarter = axis_angle({0, 1, 0}, std::numbers::pi / 2);
    vs.turn_light(0, quarter, pivot);
    const Vec3f p1 = vs.scene().lights[0].position;
    EXPECT_NEAR(length(p1 - pivot), length(p0 - pivot), 1e-5f);
    // A quarter turn about +y, counter-clockwise seen from above: (x, z) → (z, −x).
    EXPECT_NEAR(p1.x, 6, 1e-5f);
    EXPECT_NEAR(p1.y, 3, 1e-5f);
    EXPECT_NEAR(p1.z, -1, 1e-5f);

    // An area light: its quad shape turns with it (the shape's centre follows the light).
    scene::Scene a = io::load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json");
    int light = -1;
    for (size_t i = 0; i < a.lights.size(); ++i)
        if (a.lights[i].type == scene::LightType::kArea && a.lights[i].shape >= 0) light = int(i);
    ASSERT_GE(light, 0) << "the Cornell box has an area light";
    ViewScene va(a, small());
    const scene::Light& l = va.scene().lights[size_t(light)];
    const Vec3f centre = va.scene().camera.look_at;
    const Quat tilt = axis_angle({1, 0, 0}, 0.3);
    va.turn_light(light, tilt, centre);
    const scene::Shape& quad = va.scene().shapes[size_t(l.shape)];
    const Vec3f shape_centre = transform_point(quad.world_from_object, quad.center);
    EXPECT_NEAR(length(shape_centre - l.position), 0, 1e-4f)
        << "the quad must stay where the light is";
    const Vec3f n = normalize(cross(transform_vector(quad.world_from_object, quad.u),
                                    transform_vector(quad.world_from_object, quad.v)));
    EXPECT_NEAR(std::abs(dot(n, normalize(cross(l.u, l.v)))), 1, 1e-4f);
}

// Radiosity's build-up (docs/viewer.md): the solution after one shot is not the one after two,
// each is what a render stopped after that many shots gives, and drop() forgets it.
TEST(ViewScene, RadiositySolutionsAfterMoreShotsDiffer) {
    render::Settings s;
    s.width = 32;
    s.height = 32;
    s.spp = 1;
    ViewScene vs(io::load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json"), s);
    const render::View view = render::scene_view(vs.scene(), vs.settings());
    film::Frame frame;
    vs.radiosity_after(1).render(view, 0, 1, frame, nullptr);
    const auto one = film::to_srgb8(frame.image());
    vs.radiosity_after(2).render(view, 0, 1, frame, nullptr);
    const auto two = film::to_srgb8(frame.image());
    EXPECT_FALSE(one == two) << "a second shot must add light";
    render::Settings two_shots = s;
    two_shots.radiosity.iterations = 2;
    EXPECT_TRUE(two == film::to_srgb8(make_method("radiosity")->render(vs.scene(), two_shots)));
    EXPECT_TRUE(vs.prepared("radiosity"));
    vs.drop("radiosity");
    EXPECT_FALSE(vs.prepared("radiosity"));
}

TEST(ViewScene, ViewRotationsBecomeWorldRotationsThroughTheCameraOrientation) {
    // A camera turned a quarter about +y: its view x axis is the world's −z.
    const Quat o = axis_angle({0, 1, 0}, std::numbers::pi / 2);
    const Quat view_about_x = axis_angle({1, 0, 0}, 0.5);
    const Quat w = world_rotation(o, view_about_x);
    const Vec3d axis = rotate(o, Vec3d{1, 0, 0});
    EXPECT_NEAR(axis.z, -1, 1e-12);
    // w turns about that axis: it leaves it fixed and turns the world's y by 0.5 rad.
    const Vec3d fixed = rotate(w, axis);
    EXPECT_NEAR(fixed.x, axis.x, 1e-12);
    EXPECT_NEAR(fixed.z, axis.z, 1e-12);
    EXPECT_NEAR(rotation_angle(w), 0.5, 1e-12);
    EXPECT_TRUE(hdr_method("path"));
    EXPECT_FALSE(hdr_method("phong"));
}

}  // namespace
}  // namespace candela::app
