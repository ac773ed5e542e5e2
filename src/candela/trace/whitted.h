// Whitted ray tracing ("An Improved Illumination Model for Shaded Display", CACM 23(6), 1980),
// `candela render -m whitted`. At each hit the local term of trace/local.h — the rasterizer's
// OpenGL lighting equation — with a shadow feeler per light, plus the mirror and the refracted
// rays, recursively:
//
//   I = I_local(S_1 … S_n) + w_r · I(R) + w_t · I(T)
//
// with w_r = kr, w_t = kt (constant, as in the paper) or, with Fresnel on, w_r = kr + kt·F and
// w_t = kt·(1 − F); on total internal reflection all of kt goes to the reflected ray. The ray
// tree (left: reflection, right: refraction) ends where a ray leaves the scene (the background
// colour), hits a light's own surface, reaches max_depth levels below the primary ray, or where a
// branch's accumulated weight falls below min_contribution (adaptive tree depth, Hall & Greenberg
// 1983). Nested media are tracked with an index stack (trace/optics.h), so glass in water refracts
// by 1.5/1.33. Shadow feelers through transparent objects are attenuated by kt at every surface
// they cross (optional: "transmissive_shadows"); a light's ambient term is never shadowed.
//
// Antialiasing: `spp` stratified jittered samples per pixel (one at the pixel centre when spp =
// 1), or Whitted's adaptive supersampling (rays at the pixel corners, each square split in four
// where its corners differ by more than a threshold, to a maximum depth). Distribution ray
// tracing (Cook, Porter & Carpenter, "Distributed Ray Tracing", SIGGRAPH 1984), each switchable
// in the scene's "render" settings: area lights as n×n stratified point samples (soft shadows),
// glossy reflection and refraction (Phong lobes of exponent `gloss` about R and T), and depth of
// field (a thin lens). Every random number is keyed by (seed, pixel, sample, dimension)
// (trace/sampler.h): images are bit-identical for any thread count. Fog (GL's) applies to the
// pixel's colour by the primary hit's eye distance. Film::depth and Film::normal come from the ray
// through the pixel centre.
#pragma once

#include <memory>

#include "candela/accel/intersector.h"
#include "candela/render/session.h"
#include "candela/trace/aov.h"

namespace candela::trace {

struct WhittedOptions {
    accel::Kind accel = accel::Kind::kBvh;
    Aov aov = Aov::kNone;
};

// The `whitted` method (render/session.h): prepare builds the acceleration structure; a session
// renders each view in one pass of all its samples. render::Settings::accel and ::aov, where set,
// replace options'.
std::unique_ptr<render::Method> make_whitted_method();
std::unique_ptr<render::Method> make_whitted_method(const WhittedOptions& options);

}  // namespace candela::trace
