// Fresnel reflectance for unpolarised light (Born & Wolf, "Principles of Optics", §1.5.2; PBRT
// §9.3.4–9.3.6): the exact dielectric equations, with the s and p parts apart (the Brewster angle
// has R_p = 0); the exact conductor equations with a complex index η + i·k, one per RGB channel
// (PBRT §9.3.6 "FrComplex"); and Schlick's approximation ("An Inexpensive BRDF Model for
// Physically-based Rendering", 1994) with the reflectance F0 at normal incidence.
// cos_i is the cosine between the incident direction and the normal; eta is the relative index
// η_t/η_i of the side the normal points away from (the inside of a glass object for its outward
// normal). A negative cos_i means the light arrives from that inside: eta is inverted.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>

#include "candela/core/math.h"

namespace candela::trace {

struct FresnelSP {
    float rs = 1, rp = 1;  // amplitude reflection coefficients squared (the two polarisations)
    float mean() const { return 0.5f * (rs + rp); }
};

inline FresnelSP fresnel_dielectric_sp(float cos_i, float eta) {
    cos_i = std::clamp(cos_i, -1.0f, 1.0f);
    if (cos_i < 0) {
        eta = 1 / eta;
        cos_i = -cos_i;
    }
    const float sin2_t = (1 - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1) return {};  // total internal reflection
    const float cos_t = std::sqrt(std::max(0.0f, 1 - sin2_t));
    const float r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    const float r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    return {r_perp * r_perp, r_parl * r_parl};
}

inline float fresnel_dielectric(float cos_i, float eta) {
    return fresnel_dielectric_sp(cos_i, eta).mean();
}

// A conductor, light arriving from outside (cos_i in [0, 1]; its sign is ignored).
inline float fresnel_complex(float cos_i, float eta, float k) {
    using C = std::complex<float>;
    cos_i = std::clamp(std::fabs(cos_i), 0.0f, 1.0f);
    const C n(eta, k);
    const float sin2_i = 1 - cos_i * cos_i;
    const C sin2_t = sin2_i / (n * n);
    const C cos_t = std::sqrt(C(1) - sin2_t);
    const C r_parl = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    const C r_perp = (cos_i - n * cos_t) / (cos_i + n * cos_t);
    return 0.5f * (std::norm(r_parl) + std::norm(r_perp));
}

inline Vec3f fresnel_complex(float cos_i, Vec3f eta, Vec3f k) {
    return {fresnel_complex(cos_i, eta.x, k.x), fresnel_complex(cos_i, eta.y, k.y),
            fresnel_complex(cos_i, eta.z, k.z)};
}

inline Vec3f fresnel_schlick(float cos_i, Vec3f f0) {
    const float m = 1 - std::clamp(std::fabs(cos_i), 0.0f, 1.0f);
    const float m5 = m * m * m * m * m;
    return f0 + (Vec3f(1) - f0) * m5;
}

}  // namespace candela::trace
