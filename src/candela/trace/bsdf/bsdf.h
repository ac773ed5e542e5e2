// The BSDF at a surface point: one of the closed set of models in trace/bsdf/, held by value in a
// std::variant and dispatched with std::visit — no virtual call and no allocation per hit
// (DESIGN.md "Hot paths"; PBRT §9.1's BSDF with its tagged-pointer BxDF). Every model works in
// the local shading frame (bxdf.h: z = the shading normal, both hemispheres; transmission goes to
// z < 0) and offers
//   eval(wo, wi)           f, without the cosine; 0 for delta lobes
//   pdf(wo, wi)            the solid-angle density sample() draws wi with (its non-delta part)
//   sample(wo, u1, u2)     {wi, f, pdf, flags}; u1 picks a lobe, u2 the direction
// SurfaceBsdf adds the frame: world-space directions for the integrator.
#pragma once

#include <type_traits>
#include <utility>
#include <variant>

#include "candela/trace/bsdf/bxdf.h"
#include "candela/trace/bsdf/conductor.h"
#include "candela/trace/bsdf/dielectric.h"
#include "candela/trace/bsdf/lambert.h"
#include "candela/trace/bsdf/measured.h"
#include "candela/trace/bsdf/metallic_roughness.h"
#include "candela/trace/bsdf/mirror.h"
#include "candela/trace/bsdf/phong.h"
#include "candela/trace/bsdf/sampling.h"
#include "candela/trace/sampler.h"

namespace candela::trace {

struct Bsdf {
    using Model = std::variant<LambertBxdf, PhongBxdf, ConductorBxdf, DielectricBxdf,
                               MetallicRoughnessBxdf, MirrorDiffuseBxdf, MeasuredBxdf>;
    Model model = LambertBxdf{Vec3f(0.8f)};

    Vec3f eval(Vec3f wo, Vec3f wi) const {
        return std::visit([&](const auto& m) { return m.eval(wo, wi); }, model);
    }
    float pdf(Vec3f wo, Vec3f wi) const {
        return std::visit([&](const auto& m) { return m.pdf(wo, wi); }, model);
    }
    // eval and pdf at once (one dispatch), for next-event estimation's MIS weight.
    Vec3f eval(Vec3f wo, Vec3f wi, float* pdf) const {
        return std::visit(
            [&](const auto& m) {
                *pdf = m.pdf(wo, wi);
                return m.eval(wo, wi);
            },
            model);
    }
    BsdfSample sample(Vec3f wo, float u1, Vec2f u2) const {
        return std::visit([&](const auto& m) { return m.sample(wo, u1, u2); }, model);
    }
    // Whether some lobe is a Dirac delta, and whether all are (then next-event estimation has
    // nothing to evaluate).
    bool has_delta() const {
        return std::visit([](const auto& m) { return m.has_delta(); }, model);
    }
    bool all_delta() const {
        return std::visit([](const auto& m) { return m.all_delta(); }, model);
    }
    // Whether sample() reads u1 (chooses among lobes); a model that declares kOneLobe ignores it,
    // and an integrator need not draw it.
    bool uses_lobe_sample() const {
        return std::visit(
            [](const auto& m) {
                using M = std::decay_t<decltype(m)>;
                if constexpr (requires { M::kOneLobe; }) return !M::kOneLobe;
                return true;
            },
            model);
    }

    // The directional albedo ∫ f |cosθi| dωi for wo, estimated with n² samples of sample():
    // u2 stratified on an n × n grid, u1 (the lobe choice) hashed independently of it
    // (deterministic: the same wo gives the same estimate).
    Vec3f albedo(Vec3f wo, int n = 8) const {
        Vec3f sum;
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                const PixelSampler rng(0x5EED, 0, uint64_t(i * n + j));
                const Vec2f u2{(float(i) + rng.uniform(1)) / float(n),
                               (float(j) + rng.uniform(2)) / float(n)};
                const BsdfSample s = sample(wo, rng.uniform(0), u2);
                if (s.valid()) sum += s.f * (abs_cos_theta(s.wi) / s.pdf);
            }
        }
        return sum / float(n * n);
    }
};

// A BSDF placed at a surface: `frame.n` is the outward shading normal (the side the geometric
// normal points to), wo the world direction towards the viewer (unit).
struct SurfaceBsdf {
    Frame frame;
    Vec3f wo;  // local
    Bsdf bsdf;

    SurfaceBsdf(Vec3f n, Vec3f wo_world, const Bsdf& b)
        : frame(n), wo(frame.to_local(wo_world)), bsdf(b) {}

    Vec3f f(Vec3f wi) const { return bsdf.eval(wo, frame.to_local(wi)); }
    float pdf(Vec3f wi) const { return bsdf.pdf(wo, frame.to_local(wi)); }
    Vec3f f(Vec3f wi, float* pdf) const { return bsdf.eval(wo, frame.to_local(wi), pdf); }
    // The sample with wi in world space.
    BsdfSample sample(float u1, Vec2f u2) const {
        BsdfSample s = bsdf.sample(wo, u1, u2);
        if (s.valid()) s.wi = normalize(frame.to_world(s.wi));
        return s;
    }
    bool all_delta() const { return bsdf.all_delta(); }
    bool uses_lobe_sample() const { return bsdf.uses_lobe_sample(); }
};

}  // namespace candela::trace
