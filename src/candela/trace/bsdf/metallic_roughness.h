// The glTF 2.0 metallic-roughness material (glTF 2.0 specification, Appendix B "BRDF
// Implementation") with KHR_materials_transmission, as a sum of three lobes:
//   diffuse    28/(23π)·c_diff·(1 − F0)·(1 − (1 − cosθo/2)⁵)·(1 − (1 − cosθi/2)⁵), F0 = 0.04,
//              c_diff = base·(1 − metallic)·(1 − transmission): Ashikhmin & Shirley's diffuse
//              coupled to a Schlick specular layer ("An Anisotropic Phong BRDF Model", JGT 2000,
//              eq. 5), reciprocal and energy-conserving. glTF's Appendix B weights the diffuse by
//              (1 − F(wo·h)) instead, which reflects up to 12% more than it receives at grazing
//              incidence (white base, bsdf_test's albedo check), so Candela does not use it.
//   specular   GGX (ggx.h) with Schlick's F = F0 + (1 − F0)(1 − wo·h)⁵, where the metal part
//              (weight metallic, F0 = base) and the opaque dielectric part (weight
//              (1 − metallic)(1 − transmission), F0 = 0.04) add up linearly in F0 — for
//              transmission = 0 this is F0 = mix(0.04, base, metallic) exactly
//   glass      (1 − metallic)·transmission × a rough dielectric (dielectric.h) of index `ior`
//              and the same alpha, its refraction tinted by base (KHR_materials_transmission)
// Sampling picks a lobe with probability proportional to its weight at wo and returns the
// mixture pdf (PBRT §9.1.2); a smooth glass lobe (alpha < kSmoothAlpha) is a delta lobe while the
// GGX specular stays rough at alpha ≥ kSmoothAlpha, so eval/pdf cover diffuse + specular (+ rough
// glass). The opaque lobes are two-sided; the glass knows inside from outside. Local frame.
#pragma once

#include <algorithm>
#include <cmath>

#include "candela/trace/bsdf/bxdf.h"
#include "candela/trace/bsdf/dielectric.h"
#include "candela/trace/bsdf/fresnel.h"
#include "candela/trace/bsdf/ggx.h"
#include "candela/trace/bsdf/sampling.h"

namespace candela::trace {

struct MetallicRoughnessBxdf {
    Ggx ggx;               // alpha ≥ kSmoothAlpha
    Vec3f c_diff;          // base·(1 − metallic)·(1 − transmission)
    Vec3f spec_a, spec_b;  // F = spec_a + spec_b·(1 − wo·h)⁵
    float glass_weight = 0;
    DielectricBxdf glass;

    // Builds the lobes from the glTF factors (alpha = roughness², clamped to kSmoothAlpha).
    static MetallicRoughnessBxdf make(Vec3f base, float metallic, float roughness,
                                      float transmission, float ior) {
        MetallicRoughnessBxdf m;
        metallic = std::clamp(metallic, 0.0f, 1.0f);
        transmission = std::clamp(transmission, 0.0f, 1.0f);
        const float alpha = roughness_to_alpha(roughness);
        m.ggx.alpha = std::max(alpha, kSmoothAlpha);
        const float w_opaque = (1 - metallic) * (1 - transmission);
        m.c_diff = base * w_opaque;
        m.spec_a = base * metallic + Vec3f(0.04f * w_opaque);
        m.spec_b = (Vec3f(1) - base) * metallic + Vec3f(0.96f * w_opaque);
        m.glass_weight = (1 - metallic) * transmission;
        m.glass.eta = ior > 0 ? ior : 1.5f;
        m.glass.ggx.alpha = alpha;
        m.glass.tint = base;
        return m;
    }

    struct Weights {
        float diffuse, spec, glass;
    };
    Weights weights(Vec3f wo) const {
        const float m = 1 - std::min(1.0f, abs_cos_theta(wo)), m5 = m * m * m * m * m;
        Weights w{luminance(c_diff) * 0.96f * coupling(wo), luminance(spec_a + spec_b * m5),
                  glass_weight};
        const float sum = w.diffuse + w.spec + w.glass;
        if (!(sum > 0)) return {1, 0, 0};
        return {w.diffuse / sum, w.spec / sum, w.glass / sum};
    }

    // Ashikhmin & Shirley's 1 − (1 − |cosθ|/2)⁵.
    static float coupling(Vec3f w) {
        const float m = 1 - std::min(1.0f, abs_cos_theta(w)) / 2;
        return 1 - m * m * m * m * m;
    }

    Vec3f eval(Vec3f wo, Vec3f wi) const {
        Vec3f f;
        if (glass_weight > 0) f = glass.eval(wo, wi) * glass_weight;
        if (!same_hemisphere(wo, wi)) return f;
        const float co = abs_cos_theta(wo), ci = abs_cos_theta(wi);
        const Vec3f h = normalize(wo + wi);
        const float oh = std::fabs(dot(wo, h));
        const float m = 1 - std::min(1.0f, oh), m5 = m * m * m * m * m;
        f += c_diff * (28 / (23 * kPi) * 0.96f * coupling(wo) * coupling(wi));
        if (co > 0 && ci > 0)
            f += (spec_a + spec_b * m5) * (ggx.d(h) * ggx.g2(wo, wi) / (4 * co * ci));
        return f;
    }

    float pdf(Vec3f wo, Vec3f wi) const {
        const Weights w = weights(wo);
        float p = 0;
        if (w.glass > 0) p += w.glass * glass.pdf(wo, wi);
        if (!same_hemisphere(wo, wi)) return p;
        p += w.diffuse * abs_cos_theta(wi) / kPi;
        Vec3f h = normalize(wo + wi);
        if (h.z < 0) h = -h;
        const float oh = std::fabs(dot(wo, h));
        if (oh > 0) p += w.spec * ggx.d_visible(wo, h) / (4 * oh);
        return p;
    }

    BsdfSample sample(Vec3f wo, float u1, Vec2f u2) const {
        BsdfSample s;
        if (wo.z == 0) return s;
        const Weights w = weights(wo);
        if (u1 >= w.diffuse + w.spec && w.glass > 0) {
            // Rescale u1 to [0, 1) for the glass's own choice of reflection or refraction.
            const float u = std::min((u1 - w.diffuse - w.spec) / w.glass, 0.99999994f);
            s = glass.sample(wo, u, u2);
            if (!s.valid()) return s;
            if (s.delta()) {
                s.f = s.f * glass_weight;
                s.pdf *= w.glass;
                return s;
            }
        } else if (u1 < w.diffuse) {
            Vec3f wi = sample_cosine_hemisphere(u2);
            if (!(wi.z > 0)) return s;
            if (wo.z < 0) wi.z = -wi.z;
            s.wi = wi;
        } else {
            const Vec3f wm = ggx.sample_visible(wo, u2);
            const Vec3f wi = normalize(reflect(wo, wm));
            if (!same_hemisphere(wo, wi)) return s;
            s.wi = wi;
        }
        s.f = eval(wo, s.wi);
        s.pdf = pdf(wo, s.wi);
        s.flags = same_hemisphere(wo, s.wi) ? kBsdfReflection : kBsdfTransmission;
        if (!(s.pdf > 0)) s = BsdfSample{};
        return s;
    }

    bool has_delta() const { return glass_weight > 0 && glass.smooth(); }
    bool all_delta() const {
        return has_delta() && !(luminance(c_diff) > 0) && !(max_component(spec_a + spec_b) > 0);
    }
};

}  // namespace candela::trace
