#include "candela/accel/shapes.h"

#include <algorithm>
#include <cmath>

namespace candela::accel {

namespace {

constexpr double kTwoPi = 6.283185307179586;

// Orthonormal basis around unit n (Duff et al., "Building an Orthonormal Basis, Revisited",
// JCGT 6(1), 2017).
void orthonormal_basis(Vec3f n, Vec3f* b1, Vec3f* b2) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float b = n.x * n.y * a;
    *b1 = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
    *b2 = {b, sign + n.y * n.y * a, -n.y};
}

Vec3f project_on_plane(Vec3f v, Vec3f n) {
    float nn = dot(n, n);
    return nn > 0 ? v - n * (dot(v, n) / nn) : v;
}

// Roots of a t² + b t + c in ascending order, without cancellation (Press et al., Numerical
// Recipes §5.6). Returns the number of real roots.
int solve_quadratic(double a, double b, double c, double* t0, double* t1) {
    if (a == 0) {
        if (b == 0) return 0;
        *t0 = *t1 = -c / b;
        return 1;
    }
    double disc = b * b - 4 * a * c;
    if (disc < 0) return 0;
    double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    double r0 = q / a;
    double r1 = q != 0 ? c / q : r0;
    *t0 = std::min(r0, r1);
    *t1 = std::max(r0, r1);
    return 2;
}

bool inside(const Bounds3f& b, double x, double y, double z) {
    return x >= b.lo.x && x <= b.hi.x && y >= b.lo.y && y <= b.hi.y && z >= b.lo.z && z <= b.hi.z;
}

void quadric_gradient(const float* c, double x, double y, double z, double* g) {
    g[0] = 2 * c[0] * x + c[3] * y + c[4] * z + c[6];
    g[1] = 2 * c[1] * y + c[3] * x + c[5] * z + c[7];
    g[2] = 2 * c[2] * z + c[4] * x + c[5] * y + c[8];
}

Bounds3f transformed_bounds(const Mat4& m, const Bounds3f& b) {
    Bounds3f out;
    for (int i = 0; i < 8; ++i) {
        Vec3f p{(i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z};
        out.extend(transform_point(m, p));
    }
    return out;
}

}  // namespace

bool intersect_sphere(const Sphere& s, const Ray& ray, float t_min, float t_max, float* t) {
    // Under a similarity, the world-space sphere has the same ray parameters t as the object-
    // space one (points map affinely), so it is intersected in world space.
    if (s.similarity)
        return intersect_sphere_at(s.world_center, s.world_radius, ray.o, ray.d, dot(ray.d, ray.d),
                                   t_min, t_max, t);
    const Vec3f o = transform_point(s.object_from_world, ray.o);
    const Vec3f d = transform_vector(s.object_from_world, ray.d);
    return intersect_sphere_at(s.center, s.radius, o, d, dot(d, d), t_min, t_max, t);
}

namespace {

// The hit's offset from the sphere's centre in object space, put back onto the surface.
Vec3f sphere_offset(const Sphere& s, const Ray& ray, float t) {
    Vec3f q;
    if (s.similarity) {
        // The world-space offset from the centre, taken to object space (one transform per hit
        // instead of one per test).
        const Vec3f w = ray.o + ray.d * t - s.world_center;
        q = transform_vector(s.object_from_world, w);
    } else {
        const Vec3f o = transform_point(s.object_from_world, ray.o);
        const Vec3f d = transform_vector(s.object_from_world, ray.d);
        q = o + d * t - s.center;
    }
    float len = length(q);
    if (len > 0) q = q * (s.radius / len);  // back onto the surface (pbrt-v3 §3.9.4)
    return q;
}

// p, ng and ns from the object-space offset q.
void sphere_point(const Sphere& s, Vec3f q, Hit* hit) {
    Vec3f n = s.radius > 0 ? q / s.radius : Vec3f{0, 1, 0};
    hit->p = transform_point(s.world_from_object, s.center + q);
    hit->ng = normalize(transform_normal(s.object_from_world, n));
    hit->ns = hit->ng;
}

}  // namespace

void surface_sphere(const Sphere& s, const Ray& ray, float t, Hit* hit) {
    const Vec3f q = sphere_offset(s, ray, t);
    sphere_point(s, q, hit);
    Vec3f n = s.radius > 0 ? q / s.radius : Vec3f{0, 1, 0};
    float phi = std::atan2(-q.z, q.x);
    if (phi < 0) phi += float(kTwoPi);
    float theta = std::acos(std::clamp(n.y, -1.0f, 1.0f));
    hit->uv = {phi / float(kTwoPi), 1.0f - theta / kPi};
    Vec3f dpdu{q.z * float(kTwoPi), 0, -q.x * float(kTwoPi)};
    Vec3f dpdv = Vec3f{std::cos(theta) * std::cos(phi), -std::sin(theta),
                       -std::cos(theta) * std::sin(phi)} * (-kPi * s.radius);
    hit->dpdu = transform_vector(s.world_from_object, dpdu);
    hit->dpdv = transform_vector(s.world_from_object, dpdv);
}

void surface_sphere_point(const Sphere& s, const Ray& ray, float t, Hit* hit) {
    sphere_point(s, sphere_offset(s, ray, t), hit);
}

bool intersect_quadric(const Quadric& q, const Ray& ray, float t_min, float t_max, float* t) {
    Vec3f of = transform_point(q.object_from_world, ray.o);
    Vec3f df = transform_vector(q.object_from_world, ray.d);
    const double ox = of.x, oy = of.y, oz = of.z, dx = df.x, dy = df.y, dz = df.z;
    const float* c = q.c;
    double a = c[0] * dx * dx + c[1] * dy * dy + c[2] * dz * dz + c[3] * dx * dy + c[4] * dx * dz +
               c[5] * dy * dz;
    double b = 2 * (c[0] * ox * dx + c[1] * oy * dy + c[2] * oz * dz) +
               c[3] * (ox * dy + oy * dx) + c[4] * (ox * dz + oz * dx) +
               c[5] * (oy * dz + oz * dy) + c[6] * dx + c[7] * dy + c[8] * dz;
    double cc = c[0] * ox * ox + c[1] * oy * oy + c[2] * oz * oz + c[3] * ox * oy +
                c[4] * ox * oz + c[5] * oy * oz + c[6] * ox + c[7] * oy + c[8] * oz + c[9];
    double r[2];
    int n = solve_quadratic(a, b, cc, &r[0], &r[1]);
    for (int i = 0; i < n; ++i) {
        if (!(r[i] > t_min && r[i] < t_max)) continue;
        if (!inside(q.clip, ox + r[i] * dx, oy + r[i] * dy, oz + r[i] * dz)) continue;
        *t = float(r[i]);
        if (!(*t > t_min && *t < t_max)) continue;
        return true;
    }
    return false;
}

void surface_quadric(const Quadric& q, const Ray& ray, float t, Hit* hit) {
    Vec3f o = transform_point(q.object_from_world, ray.o);
    Vec3f d = transform_vector(q.object_from_world, ray.d);
    Vec3f p = o + d * t;
    double g[3];
    quadric_gradient(q.c, p.x, p.y, p.z, g);
    Vec3f n = normalize(Vec3f{float(g[0]), float(g[1]), float(g[2])});
    float phi = std::atan2(p.y, p.x);
    if (phi < 0) phi += float(kTwoPi);
    float ext = q.clip.hi.z - q.clip.lo.z;
    float v = ext > 0 && std::isfinite(ext) ? (p.z - q.clip.lo.z) / ext : 0;
    Vec3f around = Vec3f{-p.y, p.x, 0} * float(kTwoPi);
    if (dot(around, around) == 0) orthonormal_basis(n, &around, &around);
    Vec3f dpdu = project_on_plane(around, n);
    Vec3f dpdv = project_on_plane(Vec3f{0, 0, ext > 0 && std::isfinite(ext) ? ext : 1}, n);
    if (dot(dpdv, dpdv) == 0) dpdv = cross(n, dpdu);
    hit->p = transform_point(q.world_from_object, p);
    hit->ng = normalize(transform_normal(q.object_from_world, n));
    hit->ns = hit->ng;
    hit->uv = {phi / float(kTwoPi), v};
    hit->dpdu = transform_vector(q.world_from_object, dpdu);
    hit->dpdv = transform_vector(q.world_from_object, dpdv);
}

bool intersect_disk(const Disk& k, const Ray& ray, float t_min, float t_max, float* t) {
    float denom = dot(ray.d, k.normal);
    if (denom == 0) return false;
    float tt = dot(k.center - ray.o, k.normal) / denom;
    if (!(tt > t_min && tt < t_max)) return false;
    Vec3f q = ray.at(tt) - k.center;
    float r2 = dot(q, q) - dot(q, k.normal) * dot(q, k.normal);
    if (r2 > k.radius * k.radius || r2 < k.inner_radius * k.inner_radius) return false;
    *t = tt;
    return true;
}

void surface_disk(const Disk& k, const Ray& ray, float t, Hit* hit) {
    Vec3f q = ray.at(t) - k.center;
    q = q - k.normal * dot(q, k.normal);
    Vec3f bt = cross(k.normal, k.tangent);
    float r = length(q);
    float phi = std::atan2(dot(q, bt), dot(q, k.tangent));
    if (phi < 0) phi += float(kTwoPi);
    float dr = k.radius - k.inner_radius;
    hit->p = k.center + q;
    hit->ng = k.normal;
    hit->ns = k.normal;
    hit->uv = {phi / float(kTwoPi), dr > 0 ? (k.radius - r) / dr : 0};
    hit->dpdu = cross(k.normal, q) * float(kTwoPi);
    hit->dpdv = r > 0 ? q * (-dr / r) : k.tangent * -dr;
}

bool intersect_plane(const Plane& pl, const Ray& ray, float t_min, float t_max, float* t) {
    float denom = dot(ray.d, pl.normal);
    if (denom == 0) return false;
    float tt = dot(pl.point - ray.o, pl.normal) / denom;
    if (!(tt > t_min && tt < t_max)) return false;
    *t = tt;
    return true;
}

void surface_plane(const Plane& pl, const Ray& ray, float t, Hit* hit) {
    Vec3f q = ray.at(t) - pl.point;
    q = q - pl.normal * dot(q, pl.normal);
    hit->p = pl.point + q;
    hit->ng = pl.normal;
    hit->ns = pl.normal;
    hit->uv = {dot(q, pl.u_axis), dot(q, pl.v_axis)};
    hit->dpdu = pl.u_axis;
    hit->dpdv = pl.v_axis;
}

int polygon_drop_axis(Vec3f n) {
    float ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
    return ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
}

bool intersect_polygon(const Polygon& pg, const Vec2f* pv, int drop, const Ray& ray, float t_min,
                       float t_max, float* t) {
    float denom = dot(ray.d, pg.normal);
    if (denom == 0) return false;
    float tt = dot(pg.origin - ray.o, pg.normal) / denom;
    if (!(tt > t_min && tt < t_max)) return false;
    Vec3f p = ray.at(tt);
    const int ax = drop == 0 ? 1 : 0, ay = drop == 2 ? 1 : 2;
    const float px = p[ax], py = p[ay];
    // Even–odd rule by counting edge crossings of a ray in +x (Franklin's PNPOLY; Haines,
    // "Point in Polygon Strategies", Graphics Gems IV). Half-open edges make a point on an edge
    // shared by two coplanar polygons fall in exactly one of them.
    bool in = false;
    for (uint32_t i = 0, j = pg.count - 1; i < pg.count; j = i++) {
        const Vec2f a = pv[i], b = pv[j];
        if ((a.y > py) != (b.y > py) && px < (b.x - a.x) * (py - a.y) / (b.y - a.y) + a.x)
            in = !in;
    }
    if (!in) return false;
    *t = tt;
    return true;
}

bool projected_rectangle(const Vec2f* pv, uint32_t count, ProjectedRect* rect) {
    if (count != 4) return false;
    float lo[2] = {pv[0].x, pv[0].y}, hi[2] = {pv[0].x, pv[0].y};
    for (uint32_t i = 0, j = count - 1; i < count; j = i++) {
        const Vec2f a = pv[i], b = pv[j];
        // Each edge along exactly one axis, and consecutive edges along different ones.
        const bool vertical = a.x == b.x && a.y != b.y, horizontal = a.y == b.y && a.x != b.x;
        if (!vertical && !horizontal) return false;
        const Vec2f c = pv[(i + 1) % count];
        if (vertical ? !(c.y == a.y) : !(c.x == a.x)) return false;
        lo[0] = std::min(lo[0], a.x);
        hi[0] = std::max(hi[0], a.x);
        lo[1] = std::min(lo[1], a.y);
        hi[1] = std::max(hi[1], a.y);
    }
    if (!(lo[0] < hi[0] && lo[1] < hi[1])) return false;
    *rect = {{lo[0], lo[1]}, {hi[0], hi[1]}};
    return true;
}

PolygonFrame polygon_frame(const Polygon& pg) {
    PolygonFrame f;
    f.uu = dot(pg.u_edge, pg.u_edge);
    f.uv = dot(pg.u_edge, pg.v_edge);
    f.vv = dot(pg.v_edge, pg.v_edge);
    f.det = f.uu * f.vv - f.uv * f.uv;
    return f;
}

void surface_polygon(const Polygon& pg, const Ray& ray, float t, Hit* hit) {
    surface_polygon(pg, polygon_frame(pg), ray, t, hit);
}

void surface_triangle(const TriangleMesh& m, uint32_t tri, const Vec3f v[3], float b1, float b2,
                      Hit* hit) {
    const Vec3f p0 = v[0], p1 = v[1], p2 = v[2];
    const float b0 = 1 - b1 - b2;
    hit->p = p0 * b0 + p1 * b1 + p2 * b2;
    Vec3f e1 = p1 - p0, e2 = p2 - p0;
    Vec3f ng = normalize(cross(e1, e2));
    hit->ng = ng;
    const bool has_normals = m.normals.size() == m.positions.size();
    const bool has_uvs = m.uvs.size() == m.positions.size();
    uint32_t i0 = 0, i1 = 0, i2 = 0;
    if (has_normals || has_uvs) {
        i0 = m.indices[3 * tri];
        i1 = m.indices[3 * tri + 1];
        i2 = m.indices[3 * tri + 2];
    }
    if (has_normals) {
        Vec3f ns = normalize(m.normals[i0] * b0 + m.normals[i1] * b1 + m.normals[i2] * b2);
        hit->ns = dot(ns, ns) > 0 ? ns : ng;
    } else {
        hit->ns = ng;
    }
    if (!has_uvs) {
        // The default uvs (0, 0), (1, 0), (0, 1): uv is (b1, b2) and ∂p/∂u, ∂p/∂v are the edges
        // — what the general formulas below give for them, without the arithmetic.
        hit->uv = {b1, b2};
        hit->dpdu = e1;
        hit->dpdv = e2;
        return;
    }
    const Vec2f t0 = m.uvs[i0], t1 = m.uvs[i1], t2 = m.uvs[i2];
    hit->uv = t0 * b0 + t1 * b1 + t2 * b2;
    // ∂p/∂u, ∂p/∂v from the uv parameterisation (pbrt-v3 §3.6.2); any tangent frame when the uvs
    // are degenerate.
    Vec2f d1 = t1 - t0, d2 = t2 - t0;
    float det = d1.x * d2.y - d1.y * d2.x;
    if (std::fabs(det) < 1e-12f) {
        orthonormal_basis(dot(ng, ng) > 0 ? ng : Vec3f{0, 0, 1}, &hit->dpdu, &hit->dpdv);
    } else {
        float inv = 1 / det;
        hit->dpdu = (e1 * d2.y - e2 * d1.y) * inv;
        hit->dpdv = (e2 * d1.x - e1 * d2.x) * inv;
    }
}

// --- bounds ---------------------------------------------------------------------------------

Bounds3f bounds_of(const Sphere& s) {
    Bounds3f b;
    b.lo = s.center - Vec3f(s.radius);
    b.hi = s.center + Vec3f(s.radius);
    return transformed_bounds(s.world_from_object, b);
}

Bounds3f bounds_of(const Quadric& q) { return transformed_bounds(q.world_from_object, q.clip); }

Bounds3f bounds_of(const Disk& k) {
    // The disk's extent along each axis i is r·sqrt(1 − n_i²).
    Bounds3f b;
    for (int i = 0; i < 3; ++i) {
        float e = k.radius * std::sqrt(std::max(0.0f, 1 - k.normal[i] * k.normal[i]));
        b.lo[i] = k.center[i] - e;
        b.hi[i] = k.center[i] + e;
    }
    return b;
}

}  // namespace candela::accel
