// The light of rays that escape the scene (scene::Environment): the constant Scene::background, or
// an equirectangular (latitude-longitude) HDR map, +y up, image row 0 at the zenith, u = 0.5
// looking down −z and u increasing towards +x, scaled by `intensity` and turned by `rotation_deg`
// about +y. A direction d maps to θ = acos(d.y) ∈ [0, π], φ = atan2(d.x, −d.z) + rotation, and
// (u, v) = (½ + φ/2π, θ/π) with v measured down from the top row; dω = 2π²·sinθ du dv (Pharr,
// Jakob & Humphreys, "Physically Based Rendering", 4th ed., §12.5.2). Lookups are nearest-texel,
// so the radiance is exactly the piecewise-constant function the importance sampler
// (trace/lights.h) tabulates. Used by every ray tracer for escaping rays.
#pragma once

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::trace {

// (u, v) in [0, 1)² of a unit direction, with the map turned by `rotation_deg` about +y.
Vec2f environment_uv(Vec3f dir, float rotation_deg);
// The unit direction of (u, v); the inverse of environment_uv.
Vec3f environment_direction(Vec2f uv, float rotation_deg);

// The environment map's texture, or nullptr for a constant background (or an invalid index).
const scene::Texture* environment_texture(const scene::Scene& scene);

// The texel containing (u, v) (nearest), linear RGB.
Vec3f texel(const scene::Texture& t, Vec2f uv);

// Radiance arriving along the reversed direction of an escaping ray of direction `dir` (any
// length): the map times its intensity, or Scene::background.
Vec3f environment_radiance(const scene::Scene& scene, Vec3f dir);

}  // namespace candela::trace
