// Scalar ray–box slab test shared by the grid and the octree (internal to accel/): zero
// direction components are replaced by a tiny value of the same sign so that no 0·∞ NaN
// arises, and the far distance is scaled by 1 + 2γ₃ (Ize, "Robust BVH Ray Traversal", JCGT 2013).
#pragma once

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
