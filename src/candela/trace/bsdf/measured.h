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
    float pdf(Vec3f wo, Vec3f wi) const { return cosine_lobe_pdf(wo, wi); }
    BsdfSample sample(Vec3f wo, float /*u1*/, Vec2f u2) const {
        return cosine_lobe_sample(wo, u2, [&](Vec3f wi) { return eval(wo, wi); });
    }
    bool has_delta() const { return false; }
    bool all_delta() const { return false; }
};

}  // namespace candela::trace
