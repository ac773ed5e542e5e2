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

#include <cmath>

#include "candela/scene/scene.h"

namespace candela::film {

// The Mitchell–Netravali cubic on [−2, 2] (0 outside).
float mitchell_1d(float x, float b = 1.0f / 3, float c = 1.0f / 3);

struct Filter {
    scene::FilterKind kind = scene::FilterKind::kBox;
    float radius = 0.5f;

    // The box, the default, inline: the path tracer weighs every sample with it twice.
    float eval_1d(float x) const {
        if (kind == scene::FilterKind::kBox) return std::fabs(x) <= radius ? 1.0f : 0.0f;
        return eval_1d_shaped(x);
    }
    float eval(float dx, float dy) const { return eval_1d(dx) * eval_1d(dy); }

private:
    float eval_1d_shaped(float x) const;  // every kind, the box included
};

}  // namespace candela::film
