// The plane normal of a polygon by Newell's method (Sutherland, Sproull & Schumacker 1974):
// robust for non-convex and slightly non-planar polygons, its length twice the polygon's area.
#pragma once

#include <cstddef>
#include <span>

#include "candela/core/math.h"

namespace candela::scene {

// Σ (y_i − y_j)(z_i + z_j), … over the edges i → j = i + 1 (mod n); not normalized (zero for a
// polygon of no area). The vertices run counter-clockwise about the normal.
inline Vec3f newell_normal(std::span<const Vec3f> v) {
    Vec3f n;
    for (size_t i = 0; i < v.size(); ++i) {
        const Vec3f& a = v[i];
        const Vec3f& b = v[(i + 1) % v.size()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

}  // namespace candela::scene
