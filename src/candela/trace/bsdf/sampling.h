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

// Shirley & Chiu's concentric map (camera.h's concentric_disk) with its sine and cosine as
// polynomials instead of libm's sincosf, which was a tenth of the path tracer's time with the call
// around it: the angle is φ = x or π/2 − x for x = (π/4)·(b/a) or (π/4)·(a/b) in [−π/4, π/4], so
// (cos φ, sin φ) is (cos x, sin x) or (sin x, cos x), and on [−π/4, π/4] sin and cos are Cephes'
// sinf/cosf polynomials (Moshier, "Methods and Programs for Mathematical Functions", 1989; the
// coefficients of its sinf.c), within 2 ulps of the true values. The same map up to that rounding,
// so the same distribution (the χ² tests of bsdf_test.cpp; sampling_test.cpp bounds the
// difference from concentric_disk).
inline Vec2f concentric_disk_polynomial(Vec2f u) {
    const float a = 2 * u.x - 1, b = 2 * u.y - 1;
    if (a == 0 && b == 0) return {0, 0};
    const bool wide = std::fabs(a) > std::fabs(b);
    const float r = wide ? a : b;
    const float x = (kPi / 4) * (wide ? b / a : a / b);
    const float z = x * x;
    const float sin_x =
        x + x * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
    const float cos_x = 1 - 0.5f * z +
                        z * z *
                            (4.166664568298827e-2f +
                             z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
    return wide ? Vec2f{r * cos_x, r * sin_x} : Vec2f{r * sin_x, r * cos_x};
}

// A direction uniform over the unit sphere (pdf 1/(4π)), from u in [0,1)².
inline Vec3f uniform_sphere(Vec2f u) {
    const float z = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

// A direction about +z (local frame) with pdf cosθ/π over solid angle, from u in [0,1)².
inline Vec3f sample_cosine_hemisphere(Vec2f u) {
    const Vec2f d = concentric_disk_polynomial(u);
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
