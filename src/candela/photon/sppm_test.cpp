// Stochastic progressive photon mapping (photon/sppm.h): the radius rule, agreement with the path
// tracer on the Cornell box, determinism across thread counts and pass splits, and a ball lens's
// caustic at its paraxial focus.
#include "candela/photon/sppm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "candela/core/parallel.h"
#include "candela/render/session.h"
#include "candela/trace/path.h"
#include "support/film_mean.h"
#include "support/test_scenes.h"

namespace candela::photon {
namespace {

// The Cornell-box test's SPPM budget: passes and photons per pass.
constexpr int kCornellPasses = 64;
constexpr int kCornellPhotons = 50000;

// The rule by hand: N = 0, R² = 1; M = 3 photons bringing 3 → N = 2, R² = τ-factor = 2/3,
// τ = 3·2/3 = 2; a pass with no photon changes nothing; M = 6 bringing 6 → N = 6, factor 6/8.
TEST(SppmUpdate, RadiusShrinksByTheRuleOfHachisukaAndJensen) {
    SppmPixel px{0, 1, Vec3f()};
    sppm_update(&px, 3, Vec3f(3), 2.0f / 3.0f);
    EXPECT_FLOAT_EQ(px.n, 2);
    EXPECT_FLOAT_EQ(px.r2, 2.0f / 3.0f);
    EXPECT_FLOAT_EQ(px.tau.x, 2);
    sppm_update(&px, 0, Vec3f(5), 2.0f / 3.0f);
    EXPECT_FLOAT_EQ(px.n, 2);
    EXPECT_FLOAT_EQ(px.r2, 2.0f / 3.0f);
    sppm_update(&px, 6, Vec3f(6), 2.0f / 3.0f);
    EXPECT_FLOAT_EQ(px.n, 6);
    EXPECT_FLOAT_EQ(px.r2, 0.5f);
    EXPECT_FLOAT_EQ(px.tau.x, 6);
}

// With photons of density λ per pass and irradiance-like flux E per unit area (a pass brings
// M = λ·πR² photons and Φ = E·πR²), the rule makes R² fall as K^(α−1) (Hachisuka, Ogaki & Jensen
// 2008, §4.3) and τ/(πR²K) converge to E: the estimate is consistent.
TEST(SppmUpdate, RadiusFallsAsKToTheAlphaMinusOneAndTheEstimateConverges) {
    const float alpha = 2.0f / 3.0f, lambda = 50, e = 0.7f;
    SppmPixel px{0, 1, Vec3f()};
    double r2_at_1000 = 0;
    const int kPasses = 100000;
    for (int k = 1; k <= kPasses; ++k) {
        const float area = kPi * px.r2;
        sppm_update(&px, lambda * area, Vec3f(e * area), alpha);
        if (k == 1000) r2_at_1000 = px.r2;
    }
    const double slope = std::log(double(px.r2) / r2_at_1000) / std::log(double(kPasses) / 1000);
    std::printf("R² slope %.4f (α − 1 = %.4f), estimate %.5f (E = %.5f)\n", slope, alpha - 1,
                px.tau.x / (kPi * px.r2 * kPasses), e);
    EXPECT_NEAR(slope, alpha - 1, 0.01);
    EXPECT_NEAR(px.tau.x / (kPi * px.r2 * kPasses), e, 1e-3 * e);
}

film::Film render_sppm(const scene::Scene& s) { return make_sppm_method()->render(s, {}); }

// McGuire's diffuse box (no lid, one-sided emission): SPPM's mean within 1 % of the path
// tracer's at high spp, channel by channel.
TEST(SppmRender, CornellBoxMeanWithinOnePercentOfThePathTracer) {
    scene::Scene s = testing::cornell_box_one_emitter(16);
    s.settings.width = 32;
    s.settings.height = 32;
    s.settings.spp = 1024;
    const Vec3f path = testing::film_mean(trace::make_path_method()->render(s, {}));
    s.settings.spp = kCornellPasses;
    s.settings.sppm.photons = kCornellPhotons;
    s.settings.sppm.max_depth = 16;
    const Vec3f sppm = testing::film_mean(render_sppm(s));
    std::printf(
        "cornell box: sppm mean %.4f %.4f %.4f (%d passes of %d photons), path %.4f %.4f "
        "%.4f (1024 spp)\n",
        sppm.x, sppm.y, sppm.z, kCornellPasses, kCornellPhotons, path.x, path.y, path.z);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sppm[c], path[c], 0.01f * path[c]) << c;
}

// The same bits at one and two threads, and for passes 1 + 1 + 2 as for one pass of 4; fewer
// passes are another image (so the comparison can fail).
TEST(SppmRender, SameBitsAtOneAndTwoThreadsAndAnyPassSplit) {
    scene::Scene s = testing::cornell_box_one_emitter(8);
    s.settings.width = 24;
    s.settings.height = 16;
    s.settings.spp = 4;
    s.settings.sppm.photons = 20000;
    const auto session = make_sppm_method()->prepare(s, {});
    const render::View v = render::scene_view(s, {});
    film::Frame one, split, fewer;
    set_thread_count(1);
    session->render(v, 0, 4, one, nullptr);
    set_thread_count(2);
    for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {2, 4}}) session->render(v, a, b, split, nullptr);
    session->render(v, 0, 3, fewer, nullptr);
    set_thread_count(0);
    const film::Film x = one.image(), y = split.image(), z = fewer.image();
    ASSERT_EQ(x.rgb.size(), y.rgb.size());
    EXPECT_EQ(one.samples, 4);
    EXPECT_EQ(split.samples, 4);
    EXPECT_EQ(std::memcmp(x.rgb.data(), y.rgb.data(), x.rgb.size() * sizeof(Vec3f)), 0);
    EXPECT_NE(std::memcmp(x.rgb.data(), z.rgb.data(), x.rgb.size() * sizeof(Vec3f)), 0);
}

// A glass ball (radius R = 1, n = 1.5) under parallel light travelling −y focuses it on a white
// plane below; the paraxial focus lies at f = nR/(2(n − 1)) = 1.5 R from the centre. Marginal
// rays cross the axis nearer (spherical aberration), paraxial ones at f, and none beyond it, so
// the axis carries the brightest light up to f and only there. A measurement over a small patch
// (here a pixel, ~0.013 R across, ~0.02 R along the plane's slope, and the SPPM radius) peaks
// slightly short of f: a ray-traced model of the same lens (two refractions, no Fresnel)
// gives the brightest 0.01 R disc at 1.45 R and the brightest 0.02 R disc at 1.40 R. The test
// scans receiving planes at 1.3 … 1.7 R, renders each with SPPM (a camera at 35° above the plane,
// beside the ball), and asserts that the brightest pixel near the axis is brightest on a plane in
// [f − 0.1 R, f], and that the planes beyond f are at least twice dimmer.
TEST(SppmRender, BallLensCausticPeaksAtTheParaxialFocus) {
    const float n = 1.5f, r = 1.0f, f = n * r / (2 * (n - 1));
    auto peak_at = [&](float z) {
        scene::Scene s;
        scene::Material glass;
        glass.kd = Vec3f(0);
        glass.kt = Vec3f(1);
        glass.ior = n;
        scene::Material white;
        white.kd = Vec3f(0.8f);
        s.materials = {glass, white};
        scene::Shape ball;
        ball.type = scene::ShapeType::kSphere;
        ball.radius = r;
        ball.material = 0;
        scene::Shape plane;
        plane.type = scene::ShapeType::kQuad;
        plane.center = Vec3f(0, -z, 0);
        plane.u = Vec3f(1, 0, 0);
        plane.v = Vec3f(0, 0, -1);  // u × v = +y: the front faces the ball
        plane.material = 1;
        s.shapes = {ball, plane};
        scene::Light sun;
        sun.type = scene::LightType::kDirectional;
        sun.direction = Vec3f(0, -1, 0);
        s.lights.push_back(sun);
        const float elevation = 35 * kPi / 180;
        s.camera.look_at = Vec3f(0, -z, 0);
        s.camera.position =
            s.camera.look_at + Vec3f(0, std::sin(elevation), std::cos(elevation)) * 3;
        s.camera.fov_y_deg = 8;
        s.settings.width = s.settings.height = 33;
        s.settings.spp = 8;
        s.settings.sppm.photons = 100000;
        s.settings.sppm.radius = 0.005f;
        const film::Film img = render_sppm(s);
        float peak = 0;
        for (int y = 12; y <= 20; ++y)
            for (int x = 12; x <= 20; ++x) peak = std::max(peak, img.rgb[size_t(y) * 33 + x].y);
        return peak;
    };
    const float planes[] = {1.3f, 1.4f, 1.45f, 1.5f, 1.6f, 1.7f};
    float best = 0, best_z = 0, beyond = 0;
    for (float z : planes) {
        const float p = peak_at(z);
        std::printf("ball lens: plane at %.2f R, peak %.3f\n", z, p);
        if (p > best) best = p, best_z = z;
        if (z > f + 1e-3f) beyond = std::max(beyond, p);
    }
    EXPECT_GE(best_z, f - 0.1f * r - 1e-4f);
    EXPECT_LE(best_z, f + 1e-4f);
    EXPECT_GT(best, 2 * beyond);
}


// A caustic seen through glass (L S D S E paths, which only a consistent photon method and the
// path tracer render without bias). A glass ball (R = 0.5, n = 1.5) under a square lamp (1.2
// wide, 2.1 above the ball) focuses its light on a white floor within the ball's own shadow, where
// next-event estimation finds little (shadow rays do not pass glass): the light there is almost
// all caustic. The camera
// looks at it through a vertical glass plate, so every camera ray reaches the floor through two
// refractions. The path tracer finds the caustic by BSDF sampling alone (its unbiased answer, at
// high spp); SPPM gathers the ball's photons at visible points behind the plate. Their means over
// the caustic (84 pixels) and over the image agree within 4 % and 2 %: at 2048 spp against 64
// passes of 50 000 photons the differences were −0.6 %, −0.1 %, +1.4 % (caustic) and +0.8 %,
// +0.3 %, +0.6 % (image) for seeds 1, 2, 3 — about 4σ of that spread; at 1024 spp the path
// tracer alone still moved by 2 % between seeds. (8192 spp: 0.837 on the inner caustic, SPPM at
// 512 passes 0.836.)
scene::Scene caustic_behind_glass() {
    scene::Scene s;
    scene::Material glass;
    glass.kd = Vec3f(0);
    glass.kt = Vec3f(1);
    glass.ior = 1.5f;
    scene::Material white;
    white.kd = Vec3f(0.8f);
    scene::Material lamp;
    lamp.kd = Vec3f(0);
    lamp.ke = Vec3f(5);
    s.materials = {glass, white, lamp};
    scene::Shape ball;
    ball.type = scene::ShapeType::kSphere;
    ball.center = Vec3f(0, 0.9f, 0);
    ball.radius = 0.5f;
    ball.material = 0;
    scene::Shape plate;
    plate.type = scene::ShapeType::kBox;
    plate.box_min = Vec3f(-1.5f, 0, 1.8f);
    plate.box_max = Vec3f(1.5f, 2.5f, 2.0f);
    plate.material = 0;
    scene::Shape floor;
    floor.type = scene::ShapeType::kQuad;
    floor.u = Vec3f(4, 0, 0);
    floor.v = Vec3f(0, 0, -4);  // u × v = +y
    floor.material = 1;
    scene::Shape light;
    light.type = scene::ShapeType::kQuad;
    light.center = Vec3f(0, 3, 0);
    light.u = Vec3f(1.2f, 0, 0);
    light.v = Vec3f(0, 0, 1.2f);  // u × v = −y: the front faces the floor
    light.material = 2;
    s.shapes = {ball, plate, floor, light};
    s.camera.position = Vec3f(0, 2.2f, 3.2f);
    s.camera.look_at = Vec3f(0, 0, 0);
    s.camera.fov_y_deg = 14;
    s.settings.width = s.settings.height = 24;
    s.settings.path.max_depth = 12;
    s.settings.sppm.max_depth = 12;
    return s;
}

TEST(SppmRender, CausticSeenThroughGlassConvergesToThePathTracer) {
    scene::Scene s = caustic_behind_glass();
    s.settings.spp = 2048;
    const film::Film path = trace::make_path_method()->render(s, {});
    s.settings.spp = 64;
    s.settings.sppm.photons = 50000;
    const film::Film sppm = render_sppm(s);
    auto mean_over = [](const film::Film& f, int x0, int x1, int y0, int y1) {
        double sum = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) sum += f.rgb[size_t(y) * f.width + x].y;
        return sum / ((x1 - x0) * (y1 - y0));
    };
    // The caustic: pixels x 6–17, y 10–16 (radiance 0.5–0.9 there, under 0.1 around it).
    const double pc = mean_over(path, 6, 18, 10, 17), sc = mean_over(sppm, 6, 18, 10, 17);
    const double ring = mean_over(path, 0, 24, 19, 24);  // the floor in front of it
    const double pa = mean_over(path, 0, 24, 0, 24), sa = mean_over(sppm, 0, 24, 0, 24);
    std::printf("caustic through glass: caustic sppm %.4f path %.4f (%+.2f %%), floor in front "
                "%.4f; image sppm %.4f path %.4f (%+.2f %%)\n",
                sc, pc, 100 * (sc / pc - 1), ring, sa, pa, 100 * (sa / pa - 1));
    EXPECT_GT(pc, 8 * ring);  // the region is the caustic: the test measures L S D S E light
    EXPECT_NEAR(sc, pc, 0.04 * pc);
    EXPECT_NEAR(sa, pa, 0.02 * pa);
}

}  // namespace
}  // namespace candela::photon
