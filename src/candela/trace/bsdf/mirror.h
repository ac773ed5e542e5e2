// The classic `kr` mirror of the scene format under the physical renderers: a perfect mirror of
// constant reflectance kr (a delta lobe, f = kr/|cosθi|, as a smooth conductor with constant
// Fresnel) layered with a Lambertian kd/π, one of the two chosen per sample with probability
// proportional to its luminance (PBRT §9.1.2 for mixing BxDFs by a stochastic choice). With
// kd + kr ≤ 1 (material_bsdf.h scales them down otherwise) the albedo is at most 1. eval and pdf
// give the Lambertian part only; the mirror is reachable by sampling alone. Two-sided.
#pragma once

#include "candela/trace/bsdf/bxdf.h"
#include "candela/trace/bsdf/sampling.h"

namespace candela::trace {

struct MirrorDiffuseBxdf {
    Vec3f kr, kd;

    float mirror_probability() const {
        const float lr = luminance(kr), ld = luminance(kd);
        return lr + ld > 0 ? lr / (lr + ld) : 1.0f;
    }
    Vec3f eval(Vec3f wo, Vec3f wi) const { return same_hemisphere(wo, wi) ? kd / kPi : Vec3f(0); }
    float pdf(Vec3f wo, Vec3f wi) const {
        return same_hemisphere(wo, wi) ? (1 - mirror_probability()) * abs_cos_theta(wi) / kPi
                                       : 0.0f;
    }
    BsdfSample sample(Vec3f wo, float u1, Vec2f u2) const {
        BsdfSample s;
        if (wo.z == 0) return s;
        const float pm = mirror_probability();
        if (u1 < pm) {
            s.wi = {-wo.x, -wo.y, wo.z};
            s.f = kr / abs_cos_theta(wo);
            s.pdf = pm;
            s.flags = kBsdfReflection | kBsdfDelta;
            return s;
        }
        Vec3f wi = sample_cosine_hemisphere(u2);
        if (!(wi.z > 0)) return s;
        if (wo.z < 0) wi.z = -wi.z;
        s.wi = wi;
        s.f = kd / kPi;
        s.pdf = (1 - pm) * abs_cos_theta(wi) / kPi;
        s.flags = kBsdfReflection;
        return s;
    }
    bool has_delta() const { return max_component(kr) > 0; }
    bool all_delta() const { return !(max_component(kd) > 0); }
};

}  // namespace candela::trace
