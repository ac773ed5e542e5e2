// Stochastic progressive photon mapping (T. Hachisuka and H. W. Jensen, "Stochastic Progressive
// Photon Mapping", SIGGRAPH Asia 2009), `candela render -m sppm`. A consistent photon method:
// each pass of the session is one SPPM iteration —
//   1. a camera pass: one camera ray per pixel (the path tracer's jitter and sampler, keyed by
//      (seed, pixel, pass)) followed through delta (specular) bounces to its first surface with a
//      non-delta lobe, the visible point: its position, throughput β and BSDF are kept for the
//      photon pass; emission seen on the way (and the environment where the ray escapes) and
//      next-event estimation at the visible point (photon_tracer.h, the path tracer's light
//      sampling) are the pixel's direct term, averaged over the passes;
//   2. a photon pass: settings.sppm.photons photons (photon_tracer.h, every emitter including the
//      environment), photon i of pass p keyed by (seed, p, i); every photon landing on a
//      non-delta surface after one or more bounces (straight from an emitter it is direct light,
//      next-event estimation's) is gathered by the visible points within their radius (a kd-tree
//      over the pass's photons, photon_map.h): Φ += β·f(ωp)·Φp, M += 1 for each with f > 0;
//   3. each pixel's statistics (N, R, τ) by the SPPM rule (sppm_update).
// The image after K passes: L = direct/K + τ/(π R² K) (photon powers are normalised per pass, so
// K passes' photons are K·photons emitted). The radius shrinks as R² ∝ K^(α−1), the bias with it,
// while the number of photons a pixel gathers grows without bound: the estimate converges to the
// path tracer's answer, caustics seen through glass (L S+ D S+ E) included.
// Deterministic: camera rays and photons are keyed by index, every pixel gathers its photons in
// the kd-tree's traversal order, so images are the same bits for any thread count and any split
// of the frame's passes.
#pragma once

#include <memory>

#include "candela/accel/intersector.h"
#include "candela/core/math.h"
#include "candela/render/session.h"

namespace candela::photon {

struct SppmOptions {
    accel::Kind accel = accel::Kind::kBvh;
};

// The `sppm` method (render/session.h): prepare builds the acceleration structure, the lights,
// the photon emitters and the BSDFs; its sessions are progressive, one SPPM iteration a sample.
std::unique_ptr<render::Method> make_sppm_method();
std::unique_ptr<render::Method> make_sppm_method(const SppmOptions& options);

// One pixel's progressive statistics: N the photons it keeps (fractional), R² its radius², τ the
// flux (times β and f) its photons brought.
struct SppmPixel {
    float n = 0;
    float r2 = 0;
    Vec3f tau;
};

// The progressive radius reduction (Hachisuka, Ogaki & Jensen 2008, §4.2; kept by SPPM): after a
// photon pass in which M photons bringing Φ fell within the pixel's radius,
//   N ← N + αM,  R² ← R²·(N + αM)/(N + M),  τ ← (τ + Φ)·(N + αM)/(N + M).
// M = 0 leaves the pixel unchanged.
void sppm_update(SppmPixel* pixel, float m, Vec3f phi, float alpha);

}  // namespace candela::photon
