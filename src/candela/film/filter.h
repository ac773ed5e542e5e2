// Pixel reconstruction filters for the path tracer's film (Pharr, Jakob & Humphreys, "Physically
// Based Rendering", 4th ed., §8.8.2 ff.): every sample is splatted to the pixels whose centres lie
// within `radius` (pixels) of it with weight f(dx, dy), and each pixel is the weighted average
// Σ f·L / Σ f, so a filter's scale does not matter. All are separable, f(dx, dy) = f(dx)·f(dy):
//   box       1 within r: radius ½ is the pixel itself (a sample counts for its own pixel only);
//   gaussian  max(0, g(x) − g(r)) with g the normal density of σ = r/3 (pbrt's default σ = ½ at
//             radius 1.5), so it falls to 0 at the radius;
//   mitchell  Mitchell & Netravali, "Reconstruction Filters in Computer Graphics", SIGGRAPH 1988,
//             with B = C = ⅓, its support [−2, 2] scaled to [−r, r] (negative lobes included).
#pragma once

#include "candela/scene/scene.h"

namespace candela::film {

// The Mitchell–Netravali cubic on [−2, 2] (0 outside).
float mitchell_1d(float x, float b = 1.0f / 3, float c = 1.0f / 3);

struct Filter {
    scene::FilterKind kind = scene::FilterKind::kBox;
    float radius = 0.5f;

    float eval_1d(float x) const;
    float eval(float dx, float dy) const { return eval_1d(dx) * eval_1d(dy); }
};

}  // namespace candela::film
