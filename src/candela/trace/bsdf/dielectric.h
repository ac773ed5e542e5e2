// A dielectric boundary (glass, water): reflection and refraction chosen by the exact Fresnel
// reflectance (fresnel.h), smooth (two delta lobes) below kSmoothAlpha, otherwise the rough GGX
// model of Walter, Marschner, Li & Torrance, "Microfacet Models for Refraction through Rough
// Surfaces", EGSR 2007, as PBRT §9.5 and §9.7 "DielectricBxDF" write it:
//   reflection   f = D(ωm)·F·G2 / (4 |cosθo cosθi|),         ωm = (wo + wi)/|…|      (eq. 20)
//   refraction   f = D(ωm)·(1−F)·G2·|wi·ωm||wo·ωm| / (|cosθo cosθi|·(wi·ωm + wo·ωm/η')²) / η'²
//                ωm = (η' wi + wo)/|…|, the generalised half vector (eq. 16, 21)
// with η' the relative index of the side wi lies in over the side of wo. The pdfs use the
// visible-normal density and the Jacobians dωm/dωi = 1/(4|wo·ωm|) (reflection, eq. 14) and
// |wi·ωm|/(wi·ωm + wo·ωm/η')² (refraction, eq. 17); the lobe is chosen with probability F or 1−F.
// The 1/η'² is the radiance scaling of refraction (PBRT §9.5.2, Veach 1997 §5.2): the path
// tracer carries radiance, so a ray entering glass (η' = η) has its throughput divided by η² and
// multiplied back on leaving; in a closed object the two cancel.
// `eta` is the index of the inside (the side the frame's z points away from) over the outside;
// `tint` multiplies refracted light (the classic kt). Local frame, z = the outward shading normal.
#pragma once

#include <cmath>

#include "candela/trace/bsdf/bxdf.h"
#include "candela/trace/bsdf/fresnel.h"
#include "candela/trace/bsdf/ggx.h"

namespace candela::trace {

struct DielectricBxdf {
    float eta = 1.5f;
    Ggx ggx;
    Vec3f tint{1};

    bool index_matched() const { return eta == 1; }
    bool smooth() const { return ggx.smooth() || index_matched(); }

    // The generalised half vector of (wo, wi), facing +z, and η'; false where it is undefined or
    // the microfacet is back-facing for either direction.
    bool half_vector(Vec3f wo, Vec3f wi, Vec3f* wm, float* etap) const {
        const float co = wo.z, ci = wi.z;
        if (co == 0 || ci == 0) return false;
        const bool reflect = co * ci > 0;
        *etap = reflect ? 1.0f : (co > 0 ? eta : 1 / eta);
        Vec3f m = wi * *etap + wo;
        if (!(dot(m, m) > 0)) return false;
        m = normalize(m);
        if (m.z < 0) m = -m;
        *wm = m;
        return !(dot(m, wi) * ci < 0 || dot(m, wo) * co < 0);
    }

    Vec3f eval(Vec3f wo, Vec3f wi) const {
        if (smooth()) return Vec3f(0);
        Vec3f wm;
        float etap;
        if (!half_vector(wo, wi, &wm, &etap)) return Vec3f(0);
        const float co = wo.z, ci = wi.z;
        const float fr = fresnel_dielectric(dot(wo, wm), eta);
        if (co * ci > 0) return Vec3f(ggx.d(wm) * ggx.g2(wo, wi) * fr / std::fabs(4 * ci * co));
        const float denom = sq(dot(wi, wm) + dot(wo, wm) / etap) * ci * co;
        const float ft = ggx.d(wm) * (1 - fr) * ggx.g2(wo, wi) *
                         std::fabs(dot(wi, wm) * dot(wo, wm) / denom) / (etap * etap);
        return tint * ft;
    }

    float pdf(Vec3f wo, Vec3f wi) const {
        if (smooth()) return 0;
        Vec3f wm;
        float etap;
        if (!half_vector(wo, wi, &wm, &etap)) return 0;
        const float r = fresnel_dielectric(dot(wo, wm), eta), t = 1 - r;
        if (wo.z * wi.z > 0) return ggx.d_visible(wo, wm) / (4 * std::fabs(dot(wo, wm))) * r;
        const float denom = sq(dot(wi, wm) + dot(wo, wm) / etap);
        return ggx.d_visible(wo, wm) * std::fabs(dot(wi, wm)) / denom * t;
    }

    BsdfSample sample(Vec3f wo, float u1, Vec2f u2) const {
        BsdfSample s;
        if (wo.z == 0) return s;
        if (smooth()) {
            const float r = index_matched() ? 0.0f : fresnel_dielectric(wo.z, eta), t = 1 - r;
            if (u1 < r) {
                s.wi = {-wo.x, -wo.y, wo.z};
                s.f = Vec3f(r / abs_cos_theta(s.wi));
                s.pdf = r;
                s.flags = kBsdfReflection | kBsdfDelta;
                return s;
            }
            float etap;
            Vec3f wi;
            if (!refract_dir(wo, Vec3f{0, 0, 1}, eta, &etap, &wi) || wi.z == 0) return s;
            s.wi = wi;
            s.f = tint * (t / abs_cos_theta(wi) / (etap * etap));
            s.pdf = t;
            s.flags = kBsdfTransmission | kBsdfDelta;
            return s;
        }
        const Vec3f wm = ggx.sample_visible(wo, u2);
        const float r = fresnel_dielectric(dot(wo, wm), eta), t = 1 - r;
        const float om = std::fabs(dot(wo, wm));
        if (!(om > 0)) return s;
        if (u1 < r) {
            const Vec3f wi = normalize(reflect(wo, wm));
            if (!same_hemisphere(wo, wi)) return s;
            s.wi = wi;
            s.pdf = ggx.d_visible(wo, wm) / (4 * om) * r;
            s.f = Vec3f(ggx.d(wm) * ggx.g2(wo, wi) * r / std::fabs(4 * wi.z * wo.z));
            s.flags = kBsdfReflection;
            return s;
        }
        float etap;
        Vec3f wi;
        if (!refract_dir(wo, wm, eta, &etap, &wi)) return s;
        wi = normalize(wi);
        if (same_hemisphere(wo, wi) || wi.z == 0) return s;
        const float denom = sq(dot(wi, wm) + dot(wo, wm) / etap);
        s.wi = wi;
        s.pdf = ggx.d_visible(wo, wm) * std::fabs(dot(wi, wm)) / denom * t;
        s.f = tint * (ggx.d(wm) * t * ggx.g2(wo, wi) *
                      std::fabs(dot(wi, wm) * dot(wo, wm) / (wi.z * wo.z * denom)) / (etap * etap));
        s.flags = kBsdfTransmission;
        return s;
    }

    bool has_delta() const { return smooth(); }
    bool all_delta() const { return smooth(); }

private:
    static float sq(float x) { return x * x; }
};

}  // namespace candela::trace
