// A conductor: GGX microfacet reflection with the exact Fresnel equations of a complex index
// η + i·k per RGB channel (Cook & Torrance, "A Reflectance Model for Computer Graphics", 1982;
// Walter et al. 2007 eq. 20; PBRT §9.6.5 "ConductorBxDF"):
//   f(wo, wi) = D(ωm)·F(wo·ωm)·G2(wo, wi) / (4 |cosθo| |cosθi|),   ωm = (wo + wi)/|wo + wi|
// sampled by visible normals (ggx.h), pdf = D_wo(ωm)/(4 |wo·ωm|). Below kSmoothAlpha it is a
// perfect mirror (a delta lobe, f = F/|cosθi|). The Fresnel term may instead be Schlick's with a
// reflectance at normal incidence F0 (glTF metals) or a constant reflectance (the classic `kr`
// mirror). Two-sided. Local frame, z = the shading normal.
//
// Named presets (conductor_preset) give η, k at the Rec.709 primaries, from the measured spectral
// data pbrt-v4 and Mitsuba ship (Palik, "Handbook of Optical Constants of Solids", 1985), reduced
// to RGB as Mitsuba 0.6's ComplexIorData does.
#pragma once

#include <cmath>
#include <string_view>

#include "candela/trace/bsdf/bxdf.h"
#include "candela/trace/bsdf/fresnel.h"
#include "candela/trace/bsdf/ggx.h"

namespace candela::trace {

struct ConductorPreset {
    std::string_view name;
    Vec3f eta, k;
};

inline const ConductorPreset* conductor_preset(std::string_view name) {
    static const ConductorPreset kPresets[] = {
        {"gold", {0.143119f, 0.374957f, 1.44248f}, {3.98316f, 2.38572f, 1.60322f}},
        {"copper", {0.200438f, 0.924033f, 1.10221f}, {3.91295f, 2.45285f, 2.14219f}},
        {"silver", {0.155265f, 0.116723f, 0.138342f}, {4.82835f, 3.12225f, 2.14696f}},
        {"aluminium", {1.65746f, 0.880369f, 0.521229f}, {9.22387f, 6.26952f, 4.837f}},
    };
    for (const ConductorPreset& p : kPresets)
        if (p.name == name) return &p;
    if (name == "aluminum") return &kPresets[3];
    return nullptr;
}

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
        const Vec3f wi = normalize(reflect_about(wo, wm));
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
