// Specular optics for the ray tracers (the Whitted renderer here, the BSDFs of trace/bsdf/).
//
// The one direction convention of trace/: wo (towards the viewer, the reversed incoming ray) and
// wi (towards the light, the direction a reflected or refracted ray leaves in) both point AWAY from
// the surface and are unit; n is a unit normal. A renderer holding a ray direction d (pointing
// towards the surface) passes wo = −d.
//   reflection  wi = −wo + 2(wo·n)n                                 (Whitted 1980, eq. 3 with
//               d = −wo: R = d − 2(d·n)n; PBRT eq. 9.1)
//   refraction  with n on wo's side (wo·n > 0) and eta = η_i/η_t, the index of the medium wo is in
//               over the index of the one the ray enters:
//               T = −η wo + (η cos θi − cos θt) n,  cos θi = wo·n,  cos θt = √(1 − η²(1 − cos² θi))
//               (Heckbert, "Writing a Ray Tracer", in Glassner ed., An Introduction to Ray
//               Tracing, 1989; the T = η u − (cos θr − η cos θi) n with n the other way)
//   total internal reflection when η²(1 − cos² θi) > 1.
//   Fresnel for unpolarised light at a dielectric boundary, exact (Born & Wolf §1.5) or Schlick's
//   approximation ("An Inexpensive BRDF Model for Physically-based Rendering", 1994).
// (trace/bsdf/bxdf.h's refract_dir is the BSDFs' form of refraction: the same convention, eta the
// other way up, either side of n.)
//
// MediumStack tracks nested media (glass in water): the media (ids chosen by the caller; the
// Whitted renderer uses material indices) a ray is inside, innermost last, with air (η = 1)
// outside them all.
#pragma once

#include <algorithm>
#include <cmath>

#include "candela/core/math.h"

namespace candela::trace {

// The mirror direction of wo about n (both away from the surface).
inline Vec3f reflect(Vec3f wo, Vec3f n) { return -wo + n * (2 * dot(wo, n)); }

// The refracted direction of wo (n on wo's side, eta = η_i/η_t); false on total internal
// reflection (then *t is untouched).
inline bool refract(Vec3f wo, Vec3f n, float eta, Vec3f* t) {
    const float cos_i = dot(n, wo);
    const float k = 1 - eta * eta * (1 - cos_i * cos_i);
    if (k < 0) return false;
    *t = normalize(-wo * eta + n * (eta * cos_i - std::sqrt(k)));
    return true;
}

// Reflectance of a smooth dielectric boundary, cos_i = cos θi ≥ 0; 1 on total internal reflection.
inline float fresnel_exact(float cos_i, float eta_i, float eta_t) {
    cos_i = std::clamp(cos_i, 0.0f, 1.0f);
    const float sin_t = eta_i / eta_t * std::sqrt(std::max(0.0f, 1 - cos_i * cos_i));
    if (sin_t >= 1) return 1;
    const float cos_t = std::sqrt(std::max(0.0f, 1 - sin_t * sin_t));
    const float rs = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
    const float rp = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
    return 0.5f * (rs * rs + rp * rp);
}

// Schlick, with the cosine on the optically thinner side (so it also holds leaving glass).
inline float fresnel_schlick(float cos_i, float eta_i, float eta_t) {
    cos_i = std::clamp(cos_i, 0.0f, 1.0f);
    float c = cos_i;
    if (eta_i > eta_t) {
        const float sin_t2 = (eta_i / eta_t) * (eta_i / eta_t) * (1 - cos_i * cos_i);
        if (sin_t2 >= 1) return 1;
        c = std::sqrt(1 - sin_t2);
    }
    float r0 = (eta_i - eta_t) / (eta_i + eta_t);
    r0 *= r0;
    const float m = 1 - c;
    return r0 + (1 - r0) * m * m * m * m * m;
}

struct MediumStack {
    static constexpr int kMax = 8;
    int count = 0;
    int shape[kMax] = {};
    float ior[kMax] = {};

    float current() const { return count > 0 ? ior[count - 1] : 1.0f; }
    // Entering medium s of index η; the outermost entry is dropped when the stack is full.
    void push(int s, float eta) {
        if (count == kMax) {
            std::copy(shape + 1, shape + kMax, shape);
            std::copy(ior + 1, ior + kMax, ior);
            --count;
        }
        shape[count] = s;
        ior[count] = eta;
        ++count;
    }
    // Leaving medium s: removes its innermost entry; false when the ray was not known to be inside
    // it (a camera inside glass, an open surface), and then the stack is unchanged.
    bool remove(int s) {
        for (int i = count - 1; i >= 0; --i) {
            if (shape[i] != s) continue;
            std::copy(shape + i + 1, shape + count, shape + i);
            std::copy(ior + i + 1, ior + count, ior + i);
            --count;
            return true;
        }
        return false;
    }
};

// Schlick's approximation with a given reflectance at normal incidence r0 (per channel): an
// opaque mirror whose reflectance rises to 1 at grazing incidence (MTL illum 5).
inline Vec3f fresnel_schlick_r0(float cos_i, Vec3f r0) {
    const float m = 1 - std::clamp(cos_i, 0.0f, 1.0f);
    const float m5 = m * m * m * m * m;
    return r0 + (Vec3f(1) - r0) * m5;
}

}  // namespace candela::trace
