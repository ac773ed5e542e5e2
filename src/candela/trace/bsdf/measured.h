// A measured BRDF (measured/merl.h) as a BSDF model: the table's f, two-sided, sampled with the
// cosine-weighted hemisphere (pdf |cosθi|/π; Matusik et al.'s data has no analytic lobe to
// importance-sample). The table is shared and owned by the caller (material_bsdf.h keeps one per
// material for the whole render).
#pragma once

#include "candela/trace/bsdf/bxdf.h"
#include "candela/trace/bsdf/measured/merl.h"
#include "candela/trace/bsdf/sampling.h"

namespace candela::trace {

struct MeasuredBxdf {
    const Merl* merl = nullptr;
    static constexpr bool kOneLobe = true;  // sample() ignores u1 (bsdf.h)

    Vec3f eval(Vec3f wo, Vec3f wi) const {
        if (!merl || !same_hemisphere(wo, wi)) return Vec3f(0);
        if (wo.z < 0) {
            wo.z = -wo.z;
            wi.z = -wi.z;
        }
        return merl->eval(wo, wi);
    }
    float pdf(Vec3f wo, Vec3f wi) const {
        return same_hemisphere(wo, wi) ? abs_cos_theta(wi) / kPi : 0.0f;
    }
    BsdfSample sample(Vec3f wo, float /*u1*/, Vec2f u2) const {
        BsdfSample s;
        Vec3f wi = sample_cosine_hemisphere(u2);
        if (!(wi.z > 0) || wo.z == 0) return s;
        if (wo.z < 0) wi.z = -wi.z;
        s.wi = wi;
        s.f = eval(wo, wi);
        s.pdf = abs_cos_theta(wi) / kPi;
        s.flags = kBsdfReflection;
        return s;
    }
    bool has_delta() const { return false; }
    bool all_delta() const { return false; }
};

}  // namespace candela::trace
