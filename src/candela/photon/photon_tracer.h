// What the photon methods (photon.h, sppm.h) share below their sessions: the BSDF at a hit as
// both the photon and the camera passes see it (the path tracer's normals), the photon tracer
// (a photon followed through the path tracer's BSDFs with Russian roulette by albedo, each
// non-specular hit handed to a visitor) and next-event estimation at a non-specular point.
// Directions point away from the surface; powers are RGB flux.
#pragma once

#include <algorithm>
#include <cmath>

#include "candela/accel/intersector.h"
#include "candela/core/math.h"
#include "candela/photon/photon.h"
#include "candela/trace/bsdf/bsdf.h"
#include "candela/trace/bsdf/material_bsdf.h"
#include "candela/trace/lights.h"
#include "candela/trace/local.h"
#include "candela/trace/sampler.h"

namespace candela::photon {

// A photon's numbers per bounce b: these purposes at node_dimension(b + 1, purpose) of its
// PixelSampler (its emission takes dimensions 0–3, PhotonEmitters::emit).
enum BounceDimension : uint64_t { kBounceBsdf = 1, kBounceLobe = 2, kBounceRoulette = 3 };

// The BSDF at a hit reached along unit direction d, with the path tracer's normals
// (trace/path.cpp): n and ng on the side d arrives from, the BSDF's frame the outward shading
// normal.
struct SurfacePoint {
    Vec3f n, ng;
    trace::SurfaceBsdf bsdf;
};

inline SurfacePoint surface_at(const scene::Scene& scene, const trace::MaterialBsdfs& bsdfs,
                               const accel::Hit& hit, Vec3f d) {
    const scene::Material* m = trace::material_of(scene, hit.shape);
    const Vec3f ng = dot(hit.ng, d) < 0 ? hit.ng : -hit.ng;
    Vec3f n = dot(hit.ns, d) < 0 ? hit.ns : -hit.ns;
    if (!(dot(n, ng) > 0)) n = ng;
    const bool front = dot(hit.ng, d) < 0;
    const Vec3f n_out = bsdfs.shading_normal(m, hit, front ? n : -n);
    n = front ? n_out : -n_out;
    const trace::Bsdf* uniform = bsdfs.uniform(m);
    return {n, ng, trace::SurfaceBsdf(n_out, -d, uniform ? *uniform : bsdfs.make(m, hit.uv))};
}

// The photon pass over one scene.
class PhotonTracer {
public:
    PhotonTracer(const scene::Scene& scene, const accel::Intersector& accel, int max_depth)
        : scene_(scene), accel_(accel), bsdfs_(scene), max_depth_(std::max(0, max_depth)) {}

    // Follows photon ph: at every hit on a surface with a non-delta lobe calls
    // visit(p, wi, power, bounces, specular) — p the hit, wi the unit direction it came from,
    // power its flux there, bounces the scattering events before it (0: straight from the
    // emitter), specular how many of them were delta — and stops where visit returns false.
    template <class Visit>
    void walk(const EmittedPhoton& ph, const trace::PixelSampler& rng, const Visit& visit) const {
        Vec3f power = ph.power;
        accel::Ray ray = ph.n == Vec3f(0) ? accel::Ray(ph.o, ph.d, 0, INFINITY)
                                          : accel::spawn_ray(ph.o, ph.n, ph.d);
        int specular = 0;
        for (int bounce = 0; bounce < max_depth_; ++bounce) {
            accel::Hit hit;
            if (!accel_.intersect(ray, &hit)) return;
            const Vec3f d = normalize(ray.d);
            const SurfacePoint sp = surface_at(scene_, bsdfs_, hit, d);
            if (!sp.bsdf.all_delta() && !visit(hit.p, -d, power, bounce, specular)) return;
            if (bounce + 1 >= max_depth_) return;
            const uint64_t node = uint64_t(bounce) + 1;
            const float u1 = sp.bsdf.uses_lobe_sample()
                                 ? rng.uniform(trace::node_dimension(node, kBounceLobe))
                                 : 0.0f;
            const trace::BsdfSample s =
                sp.bsdf.sample(u1, rng.uniform2(trace::node_dimension(node, kBounceBsdf)));
            const float cos_i = dot(s.wi, sp.n);
            if (!s.valid() || !(max_component(s.f) > 0) || !(cos_i * dot(s.wi, sp.ng) > 0)) return;
            if (s.delta()) ++specular;
            // Russian roulette by the bounce's albedo: survivors carry power·t/q.
            const Vec3f t = s.f * (std::fabs(cos_i) / s.pdf);
            const float q = std::min(1.0f, max_component(t));
            if (!(q > 0)) return;
            if (q < 1 && rng.uniform(trace::node_dimension(node, kBounceRoulette)) >= q) return;
            power = power * t / q;
            ray = accel::spawn_ray(hit.p, sp.ng, s.wi);
        }
    }

    // Photon ph's stored photons into *out: every hit on a surface with a non-delta lobe
    // (global), or only the first such hit after one or more delta bounces (caustic).
    void trace(const EmittedPhoton& ph, const trace::PixelSampler& rng, bool caustic,
               std::vector<Photon>* out) const {
        walk(ph, rng, [&](Vec3f p, Vec3f wi, Vec3f power, int, int specular) {
            if (!caustic) {
                out->push_back({p, wi, power});
                return true;
            }
            if (specular > 0) out->push_back({p, wi, power});
            return false;  // a caustic photon ends at its first diffuse surface
        });
    }

    const trace::MaterialBsdfs& bsdfs() const { return bsdfs_; }

private:
    const scene::Scene& scene_;
    const accel::Intersector& accel_;
    trace::MaterialBsdfs bsdfs_;
    int max_depth_;
};

// Next-event estimation at p as the path tracer's, without MIS (emission that other rays find
// is not counted by the caller): every delta light, and one emitter chosen by power with
// u_select and sampled with u (LightSet::sample, the environment included). The reflected
// radiance towards sp.bsdf.wo.
inline Vec3f next_event(const trace::LightSet& lights, const accel::Intersector& accel, Vec3f p,
                        const SurfacePoint& sp, float u_select, Vec2f u) {
    const Vec3f n = sp.n, ng = sp.ng;
    Vec3f c;
    for (const trace::DeltaLight& l : lights.deltas()) {
        Vec3f wi, e;
        accel::Ray shadow;
        if (!trace::delta_light_towards(l, p, ng, &wi, &e, &shadow)) continue;
        const float cos_s = dot(n, wi);
        if (!(cos_s * dot(ng, wi) > 0)) continue;
        const Vec3f f = sp.bsdf.f(wi);
        if (!(max_component(f) > 0)) continue;
        if (accel.occluded(shadow, shadow.t_max)) continue;
        c += f * e * std::fabs(cos_s);
    }
    if (!lights.has_emitters()) return c;
    const trace::LightSample ls = lights.sample(p, u_select, u);
    if (!(ls.pdf > 0) || !(max_component(ls.le) > 0)) return c;
    const float cos_s = dot(n, ls.wi);
    if (!(cos_s * dot(ng, ls.wi) > 0)) return c;
    const Vec3f f = sp.bsdf.f(ls.wi);
    if (!(max_component(f) > 0)) return c;
    const accel::Ray shadow =
        ls.infinite ? accel::spawn_ray(p, ng, ls.wi) : accel::spawn_ray_to(p, ng, ls.p);
    if (accel.occluded(shadow, shadow.t_max)) return c;
    return c + f * ls.le * (std::fabs(cos_s) / ls.pdf);
}

}  // namespace candela::photon
