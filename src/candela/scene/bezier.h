// Bicubic Bézier patches: 16 control points, row by row (cp[4·r + c], c along u, r along v), the
// position and both partial derivatives at (u, v) — what the ray tracer intersects
// (accel/shapes.cpp) and what tessellation meshes (scene/tessellate.cpp).
//
// The cubic Bernstein basis comes in two spellings that differ only in the order of their
// products (3·s·s·t or 3·t·s·s, s = 1 − t): float products round differently in different
// orders, and each user keeps the order it has always had, so that intersections and meshes —
// and every image made from them — stay bit for bit what they were. The tensor-product sum, the
// part that is the same, is written once.
#pragma once

#include "candela/core/math.h"

namespace candela::scene {

// B_i(t) and B_i'(t), i = 0…3.
struct CubicBasis {
    float b[4], d[4];
};

// The basis as the intersector evaluates it: 3·s·s·t, 3·s·t·t.
inline CubicBasis cubic_bernstein(float t) {
    const float s = 1 - t;
    CubicBasis k;
    k.b[0] = s * s * s;
    k.b[1] = 3 * s * s * t;
    k.b[2] = 3 * s * t * t;
    k.b[3] = t * t * t;
    k.d[0] = -3 * s * s;
    k.d[1] = 3 * s * s - 6 * s * t;
    k.d[2] = 6 * s * t - 3 * t * t;
    k.d[3] = 3 * t * t;
    return k;
}

// The same basis with the factors in tessellation's order: 3·t·s·s, 3·t·t·s.
inline CubicBasis cubic_bernstein_t_first(float t) {
    const float s = 1 - t;
    CubicBasis k;
    k.b[0] = s * s * s;
    k.b[1] = 3 * t * s * s;
    k.b[2] = 3 * t * t * s;
    k.b[3] = t * t * t;
    k.d[0] = -3 * s * s;
    k.d[1] = 3 * s * s - 6 * t * s;
    k.d[2] = 6 * t * s - 3 * t * t;
    k.d[3] = 3 * t * t;
    return k;
}

// Σ_r Σ_c cp[4r + c]·Bc(u)·Br(v), and ∂/∂u, ∂/∂v where asked for (null pointers skip nothing
// but the store).
inline Vec3f bezier_eval(const Vec3f* cp, const CubicBasis& bu, const CubicBasis& bv,
                         Vec3f* dpdu = nullptr, Vec3f* dpdv = nullptr) {
    Vec3f p, du, dv;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            const Vec3f& q = cp[4 * r + c];
            p += q * (bu.b[c] * bv.b[r]);
            du += q * (bu.d[c] * bv.b[r]);
            dv += q * (bu.b[c] * bv.d[r]);
        }
    }
    if (dpdu) *dpdu = du;
    if (dpdv) *dpdv = dv;
    return p;
}

// Position (and derivatives) at (u, v) with the intersector's basis, cubic_bernstein.
inline Vec3f bezier_eval(const Vec3f* cp, float u, float v, Vec3f* dpdu = nullptr,
                         Vec3f* dpdv = nullptr) {
    return bezier_eval(cp, cubic_bernstein(u), cubic_bernstein(v), dpdu, dpdv);
}

}  // namespace candela::scene
