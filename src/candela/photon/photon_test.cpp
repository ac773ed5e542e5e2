// Photon mapping (photon/photon.h): emitted power, the furnace, agreement with the path tracer on
// the Cornell box, determinism across thread counts.
#include "candela/photon/photon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "candela/accel/intersector.h"
#include "candela/core/parallel.h"
#include "candela/render/session.h"
#include "candela/trace/path.h"
#include "support/test_scenes.h"
#include "support/film_mean.h"

namespace candela::photon {
namespace {

scene::Scene one_quad_light(Vec3f ke, float w, float h) {
    scene::Scene s;
    scene::Material m;
    m.kd = Vec3f(0.5f);
    m.ke = ke;
    s.materials.push_back(m);
    scene::Shape q;
    q.type = scene::ShapeType::kQuad;
    q.center = Vec3f(0, 1, 0);
    q.u = Vec3f(w, 0, 0);
    q.v = Vec3f(0, 0, h);
    q.material = 0;
    s.shapes.push_back(q);
    return s;
}

// (a) The photons of a quad light carry π·ke·A and leave its front face, the side of u × v
// (−y here); a two-sided emitter's carry 2π·ke·A and leave each face half the time.
TEST(PhotonEmission, QuadLightPhotonsCarryItsPower) {
    for (const bool two_sided : {false, true}) {
        SCOPED_TRACE(two_sided ? "two-sided" : "front face");
        const Vec3f ke(1, 2, 4);
        scene::Scene s = one_quad_light(ke, 0.5f, 2);
        s.materials[0].emission_two_sided = two_sided;
        const PhotonEmitters emitters(s);
        const Vec3f want = ke * ((two_sided ? 2 : 1) * kPi * 0.5f * 2);
        EXPECT_NEAR(emitters.power().x, want.x, 1e-4f * want.x);
        EXPECT_NEAR(emitters.power().z, want.z, 1e-4f * want.z);
        constexpr int kCount = 10000;
        double sum[3] = {0, 0, 0};
        int up = 0;
        for (int i = 0; i < kCount; ++i) {
            const EmittedPhoton ph = emitters.emit(7, uint64_t(i), kCount);
            ASSERT_TRUE(ph.valid);
            for (int c = 0; c < 3; ++c) sum[c] += ph.power[c];
            EXPECT_NEAR(ph.o.y, 1.0f, 1e-5f);
            EXPECT_GT(dot(ph.d, ph.n), 0);
            up += ph.d.y > 0;
        }
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], want[c], 1e-3 * want[c]) << c;
        if (two_sided) {
            EXPECT_NEAR(double(up) / kCount, 0.5, 0.02);
        } else {
            EXPECT_EQ(up, 0);
        }
    }
}

// A point light of intensity I has radiant intensity π·I: power 4π·π·I; with a quad light beside
// it photons are chosen by power and still carry the total.
TEST(PhotonEmission, PointAndQuadLightsTogetherCarryTheirPower) {
    scene::Scene s = one_quad_light(Vec3f(1), 1, 1);
    scene::Light l;
    l.type = scene::LightType::kPoint;
    l.position = Vec3f(0, 3, 0);
    l.diffuse = Vec3f(0.5f, 0.25f, 1);
    s.lights.push_back(l);
    const PhotonEmitters emitters(s);
    const Vec3f want = Vec3f(kPi) + l.diffuse * (4 * kPi * kPi);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(emitters.power()[c], want[c], 1e-4f * want[c]);
    constexpr int kCount = 200000;
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < kCount; ++i) {
        const EmittedPhoton ph = emitters.emit(3, uint64_t(i), kCount);
        for (int c = 0; c < 3; ++c) sum[c] += ph.power[c];
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], want[c], 0.01 * want[c]) << c;
}

// A constant background B emits photons with power π·R²·∫B dω = π·R²·4π·B (R the radius of the
// scene's bounding sphere, LightSet's power), directions isotropic, each from the disc of radius R
// across its direction behind the scene. The irradiance they bring to a small disc at the centre
// from one side is π·B, the analytic irradiance under a uniform sky.
TEST(PhotonEmission, ConstantEnvironmentEmitsPiRSquaredTimesFourPiB) {
    scene::Scene s = one_quad_light(Vec3f(0), 2, 2);  // a dark quad: the scene's extent
    s.shapes[0].center = Vec3f(0);
    s.background = Vec3f(0.5f, 1, 2);
    const Bounds3f b = s.world_bounds();
    const float r = 0.5f * length(b.diagonal());
    const PhotonEmitters emitters(s);
    const Vec3f want = s.background * (kPi * r * r * 4 * kPi);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(emitters.power()[c], want[c], 1e-4f * want[c]) << c;
    constexpr int kCount = 400000;
    const float disc = 0.3f * r;  // a disc of this radius at the centre, normal +y
    double sum[3] = {0, 0, 0}, through = 0, mean_d[3] = {0, 0, 0};
    for (int i = 0; i < kCount; ++i) {
        const EmittedPhoton ph = emitters.emit(5, uint64_t(i), kCount);
        ASSERT_TRUE(ph.valid);
        for (int c = 0; c < 3; ++c) sum[c] += ph.power[c], mean_d[c] += ph.d[c] / kCount;
        EXPECT_GE(length(ph.o - b.center()), r);  // from outside the bounding sphere
        if (!(ph.d.y < 0)) continue;              // arriving from above
        const float t = (b.center().y - ph.o.y) / ph.d.y;
        const Vec3f p = ph.o + ph.d * t - b.center();
        if (p.x * p.x + p.z * p.z < disc * disc) through += ph.power.y;
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], want[c], 1e-3 * want[c]) << c;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_d[c], 0, 0.01) << c;
    const double e = through / (kPi * disc * disc);
    std::printf("environment photons: irradiance at the centre %.4f, pi*B %.4f\n", e,
                kPi * s.background.y);
    EXPECT_NEAR(e, kPi * s.background.y, 0.03 * kPi * s.background.y);
}

film::Film render(const char* method, const scene::Scene& s) {
    if (std::strcmp(method, "photon") == 0) return make_photon_method()->render(s, {});
    return trace::make_path_method()->render(s, {});
}

Vec3f mean(const film::Film& f) { return testing::film_mean(f); }

// (b) Inside a closed box of albedo ρ emitting E every point's radiance is E/(1 − ρ).
TEST(PhotonRender, FurnaceRadianceIsEOverOneMinusRho) {
    const float rho = 0.5f, e = 1;
    scene::Scene s = testing::furnace_scene(rho, e);
    s.camera.position = Vec3f(0.5f, 0.5f, 0.7f);
    s.camera.look_at = Vec3f(0.5f, 0.5f, 0);
    s.camera.fov_y_deg = 60;
    s.settings.width = 16;
    s.settings.height = 16;
    s.settings.spp = 4;
    s.settings.photon.photons = 100000;
    s.settings.photon.caustic_photons = 0;
    s.settings.photon.max_depth = 64;
    s.settings.photon.k = 100;
    const Vec3f m = mean(render("photon", s));
    const float want = e / (1 - rho);
    std::printf("furnace: photon mean %.4f %.4f %.4f, E/(1-rho) %.4f\n", m.x, m.y, m.z, want);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[c], want, 0.03f * want) << c;
}

// (c) The Cornell box: the photon map's mean radiance within 5 % of the path tracer's.
TEST(PhotonRender, CornellBoxMeanAgreesWithThePathTracer) {
    scene::Scene s = testing::cornell_box_one_emitter(16);
    s.settings.width = 32;
    s.settings.height = 32;
    s.settings.photon.max_depth = 16;
    s.settings.spp = 256;
    const Vec3f path = mean(render("path", s));
    s.settings.spp = 8;
    const Vec3f photon = mean(render("photon", s));
    std::printf("cornell box: photon mean %.4f %.4f %.4f, path %.4f %.4f %.4f\n", photon.x,
                photon.y, photon.z, path.x, path.y, path.z);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(photon[c], path[c], 0.05f * path[c]) << c;
}

// (d) The same bits at one and two threads: photons in fixed ranges, pixels keyed by index.
TEST(PhotonRender, SameBitsAtOneAndTwoThreads) {
    scene::Scene s = testing::cornell_box_one_emitter(8);
    s.settings.width = 24;
    s.settings.height = 16;
    s.settings.spp = 2;
    s.settings.photon.photons = 30000;
    s.settings.photon.caustic_photons = 30000;
    set_thread_count(1);
    const film::Film a = render("photon", s);
    set_thread_count(2);
    const film::Film b = render("photon", s);
    set_thread_count(0);
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(Vec3f)), 0);
}

// `--aov photons` draws the stored photons the camera sees: with more photons more pixels are lit,
// every lit pixel is finite and non-negative, and the picture is the same at 1 and 2 threads.
TEST(PhotonRender, PhotonsAovDrawsTheStoredPhotons) {
    scene::Scene s = testing::cornell_box_one_emitter(8);
    s.settings.width = 64;
    s.settings.height = 48;
    s.settings.photon.caustic_photons = 1000;
    const auto method = make_photon_method();
    auto lit = [&](int photons, film::Film* out) {
        render::Settings o;
        o.aov = render::Aov::kPhotons;
        o.photons = photons;
        *out = method->render(s, o);
        size_t n = 0;
        for (const Vec3f& c : out->rgb) {
            EXPECT_TRUE(std::isfinite(c.x) && c.x >= 0 && c.y >= 0 && c.z >= 0);
            if (max_component(c) > 0) ++n;
        }
        return n;
    };
    film::Film few, many, again;
    const size_t n_few = lit(500, &few), n_many = lit(20000, &many);
    EXPECT_GT(n_few, 50u);
    EXPECT_GT(n_many, 4 * n_few);
    EXPECT_LT(n_many, size_t(64 * 48));  // the background and the shadows stay black
    set_thread_count(1);
    lit(20000, &again);
    set_thread_count(0);
    EXPECT_EQ(std::memcmp(many.rgb.data(), again.rgb.data(), many.rgb.size() * sizeof(Vec3f)), 0);
}

// render::Settings::photons (`--photons N`) overrides the scene's render.photon.photons: the same
// scene with its own count given as the override is the same image bit for bit, another count is
// another image; the scene is not changed.
TEST(PhotonRender, PhotonsOverrideReplacesTheScenesCount) {
    scene::Scene s = testing::cornell_box_one_emitter(8);
    s.settings.width = 16;
    s.settings.height = 12;
    s.settings.spp = 1;
    s.settings.photon.photons = 20000;
    s.settings.photon.caustic_photons = 1000;
    const auto method = make_photon_method();
    const film::Film own = method->render(s, {});
    render::Settings same;
    same.photons = 20000;
    render::Settings fewer;
    fewer.photons = 2000;
    const film::Film a = method->render(s, same), b = method->render(s, fewer);
    EXPECT_EQ(std::memcmp(own.rgb.data(), a.rgb.data(), a.rgb.size() * sizeof(Vec3f)), 0);
    EXPECT_NE(std::memcmp(own.rgb.data(), b.rgb.data(), b.rgb.size() * sizeof(Vec3f)), 0);
    EXPECT_EQ(s.settings.photon.photons, 20000);
}

}  // namespace
}  // namespace candela::photon
