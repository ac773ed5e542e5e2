// Scalar ray–box slab test shared by the grid and the octree (internal to accel/): zero
// direction components are replaced by a tiny value of the same sign so that no 0·∞ NaN
// arises, and the far distance is scaled by 1 + 2γ₃ (Ize, "Robust BVH Ray Traversal", JCGT 2013).
#pragma once

#include <algorithm>
#include <cmath>

#include "candela/accel/ray.h"

namespace candela::accel {

constexpr float kRobustFarScale = 1.0f + 2.0f * (3 * 0x1p-24f) / (1 - 3 * 0x1p-24f);

inline Vec3f safe_inverse(Vec3f d) {
    auto inv = [](float x) {
        constexpr float kTiny = 1e-20f;
        return 1.0f / (std::fabs(x) < kTiny ? std::copysign(kTiny, x) : x);
    };
    return {inv(d.x), inv(d.y), inv(d.z)};
}

inline bool ray_box(Vec3f o, Vec3f inv_d, const Bounds3f& b, float t_min, float t_max, float* t0,
                    float* t1) {
    for (int a = 0; a < 3; ++a) {
        float tn = (b.lo[a] - o[a]) * inv_d[a];
        float tf = (b.hi[a] - o[a]) * inv_d[a];
        if (tn > tf) std::swap(tn, tf);
        tf *= kRobustFarScale;
        t_min = tn > t_min ? tn : t_min;
        t_max = tf < t_max ? tf : t_max;
        if (t_min > t_max) return false;
    }
    *t0 = t_min;
    *t1 = t_max;
    return true;
}

// Whether triangle (v0, v1, v2) overlaps the box of centre c and half extents h: the separating
// axis test of Akenine-Möller, "Fast 3D Triangle-Box Overlap Testing" (JGT 2001) — the three box
// normals, the triangle's normal and the nine edge × axis cross products. Exact arithmetic aside,
// callers grow the box by a margin far above float rounding, which keeps the test conservative.
inline bool triangle_box_overlap(Vec3f c, Vec3f h, Vec3f v0, Vec3f v1, Vec3f v2) {
    const Vec3f p[3] = {v0 - c, v1 - c, v2 - c};
    // Box normals: the triangle's bounds against the box.
    for (int a = 0; a < 3; ++a) {
        const float lo = std::min(p[0][a], std::min(p[1][a], p[2][a]));
        const float hi = std::max(p[0][a], std::max(p[1][a], p[2][a]));
        if (lo > h[a] || hi < -h[a]) return false;
    }
    const Vec3f e[3] = {p[1] - p[0], p[2] - p[1], p[0] - p[2]};
    // Edge × box axis (a = 0: x, ...): axis = unit_a × e; project the vertices and the box.
    for (int i = 0; i < 3; ++i)
        for (int a = 0; a < 3; ++a) {
            const int b = (a + 1) % 3, d = (a + 2) % 3;
            // unit_a × e has components b: −e[d], d: e[b] (and 0 on a).
            const float ab = -e[i][d], ad = e[i][b];
            float lo = INFINITY, hi = -INFINITY;
            for (int k = 0; k < 3; ++k) {
                const float q = ab * p[k][b] + ad * p[k][d];
                lo = std::min(lo, q);
                hi = std::max(hi, q);
            }
            const float r = std::fabs(ab) * h[b] + std::fabs(ad) * h[d];
            if (lo > r || hi < -r) return false;
        }
    // The triangle's plane against the box.
    const Vec3f n = cross(e[0], e[1]);
    const float r = std::fabs(n.x) * h.x + std::fabs(n.y) * h.y + std::fabs(n.z) * h.z;
    return std::fabs(dot(n, p[0])) <= r;
}

// Grows a box by a small fraction of its size (and a few ulps) so that primitives touching a
// cell boundary are assigned to both cells despite rounding.
inline Bounds3f grown(const Bounds3f& b, float fraction) {
    Vec3f e = b.diagonal() * fraction;
    Bounds3f out;
    for (int a = 0; a < 3; ++a) {
        out.lo[a] = b.lo[a] - e[a] - std::fabs(b.lo[a]) * 4e-7f - 1e-30f;
        out.hi[a] = b.hi[a] + e[a] + std::fabs(b.hi[a]) * 4e-7f + 1e-30f;
    }
    return out;
}

}  // namespace candela::accel
