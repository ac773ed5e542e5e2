// Exact ray–surface intersection for every shape kind, one function per kind. Each tests the open
// interval (t_min, t_max) and, on a hit, returns t and the few numbers (barycentrics, patch
// parameters) from which surface_* rebuilds the full Hit once the nearest hit is known, so the
// traversal carries only (t, primitive, u, v).
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "candela/accel/geometry.h"
#include "candela/accel/ray.h"

namespace candela::accel {

// The ray in the form the watertight triangle test wants (Woop, Benthin & Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2(1), 2013): the dominant axis kz of d, the other two in an
// order that keeps the winding, and the shear that maps d to +z.
struct WatertightRay {
    Vec3f o;
    int kx = 0, ky = 1, kz = 2;
    float sx = 0, sy = 0, sz = 1;

    explicit WatertightRay(const Ray& r) : o(r.o) {
        float ax = std::fabs(r.d.x), ay = std::fabs(r.d.y), az = std::fabs(r.d.z);
        kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
        kx = kz == 2 ? 0 : kz + 1;
        ky = kx == 2 ? 0 : kx + 1;
        if (r.d[kz] < 0) std::swap(kx, ky);
        sx = r.d[kx] / r.d[kz];
        sy = r.d[ky] / r.d[kz];
        sz = 1.0f / r.d[kz];
    }
};

// Watertight test, no back-face culling. On a hit writes t and the barycentrics of v1 (b1) and
// v2 (b2). A ray through a shared edge or vertex hits at least one of the triangles sharing it.
inline bool intersect_triangle(const WatertightRay& r, Vec3f v0, Vec3f v1, Vec3f v2, float t_min,
                               float t_max, float* t_out, float* b1_out, float* b2_out) {
    const Vec3f a = v0 - r.o, b = v1 - r.o, c = v2 - r.o;
    const float ax = a[r.kx] - r.sx * a[r.kz], ay = a[r.ky] - r.sy * a[r.kz];
    const float bx = b[r.kx] - r.sx * b[r.kz], by = b[r.ky] - r.sy * b[r.kz];
    const float cx = c[r.kx] - r.sx * c[r.kz], cy = c[r.ky] - r.sy * c[r.kz];
    float u = cx * by - cy * bx;
    float v = ax * cy - ay * cx;
    float w = bx * ay - by * ax;
    // On an edge in single precision: decide it in double, as the paper does (section 3.3).
    if (u == 0 || v == 0 || w == 0) {
        u = float(double(cx) * double(by) - double(cy) * double(bx));
        v = float(double(ax) * double(cy) - double(ay) * double(cx));
        w = float(double(bx) * double(ay) - double(by) * double(ax));
    }
    if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
    const float det = u + v + w;
    if (det == 0) return false;
    const float az = r.sz * a[r.kz], bz = r.sz * b[r.kz], cz = r.sz * c[r.kz];
    const float tt = u * az + v * bz + w * cz;
    // Compare t·det against the interval scaled by |det| to stay division-free until a hit.
    const float sign = det < 0 ? -1.0f : 1.0f;
    const float tt_s = tt * sign, det_a = det * sign;
    if (!(tt_s > t_min * det_a) || !(tt_s < t_max * det_a)) return false;
    const float inv = 1.0f / det;
    *t_out = tt * inv;
    *b1_out = v * inv;
    *b2_out = w * inv;
    return true;
}

// A piece of a Bézier patch: its control points re-derived for the sub-domain [u0,u1]×[v0,v1] of
// patch `patch` (de Casteljau halvings), so that their box bounds it tightly. The structures hold
// pieces, not whole patches.
struct BezierPiece {
    Vec3f cp[16];
    uint32_t patch = 0;
    float u0 = 0, u1 = 1, v0 = 0, v1 = 1;
    // An orthonormal frame: ∂P/∂u and the unit normal at the piece's parameter centre
    // (axis[2]), and the box in it that holds the control points (lo, hi per axis, padded);
    // graze: the sine of the widest angle between that normal and the piece's others (1:
    // unknown) — rays steeper than that meet the piece at most once.
    Vec3f axis[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    float graze = 1;
};
// The pieces of patch `index` (accel/bezier.cpp): halved in u or v, whichever is more curved,
// until each is flat (its control points within 2% of its size of the chords), appended in
// order; together they tile [0,1]² exactly.
void split_bezier_patch(const BezierPatch& patch, uint32_t index, std::vector<BezierPiece>* out);

// Each returns true on a hit with *t in (t_min, t_max). Where a shape needs its hit parameters
// later they are written to *u, *v.
bool intersect_sphere(const Sphere& s, const Ray& ray, float t_min, float t_max, float* t);
// The sphere test itself, on a ray o + t·d in the sphere's own frame with a = d·d > 0 given (a
// caller testing several spheres computes it once per ray). Haines et al., "Precision
// Improvements for Ray/Sphere Intersection", Ray Tracing Gems ch. 7: the discriminant from the
// distance of the line to the centre (no b² − ac cancellation), the near root from the stable
// quadratic formula. sphere_roots_at gives both roots in ascending order (false where the line
// misses): the very t0 and t1 that intersect_sphere_at chooses from.
inline bool sphere_roots_at(Vec3f center, float radius, Vec3f o, Vec3f d, float a, float* t0_out,
                            float* t1_out) {
    if (!(a > 0)) return false;
    const Vec3f f = o - center;
    const float b = -dot(f, d);
    const Vec3f l = f + d * (b / a);
    const float r2 = radius * radius;
    const float disc = r2 - dot(l, l);
    if (disc < 0) return false;
    const float c = dot(f, f) - r2;
    const float q = b + std::copysign(std::sqrt(a * disc), b);
    float t0, t1;
    if (q == 0) {
        t0 = t1 = 0;
    } else {
        t0 = c / q;
        t1 = q / a;
    }
    if (t0 > t1) std::swap(t0, t1);
    *t0_out = t0;
    *t1_out = t1;
    return true;
}
inline bool intersect_sphere_at(Vec3f center, float radius, Vec3f o, Vec3f d, float a,
                                float t_min, float t_max, float* t) {
    float t0, t1;
    if (!sphere_roots_at(center, radius, o, d, a, &t0, &t1)) return false;
    if (t0 > t_min && t0 < t_max) {
        *t = t0;
        return true;
    }
    if (t1 > t_min && t1 < t_max) {
        *t = t1;
        return true;
    }
    return false;
}
// How many times the segment (t_min, t_max) of the ray crosses that sphere (0, 1 or 2): what
// intersect_sphere_at from t_min, then again from the root it found, counts — from one solution.
inline int sphere_crossings_at(Vec3f center, float radius, Vec3f o, Vec3f d, float a, float t_min,
                               float t_max) {
    float t0, t1;
    if (!sphere_roots_at(center, radius, o, d, a, &t0, &t1)) return 0;
    if (t0 > t_min && t0 < t_max) return t1 > t0 && t1 < t_max ? 2 : 1;
    return t1 > t_min && t1 < t_max ? 1 : 0;
}
bool intersect_quadric(const Quadric& q, const Ray& ray, float t_min, float t_max, float* t);
bool intersect_disk(const Disk& d, const Ray& ray, float t_min, float t_max, float* t);
bool intersect_plane(const Plane& p, const Ray& ray, float t_min, float t_max, float* t);
bool intersect_polygon(const Polygon& p, const Vec2f* projected, int drop_axis, const Ray& ray,
                       float t_min, float t_max, float* t);
// A polygon whose projection (its drop axis removed, as intersect_polygon sees it) is a rectangle
// with sides along the two remaining axes: an axis-aligned quad such as a sized "plane" or a
// "quad" in a coordinate plane. For it the even–odd test reduces to lo ≤ p < hi on each axis —
// exactly PNPOLY's answer, not an approximation: a vertical edge's crossing abscissa
// (b.x − a.x)·(…) + a.x is a.x to the bit, a horizontal edge never counts, and the half-open
// rule (a.y > py) != (b.y > py) is lo ≤ py < hi — so no point changes side, not even on an edge.
struct ProjectedRect {
    float lo[2], hi[2];  // the projected bounds: [0] the first kept axis, [1] the second
};
// Whether the `count` projected vertices form such a rectangle (four, each edge along one axis,
// of positive extent on both); *rect receives its bounds.
bool projected_rectangle(const Vec2f* projected, uint32_t count, ProjectedRect* rect);
// intersect_polygon for a polygon of which projected_rectangle holds (its normal and origin
// passed): the same t, the same answer. ax and ay are the kept axes (drop 0: 1, 2; drop 1: 0, 2; drop 2: 0, 1).
inline bool intersect_polygon_rect(Vec3f normal, Vec3f origin, const ProjectedRect& r, int ax,
                                   int ay, const Ray& ray, float t_min, float t_max, float* t) {
    const float denom = dot(ray.d, normal);
    if (denom == 0) return false;
    const float tt = dot(origin - ray.o, normal) / denom;
    if (!(tt > t_min && tt < t_max)) return false;
    // ray.at(tt) on the two kept axes only, term for term.
    const float px = ray.o[ax] + ray.d[ax] * tt, py = ray.o[ay] + ray.d[ay] * tt;
    if (!(r.lo[0] <= px && px < r.hi[0] && r.lo[1] <= py && py < r.hi[1])) return false;
    *t = tt;
    return true;
}
// Newton's method from the piece's parameter centre in the ray's sheared frame (the triangle
// test's), the root kept where it lies in the piece's domain up to its float uncertainty, so
// that pieces and patches sharing an edge overlap by that much and no ray slips between them;
// subdivision in the ray frame where Newton does not settle. accel/bezier.cpp says more. *u, *v
// are the patch's own parameters, in [0, 1].
bool intersect_bezier(const BezierPiece& piece, const Ray& ray, const WatertightRay& wr,
                      float t_min, float t_max, float* t, float* u, float* v);

// Full hit records from the traversal's (t, u, v). surface_triangle takes the triangle's three
// vertices (mesh.positions of its indices, e.g. PrimitiveSet's packed copy) and reads the index
// list only for vertex normals and uvs.
void surface_triangle(const TriangleMesh& mesh, uint32_t tri, const Vec3f v[3], float b1, float b2,
                      Hit* hit);
void surface_sphere(const Sphere& s, const Ray& ray, float t, Hit* hit);
// Only p, ng and ns of surface_sphere (the same values): uv and the derivatives take an atan2,
// an acos and four sines and cosines, which a surface without a texture does not need.
void surface_sphere_point(const Sphere& s, const Ray& ray, float t, Hit* hit);
// surface_sphere_point for a sphere whose world_from_object is the identity (a sphere given by
// its centre and radius, the common case): the same values without the three transforms.
inline void surface_sphere_point_untransformed(const Sphere& s, const Ray& ray, float t,
                                               Hit* hit) {
    // sphere_offset and sphere_point with every transform the identity, which maps each
    // coordinate to itself exactly (x·1 + 0 = x; only a −0 may come out +0).
    Vec3f q = ray.o + ray.d * t - s.world_center;
    float len = length(q);
    if (len > 0) q = q * (s.radius / len);
    const Vec3f n = s.radius > 0 ? q / s.radius : Vec3f{0, 1, 0};
    hit->p = s.center + q;
    hit->ng = normalize(n);
    hit->ns = hit->ng;
}

void surface_quadric(const Quadric& q, const Ray& ray, float t, Hit* hit);
void surface_disk(const Disk& d, const Ray& ray, float t, Hit* hit);
void surface_plane(const Plane& p, const Ray& ray, float t, Hit* hit);
void surface_polygon(const Polygon& p, const Ray& ray, float t, Hit* hit);
// surface_polygon with the polygon's constants given (polygon_frame: the Gram matrix of its uv
// edges and its determinant), for a caller that keeps them: the same values.
struct PolygonFrame {
    float uu = 1, uv = 0, vv = 1, det = 1;
};
PolygonFrame polygon_frame(const Polygon& p);
inline void surface_polygon(const Polygon& pg, const PolygonFrame& f, const Ray& ray, float t,
                            Hit* hit) {
    Vec3f q = ray.at(t) - pg.origin;
    q = q - pg.normal * dot(q, pg.normal);
    // Solve q = a·u_edge + b·v_edge by the 2×2 normal equations.
    const float qu = dot(q, pg.u_edge), qv = dot(q, pg.v_edge);
    hit->p = pg.origin + q;
    hit->ng = pg.normal;
    hit->ns = pg.normal;
    hit->uv = f.det != 0 ? Vec2f{(qu * f.vv - qv * f.uv) / f.det, (qv * f.uu - qu * f.uv) / f.det}
                         : Vec2f{};
    hit->dpdu = pg.u_edge;
    hit->dpdv = pg.v_edge;
}
void surface_bezier(const BezierPatch& patch, float u, float v, Hit* hit);

// World-space bounds.
Bounds3f bounds_of(const Sphere& s);
Bounds3f bounds_of(const Quadric& q);
Bounds3f bounds_of(const Disk& d);
// The piece's control-point box, padded a little (conservative: the convex hull property).
Bounds3f bounds_of(const BezierPiece& p);

// The polygon in 2D with its dominant normal axis dropped, for the even–odd test.
int polygon_drop_axis(Vec3f normal);

}  // namespace candela::accel
