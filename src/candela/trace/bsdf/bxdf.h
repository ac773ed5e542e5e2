// What every BSDF model in trace/bsdf/ shares: the local shading frame (z = the shading normal,
// both hemispheres meaningful: z < 0 is the back side, where transmitted light goes), the result
// of sampling, and small local-frame helpers. Directions wo (towards the viewer) and wi (towards
// the light) point away from the surface and are unit. f is the BSDF value without the cosine;
// pdf is over solid angle. For delta lobes (perfect mirror, smooth glass) f and pdf carry the
// Dirac weight implicitly: f·|cosθi|/pdf is the throughput, as in Pharr, Jakob & Humphreys,
// "Physically Based Rendering", 4th ed. (PBRT), §9.1 "BSDF Representation".
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "candela/core/math.h"
#include "candela/trace/bsdf/sampling.h"
#include "candela/trace/optics.h"

namespace candela::trace {

enum BsdfFlags : uint8_t {
    kBsdfReflection = 1,
    kBsdfTransmission = 2,
    kBsdfDelta = 4,  // a Dirac lobe: not reachable by next-event estimation, no MIS
};

struct BsdfSample {
    Vec3f wi;  // local frame, unit
    Vec3f f;   // BSDF value (radiance transport: transmission divided by η², PBRT §9.5.2)
    float pdf =
        0;  // solid angle; for a delta lobe the discrete probability of choosing it; 0 = none
    uint8_t flags = 0;
    bool delta() const { return (flags & kBsdfDelta) != 0; }
    bool valid() const { return pdf > 0; }
};

inline float abs_cos_theta(Vec3f w) { return std::fabs(w.z); }
inline bool same_hemisphere(Vec3f a, Vec3f b) { return a.z * b.z > 0; }
// The cosine-weighted lobe on wo's side of the shading frame (z the normal), shared by the BxDFs
// sampled that way (Lambert, measured): pdf |cos θi|/π where wi is on wo's side, else 0; and a
// direction drawn from it, false (wi untouched) where none results (u on the rim, or wo in the
// tangent plane).
inline float cosine_lobe_pdf(Vec3f wo, Vec3f wi) {
    return same_hemisphere(wo, wi) ? abs_cos_theta(wi) / kPi : 0.0f;
}
inline bool sample_cosine_lobe(Vec3f wo, Vec2f u, Vec3f* wi) {
    Vec3f w = sample_cosine_hemisphere(u);
    if (!(w.z > 0) || wo.z == 0) return false;
    if (wo.z < 0) w.z = -w.z;
    *wi = w;
    return true;
}
// A sample of a BxDF sampled by its cosine lobe (sample_cosine_lobe): a reflection with pdf
// |cos θi|/π and f = f_of(wi); invalid where the lobe gives no direction.
template <class F>
inline BsdfSample cosine_lobe_sample(Vec3f wo, Vec2f u, F&& f_of) {
    BsdfSample s;
    if (!sample_cosine_lobe(wo, u, &s.wi)) return s;
    s.f = f_of(s.wi);
    s.pdf = abs_cos_theta(s.wi) / kPi;
    s.flags = kBsdfReflection;
    return s;
}

// The mirror direction of w about the unit normal n is trace/optics.h's reflect(w, n), whose
// direction convention (wo and wi away from the surface) is the one stated above.

// Refraction of w (pointing away from the surface) through a boundary with normal n and relative
// index eta = η_t/η_i of the side opposite n (PBRT §9.3.2 "Refract"). Handles w below n by
// flipping; *etap receives the relative index actually used. False on total internal reflection.
inline bool refract_dir(Vec3f w, Vec3f n, float eta, float* etap, Vec3f* wt) {
    float cos_i = dot(n, w);
    if (cos_i < 0) {
        eta = 1 / eta;
        cos_i = -cos_i;
        n = -n;
    }
    const float sin2_i = std::max(0.0f, 1 - cos_i * cos_i);
    const float sin2_t = sin2_i / (eta * eta);
    if (sin2_t >= 1) return false;
    const float cos_t = std::sqrt(std::max(0.0f, 1 - sin2_t));
    *wt = -w / eta + n * (cos_i / eta - cos_t);
    *etap = eta;
    return true;
}

}  // namespace candela::trace
