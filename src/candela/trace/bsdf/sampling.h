// Sampling helpers for the physical renderers: the cosine-weighted hemisphere (Malley's method —
// a concentric disk sample lifted onto the hemisphere, Pharr, Jakob & Humphreys, "Physically Based
// Rendering", 4th ed., §A.5.3), an orthonormal frame about a normal (Duff et al., "Building an
// Orthonormal Basis, Revisited", JCGT 6(1), 2017) and the power heuristic of multiple importance
// sampling (Veach, "Robust Monte Carlo Methods for Light Transport Simulation", PhD thesis,
// Stanford 1997, §9.2.4, β = 2).
#pragma once

#include <algorithm>
#include <cmath>

#include "candela/core/math.h"
#include "candela/trace/camera.h"

namespace candela::trace {

// A direction about +z (local frame) with pdf cosθ/π over solid angle, from u in [0,1)².
inline Vec3f sample_cosine_hemisphere(Vec2f u) {
    const Vec2f d = concentric_disk(u);
    const float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}

inline float cosine_hemisphere_pdf(float cos_theta) {
    return cos_theta > 0 ? cos_theta / kPi : 0.0f;
}

// Tangents t, b with (t, b, n) right-handed and orthonormal, for a unit n.
struct Frame {
    Vec3f t, b, n;
    explicit Frame(Vec3f n_) : n(n_) {
        const float s = std::copysign(1.0f, n.z);
        const float a = -1.0f / (s + n.z), c = n.x * n.y * a;
        t = {1.0f + s * n.x * n.x * a, s * c, -s * n.x};
        b = {c, s + n.y * n.y * a, -n.y};
    }
    Vec3f to_world(Vec3f v) const { return t * v.x + b * v.y + n * v.z; }
    Vec3f to_local(Vec3f v) const { return {dot(v, t), dot(v, b), dot(v, n)}; }
};

// Veach 1997's power heuristic with β = 2 for one sample from each of two strategies.
inline float power_heuristic(float pdf_a, float pdf_b) {
    const float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
    return a + b > 0 ? a / (a + b) : 0.0f;
}

}  // namespace candela::trace
