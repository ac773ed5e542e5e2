// The BSDF models against their own pdfs and against physics: a χ² goodness-of-fit test of every
// sampling routine against its pdf (the protocol of pbrt-v4's bsdfs_test.cpp and Mitsuba's
// chi2 module: 10 × 20 cells in (cosθ, φ) over the sphere, expected counts from the pdf
// integrated numerically over each cell, cells with low expectation pooled, a Šidák-corrected
// significance level), the pdf integrating to at most 1, energy conservation (directional albedo
// ≤ 1), reciprocity, the normalisation of GGX's D, Fresnel against closed forms (normal
// incidence, Brewster's angle, the conductor reflectance (n−1)²+k² / (n+1)²+k²), total internal
// reflection, and the MERL reader against synthetic tables.
#include "candela/trace/bsdf/bsdf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/merl.h"
#include "candela/trace/bsdf/material_bsdf.h"
#include "candela/trace/optics.h"
#include "candela/trace/sampler.h"
#include "support/file_fixture.h"
#include "support/test_random.h"

namespace candela::trace {
namespace {

Vec3f direction(float theta_deg, float phi_deg = 0) {
    const float t = radians(theta_deg), p = radians(phi_deg);
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

using testing::chi2_upper_tail;

// The number of χ² tests below (16 expect_chi2 calls of 6 each, and one), for Šidák's correction.
constexpr int kChi2Tests = 97;
const double kSignificance = 1 - std::pow(1 - 0.01, 1.0 / kChi2Tests);

struct Chi2 {
    double p_value = 0;
    double integral = 0;  // ∫ pdf over the sphere
    std::string detail;
};

Chi2 chi2_test(const Bsdf& bsdf, Vec3f wo, uint64_t seed, int samples = 100000) {
    constexpr int kTheta = 10, kPhi = 20, kSub = 40;
    constexpr double kMinExpected = 5;
    std::vector<double> observed(kTheta * kPhi, 0), expected(kTheta * kPhi, 0);
    auto cell = [&](Vec3f w) {
        double phi = std::atan2(double(w.y), double(w.x));
        if (phi < 0) phi += 2 * M_PI;
        const int a = std::clamp(int((w.z + 1) / 2 * kTheta), 0, kTheta - 1);
        const int b = std::clamp(int(phi / (2 * M_PI) * kPhi), 0, kPhi - 1);
        return size_t(a) * kPhi + size_t(b);
    };
    for (int i = 0; i < samples; ++i) {
        const PixelSampler rng(seed, 0, uint64_t(i));
        const BsdfSample s = bsdf.sample(wo, rng.uniform(0), rng.uniform2(1));
        if (!s.valid() || s.delta()) continue;
        observed[cell(s.wi)] += 1;
    }
    // ∫ pdf dω over a cell; dω = d(cosθ) dφ, so the midpoint rule in (cosθ, φ) is unweighted.
    Chi2 r;
    for (int a = 0; a < kTheta; ++a) {
        for (int b = 0; b < kPhi; ++b) {
            double sum = 0;
            const double dz = 2.0 / kTheta / kSub, dp = 2 * M_PI / kPhi / kSub;
            for (int i = 0; i < kSub; ++i) {
                const double z = -1 + 2.0 * a / kTheta + (i + 0.5) * dz;
                const double sn = std::sqrt(std::max(0.0, 1 - z * z));
                for (int j = 0; j < kSub; ++j) {
                    const double phi = 2 * M_PI * b / kPhi + (j + 0.5) * dp;
                    const Vec3f w{float(sn * std::cos(phi)), float(sn * std::sin(phi)), float(z)};
                    sum += bsdf.pdf(wo, w);
                }
            }
            expected[size_t(a) * kPhi + b] = sum * dz * dp;
            r.integral += sum * dz * dp;
        }
    }
    // Pool the cells of low expectation (pbrt-v4's chi2test); a sample where the pdf is 0 fails.
    std::vector<size_t> order(expected.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t x, size_t y) { return expected[x] < expected[y]; });
    double pooled_o = 0, pooled_e = 0, chi2 = 0;
    int cells = 0;
    for (size_t i : order) {
        const double e = expected[i] * samples, o = observed[i];
        if (expected[i] == 0) {
            if (o > samples * 1e-5) {
                r.detail = "samples in a cell of pdf 0";
                return r;
            }
        } else if (e < kMinExpected) {
            pooled_o += o;
            pooled_e += e;
        } else {
            chi2 += (o - e) * (o - e) / e;
            ++cells;
        }
    }
    if (pooled_e >= kMinExpected) {
        chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
        ++cells;
    }
    r.p_value = chi2_upper_tail(chi2, cells - 1);
    r.detail = "chi2 = " + std::to_string(chi2) + " over " + std::to_string(cells) + " cells";
    return r;
}

void expect_chi2(const Bsdf& b, const std::string& what, uint64_t seed) {
    for (float theta : {10.0f, 45.0f, 80.0f}) {
        for (float side : {1.0f, -1.0f}) {
            Vec3f wo = direction(theta, 30);
            wo.z *= side;
            const Chi2 r = chi2_test(b, wo, seed++, 100000);
            SCOPED_TRACE(what + " at θo = " + std::to_string(side * theta));
            EXPECT_GT(r.p_value, kSignificance) << r.detail;
            EXPECT_LE(r.integral, 1.0 + 2e-3);
        }
    }
}

ConductorBxdf gold(float roughness) {
    ConductorBxdf c;
    c.ggx.alpha = roughness_to_alpha(roughness);
    const ConductorPreset* p = conductor_preset("gold");
    c.fresnel = {ConductorFresnel::Kind::kComplex, p->eta, p->k};
    return c;
}

DielectricBxdf glass(float roughness, float eta = 1.5f) {
    DielectricBxdf d;
    d.eta = eta;
    d.ggx.alpha = roughness_to_alpha(roughness);
    return d;
}

// Models with a non-delta part, as the χ² test sees them (two of each at different parameters
// run in two tests below to keep each under a few seconds).
TEST(BsdfChi2, LambertAndPhong) {
    expect_chi2(Bsdf{LambertBxdf{Vec3f(0.5f)}}, "lambert", 1000);
    for (float n : {1.0f, 12.0f, 60.0f}) {
        expect_chi2(Bsdf{PhongBxdf{Vec3f(0.3f), Vec3f(0.6f), n, false}},
                    "phong n=" + std::to_string(n), 2000 + uint64_t(n) * 10);
    }
}

TEST(BsdfChi2, BlinnPhong) {
    for (float n : {1.0f, 12.0f, 60.0f}) {
        expect_chi2(Bsdf{PhongBxdf{Vec3f(0.3f), Vec3f(0.6f), n, true}},
                    "blinn n=" + std::to_string(n), 3000 + uint64_t(n) * 10);
    }
}

TEST(BsdfChi2, RoughConductor) {
    for (float r : {0.4f, 0.6f}) {
        expect_chi2(Bsdf{gold(r)}, "conductor roughness " + std::to_string(r),
                    4000 + uint64_t(r * 100));
    }
}

TEST(BsdfChi2, VeryRoughConductor) {
    expect_chi2(Bsdf{gold(0.9f)}, "conductor roughness 0.9", 4090);
}

TEST(BsdfChi2, RoughDielectric) {
    for (float r : {0.5f, 0.8f}) {
        expect_chi2(Bsdf{glass(r)}, "dielectric roughness " + std::to_string(r),
                    5000 + uint64_t(r * 100));
    }
}

TEST(BsdfChi2, MetallicRoughnessMirrorMeasured) {
    const Vec3f base{0.8f, 0.5f, 0.2f};
    expect_chi2(Bsdf{MetallicRoughnessBxdf::make(base, 0, 0.6f, 0, 1.5f)}, "mr dielectric", 6000);
    expect_chi2(Bsdf{MetallicRoughnessBxdf::make(base, 0.5f, 0.5f, 0, 1.5f)}, "mr half", 6100);
    expect_chi2(Bsdf{MetallicRoughnessBxdf::make(base, 0, 0.7f, 0.5f, 1.5f)}, "mr glass", 6200);
    // The Lambertian layer of the classic mirror (its delta samples are left out of the count).
    expect_chi2(Bsdf{MirrorDiffuseBxdf{Vec3f(0.3f), Vec3f(0.5f)}}, "mirror+diffuse", 6300);
}

// Directional albedo by Monte Carlo over sample(): f·|cosθi|/pdf averaged.
Vec3f albedo(const Bsdf& b, Vec3f wo, bool importance = false, int n = 40000) {
    Vec3f sum;
    for (int i = 0; i < n; ++i) {
        const PixelSampler rng(77, 1, uint64_t(i));
        const BsdfSample s = b.sample(wo, rng.uniform(0), rng.uniform2(1));
        if (!s.valid()) continue;
        float w = std::fabs(s.wi.z) / s.pdf;
        // Undo the radiance scaling 1/η'² so that what is left is the fraction of energy (PBRT
        // §9.5.2): R + T for a lossless boundary.
        if (importance && !same_hemisphere(wo, s.wi)) {
            const float etap = wo.z > 0 ? 1.5f : 1 / 1.5f;
            w *= etap * etap;
        }
        sum += s.f * w;
    }
    return sum / float(n);
}

TEST(BsdfEnergy, AlbedoAtMostOne) {
    const float tol = 0.01f;
    std::vector<std::pair<std::string, Bsdf>> models = {
        {"lambert", Bsdf{LambertBxdf{Vec3f(1)}}},
        {"mirror+diffuse", Bsdf{MirrorDiffuseBxdf{Vec3f(0.5f), Vec3f(0.5f)}}},
        {"measured-free conductor F=1",
         Bsdf{ConductorBxdf{Ggx{0.3f}, {ConductorFresnel::Kind::kConstant, Vec3f(1), Vec3f(0)}}}},
        {"gold", Bsdf{gold(0.5f)}},
        {"smooth gold", Bsdf{gold(0)}},
        {"mr white dielectric", Bsdf{MetallicRoughnessBxdf::make(Vec3f(1), 0, 0.5f, 0, 1.5f)}},
        {"mr white metal", Bsdf{MetallicRoughnessBxdf::make(Vec3f(1), 1, 0.3f, 0, 1.5f)}},
    };
    for (float n : {0.0f, 1.0f, 10.0f, 100.0f}) {
        models.push_back(
            {"phong " + std::to_string(n), Bsdf{PhongBxdf{Vec3f(0), Vec3f(1), n, false}}});
        models.push_back({"phong mixed " + std::to_string(n),
                          Bsdf{PhongBxdf{Vec3f(0.5f), Vec3f(0.5f), n, false}}});
        models.push_back(
            {"blinn " + std::to_string(n), Bsdf{PhongBxdf{Vec3f(0), Vec3f(1), n, true}}});
    }
    for (const auto& [name, b] : models) {
        for (float theta : {0.0f, 30.0f, 60.0f, 85.0f}) {
            const Vec3f a = albedo(b, direction(theta, 10));
            EXPECT_LE(max_component(a), 1 + tol) << name << " at θo = " << theta;
            EXPECT_GE(a.x, 0) << name;
        }
    }
    // Lambert white is exactly 1; white normalized Phong and Blinn-Phong lobes seen along the
    // normal (the lobe entirely above the horizon) are exactly 1 too: their normalisations.
    EXPECT_NEAR(albedo(Bsdf{LambertBxdf{Vec3f(1)}}, direction(40)).x, 1, 1e-4);
    for (float n : {1.0f, 10.0f, 60.0f}) {
        EXPECT_NEAR(albedo(Bsdf{PhongBxdf{Vec3f(0), Vec3f(1), n, false}}, direction(0)).x, 1, 0.01);
        EXPECT_NEAR(albedo(Bsdf{PhongBxdf{Vec3f(0), Vec3f(1), n, true}}, direction(0)).x, 1, 0.01);
    }
    // The Bsdf's own deterministic estimate agrees with the Monte Carlo one.
    for (const Bsdf& g : {Bsdf{gold(0.5f)}, Bsdf{PhongBxdf{Vec3f(0.3f), Vec3f(0.6f), 30, false}},
                          Bsdf{MetallicRoughnessBxdf::make(Vec3f(0.7f), 0.3f, 0.4f, 0.5f, 1.5f)}}) {
        EXPECT_NEAR(g.albedo(direction(30), 32).x, albedo(g, direction(30)).x, 0.02);
    }
}

TEST(BsdfEnergy, DielectricIsLossless) {
    // A smooth boundary splits energy exactly: R + T = 1 from either side, including past the
    // critical angle (then R = 1). A rough one loses what single scattering leaves out (a few
    // per cent at these roughnesses) but never gains.
    for (float side : {1.0f, -1.0f}) {
        for (float theta : {0.0f, 30.0f, 60.0f, 85.0f}) {
            Vec3f wo = direction(theta, 20);
            wo.z *= side;
            EXPECT_NEAR(albedo(Bsdf{glass(0)}, wo, true).x, 1, 1e-4) << side * theta;
            for (float r : {0.3f, 0.6f}) {
                const float a = albedo(Bsdf{glass(r)}, wo, true).x;
                EXPECT_LE(a, 1.01f) << r << " " << side * theta;
                // From inside, where most light is totally reflected, single scattering loses
                // more (Walter et al. 2007 §5.4): 0.74 at roughness 0.6, 60° measured.
                EXPECT_GE(a, theta >= 80 ? 0.6f
                             : side > 0  ? 0.85f
                                         : 0.65f)
                    << r << " " << side * theta;
            }
        }
    }
}

// What sample() returns agrees with eval() and pdf() at the sampled direction (so that the
// integrator's BSDF-sampled and light-sampled estimates weigh the same function).
TEST(BsdfSampling, SampleAgreesWithEvalAndPdf) {
    const std::vector<std::pair<std::string, Bsdf>> models = {
        {"phong", Bsdf{PhongBxdf{Vec3f(0.2f), Vec3f(0.7f), 15, false}}},
        {"blinn", Bsdf{PhongBxdf{Vec3f(0.2f), Vec3f(0.7f), 15, true}}},
        {"gold", Bsdf{gold(0.4f)}},
        {"rough glass", Bsdf{glass(0.4f)}},
        {"metallic-roughness glass",
         Bsdf{MetallicRoughnessBxdf::make(Vec3f(0.7f), 0.2f, 0.5f, 0.5f, 1.5f)}},
    };
    for (const auto& [name, b] : models) {
        int n = 0;
        for (int i = 0; i < 2000; ++i) {
            const PixelSampler rng(5, 0, uint64_t(i));
            Vec3f wo = sample_cosine_hemisphere(rng.uniform2(0));
            if (i % 2) wo.z = -wo.z;
            if (std::fabs(wo.z) < 0.05f) continue;
            const BsdfSample s = b.sample(wo, rng.uniform(3), rng.uniform2(4));
            if (!s.valid()) continue;
            ++n;
            const Vec3f f = b.eval(wo, s.wi);
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(s.f[k], f[k], 2e-3f * std::max(1.0f, f[k])) << name;
            ASSERT_NEAR(s.pdf, b.pdf(wo, s.wi), 2e-3f * std::max(1.0f, s.pdf)) << name;
            // eval with the pdf at once is eval and pdf, exactly.
            float pdf = -1;
            const Vec3f f2 = b.eval(wo, s.wi, &pdf);
            for (int k = 0; k < 3; ++k) ASSERT_EQ(f2[k], f[k]) << name;
            ASSERT_EQ(pdf, b.pdf(wo, s.wi)) << name;
        }
        EXPECT_GT(n, 1000) << name;
    }
}

// A model that says it ignores u1 (so the path tracer does not draw it) samples the same
// direction, value and pdf whatever u1 is; the models with lobes to choose say so.
// The hemisphere's concentric map with polynomial sine and cosine (sampling.h) is Shirley & Chiu's
// map up to rounding: within 3e-7 of concentric_disk (libm's sincosf) over a 1024² grid of u
// and its edges, never outside the unit disk by more than that, the centre exactly 0.
TEST(BsdfSampling, PolynomialConcentricDiskIsTheConcentricMap) {
    double worst = 0, worst_radius = 0;
    for (int i = 0; i <= 1024; ++i)
        for (int j = 0; j <= 1024; ++j) {
            const Vec2f u{std::min(float(i) / 1024.0f, 0.99999994f),
                          std::min(float(j) / 1024.0f + 0.3e-3f * float(i % 3), 0.99999994f)};
            const Vec2f p = concentric_disk_polynomial(u), e = concentric_disk(u);
            worst = std::max({worst, double(std::fabs(p.x - e.x)), double(std::fabs(p.y - e.y))});
            worst_radius = std::max(worst_radius, double(p.x * p.x + p.y * p.y) - 1);
        }
    EXPECT_LT(worst, 3e-7);
    EXPECT_LT(worst_radius, 6e-7);
    const Vec2f c = concentric_disk_polynomial({0.5f, 0.5f});
    EXPECT_EQ(c.x, 0.0f);
    EXPECT_EQ(c.y, 0.0f);
}

TEST(BsdfSampling, OneLobeModelsIgnoreU1) {
    const std::vector<std::pair<std::string, Bsdf>> one_lobe = {
        {"lambert", Bsdf{LambertBxdf{Vec3f(0.6f)}}},
        {"gold", Bsdf{gold(0.4f)}},
        {"smooth gold", Bsdf{gold(0.0f)}},
        {"measured (no table)", Bsdf{MeasuredBxdf{}}},
    };
    for (const auto& [name, b] : one_lobe) {
        EXPECT_FALSE(b.uses_lobe_sample()) << name;
        for (int i = 0; i < 500; ++i) {
            const PixelSampler rng(6, 0, uint64_t(i));
            Vec3f wo = sample_cosine_hemisphere(rng.uniform2(0));
            if (i % 2) wo.z = -wo.z;
            const Vec2f u2 = rng.uniform2(4);
            const BsdfSample a = b.sample(wo, 0.0f, u2);
            for (const float u1 : {rng.uniform(3), 0.5f, 0.99999994f}) {
                const BsdfSample c = b.sample(wo, u1, u2);
                ASSERT_EQ(a.valid(), c.valid()) << name;
                if (!a.valid()) continue;
                for (int k = 0; k < 3; ++k) {
                    ASSERT_EQ(a.wi[k], c.wi[k]) << name;
                    ASSERT_EQ(a.f[k], c.f[k]) << name;
                }
                ASSERT_EQ(a.pdf, c.pdf) << name;
                ASSERT_EQ(a.flags, c.flags) << name;
            }
        }
    }
    EXPECT_TRUE((Bsdf{PhongBxdf{Vec3f(0.2f), Vec3f(0.7f), 15, false}}.uses_lobe_sample()));
    EXPECT_TRUE(Bsdf{glass(0.4f)}.uses_lobe_sample());
    EXPECT_TRUE((Bsdf{MirrorDiffuseBxdf{Vec3f(0.5f), Vec3f(0.3f)}}.uses_lobe_sample()));
    EXPECT_TRUE(Bsdf{MetallicRoughnessBxdf::make(Vec3f(0.7f), 0.2f, 0.5f, 0.5f, 1.5f)}
                    .uses_lobe_sample());
}

TEST(BsdfReciprocity, ReflectionModels) {
    const Vec3f base{0.8f, 0.5f, 0.2f};
    const std::vector<std::pair<std::string, Bsdf>> models = {
        {"lambert", Bsdf{LambertBxdf{Vec3f(0.5f)}}},
        {"phong", Bsdf{PhongBxdf{Vec3f(0.2f), Vec3f(0.7f), 15, false}}},
        {"blinn", Bsdf{PhongBxdf{Vec3f(0.2f), Vec3f(0.7f), 15, true}}},
        {"gold", Bsdf{gold(0.4f)}},
        {"glass reflection", Bsdf{glass(0.4f)}},
        {"metallic-roughness", Bsdf{MetallicRoughnessBxdf::make(base, 0.3f, 0.5f, 0, 1.5f)}},
    };
    for (const auto& [name, b] : models) {
        for (int i = 0; i < 500; ++i) {
            const PixelSampler rng(3, 0, uint64_t(i));
            const Vec3f wo = sample_cosine_hemisphere(rng.uniform2(0));
            const Vec3f wi = sample_cosine_hemisphere(rng.uniform2(1));
            if (wo.z < 1e-3f || wi.z < 1e-3f) continue;
            const Vec3f a = b.eval(wo, wi), c = b.eval(wi, wo);
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(a[k], c[k], 1e-4f * std::max(1.0f, std::fabs(a[k]))) << name;
        }
    }
}

TEST(BsdfGgx, DistributionIsNormalised) {
    for (float alpha : {0.05f, 0.2f, 0.5f, 1.0f}) {
        const Ggx g{alpha};
        // ∫ D(ωm) cosθm dωm = 2π ∫₀¹ D(c) c dc (D is isotropic), by the midpoint rule in c.
        double sum = 0;
        constexpr int kN = 200000;
        for (int i = 0; i < kN; ++i) {
            const double c = (i + 0.5) / kN;
            const Vec3f m{float(std::sqrt(1 - c * c)), 0, float(c)};
            sum += g.d(m) * c;
        }
        EXPECT_NEAR(sum * 2 * M_PI / kN, 1.0, 2e-3) << alpha;
        // The normals visible from any w (w·m > 0) integrate to 1 as well (Heitz 2014, eq. 38).
        for (float theta : {0.0f, 40.0f, 75.0f}) {
            const Vec3f w = direction(theta);
            double vis = 0;
            // Over θ (dω = sinθ dθ dφ), fine enough for the narrow lobe of alpha = 0.05.
            constexpr int kT = 4000, kP = 200;
            for (int i = 0; i < kT; ++i) {
                const double t = (i + 0.5) / kT * M_PI / 2, c = std::cos(t), s = std::sin(t);
                for (int j = 0; j < kP; ++j) {
                    const double p = 2 * M_PI * (j + 0.5) / kP;
                    const Vec3f m{float(s * std::cos(p)), float(s * std::sin(p)), float(c)};
                    if (dot(w, m) > 0) vis += g.d_visible(w, m) * s;
                }
            }
            EXPECT_NEAR(vis * (2 * M_PI / kP) * (M_PI / 2 / kT), 1.0, 2e-3)
                << alpha << " " << theta;
        }
    }
}

TEST(BsdfFresnel, AgainstClosedForms) {
    // Glass η = 1.5 at normal incidence: ((η − 1)/(η + 1))² = 0.04, as Schlick's F0.
    EXPECT_NEAR(fresnel_dielectric(1, 1.5f), 0.04f, 1e-6f);
    EXPECT_NEAR(fresnel_schlick(1, Vec3f(0.04f)).x, fresnel_dielectric(1, 1.5f), 1e-6f);
    // Brewster's angle tan θB = η: the p-polarised reflectance vanishes, s does not.
    const FresnelSP b = fresnel_dielectric_sp(std::cos(std::atan(1.5f)), 1.5f);
    EXPECT_NEAR(b.rp, 0, 1e-6f);
    EXPECT_GT(b.rs, 0.1f);
    // Grazing incidence reflects everything; from inside, past the critical angle, too.
    EXPECT_NEAR(fresnel_dielectric(0, 1.5f), 1, 1e-5f);
    EXPECT_EQ(fresnel_dielectric(-std::cos(radians(45)), 1.5f), 1);
    // The same equations as the Whitted renderer's independent implementation (optics.h).
    for (float c = 0.05f; c <= 1; c += 0.05f) {
        EXPECT_NEAR(fresnel_dielectric(c, 1.5f), fresnel_exact(c, 1, 1.5f), 1e-5f);
        EXPECT_NEAR(fresnel_dielectric(-c, 1.5f), fresnel_exact(c, 1.5f, 1), 1e-5f);
        // A conductor with k = 0 is a dielectric.
        EXPECT_NEAR(fresnel_complex(c, 1.5f, 0), fresnel_dielectric(c, 1.5f), 1e-5f);
    }
    // Conductors at normal incidence: ((n − 1)² + k²)/((n + 1)² + k²).
    for (const char* name : {"gold", "copper", "silver", "aluminium"}) {
        const ConductorPreset* p = conductor_preset(name);
        ASSERT_NE(p, nullptr) << name;
        for (int c = 0; c < 3; ++c) {
            const float n = p->eta[c], k = p->k[c];
            const float f0 = ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k);
            EXPECT_NEAR(fresnel_complex(1, n, k), f0, 1e-5f) << name;
            EXPECT_NEAR(fresnel_schlick(1, Vec3f(f0)).x, f0, 1e-6f);
        }
    }
    // Gold reflects red more than blue; silver is nearly white and bright.
    const Vec3f g = fresnel_complex(1, conductor_preset("gold")->eta, conductor_preset("gold")->k);
    EXPECT_GT(g.x, g.z + 0.3f);
    EXPECT_GT(fresnel_complex(1, conductor_preset("silver")->eta, conductor_preset("silver")->k).z,
              0.9f);
    EXPECT_EQ(conductor_preset("unobtainium"), nullptr);
}

TEST(BsdfDielectric, SmoothSplitAndTotalInternalReflection) {
    const Bsdf b{glass(0)};
    // From outside at 60°: reflection with probability F, refraction by Snell's law.
    const Vec3f wo = direction(60, 0);
    const float f = fresnel_dielectric(wo.z, 1.5f);
    int reflected = 0;
    constexpr int kN = 20000;
    for (int i = 0; i < kN; ++i) {
        const PixelSampler rng(9, 0, uint64_t(i));
        const BsdfSample s = b.sample(wo, rng.uniform(0), rng.uniform2(1));
        ASSERT_TRUE(s.valid());
        ASSERT_TRUE(s.delta());
        if (s.wi.z > 0) {
            ++reflected;
            EXPECT_NEAR(s.wi.x, -wo.x, 1e-6f);
        } else {
            // sinθt = sinθi/η, on the other side of the normal.
            const float sin_t = std::sqrt(s.wi.x * s.wi.x + s.wi.y * s.wi.y);
            EXPECT_NEAR(sin_t, std::sin(radians(60)) / 1.5f, 1e-5f);
            EXPECT_LT(s.wi.x, 0);
            EXPECT_NEAR(s.f.x * std::fabs(s.wi.z) / s.pdf, 1 / 2.25f, 1e-5f);
        }
    }
    const double sigma = std::sqrt(f * (1 - f) / kN);
    EXPECT_NEAR(double(reflected) / kN, f, 5 * sigma);
    // From inside past the critical angle (41.8°): always reflected, throughput 1.
    Vec3f inside = direction(50, 0);
    inside.z = -inside.z;
    for (int i = 0; i < 100; ++i) {
        const PixelSampler rng(10, 0, uint64_t(i));
        const BsdfSample s = b.sample(inside, rng.uniform(0), rng.uniform2(1));
        ASSERT_TRUE(s.valid());
        EXPECT_LT(s.wi.z, 0);
        EXPECT_NEAR(s.f.x * std::fabs(s.wi.z) / s.pdf, 1, 1e-5f);
    }
    // Delta lobes are invisible to eval and pdf.
    EXPECT_EQ(b.eval(wo, Vec3f{-wo.x, -wo.y, wo.z}), Vec3f(0));
    EXPECT_TRUE(b.all_delta());
    EXPECT_FALSE(Bsdf{glass(0.3f)}.has_delta());
}

TEST(BsdfMaterial, AutoRules) {
    scene::Scene s;
    scene::Material m;
    m.kd = Vec3f(0.5f);
    s.materials.push_back(m);  // Lambert
    m.ks = Vec3f(0.7f);
    m.shininess = 20;
    s.materials.push_back(m);  // Blinn-Phong (the default highlight), scaled to kd + ks = 1
    m.ks = Vec3f(0);
    m.kr = Vec3f(0.4f);
    s.materials.push_back(m);  // mirror + Lambert
    m.kt = Vec3f(0.9f);
    m.ior = 1.5f;
    s.materials.push_back(m);  // glass
    const MaterialBsdfs bsdfs(s);
    EXPECT_TRUE(std::holds_alternative<LambertBxdf>(bsdfs.make(&s.materials[0], {}).model));
    const Bsdf phong = bsdfs.make(&s.materials[1], {});
    ASSERT_TRUE(std::holds_alternative<PhongBxdf>(phong.model));
    const PhongBxdf& p = std::get<PhongBxdf>(phong.model);
    EXPECT_TRUE(p.blinn);
    EXPECT_NEAR(p.kd.x + p.ks.x, 1, 1e-6f);
    EXPECT_EQ(p.exponent, 20);
    const Bsdf mirror = bsdfs.make(&s.materials[2], {});
    ASSERT_TRUE(std::holds_alternative<MirrorDiffuseBxdf>(mirror.model));
    EXPECT_TRUE(mirror.has_delta());
    EXPECT_FALSE(mirror.all_delta());
    const Bsdf g = bsdfs.make(&s.materials[3], {});
    ASSERT_TRUE(std::holds_alternative<DielectricBxdf>(g.model));
    EXPECT_TRUE(g.all_delta());
    EXPECT_EQ(std::get<DielectricBxdf>(g.model).tint, Vec3f(0.9f));
    EXPECT_TRUE(std::holds_alternative<LambertBxdf>(bsdfs.make(nullptr, {}).model));
}

// Normal maps: a 1×1 map of one tangent-space normal, in the frame of ∂p/∂u and ∂p/∂v.
TEST(BsdfMaterial, NormalMapTiltsTheShadingNormal) {
    scene::Scene s;
    auto texel = [&](Vec3f rgb) {
        scene::Texture t;
        t.width = t.height = 1;
        t.rgba = {rgb.x, rgb.y, rgb.z, 1};
        s.textures.push_back(t);
        return int(s.textures.size()) - 1;
    };
    scene::Material flat, tilt_u, tilt_v;
    flat.normal_texture = texel({0.5f, 0.5f, 1});
    tilt_u.normal_texture = texel({0.75f, 0.5f, 1});  // (0.5, 0, 1)
    tilt_u.normal_scale = 2;                          // (1, 0, 1)
    tilt_v.normal_texture = texel({0.5f, 0.75f, 1});  // (0, 0.5, 1)
    s.materials = {flat, tilt_u, tilt_v, scene::Material{}};
    const MaterialBsdfs bsdfs(s);
    accel::Hit hit;
    hit.ng = hit.ns = {0, 0, 1};
    hit.dpdu = {2, 0, 0};
    hit.dpdv = {0, -3, 0};  // the bitangent follows ∂p/∂v, here −y
    const Vec3f n{0, 0, 1};
    auto near = [](Vec3f a, Vec3f b) { return length(a - b) < 1e-5f; };
    EXPECT_TRUE(near(bsdfs.shading_normal(&s.materials[0], hit, n), n));
    EXPECT_TRUE(near(bsdfs.shading_normal(&s.materials[1], hit, n), normalize(Vec3f{1, 0, 1})));
    EXPECT_TRUE(near(bsdfs.shading_normal(&s.materials[2], hit, n), normalize(Vec3f{0, -0.5f, 1})));
    EXPECT_TRUE(near(bsdfs.shading_normal(&s.materials[3], hit, n), n));  // no map
    // Seen from the back (n = −ng's side), the map works in the flipped frame.
    EXPECT_TRUE(near(bsdfs.shading_normal(&s.materials[1], hit, -n), normalize(Vec3f{1, 0, -1})));
}

// A mesh's own tangents (glTF TANGENT, w the bitangent's sign) take precedence over ∂p/∂u.
TEST(BsdfMaterial, NormalMapUsesMeshTangents) {
    scene::Scene s;
    scene::Texture tex;
    tex.width = tex.height = 1;
    tex.rgba = {0.75f, 0.75f, 1, 1};  // (0.5, 0.5, 1)
    s.textures.push_back(tex);
    scene::Material m;
    m.normal_texture = 0;
    s.materials.push_back(m);
    scene::Mesh mesh;  // one triangle in z = 0, tangent +x, bitangent −y (w = −1)
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.indices = {0, 1, 2};
    mesh.tangents = {{1, 0, 0, -1}, {1, 0, 0, -1}, {1, 0, 0, -1}};
    s.meshes.push_back(mesh);
    scene::Shape shape;
    shape.type = scene::ShapeType::kMesh;
    shape.mesh = 0;
    shape.world_from_object = translate(Vec3f{0, 0, 2});
    s.shapes.push_back(shape);
    const MaterialBsdfs bsdfs(s);
    accel::Hit hit;
    hit.shape = 0;
    hit.primitive = 0;
    hit.p = {0.2f, 0.3f, 2};
    hit.ng = hit.ns = {0, 0, 1};
    hit.dpdu = {0, 1, 0};  // disagrees with the tangent on purpose
    hit.dpdv = {1, 0, 0};
    const Vec3f out = bsdfs.shading_normal(&s.materials[0], hit, {0, 0, 1});
    EXPECT_LT(length(out - normalize(Vec3f{0.5f, -0.5f, 1})), 1e-5f);
    // Without tangents, ∂p/∂u and ∂p/∂v give the frame.
    s.meshes[0].tangents.clear();
    const Vec3f du = MaterialBsdfs(s).shading_normal(&s.materials[0], hit, {0, 0, 1});
    EXPECT_LT(length(du - normalize(Vec3f{0.5f, 0.5f, 1})), 1e-5f);
}

// MERL: synthetic tables.
std::vector<double> merl_table(double r, double g, double b) {
    std::vector<double> t(size_t(Merl::kSize) * 3);
    std::fill(t.begin(), t.begin() + Merl::kSize, r);
    std::fill(t.begin() + Merl::kSize, t.begin() + 2 * Merl::kSize, g);
    std::fill(t.begin() + 2 * Merl::kSize, t.end(), b);
    return t;
}

std::string merl_bytes(const std::vector<double>& t, int32_t d0 = 90, int32_t d1 = 90,
                       int32_t d2 = 180) {
    std::string bytes(12 + t.size() * 8, '\0');
    const int32_t dims[3] = {d0, d1, d2};
    std::memcpy(bytes.data(), dims, 12);
    if (!t.empty()) std::memcpy(bytes.data() + 12, t.data(), t.size() * 8);  // no memcpy from null
    return bytes;
}

class BsdfMerl : public candela::testing::FileFixture {};

TEST_F(BsdfMerl, ReadsConstantTableWithChannelScales) {
    const std::string path = write("const.binary", merl_bytes(merl_table(3, 2, 1)));
    const Merl merl(io::read_merl(path).raw);
    for (float a : {5.0f, 30.0f, 70.0f}) {
        const Vec3f f = merl.eval(direction(a, 10), direction(20, 200));
        EXPECT_NEAR(f.x, 3.0f / 1500, 1e-7f);
        EXPECT_NEAR(f.y, 2 * 1.15f / 1500, 1e-7f);
        EXPECT_NEAR(f.z, 1.66f / 1500, 1e-7f);
    }
    EXPECT_EQ(merl.eval(direction(30), Vec3f{0, 0, -1}), Vec3f(0));
}

TEST_F(BsdfMerl, HalfDifferenceIndexing) {
    // Each entry stores its own (θh, θd, φd) indices in the three channels; build directions from
    // known half/difference angles (Rusinkiewicz 1998) and read the indices back.
    std::vector<double> t(size_t(Merl::kSize) * 3);
    for (int ih = 0; ih < Merl::kThetaH; ++ih)
        for (int id = 0; id < Merl::kThetaD; ++id)
            for (int ip = 0; ip < Merl::kPhiD; ++ip) {
                const size_t i = size_t(ip + id * Merl::kPhiD + ih * Merl::kPhiD * Merl::kThetaD);
                t[i] = ih * 1500.0;
                t[i + Merl::kSize] = id * 1500.0 / 1.15;
                t[i + 2 * Merl::kSize] = ip * 1500.0 / 1.66;
            }
    const Merl merl(t);
    struct Case {
        float theta_h, theta_d, phi_d;
        int ih, id, ip;
    };
    // θh index = ⌊√(θh/90°)·90⌋: 22° → 44, 23° → 45 (the square-root mapping); θd, φd linear,
    // φd + 180° folded onto φd.
    for (const Case& c : {Case{23, 30.5f, 100.5f, 45, 30, 100}, Case{22, 10.5f, 250.5f, 44, 10, 70},
                          Case{60, 5.5f, 20.5f, 73, 5, 20}}) {
        const float th = radians(c.theta_h), td = radians(c.theta_d), pd = radians(c.phi_d);
        const Vec3f diff{std::sin(td) * std::cos(pd), std::sin(td) * std::sin(pd), std::cos(td)};
        const Vec3f wi{diff.x * std::cos(th) + diff.z * std::sin(th), diff.y,
                       -diff.x * std::sin(th) + diff.z * std::cos(th)};
        const Vec3f h{std::sin(th), 0, std::cos(th)};
        const Vec3f wo = h * (2 * dot(wi, h)) - wi;
        ASSERT_GT(wo.z, 0);
        ASSERT_GT(wi.z, 0);
        const Vec3f f = merl.eval(wo, wi);
        EXPECT_NEAR(f.x, float(c.ih), 1e-3f) << c.theta_h;
        EXPECT_NEAR(f.y, float(c.id), 1e-3f) << c.theta_d;
        EXPECT_NEAR(f.z, float(c.ip), 1e-3f) << c.phi_d;
    }
}

TEST_F(BsdfMerl, TruncatedOrMalformedFilesThrow) {
    std::string bytes = merl_bytes(merl_table(1, 1, 1));
    const std::string path = write("short.binary", bytes.substr(0, 12 + 1000 * 8 + 3));
    try {
        io::read_merl(path);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(std::string(e.what()).find("offset 8012"), std::string::npos) << e.what();
    }
    const std::string dims = write("dims.binary", merl_bytes({}, 90, 90, 360));
    EXPECT_THROW(io::read_merl(dims), Error);
    EXPECT_THROW(io::read_merl(write("empty.binary", "abc")), Error);
    // Dimensions whose product overflows int64 are refused before it is formed (fuzz_merl;
    // tests/fuzz/regressions/merl): UBSan reported the multiplication.
    EXPECT_THROW(
        io::read_merl(write("huge.binary", merl_bytes({}, 2147483647, -2147483647, 2147483647))),
        Error);
    EXPECT_THROW(io::read_merl((dir_ / "missing.binary").string()), Error);
    // A measured material without its table (io/ loads it with the scene) fails when the
    // render's BSDFs are built.
    scene::Scene s;
    scene::Material m;
    m.model = scene::BsdfModel::kMeasured;
    m.measured = path;
    s.materials.push_back(m);
    EXPECT_THROW(MaterialBsdfs{s}, Error);
}

TEST_F(BsdfMerl, MeasuredModelSamplesCosine) {
    const std::string path = write("m.binary", merl_bytes(merl_table(1500 / kPi, 0, 0)));
    scene::Scene s;
    scene::Material m;
    m.model = scene::BsdfModel::kMeasured;
    m.measured = path;
    m.measured_brdf = 0;
    s.measured_brdfs.push_back(io::read_merl(path));
    s.materials.push_back(m);
    const MaterialBsdfs bsdfs(s);
    const Bsdf b = bsdfs.make(&s.materials[0], {});
    ASSERT_TRUE(std::holds_alternative<MeasuredBxdf>(b.model));
    // A constant table of 1/π is a white Lambertian surface: albedo 1.
    EXPECT_NEAR(albedo(b, direction(35), false, 2000).x, 1, 1e-3f);
    const Chi2 r = chi2_test(b, direction(35), 99, 50000);
    EXPECT_GT(r.p_value, kSignificance) << r.detail;
}

}  // namespace
}  // namespace candela::trace
