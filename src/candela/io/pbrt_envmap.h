// pbrt-v4's image infinite lights as Candela's environment (scene::Environment, trace/
// environment.h: an equirectangular map, +y up, u = 0.5 looking down −z).
//
// pbrt-v4 stores an environment as a square equal-area octahedral map (Clarberg, "Fast
// Equal-Area Mapping of the (Hemi)Sphere using SIMD", JGT 2008; pbrt-v4 §A.5.3,
// EqualAreaSquareToSphere): in the light's own space, +z at the centre of the square, −z at its
// four corners. The loader resamples it at load into a lat-long map of 2N × N texels (N the
// square's side), each texel the bilinear lookup of its centre's direction; a 2:1 image is read
// as pbrt-v3's lat-long map (z up, u = φ/2π with φ = atan2(y, x), v = θ/π from +z) and resampled
// the same way.
#pragma once

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::io {

// Clarberg's equal-area map of the unit square onto the sphere, and its inverse, as pbrt-v4
// defines them ((0.5, 0.5) ↔ +z).
Vec3f equal_area_square_to_sphere(Vec2f p);
Vec2f equal_area_sphere_to_square(Vec3f d);

// The unit direction of Candela's environment map at (u, v) (v down from the top row).
Vec3f latlong_direction(Vec2f uv);

enum class EnvironmentLayout { kEqualAreaOctahedral, kPbrtV3LatLong };

// `source` (linear RGBA, row 0 at the top as read) resampled into Candela's lat-long layout.
// `light_from_world` maps a direction of Candela's world into the map's own space (a linear map;
// the result is normalised).
scene::Texture resample_environment(const scene::Texture& source, EnvironmentLayout layout,
                                    const Mat4& light_from_world);

}  // namespace candela::io
