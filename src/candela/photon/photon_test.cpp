// Photon mapping (photon/photon.h): emitted power, the furnace, agreement with the path tracer on
// the Cornell box, determinism across thread counts.
#include "candela/photon/photon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "candela/accel/geometry.h"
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

// (c) The Cornell box: the photon map's mean radiance within 3 % of the path tracer's (the
// issue's bound; measured +2.0–2.5 %).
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
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(photon[c], path[c], 0.03f * path[c]) << c;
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


// (e) Energy: in a closed box whose walls all emit E and reflect ρ (Lambertian, per channel), a
// photon's power at its k-th hit is, on average, Φe·ρ^k (Russian roulette by the bounce's albedo,
// max ρ, leaves the mean unchanged), and every hit is stored in the global map. The map's power is
// Φe·Σk ρ^k = Φe·(1 − ρ^D)/(1 − ρ) per channel (D = max_depth), Φe = π·A·E; nothing reaches a
// diffuse surface through a specular one, so the caustic map is empty. Coloured ρ checks that the
// roulette's survivors are reweighted channel by channel.
TEST(PhotonMaps, FurnaceMapHoldsEmittedPowerTimesOneOverOneMinusRho) {
    const Vec3f rho(0.3f, 0.5f, 0.7f);
    const float e = 1;
    scene::Scene s = testing::furnace_scene(0.5f, e);
    s.materials[0].kd = rho;
    constexpr int kPhotons = 100000, kDepth = 64;
    s.settings.photon.photons = kPhotons;
    s.settings.photon.caustic_photons = kPhotons;
    s.settings.photon.max_depth = kDepth;
    const auto accel = accel::make_intersector(accel::Kind::kBvh, accel::build_geometry(s));
    const PhotonMaps maps = build_photon_maps(s, *accel, s.settings);
    const float emitted = kPi * 6 * e;  // six unit walls, front faces inwards
    EXPECT_NEAR(PhotonEmitters(s).power().x, emitted, 1e-4f * emitted);
    double stored[3] = {0, 0, 0};
    for (const Photon& p : maps.global.photons())
        for (int c = 0; c < 3; ++c) stored[c] += p.power[c];
    for (int c = 0; c < 3; ++c) {
        const double want = emitted * (1 - std::pow(double(rho[c]), kDepth)) / (1 - rho[c]);
        std::printf("furnace map: channel %d stored %.4f, Phi_e/(1-rho) %.4f (%+.3f %%)\n", c,
                    stored[c], want, 100 * (stored[c] / want - 1));
        // The photons' path lengths are geometric: σ/mean of the sum ≈ 0.3 % here; 1 % allowed.
        EXPECT_NEAR(stored[c], want, 0.01 * want) << c;
    }
    // Every photon is stored at least once (the box is closed), and on average 1/(1 − max ρ)
    // times: roulette by the largest albedo.
    EXPECT_NEAR(double(maps.global.size()) / kPhotons, 1 / (1 - 0.7), 0.02 / (1 - 0.7));
    EXPECT_TRUE(maps.caustic.empty());
}

// (f) The cardioid ("coffee cup") caustic. A mirror ring of radius R (an open cylinder, kr = 1)
// stands on a white floor under parallel light nearly in the floor's plane (12° below the
// horizon, travelling +x). The ring's wall is vertical, so a reflection keeps the light's
// downward slope and turns its horizontal part as a circle in the plane turns parallel rays:
// rays reflected at angle φ from the axis cross it at R/(2 cos φ) from the centre, never nearer
// than R/2, so the caustic (a nephroid, whose half the cup shows as a cardioid) has its cusp at
// R/2 from the centre along the light's direction, and the axis is dark between the centre and
// the cusp. The paraxial rays that land at the cusp are those reflected at height (R/2)·tan 12°,
// within the wall's 0.3 R. The test reads the caustic map's irradiance (its photons' power within
// a disc over the disc's area) along the axis, at steps of 0.005 R.
TEST(PhotonMaps, MirrorRingCausticCuspLiesAtHalfTheRadius) {
    const float r = 1, elevation = 12 * kPi / 180;
    scene::Scene s;
    scene::Material mirror;
    mirror.kd = Vec3f(0);
    mirror.kr = Vec3f(1);
    scene::Material white;
    white.kd = Vec3f(0.8f);
    s.materials = {mirror, white};
    scene::Shape ring;
    ring.type = scene::ShapeType::kQuadric;
    ring.quadric = scene::QuadricType::kCylinder;
    ring.radius = r;
    ring.height = 0.3f * r;
    ring.material = 0;
    scene::Shape floor;
    floor.type = scene::ShapeType::kQuad;
    floor.center = Vec3f(0);
    floor.u = Vec3f(2.4f * r, 0, 0);
    floor.v = Vec3f(0, 0, -2.4f * r);  // u × v = +y
    floor.material = 1;
    s.shapes = {ring, floor};
    scene::Light sun;
    sun.type = scene::LightType::kDirectional;
    sun.direction = Vec3f(std::cos(elevation), -std::sin(elevation), 0);
    s.lights.push_back(sun);
    s.settings.photon.photons = 0;
    s.settings.photon.caustic_photons = 2000000;
    const auto accel = accel::make_intersector(accel::Kind::kBvh, accel::build_geometry(s));
    const PhotonMaps maps = build_photon_maps(s, *accel, s.settings);
    ASSERT_GT(maps.caustic.size(), 10000u);
    std::vector<uint32_t> found;
    auto irradiance = [&](float x, float disc) {
        maps.caustic.within(Vec3f(x, 0, 0), disc, &found);
        double sum = 0;
        for (uint32_t i : found) sum += maps.caustic.photons()[i].power.y;
        return sum / (kPi * disc * disc);
    };
    // The cusp is a singularity whose bright side (three rays through each point) lies towards
    // the wall, the dark side (one ray) towards the centre, so a disc of radius ρ is brightest
    // with its centre a little beyond R/2 — measured 2 ρ beyond it for ρ = 0.015 R and 0.0075 R,
    // 2.5 ρ for 0.004 R (8·10^6 photons): the offset shrinks with the disc. Asserted: the
    // brightest disc lies in [R/2 − ρ, R/2 + 3ρ] for both discs, the smaller no farther from R/2,
    // and the cusp at least 3× brighter than the axis between it and the centre (0.35 R) and
    // 2× brighter than the caustic's inside nearer the wall (0.7 R).
    double offset[2] = {0, 0};
    const float discs[2] = {0.015f * r, 0.0075f * r};
    for (int k = 0; k < 2; ++k) {
        const float disc = discs[k];
        double best = 0, best_x = 0;
        for (int i = 0; i <= 160; ++i) {
            const float x = (0.1f + 0.005f * float(i)) * r;
            const double e = irradiance(x, disc);
            if (e > best) best = e, best_x = x;
        }
        const double inside = irradiance(0.35f * r, disc), wall_side = irradiance(0.7f * r, disc);
        std::printf(
            "ring caustic: %zu caustic photons, disc %.4f R: brightest at %.3f R (cusp R/2), E "
            "there %.3f, at 0.35 R %.3f, at 0.7 R %.3f\n",
            maps.caustic.size(), disc / r, best_x / r, best, inside, wall_side);
        EXPECT_GE(best_x, 0.5f * r - disc - 1e-4f);
        EXPECT_LE(best_x, 0.5f * r + 3 * disc + 1e-4f);
        EXPECT_GT(best, 3 * inside);
        EXPECT_GT(best, 2 * wall_side);
        offset[k] = std::fabs(best_x - 0.5f * r);
    }
    EXPECT_LE(offset[1], offset[0] + 1e-4);
}

}  // namespace
}  // namespace candela::photon
