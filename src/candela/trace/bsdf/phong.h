// Energy-conserving normalized Phong and Blinn-Phong BRDFs (Lafortune & Willems, "Using the
// Modified Phong Reflectance Model for Physically Based Rendering", 1994; Akenine-Möller et al.,
// "Real-Time Rendering", 4th ed., §7.8 eq. 7.47 for the (n+8)/(8π) Blinn-Phong normalisation):
//   Phong        f = kd/π + ks·(n+2)/(2π)·cosⁿα,   α between wi and the mirror direction of wo
//   Blinn-Phong  f = kd/π + ks·c(n)·cosⁿθh,  θh between the normal and h = (wo+wi)/|wo+wi|
//                c(n) = (n+2)(n+4) / (8π(2^(−n/2) + n))
// c(n) is the exact normalisation of the Blinn-Phong lobe at normal incidence (Giesen, "A Phong
// normalization factor derivation", 2009); the popular (n+8)/(8π) is its large-n approximation
// and overshoots by up to 7.5% (n ≈ 10: directional albedo 1.075 for ks = 1, measured by
// bsdf_test), so it would not conserve energy. With kd + ks ≤ 1 the directional albedo is at
// most 1 (both lobes are exactly normalised about the normal and lose energy below the horizon
// away from it). Sampling is a mixture, lobe chosen by the luminance
// weights of kd and ks: the cosine lobe (pdf cosθ/π) and the power-cosine lobe, pdf
// (n+1)/(2π)·cosⁿα about the mirror direction (Phong) or the same about the normal for h,
// transformed to wi by the reflection Jacobian 1/(4 wo·h) (PBRT §9.6.5 eq. 9.36). Two-sided:
// wo below the surface mirrors the model. Local frame, z = the shading normal.
#pragma once

#include <cmath>

#include "candela/trace/bsdf/bxdf.h"
#include "candela/trace/bsdf/sampling.h"

namespace candela::trace {

struct PhongBxdf {
    Vec3f kd, ks;
    float exponent = 0;
    bool blinn = false;  // N·H (Blinn 1977) instead of R·V (Phong 1975)

    static float blinn_normalization(float n) {
        return (n + 2) * (n + 4) / (8 * kPi * (std::exp2(-n / 2) + n));
    }

    float spec_probability() const {
        const float ld = luminance(kd), ls = luminance(ks);
        return ld + ls > 0 ? ls / (ld + ls) : 0.0f;
    }

    Vec3f eval(Vec3f wo, Vec3f wi) const {
        if (!same_hemisphere(wo, wi)) return Vec3f(0);
        if (wo.z < 0) {
            wo.z = -wo.z;
            wi.z = -wi.z;
        }
        Vec3f f = kd / kPi;
        if (blinn) {
            const Vec3f h = normalize(wo + wi);
            f += ks * (blinn_normalization(exponent) * std::pow(std::max(0.0f, h.z), exponent));
        } else {
            const float c = dot(Vec3f{-wo.x, -wo.y, wo.z}, wi);
            if (c > 0) f += ks * ((exponent + 2) / (2 * kPi) * std::pow(c, exponent));
        }
        return f;
    }

    float pdf(Vec3f wo, Vec3f wi) const {
        if (!same_hemisphere(wo, wi)) return 0;
        if (wo.z < 0) {
            wo.z = -wo.z;
            wi.z = -wi.z;
        }
        const float ps = spec_probability();
        float lobe = 0;
        if (blinn) {
            const Vec3f h = normalize(wo + wi);
            const float oh = dot(wo, h);
            if (h.z > 0 && oh > 0)
                lobe = (exponent + 1) / (2 * kPi) * std::pow(h.z, exponent) / (4 * oh);
        } else {
            const float c = dot(Vec3f{-wo.x, -wo.y, wo.z}, wi);
            if (c > 0) lobe = (exponent + 1) / (2 * kPi) * std::pow(c, exponent);
        }
        return ps * lobe + (1 - ps) * wi.z / kPi;
    }

    BsdfSample sample(Vec3f wo, float u1, Vec2f u2) const {
        BsdfSample s;
        if (wo.z == 0) return s;
        const float sign = wo.z < 0 ? -1.0f : 1.0f;
        const Vec3f wo_up{wo.x, wo.y, wo.z * sign};
        Vec3f wi;
        if (u1 < spec_probability()) {
            // cos = u^(1/(n+1)) has density (n+1)/(2π)·cosⁿ over solid angle about the axis.
            const float c = std::pow(u2.x, 1 / (exponent + 1));
            const float sn = std::sqrt(std::max(0.0f, 1 - c * c)), phi = 2 * kPi * u2.y;
            const Vec3f local{sn * std::cos(phi), sn * std::sin(phi), c};
            if (blinn) {
                wi = reflect(wo_up, local);
            } else {
                wi = Frame(Vec3f{-wo_up.x, -wo_up.y, wo_up.z}).to_world(local);
            }
        } else {
            wi = sample_cosine_hemisphere(u2);
        }
        if (!(wi.z > 0)) return s;
        wi = normalize(wi);
        s.wi = {wi.x, wi.y, wi.z * sign};
        s.f = eval(wo, s.wi);
        s.pdf = pdf(wo, s.wi);
        s.flags = kBsdfReflection;
        return s;
    }
    bool has_delta() const { return false; }
    bool all_delta() const { return false; }
};

}  // namespace candela::trace
