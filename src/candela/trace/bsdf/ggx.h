// The Trowbridge–Reitz ("GGX") microfacet distribution, isotropic with roughness alpha (Walter,
// Marschner, Li & Torrance, "Microfacet Models for Refraction through Rough Surfaces", EGSR 2007,
// eqs. 33–34; PBRT §9.6.1–9.6.4): the normal distribution D(ωm) with ∫D(ωm)cosθm dωm = 1, Smith's
// Λ, the masking G1 and the height-correlated masking-shadowing G2 = 1/(1 + Λ(ωo) + Λ(ωi))
// (Heitz, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs", JCGT 3(2),
// 2014, eq. 99), and sampling of the distribution of visible normals
// D_ωo(ωm) = G1(ωo)/|cosθo|·D(ωm)·|ωo·ωm| (Heitz, "Sampling the GGX Distribution of Visible
// Normals", JCGT 7(4), 2018; PBRT §9.6.4 "Sample_wm"). Local frame, z = the macro normal.
#pragma once

#include <algorithm>
#include <cmath>

#include "candela/core/math.h"

namespace candela::trace {

// Below this alpha a surface is treated as perfectly smooth (a delta lobe), as PBRT's
// EffectivelySmooth() does.
constexpr float kSmoothAlpha = 1e-3f;

// Perceptual roughness (glTF, the scene format's `roughness`) to GGX alpha = roughness².
inline float roughness_to_alpha(float roughness) {
    roughness = std::clamp(roughness, 0.0f, 1.0f);
    return roughness * roughness;
}

struct Ggx {
    float alpha = 0.5f;

    bool smooth() const { return alpha < kSmoothAlpha; }

    float d(Vec3f wm) const {
        const float cos2 = wm.z * wm.z;
        if (!(cos2 > 1e-12f)) return 0;
        const float tan2 = std::max(0.0f, 1 - cos2) / cos2;
        const float a2 = alpha * alpha;
        const float e = 1 + tan2 / a2;
        return 1 / (kPi * a2 * cos2 * cos2 * e * e);
    }
    float lambda(Vec3f w) const {
        const float cos2 = w.z * w.z;
        if (!(cos2 > 0)) return INFINITY;
        const float tan2 = std::max(0.0f, 1 - cos2) / cos2;
        return (std::sqrt(1 + alpha * alpha * tan2) - 1) / 2;
    }
    float g1(Vec3f w) const { return 1 / (1 + lambda(w)); }
    float g2(Vec3f wo, Vec3f wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }

    // The density of visible normals seen from w (over solid angle of ωm).
    float d_visible(Vec3f w, Vec3f wm) const {
        const float c = std::fabs(w.z);
        if (!(c > 0)) return 0;
        return g1(w) / c * d(wm) * std::fabs(dot(w, wm));
    }

    // A visible normal (upper hemisphere) for w, which may lie on either side (Heitz 2018).
    Vec3f sample_visible(Vec3f w, Vec2f u) const {
        Vec3f wh = normalize(Vec3f{alpha * w.x, alpha * w.y, w.z});
        if (wh.z < 0) wh = -wh;
        const Vec3f t1 = wh.z < 0.99999f ? normalize(cross(Vec3f{0, 0, 1}, wh)) : Vec3f{1, 0, 0};
        const Vec3f t2 = cross(wh, t1);
        // A uniform disk sample, its y squeezed onto the projected visible half of the disk.
        const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
        float px = r * std::cos(phi), py = r * std::sin(phi);
        const float h = std::sqrt(std::max(0.0f, 1 - px * px));
        const float s = (1 + wh.z) / 2;
        py = (1 - s) * h + s * py;
        const float pz = std::sqrt(std::max(0.0f, 1 - px * px - py * py));
        const Vec3f nh = t1 * px + t2 * py + wh * pz;
        return normalize(Vec3f{alpha * nh.x, alpha * nh.y, std::max(1e-6f, nh.z)});
    }
};

}  // namespace candela::trace
