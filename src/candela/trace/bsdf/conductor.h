// A conductor: GGX microfacet reflection with the exact Fresnel equations of a complex index
// η + i·k per RGB channel (Cook & Torrance, "A Reflectance Model for Computer Graphics", 1982;
// Walter et al. 2007 eq. 20; PBRT §9.6.5 "ConductorBxDF"):
//   f(wo, wi) = D(ωm)·F(wo·ωm)·G2(wo, wi) / (4 |cosθo| |cosθi|),   ωm = (wo + wi)/|wo + wi|
// sampled by visible normals (ggx.h), pdf = D_wo(ωm)/(4 |wo·ωm|). Below kSmoothAlpha it is a
// perfect mirror (a delta lobe, f = F/|cosθi|). The Fresnel term may instead be Schlick's with a
// reflectance at normal incidence F0 (glTF metals) or a constant reflectance (the classic `kr`
// mirror). Two-sided. Local frame, z = the shading normal.
//
// Named presets: scene/conductors.h.
#pragma once

#include <cmath>
#include <string_view>

#include "candela/scene/conductors.h"
#include "candela/trace/bsdf/bxdf.h"
#include "candela/trace/bsdf/fresnel.h"
#include "candela/trace/bsdf/ggx.h"

namespace candela::trace {

// The named metals live with the scene data (scene/conductors.h), where the scene loader reads them.
using scene::conductor_preset;
using scene::ConductorPreset;

struct ConductorFresnel {
    enum class Kind { kComplex, kSchlick, kConstant };
    Kind kind = Kind::kComplex;
    Vec3f a{1}, b{0};  // kComplex: η, k; kSchlick: F0; kConstant: the reflectance

    Vec3f eval(float cos_i) const {
        switch (kind) {
            case Kind::kComplex:
                return fresnel_complex(cos_i, a, b);
            case Kind::kSchlick:
                return fresnel_schlick(cos_i, a);
            case Kind::kConstant:
                return a;
        }
        return a;
    }
};

struct ConductorBxdf {
    Ggx ggx;
    ConductorFresnel fresnel;
    static constexpr bool kOneLobe = true;  // sample() ignores u1 (bsdf.h)

    Vec3f eval(Vec3f wo, Vec3f wi) const {
        if (ggx.smooth() || !same_hemisphere(wo, wi)) return Vec3f(0);
        const float co = abs_cos_theta(wo), ci = abs_cos_theta(wi);
        Vec3f wm = wo + wi;
        if (!(co > 0) || !(ci > 0) || !(dot(wm, wm) > 0)) return Vec3f(0);
        wm = normalize(wm);
        return fresnel.eval(std::fabs(dot(wo, wm))) * (ggx.d(wm) * ggx.g2(wo, wi) / (4 * co * ci));
    }

    float pdf(Vec3f wo, Vec3f wi) const {
        if (ggx.smooth() || !same_hemisphere(wo, wi)) return 0;
        Vec3f wm = wo + wi;
        if (!(dot(wm, wm) > 0)) return 0;
        wm = normalize(wm);
        if (wm.z < 0) wm = -wm;
        const float om = std::fabs(dot(wo, wm));
        return om > 0 ? ggx.d_visible(wo, wm) / (4 * om) : 0.0f;
    }

    BsdfSample sample(Vec3f wo, float /*u1*/, Vec2f u2) const {
        BsdfSample s;
        if (wo.z == 0) return s;
        if (ggx.smooth()) {
            s.wi = {-wo.x, -wo.y, wo.z};
            s.f = fresnel.eval(abs_cos_theta(wo)) / abs_cos_theta(wo);
            s.pdf = 1;
            s.flags = kBsdfReflection | kBsdfDelta;
            return s;
        }
        const Vec3f wm = ggx.sample_visible(wo, u2);
        const Vec3f wi = normalize(reflect(wo, wm));
        if (!same_hemisphere(wo, wi)) return s;
        const float om = std::fabs(dot(wo, wm));
        if (!(om > 0)) return s;
        s.wi = wi;
        s.pdf = ggx.d_visible(wo, wm) / (4 * om);
        s.f = eval(wo, wi);
        s.flags = kBsdfReflection;
        return s;
    }
    bool has_delta() const { return ggx.smooth(); }
    bool all_delta() const { return ggx.smooth(); }
};

}  // namespace candela::trace
