// Unidirectional Monte Carlo path tracing (Kajiya, "The Rendering Equation", SIGGRAPH 1986),
// `candela render -m path`: paths from the camera, surfaces shaded by the physical BSDFs of
// trace/bsdf/ (material_bsdf.h: Lambert, normalized Phong, GGX conductors and dielectrics, glTF
// metallic-roughness, MERL; the classic kd, ks, kr, kt map onto them), emission from every
// material's ke (two-sided: quads, meshes, spheres, ... all emit from both faces), and at each
// vertex next-event estimation (for BSDFs with a non-delta lobe, on both sides of the surface)
// towards
//   - area lights (Light::kArea, the emissive quad named by Light::shape): one uniform area sample
//     per light per vertex, combined with BSDF sampling by Veach's power heuristic (Veach,
//     "Robust Monte Carlo Methods for Light Transport Simulation", PhD thesis, 1997, §9.2);
//     emitters that are no light's shape are found by BSDF sampling alone; after a delta bounce
//     (mirror, smooth glass) an emitter hit counts fully;
//   - delta lights: a point or spot light has radiant intensity π·I (I = Light::diffuse, DESIGN.md
//     "Light units") with inverse-square falloff — GL's kc, kl, kq are ignored — and GL's spot
//     cone (cutoff, exponent); a directional light gives irradiance π·I·cosθ.
// Ambient terms and fog are the local model's and are ignored. Paths end on escaping (adding the
// scene background as radiance), after settings.whitted.max_depth bounces (shared with Whitted;
// default 5), or by Russian roulette after 3 bounces (survival probability max(β), at most 1,
// Pharr, Jakob & Humphreys, "Physically Based Rendering", 4th ed., §14.5.1 ff.).
// Every random number is keyed by (seed, pixel, sample, dimension) (trace/sampler.h) and tiles
// run in parallel: images are bit-identical for any thread count.
#pragma once

#include <memory>

#include "candela/accel/intersector.h"
#include "candela/renderer.h"

namespace candela::trace {

struct PathOptions {
    accel::Kind accel = accel::Kind::kBvh;
};

std::unique_ptr<Renderer> make_path_renderer();
std::unique_ptr<Renderer> make_path_renderer(const PathOptions& options);

}  // namespace candela::trace
