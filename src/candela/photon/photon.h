// Photon mapping (Jensen, "Global Illumination Using Photon Maps", EGWR 1996; "Realistic Image
// Synthesis Using Photon Mapping", 2001), `candela render -m photon`. Two passes:
//   1. prepare (view-independent, once): photons leave the emitters in proportion to their power
//      with the path tracer's emission convention (trace/lights.h): quads, meshes and spheres
//      with ke emit from their front face (Φ = π·A·ke; both faces, 2π·A·ke, where the material
//      says emission_two_sided), point and
//      spot lights have radiant intensity π·I (GL's spot cone and exponent), directional lights
//      irradiance π·I over the disc of the scene's bounding sphere, and the environment (constant
//      background or HDR map) π·R²·∫L dω: directions by its importance sampling, origins on the
//      disc of radius R across them behind the scene. Photons are traced through the path
//      tracer's BSDFs (SurfaceBsdf sample/f, photon_tracer.h) with Russian roulette by the bounce's
//      albedo, into two maps (photon_map.h): the global map (every hit on a surface with a
//      non-delta lobe) and the caustic map (paths light → specular⁺ → non-specular, from a second,
//      separate set of photons).
//   2. a session renders views progressively (film::splat_pass, as the path tracer): a camera
//      ray is followed through specular (delta) bounces; at its first surface with a non-delta
//      lobe the radiance is emission + direct light by next-event estimation (LightSet::sample,
//      every delta light) + caustics from the caustic map + indirect light by final gathering:
//      settings.photon.gather_rays BSDF-sampled rays, each followed through delta bounces to a
//      non-specular surface, where the global map's radiance estimate is taken.
// Photon i draws its numbers from PixelSampler keyed by (seed ⊕ salt, i, 0, dimension); photons
// are traced in parallel over fixed ranges of indices, each range's photons concatenated in range
// order, so the maps — and images — are the same bits for any thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "candela/accel/intersector.h"
#include "candela/core/math.h"
#include "candela/photon/photon_map.h"
#include "candela/render/session.h"
#include "candela/render/team.h"
#include "candela/scene/scene.h"

namespace candela::photon {

struct PhotonOptions {
    accel::Kind accel = accel::Kind::kBvh;
};

// The `photon` method (render/session.h): prepare builds the acceleration structure, the light
// set, the BSDFs and both photon maps once; its sessions are progressive.
std::unique_ptr<render::Method> make_photon_method();
std::unique_ptr<render::Method> make_photon_method(const PhotonOptions& options);

// A photon as it leaves its emitter.
struct EmittedPhoton {
    Vec3f o, d;   // origin (on the emitter), unit direction
    Vec3f n;      // the emitting face's normal (area emitters; 0 for delta lights)
    Vec3f power;  // its share of the emitters' power: Φ_e / (p_e · count)
    bool valid = false;
};

// The scene's photon emitters: every emitter of trace::LightSet (the environment included) and
// every delta light, chosen by the luminance of its power.
class PhotonEmitters {
public:
    explicit PhotonEmitters(const scene::Scene& scene);
    ~PhotonEmitters();
    // Photon `index` of `count`, its numbers keyed by (seed, index).
    EmittedPhoton emit(uint64_t seed, uint64_t index, uint64_t count) const;
    // The total power of the emitters (RGB).
    Vec3f power() const;
    bool empty() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct PhotonMaps {
    PhotonMap global, caustic;
};

// Traces settings.photon.photons and .caustic_photons photons of `scene` through `accel` into
// the two maps (deterministic, any thread count). With a team (render/team.h, several processes)
// each rank traces a contiguous share of the fixed index ranges and the ranks' photons are
// exchanged and concatenated in rank order, which is index order: every rank builds the maps one
// process would.
PhotonMaps build_photon_maps(const scene::Scene& scene, const accel::Intersector& accel,
                             const scene::RenderSettings& settings,
                             render::Team* team = nullptr);

}  // namespace candela::photon
