// The physical renderers' lights against their densities: chi-square tests of the environment
// map's importance sampling (directions binned in (cosθ, φ) against the integral of pdf(dir)
// over each bin) and of sphere sampling within its cone, exact geometric checks of the sphere
// samples, and the selection of emitters in proportion to their power.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/trace/environment.h"
#include "candela/trace/lights.h"
#include "candela/trace/sampler.h"
#include "support/test_random.h"

namespace candela::trace {
namespace {

using testing::chi2_upper_tail;

double chi2(const std::vector<double>& observed, const std::vector<double>& expected) {
    double c = 0;
    for (size_t i = 0; i < observed.size(); ++i) {
        EXPECT_GT(expected[i], 5.0) << "bin " << i;
        c += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    }
    return c;
}

// A 32 × 16 map: radiance 1 with a 2 × 2 spot of 40 and a horizontal gradient.
scene::Scene map_scene(float rotation_deg) {
    scene::Scene s;
    scene::Texture t;
    t.width = 32;
    t.height = 16;
    t.rgba.assign(size_t(t.width) * t.height * 4, 1.0f);
    for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x) {
            float* p = &t.rgba[(size_t(y) * t.width + x) * 4];
            const float v = (x >= 20 && x < 22 && y >= 5 && y < 7) ? 40.0f : 1.0f + x / 16.0f;
            p[0] = v;
            p[1] = 0.5f * v;
            p[2] = 0.25f * v;
        }
    s.textures.push_back(t);
    s.environment.texture = 0;
    s.environment.intensity = 2;
    s.environment.rotation_deg = rotation_deg;
    return s;
}

TEST(Lights, EnvironmentMapChiSquare) {
    // Rotated by 4 texel columns, so the φ bins stay aligned with the map's columns.
    const scene::Scene s = map_scene(45);
    const LightSet lights(s);
    ASSERT_EQ(lights.emitters().size(), 1u);
    constexpr int kCos = 16, kPhi = 32, kN = 300000;
    std::vector<double> observed(kCos * kPhi, 0.0), expected(kCos * kPhi, 0.0);
    auto bin_of = [&](Vec3f w) {
        float phi = std::atan2(w.z, w.x);
        if (phi < 0) phi += 2 * kPi;
        const int a = std::clamp(int((w.y + 1) / 2 * kCos), 0, kCos - 1);
        const int b = std::clamp(int(phi / (2 * kPi) * kPhi), 0, kPhi - 1);
        return size_t(a) * kPhi + size_t(b);
    };
    int none = 0;  // samples at a pole, sinθ = 0 after rounding: no sample (as in pbrt)
    for (int i = 0; i < kN; ++i) {
        const PixelSampler rng(11, 0, uint64_t(i));
        const LightSample ls = lights.sample({0, 0, 0}, rng.uniform(0), rng.uniform2(1));
        if (!(ls.pdf > 0)) {
            ++none;
            continue;
        }
        ASSERT_TRUE(ls.infinite);
        ASSERT_NEAR(length(ls.wi), 1.0f, 1e-4f);
        // The sample agrees with the light's own pdf and radiance for its direction.
        ASSERT_NEAR(ls.pdf, lights.pdf_environment(ls.wi), 2e-3f * ls.pdf);
        const Vec3f le = environment_radiance(s, ls.wi);
        ASSERT_NEAR(ls.le.x, le.x, 1e-5f * le.x);
        observed[bin_of(ls.wi)] += 1;
    }
    // Expected: ∫ pdf dω over each bin, split at the texel rows (θ = kπ/16); the φ bins are the
    // columns. On each piece pdf·sinθ is constant (dω = sinθ dθ dφ, and the map's density is
    // constant per texel in (θ, φ)): the piece holds pdf(mid)·sinθ(mid)·Δθ·Δφ.
    double total = 0;
    for (int a = 0; a < kCos; ++a) {
        const double c0 = -1 + 2.0 * a / kCos, c1 = -1 + 2.0 * (a + 1) / kCos;
        std::vector<double> cuts{std::acos(c1), std::acos(c0)};
        for (int k = 1; k < 16; ++k) {
            const double t = k * M_PI / 16;
            if (t > cuts[0] && t < cuts[1]) cuts.push_back(t);
        }
        std::sort(cuts.begin(), cuts.end());
        for (int b = 0; b < kPhi; ++b) {
            const double p0 = 2 * M_PI * b / kPhi, p1 = 2 * M_PI * (b + 1) / kPhi;
            double e = 0;
            for (size_t k = 0; k + 1 < cuts.size(); ++k) {
                const double tm = 0.5 * (cuts[k] + cuts[k + 1]), pm = 0.5 * (p0 + p1);
                const double sm = std::sin(tm);
                const Vec3f w{float(sm * std::cos(pm)), float(std::cos(tm)),
                              float(sm * std::sin(pm))};
                e += lights.pdf_environment(w) * sm * (cuts[k + 1] - cuts[k]) * (p1 - p0);
            }
            total += e;
            expected[size_t(a) * kPhi + b] = e * kN;
        }
    }
    EXPECT_NEAR(total, 1.0, 1e-3);
    // Directions within 3.4e-4 rad of a pole round to y = ±1 (sinθ = 0): expected
    // kN · P(row 0) · P(θ < 3.4e-4 | row 0) ≈ 300000 · 0.0096 · 0.0017 ≈ 5 at each pole's row.
    EXPECT_LE(none, 25);
    const double c = chi2(observed, expected);
    EXPECT_GT(chi2_upper_tail(c, kCos * kPhi - 1), 0.01) << "chi2 = " << c;
}

TEST(Lights, EnvironmentMappingRoundTrips) {
    for (int i = 0; i < 100; ++i) {
        const PixelSampler rng(3, 0, uint64_t(i));
        const Vec2f uv = rng.uniform2(0);
        const Vec3f d = environment_direction(uv, 30);
        const Vec2f back = environment_uv(d, 30);
        EXPECT_NEAR(back.x, uv.x, 1e-4f);
        EXPECT_NEAR(back.y, uv.y, 1e-4f);
    }
    // The documented orientation: u = 0.5 looks down −z, the top row is +y, u grows towards +x.
    EXPECT_NEAR(environment_uv({0, 0, -1}, 0).x, 0.5f, 1e-6f);
    EXPECT_NEAR(environment_uv({1, 0, 0}, 0).x, 0.75f, 1e-6f);
    EXPECT_NEAR(environment_uv({0, 1, 0}, 0).y, 0.0f, 1e-6f);
}

scene::Scene emitter_scene() {
    scene::Scene s;
    scene::Material m;
    m.ke = Vec3f(1, 2, 3);
    s.materials.push_back(m);
    return s;
}

scene::Shape sphere(Vec3f c, float r) {
    scene::Shape sh;
    sh.type = scene::ShapeType::kSphere;
    sh.center = c;
    sh.radius = r;
    return sh;
}

// Samples of a sphere seen from outside: every direction hits the sphere, first at the sampled
// point, with pdf 1/Ω, Ω = 2π(1 − cosθmax); and cosθ about the axis is uniform in
// [cosθmax, 1] (chi-square).
TEST(Lights, SphereSolidAngleSampling) {
    for (const float dist : {3.0f, 400.0f}) {  // the second takes the small-angle branch
        scene::Scene s = emitter_scene();
        const Vec3f c{0.5f, -1, 2};
        s.shapes.push_back(sphere(c, 1));
        const LightSet lights(s);
        ASSERT_EQ(lights.emitters().size(), 1u);
        const Vec3f ref = c + normalize(Vec3f{1, 2, -0.5f}) * dist;
        const double cos_max = std::sqrt(1.0 - 1.0 / (double(dist) * dist));
        const double omega = 2 * M_PI * (1 - cos_max);
        constexpr int kBins = 20, kN = 40000;
        std::vector<double> observed(kBins, 0.0), expected(kBins, double(kN) / kBins);
        const Vec3f axis = normalize(c - ref);
        for (int i = 0; i < kN; ++i) {
            const PixelSampler rng(5, 0, uint64_t(i));
            const LightSample ls = lights.sample(ref, rng.uniform(0), rng.uniform2(1));
            ASSERT_GT(ls.pdf, 0);
            EXPECT_NEAR(ls.pdf * omega, 1.0, 2e-3);
            EXPECT_NEAR(length(ls.p - c), 1.0f, 1e-3f * std::max(1.0f, dist / 10));
            // Ray–sphere: the nearest hit along wi is the sampled point.
            const Vec3f oc = ref - c;
            const double b = dot(oc, ls.wi), cc = double(dot(oc, oc)) - 1.0;
            const double disc = b * b - cc;
            ASSERT_GE(disc, -1e-3 * dist) << "the sample misses the sphere";
            const double t = -b - std::sqrt(std::max(0.0, disc));
            EXPECT_NEAR(t, length(ls.p - ref), 2e-3 * dist);
            EXPECT_NEAR(lights.pdf(0, ref, ls.wi, ls.p, normalize(ls.p - c), float(t)), ls.pdf,
                        1e-5f * ls.pdf);
            const double ct = dot(ls.wi, axis);
            const int k = std::clamp(int((ct - cos_max) / (1 - cos_max) * kBins), 0, kBins - 1);
            observed[size_t(k)] += 1;
            EXPECT_EQ(ls.le, Vec3f(1, 2, 3));
        }
        if (dist < 10) {  // at 400 the cone is below float resolution of cosθ
            const double x = chi2(observed, expected);
            EXPECT_GT(chi2_upper_tail(x, kBins - 1), 0.01) << "chi2 = " << x;
        }
    }
}

// One emitter per NEE sample, chosen in proportion to Φ = 2π·A·lum(Le): two quads, a sphere and
// a two-triangle mesh; the selection frequencies pass a chi-square test against the powers
// computed here from the geometry, and mesh samples fall on its triangles in proportion to area.
TEST(Lights, SelectionProportionalToPower) {
    scene::Scene s = emitter_scene();
    scene::Material dim;
    dim.ke = Vec3f(0.5f);
    s.materials.push_back(dim);
    scene::Shape q;
    q.type = scene::ShapeType::kQuad;
    q.u = {1, 0, 0};
    q.v = {0, 0, -2};  // area 2, material 0
    s.shapes.push_back(q);
    q.u = {3, 0, 0};
    q.center = {0, 4, 0};
    q.material = 1;  // area 6
    s.shapes.push_back(q);
    s.shapes.push_back(sphere({5, 0, 0}, 0.5f));  // area π, material 0
    scene::Mesh m;
    m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 1}, {-1, 0, 0}};
    m.indices = {0, 1, 2, 0, 3, 4};  // areas 2 and 0.5
    s.meshes.push_back(m);
    scene::Shape ms;
    ms.type = scene::ShapeType::kMesh;
    ms.mesh = 0;
    ms.material = 1;
    ms.world_from_object = translate({0, -5, 0});
    s.shapes.push_back(ms);
    scene::Material none;  // not emissive: no light
    none.ke = Vec3f(0);
    s.materials.push_back(none);
    s.shapes.push_back(sphere({9, 9, 9}, 1));
    s.shapes.back().material = 2;

    const LightSet lights(s);
    ASSERT_EQ(lights.emitters().size(), 4u);
    EXPECT_EQ(lights.light_of_shape(4), -1);
    const float lum0 = 0.2126f * 1 + 0.7152f * 2 + 0.0722f * 3, lum1 = 0.5f;
    const std::vector<double> power{2 * lum0, 6 * lum1, M_PI * lum0, 2.5 * lum1};
    const double sum = power[0] + power[1] + power[2] + power[3];
    constexpr int kN = 100000;
    std::vector<double> observed(4, 0.0), expected(4);
    for (int i = 0; i < 4; ++i) {
        expected[size_t(i)] = power[size_t(i)] / sum * kN;
        EXPECT_NEAR(lights.pdf_select(size_t(i)), power[size_t(i)] / sum, 1e-5);
    }
    int big_triangle = 0, mesh = 0;
    const Vec3f ref{0.3f, 1.1f, -3};
    for (int i = 0; i < kN; ++i) {
        const PixelSampler rng(9, 1, uint64_t(i));
        const LightSample ls = lights.sample(ref, rng.uniform(0), rng.uniform2(1));
        ASSERT_GE(ls.light, 0);
        observed[size_t(ls.light)] += 1;
        if (ls.light == 3) {  // on one of the mesh's triangles, at y = −5 (z = 0 or y-plane)
            ++mesh;
            const Vec3f o = ls.p - Vec3f{0, -5, 0};
            if (std::fabs(o.z) < 1e-5f) {
                ++big_triangle;
                EXPECT_GE(o.x, -1e-5f);
                EXPECT_GE(o.y, -1e-5f);
                EXPECT_LE(o.x + o.y, 2 + 1e-4f);
            } else {
                EXPECT_NEAR(o.y, 0, 1e-5f);
            }
            // The area pdf in solid angle: d²/(cosθ·A), A = 2.5, selection included.
            const Vec3f n = std::fabs(o.z) < 1e-5f ? Vec3f{0, 0, 1} : Vec3f{0, 1, 0};
            const float d = length(ls.p - ref);
            const float want = d * d / (std::fabs(dot(n, ls.wi)) * 2.5f) * float(power[3] / sum);
            EXPECT_NEAR(ls.pdf, want, 1e-3f * want);
            EXPECT_NEAR(lights.pdf(3, ref, ls.wi, ls.p, n, d), want, 1e-3f * want);
        }
    }
    const double x = chi2(observed, expected);
    EXPECT_GT(chi2_upper_tail(x, 3), 0.01) << "chi2 = " << x;
    // Big triangle: 2 of 2.5 of the area (binomial, 5 sigma).
    const double p = 0.8, sd = std::sqrt(mesh * p * (1 - p));
    EXPECT_NEAR(big_triangle, mesh * p, 5 * sd);
}

// A mesh light of two triangles that make a parallelogram (a quad split along its diagonal, in
// either winding) is sampled as that quad: its points on the plane and inside, uniform over the
// area by a chi-square test on 8 × 4 cells, with the area pdf of both triangles; two triangles
// that share an edge but make a kite stay a mesh light, as one that shares a vertex only.
TEST(Lights, ParallelogramMeshIsSampledAsItsQuad) {
    const std::vector<std::vector<uint32_t>> windings{{0, 1, 2, 0, 2, 3}, {1, 2, 3, 3, 0, 1},
                                                      {0, 1, 2, 2, 3, 0}};
    for (const auto& indices : windings) {
        scene::Scene s = emitter_scene();
        scene::Mesh m;
        m.positions = {{0, 0, 0}, {2, 0, 0}, {2.5f, 0, 1}, {0.5f, 0, 1}};  // a slanted quad
        m.indices = indices;
        s.meshes.push_back(m);
        scene::Shape ms;
        ms.type = scene::ShapeType::kMesh;
        ms.mesh = 0;
        ms.world_from_object = translate({1, 3, -2});
        s.shapes.push_back(ms);
        const LightSet lights(s);
        ASSERT_EQ(lights.emitters().size(), 1u);
        EXPECT_EQ(lights.emitters()[0].kind, EmitterKind::kQuad);
        EXPECT_NEAR(lights.emitters()[0].area, 2.0f, 1e-6f);
        constexpr int kN = 64000, kX = 8, kZ = 4;
        std::vector<double> observed(kX * kZ, 0.0), expected(kX * kZ, double(kN) / (kX * kZ));
        const Vec3f ref{0.3f, 5, -1};
        for (int i = 0; i < kN; ++i) {
            const PixelSampler rng(3, 7, uint64_t(i));
            const LightSample ls = lights.sample(ref, 0, rng.uniform2(1));
            ASSERT_GT(ls.pdf, 0);
            const Vec3f o = ls.p - Vec3f{1, 3, -2};
            ASSERT_NEAR(o.y, 0, 1e-6f);
            const float z = o.z, x = o.x - 0.5f * z;  // parallelogram coordinates
            ASSERT_GE(z, -1e-6f);
            ASSERT_LE(z, 1 + 1e-6f);
            ASSERT_GE(x, -1e-5f);
            ASSERT_LE(x, 2 + 1e-5f);
            const int cx = std::clamp(int(x / 2 * kX), 0, kX - 1);
            const int cz = std::clamp(int(z * kZ), 0, kZ - 1);
            observed[size_t(cz * kX + cx)] += 1;
            const float d = length(ls.p - ref);
            EXPECT_NEAR(ls.pdf, d * d / (std::fabs(ls.wi.y) * 2.0f), 1e-4f * ls.pdf);
            EXPECT_NEAR(ls.pdf, lights.pdf(0, ref, ls.wi, ls.p, {0, 1, 0}, d), 1e-4f * ls.pdf);
        }
        EXPECT_GT(chi2_upper_tail(chi2(observed, expected), kX * kZ - 1), 1e-4);
    }
    for (const Vec3f far : {Vec3f{0.7f, 0, 1.4f}, Vec3f{0.5f, 0, 1.001f}}) {
        scene::Scene s = emitter_scene();
        scene::Mesh m;
        m.positions = {{0, 0, 0}, {2, 0, 0}, {2.5f, 0, 1}, far};  // a kite, or nearly the quad
        m.indices = {0, 1, 2, 0, 2, 3};
        s.meshes.push_back(m);
        scene::Shape ms;
        ms.type = scene::ShapeType::kMesh;
        ms.mesh = 0;
        s.shapes.push_back(ms);
        EXPECT_EQ(LightSet(s).emitters()[0].kind, EmitterKind::kMesh);
    }
}

}  // namespace
}  // namespace candela::trace
