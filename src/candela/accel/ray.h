// Rays and hit records for accel/. A ray is o + t·d for t in (t_min, t_max); d need not be unit
// length and t is measured in units of |d| (so a world-space t stays valid after an affine
// transform of the ray). A Hit is everything a shader needs about the nearest surface point:
// world-space position, the geometric normal (the surface's own orientation — for triangles
// (v1−v0)×(v2−v0), counter-clockwise front faces; for closed analytic shapes outward — never
// flipped towards the ray), the shading normal (interpolated vertex normals where a mesh has them,
// else the geometric normal; unit length), uv, ∂p/∂u, ∂p/∂v, and the ids that name the surface.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "candela/core/math.h"

namespace candela::accel {

struct Ray {
    Vec3f o;
    Vec3f d{0, 0, -1};
    float t_min = 0;
    float t_max = INFINITY;

    constexpr Ray() = default;
    constexpr Ray(Vec3f o_, Vec3f d_, float t_min_ = 0, float t_max_ = INFINITY)
        : o(o_), d(d_), t_min(t_min_), t_max(t_max_) {}
    constexpr Vec3f at(float t) const { return o + d * t; }
};

// Which kind of shape a hit is on; `primitive` indexes within that kind's list in the Geometry
// (for meshes: the triangle index within the mesh).
enum class ShapeKind : uint8_t { kTriangle, kSphere, kQuadric, kDisk, kPlane, kPolygon, kBezier };

struct Hit {
    float t = INFINITY;
    Vec3f p;              // world-space position, computed from the surface (not o + t·d)
    Vec3f ng;             // geometric normal, unit length, not flipped towards the ray
    Vec3f ns;             // shading normal, unit length
    Vec2f uv;
    Vec3f dpdu, dpdv;
    uint32_t primitive = 0;   // triangle within its mesh, sphere, quadric, patch, ... index
    int shape = -1;           // the scene::Shape (or user-supplied id) this surface belongs to
    int mesh = -1;            // ShapeKind::kTriangle: the index of the mesh in Geometry::meshes
    ShapeKind kind = ShapeKind::kTriangle;
    // What the traversal cost (for --aov cost): inner nodes (or cells) visited and primitives
    // tested. Filled by intersect() whether or not it hits.
    uint32_t nodes_visited = 0;
    uint32_t prims_tested = 0;
};

// Moves a point off a surface along its geometric normal by a few ulps so that a secondary ray
// leaving towards the side `n` points to does not hit the surface it starts on (Wächter & Binder,
// "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing Gems ch. 6). The offset
// is in integer ulps away from zero, and a small absolute offset near the origin where ulps are
// tiny. Pass n = ng or −ng, whichever faces the new ray's direction.
inline Vec3f offset_ray_origin(Vec3f p, Vec3f n) {
    constexpr float kOrigin = 1.0f / 32.0f;
    constexpr float kFloatScale = 1.0f / 65536.0f;
    constexpr float kIntScale = 256.0f;
    Vec3f out;
    for (int i = 0; i < 3; ++i) {
        int32_t of = int32_t(kIntScale * n[i]);
        int32_t bits;
        std::memcpy(&bits, &p[i], 4);
        bits += (p[i] < 0) ? -of : of;
        float pi;
        std::memcpy(&pi, &bits, 4);
        out[i] = std::fabs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : pi;
    }
    return out;
}

// A secondary ray from hit point p with geometric normal ng, towards direction d (any length):
// the origin is offset to d's side of the surface.
inline Ray spawn_ray(Vec3f p, Vec3f ng, Vec3f d, float t_max = INFINITY) {
    Vec3f n = dot(ng, d) < 0 ? -ng : ng;
    return Ray(offset_ray_origin(p, n), d, 0, t_max);
}

// A shadow ray from p (normal ng) to the point `target`: t in (0, 1) covers the segment, and
// t_max stops a little short of the target so that the light's own surface does not occlude it.
inline Ray spawn_ray_to(Vec3f p, Vec3f ng, Vec3f target) {
    Vec3f n = dot(ng, target - p) < 0 ? -ng : ng;
    Vec3f o = offset_ray_origin(p, n);
    return Ray(o, target - o, 0, 1.0f - 1e-4f);
}

}  // namespace candela::accel
