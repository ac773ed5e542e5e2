// Unidirectional Monte Carlo path tracing (Kajiya, "The Rendering Equation", SIGGRAPH 1986),
// `candela render -m path`: paths from the camera, surfaces shaded by the physical BSDFs of
// trace/bsdf/ (material_bsdf.h: Lambert, normalized Phong, GGX conductors and dielectrics, glTF
// metallic-roughness, MERL; the classic kd, ks, kr, kt map onto them), emission from every
// material's ke (from the front face, or both if emission_two_sided; trace/lights.h), and at each
// vertex with a non-delta BSDF lobe (on both sides of the surface) next-event estimation
// (trace/lights.h) towards
//   - every delta light at every vertex: a point or spot light has radiant intensity π·I
//     (I = Light::diffuse, DESIGN.md "Light units") with inverse-square falloff — GL's kc, kl, kq
//     are ignored — and GL's spot cone (cutoff, exponent); a directional light gives irradiance
//     π·I·cosθ;
//   - one emitter per vertex chosen in proportion to its power: every emissive quad, sphere and
//     triangle mesh (no Light::kArea entry needed) and the environment (the background colour or
//     an HDR map, trace/environment.h), combined with BSDF sampling by Veach's power heuristic
//     (Veach, "Robust Monte Carlo Methods for Light Transport Simulation", PhD thesis, 1997,
//     §9.2) — for BSDF rays that hit an emitter and for those that escape; emitters of other
//     shapes are found by BSDF sampling alone. After a delta bounce (mirror, smooth glass) an
//     emitter hit or an escape counts fully.
// Ambient terms and fog are the local model's and are ignored. Paths end on escaping (adding the
// environment's radiance), after settings.path.max_depth bounces (default 8), or by Russian
// roulette after settings.path.roulette_depth bounces (default 3; survival probability max(β), at
// most 1, Pharr, Jakob & Humphreys, "Physically Based Rendering", 4th ed., §14.5.1 ff.).
// Every random number is keyed by (seed, pixel, sample, dimension) (trace/sampler.h; the
// independent hash or Owen-scrambled Sobol, settings.path.sampler) and tiles run in parallel.
// Samples are splatted with settings.path.filter (film/filter.h) by film::splat_pass, so images
// are bit-identical for any thread count and for any split of a frame's samples into passes (a
// box filter of radius ½ gives each pixel the plain mean of its samples, in sample order). A
// session's passes are render::Session passes; `candela render` runs 1, 1, 2, 4, ... samples per
// pixel up to spp (render::render_frame), so the image after k passes is the image of that many
// spp; settings.path.time_limit_s stops after the pass that crosses it, and cancelled() discards
// only the pass in flight. The film carries the AOVs depth, normal and albedo (kd × texture) of
// the first hit along each pixel centre, and spp, the samples each pixel got.
// DiffuseRadiance (below) shades a given surface point the same way, for light maps baked by
// path tracing (radiosity/lightmap.h, bake_lightmap_path).
#pragma once

#include <cstdint>
#include <memory>

#include "candela/accel/intersector.h"
#include "candela/core/math.h"
#include "candela/render/session.h"
#include "candela/scene/scene.h"

namespace candela::trace {

// Which estimators of direct light from emitters (not delta lights) a render uses: both,
// combined by the power heuristic (the default), or one alone — for tests that check that the
// three agree.
enum class PathStrategy { kMis, kLight, kBsdf };

struct PathOptions {
    accel::Kind accel = accel::Kind::kBvh;
    PathStrategy strategy = PathStrategy::kMis;
};

// The `path` method (render/session.h): prepare builds the acceleration structure (options.accel
// unless render::Settings::accel says otherwise), the light set and the BSDFs once; its sessions
// are progressive.
std::unique_ptr<render::Method> make_path_method();
std::unique_ptr<render::Method> make_path_method(const PathOptions& options);

// The outgoing radiance of a Lambertian surface point as this path tracer sees it — what a light
// map baked by path tracing stores (radiosity/lightmap.h): the point (p, unit normal n on the
// side light leaves towards) of reflectance kd and emission ke is shaded as the first vertex of a
// camera path that hit it, with the same lights, BSDFs further on, MIS, roulette and max_depth
// (the point is depth 0: max_depth 0 gives ke, 1 direct light only). Each of `samples` samples
// takes one cosine-distributed direction about n (Sobol's (0, 2) pair, or a jittered grid for
// the independent sampler) and follows it with the path tracer, plus next-event estimation at
// the point, MIS-weighted against that direction's pdf as at every path vertex: cosine sampling
// alone would find a small light in a fraction of a percent of its directions. The result is
//   B = ke + (1/N) Σ [NEE_k + kd · L(ω_k) · w_k],
// whose expectation is ke + kd · E/π (E the irradiance; for cosine sampling E/π is the mean of
// the incident radiance L). Every random number is keyed by (seed, key, sample, dimension),
// key e.g. a texel index: deterministic, whatever thread calls it. Radiance units, as ke.
class DiffuseRadiance {
public:
    // Builds the light set once (per scene, not per point); `accel` must outlive this.
    DiffuseRadiance(const scene::Scene& scene, const accel::Intersector& accel,
                    PathStrategy strategy = PathStrategy::kMis);
    ~DiffuseRadiance();
    DiffuseRadiance(const DiffuseRadiance&) = delete;
    DiffuseRadiance& operator=(const DiffuseRadiance&) = delete;

    // Thread-safe (const, no shared scratch).
    Vec3f estimate(Vec3f p, Vec3f n, Vec3f kd, Vec3f ke, int samples, uint64_t seed,
                   uint64_t key) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// One point's DiffuseRadiance::estimate; builds the light set each call (use the class for many).
Vec3f diffuse_radiance(const scene::Scene& scene, const accel::Intersector& accel, Vec3f p,
                       Vec3f n, Vec3f kd, Vec3f ke, int samples, uint64_t seed, uint64_t key);

}  // namespace candela::trace
