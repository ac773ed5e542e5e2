// Ray casting, "the simplest form of ray tracing, no recursion" (Appel 1968): one primary ray
// through each pixel centre, the nearest hit shaded with the local lighting equation of shading/
// — the very code the rasterizer uses, in eye space — so that with no shadows a ray-cast image
// matches the rasterizer's Phong shading of the same scene. Rays start on the near plane and end
// on the far plane, as the rasterizer clips. Fills Film::depth (eye-space −z) and Film::normal
// (world-space shading normal). An AOV replaces the colour with one quantity as an image:
// normal (n·0.5 + 0.5), depth (eye-space depth / the largest depth seen), primitive (a colour per
// shape and primitive id), uv (u, v, 0, fractional parts), cost (nodes + primitives visited by the
// traversal, as a heat map over the image's maximum); see trace/aov.h. Camera rays, the local
// term and the AOV maps are shared with the Whitted renderer (trace/camera.h, local.h, aov.h).
#pragma once

#include <memory>
#include <string>

#include "candela/accel/intersector.h"
#include "candela/render/session.h"
#include "candela/trace/aov.h"

namespace candela::trace {

struct RaycastOptions {
    accel::Kind accel = accel::Kind::kBvh;
    Aov aov = Aov::kNone;
};

// The `raycast` method (render/session.h): prepare builds the acceleration structure; one pass per
// view. render::Settings::accel and ::aov, where set, replace options'.
std::unique_ptr<render::Method> make_raycast_method();
std::unique_ptr<render::Method> make_raycast_method(const RaycastOptions& options);

}  // namespace candela::trace
