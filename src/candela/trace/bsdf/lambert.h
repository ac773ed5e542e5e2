// The Lambertian BRDF f = kd/π (Lambert 1760; Pharr, Jakob & Humphreys, "Physically Based
// Rendering", 4th ed., §9.2 "DiffuseBxDF"), sampled with the cosine-weighted hemisphere so that
// f·cosθ/pdf = kd exactly. Directions are world space; `n` is the unit shading normal on the side
// the light leaves towards (the side wo lies on). LambertBxdf is the same model in the local
// shading frame of trace/bsdf/bsdf.h, two-sided (wo and wi on the same side of the surface).
#pragma once

#include "candela/core/math.h"
#include "candela/trace/bsdf/bxdf.h"
#include "candela/trace/bsdf/sampling.h"

namespace candela::trace {

struct LambertSample {
    Vec3f wi;       // world space, unit
    Vec3f f;        // kd/π
    float pdf = 0;  // cosθ/π over solid angle; 0 = no sample
};

struct Lambert {
    Vec3f kd;

    Vec3f f(Vec3f n, Vec3f wi) const { return dot(n, wi) > 0 ? kd / kPi : Vec3f(0); }
    float pdf(Vec3f n, Vec3f wi) const { return cosine_hemisphere_pdf(dot(n, wi)); }
    LambertSample sample(Vec3f n, Vec2f u) const {
        const Vec3f local = sample_cosine_hemisphere(u);
        LambertSample s;
        if (!(local.z > 0)) return s;
        s.wi = normalize(Frame(n).to_world(local));
        s.f = kd / kPi;
        s.pdf = cosine_hemisphere_pdf(local.z);
        return s;
    }
};

struct LambertBxdf {
    Vec3f kd;
    static constexpr bool kOneLobe = true;  // sample() ignores u1 (bsdf.h)

    Vec3f eval(Vec3f wo, Vec3f wi) const { return same_hemisphere(wo, wi) ? kd / kPi : Vec3f(0); }
    float pdf(Vec3f wo, Vec3f wi) const { return cosine_lobe_pdf(wo, wi); }
    BsdfSample sample(Vec3f wo, float /*u1*/, Vec2f u2) const {
        return cosine_lobe_sample(wo, u2, [this](Vec3f) { return kd / kPi; });
    }
    bool has_delta() const { return false; }
    bool all_delta() const { return false; }
};

}  // namespace candela::trace
