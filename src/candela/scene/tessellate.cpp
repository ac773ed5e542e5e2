#include "candela/scene/tessellate.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "candela/scene/bezier.h"
#include "candela/scene/mesh_ops.h"
#include "candela/scene/polygon.h"

namespace candela::scene {

namespace {

// Sphere: θ from the +y pole (0) to the −y pole (π), φ around +y starting at +x towards −z, so
// that u = φ/2π grows left to right seen from outside; v = 1 − θ/π (texcoord origin bottom-left).
Mesh sphere_mesh(Vec3f center, float radius, int slices, int stacks) {
    Mesh m;
    slices = std::max(slices, 3);
    stacks = std::max(stacks, 2);
    for (int i = 0; i <= stacks; ++i) {
        float theta = kPi * float(i) / float(stacks);
        for (int j = 0; j <= slices; ++j) {
            float phi = 2 * kPi * float(j) / float(slices);
            Vec3f n{std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)};
            m.positions.push_back(center + n * radius);
            m.normals.push_back(n);
            m.uvs.push_back({float(j) / float(slices), 1.0f - float(i) / float(stacks)});
        }
    }
    auto idx = [&](int i, int j) { return uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i) {
        for (int j = 0; j < slices; ++j) {
            uint32_t a = idx(i, j), b = idx(i + 1, j), c = idx(i + 1, j + 1), d = idx(i, j + 1);
            // Counter-clockwise seen from outside; the pole rows give one triangle per quad.
            if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});
            if (i != stacks - 1) m.indices.insert(m.indices.end(), {b, c, d});
        }
    }
    return m;
}

void append_quad(Mesh& m, Vec3f corner, Vec3f u, Vec3f v) {
    uint32_t base = uint32_t(m.positions.size());
    Vec3f n = normalize(cross(u, v));
    const Vec2f uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (const Vec2f& t : uv) {
        m.positions.push_back(corner + u * t.x + v * t.y);
        m.normals.push_back(n);
        m.uvs.push_back(t);
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

Mesh box_mesh(Vec3f lo, Vec3f hi) {
    Mesh m;
    Vec3f d = hi - lo;
    Vec3f ex{d.x, 0, 0}, ey{0, d.y, 0}, ez{0, 0, d.z};
    append_quad(m, {lo.x, lo.y, hi.z}, ex, ey);   // +z
    append_quad(m, {hi.x, lo.y, lo.z}, -ex, ey);  // −z
    append_quad(m, {hi.x, lo.y, hi.z}, -ez, ey);  // +x
    append_quad(m, {lo.x, lo.y, lo.z}, ez, ey);   // −x
    append_quad(m, {lo.x, hi.y, hi.z}, ex, -ez);  // +y
    append_quad(m, {lo.x, lo.y, lo.z}, ex, ez);   // −y
    return m;
}

// A (u, v) grid over [0,1]², each vertex from `f`; every triangle wound so that it faces along the
// vertex normals (so the same code serves surfaces whose parameterisation runs either way).
template <class F>
Mesh grid_mesh(int nu, int nv, F f) {
    Mesh m;
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i <= nu; ++i) {
            Vec2f uv{float(i) / float(nu), float(j) / float(nv)};
            Vec3f p, n;
            f(uv, &p, &n);
            m.positions.push_back(p);
            m.normals.push_back(n);
            m.uvs.push_back(uv);
        }
    }
    auto idx = [&](int i, int j) { return uint32_t(j * (nu + 1) + i); };
    auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
        Vec3f g = cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
        if (!(dot(g, g) > 0)) return;  // collapsed at a pole or apex
        Vec3f n = m.normals[a] + m.normals[b] + m.normals[c];
        if (dot(g, n) < 0) std::swap(b, c);
        m.indices.insert(m.indices.end(), {a, b, c});
    };
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            tri(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1));
            tri(idx(i, j), idx(i + 1, j + 1), idx(i, j + 1));
        }
    }
    return m;
}

// Quadrics in their own frame (axis +z, accel/geometry.h's make_*), mapped by quadric_frame().
// u = φ/2π with φ = atan2(y, x); v runs along z over the clipped extent, as accel/ reports uv.
Mesh quadric_mesh(const Shape& s, const TessellationOptions& o) {
    const float r = s.radius, h = s.height;
    const int nu = std::max(o.quadric_slices, 3), nv = std::max(o.quadric_stacks, 1);
    Mesh m;
    switch (s.quadric) {
        case QuadricType::kCylinder:
            m = grid_mesh(nu, 1, [&](Vec2f uv, Vec3f* p, Vec3f* n) {
                float phi = 2 * kPi * uv.x;
                *n = {std::cos(phi), std::sin(phi), 0};
                *p = {r * n->x, r * n->y, h * uv.y};
            });
            break;
        case QuadricType::kCone:
            m = grid_mesh(nu, nv, [&](Vec2f uv, Vec3f* p, Vec3f* n) {
                float phi = 2 * kPi * uv.x, rho = r * (1 - uv.y);
                *p = {rho * std::cos(phi), rho * std::sin(phi), h * uv.y};
                *n = normalize(Vec3f{std::cos(phi), std::sin(phi), r / h});
            });
            break;
        case QuadricType::kParaboloid:
            m = grid_mesh(nu, nv, [&](Vec2f uv, Vec3f* p, Vec3f* n) {
                float phi = 2 * kPi * uv.x, rho = r * std::sqrt(uv.y);
                *p = {rho * std::cos(phi), rho * std::sin(phi), h * uv.y};
                // The gradient of x² + y² − (r²/h)·z, as accel/ orients it.
                Vec3f g{2 * p->x, 2 * p->y, -(r * r) / h};
                *n = normalize(g);
            });
            break;
        case QuadricType::kHyperboloid: {
            const float a = s.waist;
            const float c = (h * 0.5f) / std::sqrt(std::max(r * r / (a * a) - 1, 1e-12f));
            m = grid_mesh(nu, nv, [&](Vec2f uv, Vec3f* p, Vec3f* n) {
                float phi = 2 * kPi * uv.x, z = h * (uv.y - 0.5f);
                float rho = a * std::sqrt(1 + z * z / (c * c));
                *p = {rho * std::cos(phi), rho * std::sin(phi), z};
                *n = normalize(Vec3f{p->x / (a * a), p->y / (a * a), -z / (c * c)});
            });
            break;
        }
        case QuadricType::kEllipsoid: {
            const Vec3f rr = s.radii;
            // Radii in the quadric frame: object x, −z, y.
            const Vec3f q{rr.x, rr.z, rr.y};
            m = grid_mesh(nu, 2 * nv, [&](Vec2f uv, Vec3f* p, Vec3f* n) {
                float phi = 2 * kPi * uv.x, theta = kPi * (1 - uv.y);
                Vec3f e{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                        std::cos(theta)};
                *p = e * q;
                *n = normalize(Vec3f{e.x / q.x, e.y / q.y, e.z / q.z});
            });
            break;
        }
    }
    const Mat4 f = quadric_frame(s);
    Mat4 inv;
    if (!invert(f, &inv)) inv = Mat4::identity();
    for (Vec3f& p : m.positions) p = transform_point(f, p);
    for (Vec3f& n : m.normals) n = normalize(transform_normal(inv, n));
    return m;
}

// An annulus (a fan of quads to the centre when inner_radius = 0), uv as accel's Disk.
Mesh disk_mesh(const Shape& s, const TessellationOptions& o) {
    const Vec3f n = normalize(s.normal);
    const Vec3f a = std::fabs(n.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
    const Vec3f t = normalize(a - n * dot(a, n)), b = cross(n, t);
    const float r0 = s.inner_radius, r1 = s.radius;
    return grid_mesh(std::max(o.quadric_slices, 3), 1, [&](Vec2f uv, Vec3f* p, Vec3f* nn) {
        float phi = 2 * kPi * uv.x, rho = r1 - (r1 - r0) * uv.y;
        *p = s.center + (t * std::cos(phi) + b * std::sin(phi)) * rho;
        *nn = n;
    });
}

// Ear clipping (Meisters 1975) of a simple planar polygon, in the plane of its Newell normal.
Mesh polygon_mesh(const Shape& s) {
    Mesh m;
    const std::vector<Vec3f>& v = s.points;
    if (v.size() < 3) return m;
    Vec3f n = newell_normal(v);
    if (!(dot(n, n) > 0)) return m;
    n = normalize(n);
    Vec3f tu = v[1] - v[0];
    tu = tu - n * dot(tu, n);
    if (!(dot(tu, tu) > 0)) tu = std::fabs(n.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
    tu = normalize(tu - n * dot(tu, n));
    const Vec3f tv = cross(n, tu);
    std::vector<Vec2f> q;
    float lu = INFINITY, hu = -INFINITY, lv = INFINITY, hv = -INFINITY;
    for (const Vec3f& p : v) {
        q.push_back({dot(p - v[0], tu), dot(p - v[0], tv)});
        lu = std::min(lu, q.back().x); hu = std::max(hu, q.back().x);
        lv = std::min(lv, q.back().y); hv = std::max(hv, q.back().y);
    }
    for (size_t i = 0; i < v.size(); ++i) {
        m.positions.push_back(v[i]);
        m.normals.push_back(n);
        m.uvs.push_back({(q[i].x - lu) / std::max(hu - lu, 1e-30f),
                         (q[i].y - lv) / std::max(hv - lv, 1e-30f)});
    }
    auto cross2 = [](Vec2f a, Vec2f b, Vec2f c) {
        return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    };
    std::vector<uint32_t> ring(v.size());
    for (size_t i = 0; i < ring.size(); ++i) ring[i] = uint32_t(i);
    size_t guard = 0;
    while (ring.size() > 3 && guard++ < 4 * v.size() * v.size()) {
        bool clipped = false;
        for (size_t i = 0; i < ring.size(); ++i) {
            uint32_t a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i],
                     c = ring[(i + 1) % ring.size()];
            if (cross2(q[a], q[b], q[c]) <= 0) continue;  // reflex (the ring is counter-clockwise)
            bool empty = true;
            for (uint32_t k : ring) {
                if (k == a || k == b || k == c) continue;
                if (cross2(q[a], q[b], q[k]) >= 0 && cross2(q[b], q[c], q[k]) >= 0 &&
                    cross2(q[c], q[a], q[k]) >= 0) {
                    empty = false;
                    break;
                }
            }
            if (!empty) continue;
            m.indices.insert(m.indices.end(), {a, b, c});
            ring.erase(ring.begin() + long(i));
            clipped = true;
            break;
        }
        if (!clipped) break;  // not simple: fan the rest
    }
    for (size_t i = 1; i + 1 < ring.size(); ++i)
        m.indices.insert(m.indices.end(), {ring[0], ring[i], ring[i + 1]});
    return m;
}

// Tessellation's basis (scene/bezier.h: its products in their own order, so meshes stay bit for
// bit what they were).
Vec3f bezier_point(const Vec3f* cp, float u, float v, Vec3f* dpdu, Vec3f* dpdv) {
    return bezier_eval(cp, cubic_bernstein_t_first(u), cubic_bernstein_t_first(v), dpdu, dpdv);
}

// Bicubic patches on a grid each, normal ∂P/∂u × ∂P/∂v; where that vanishes (the teapot's lid
// and bottom centres collapse a whole row of control points), from a point a little inside.
Mesh bezier_mesh(const Shape& s, const TessellationOptions& o) {
    Mesh all;
    const int g = std::max(o.patch_grid, 1);
    for (size_t k = 0; k + 16 <= s.points.size(); k += 16) {
        const Vec3f* cp = &s.points[k];
        Mesh m = grid_mesh(g, g, [&](Vec2f uv, Vec3f* p, Vec3f* n) {
            Vec3f du, dv;
            *p = bezier_point(cp, uv.x, uv.y, &du, &dv);
            Vec3f c = cross(du, dv);
            for (float e = 1e-3f; !(dot(c, c) > 1e-12f) && e < 0.2f; e *= 4) {
                Vec2f q{std::clamp(uv.x, e, 1 - e), std::clamp(uv.y, e, 1 - e)};
                bezier_point(cp, q.x, q.y, &du, &dv);
                c = cross(du, dv);
            }
            *n = normalize(c);
        });
        // grid_mesh winds along the normals, which for patches are the patch's own orientation.
        uint32_t base = uint32_t(all.positions.size());
        all.positions.insert(all.positions.end(), m.positions.begin(), m.positions.end());
        all.normals.insert(all.normals.end(), m.normals.begin(), m.normals.end());
        all.uvs.insert(all.uvs.end(), m.uvs.begin(), m.uvs.end());
        for (uint32_t i : m.indices) all.indices.push_back(base + i);
    }
    return all;
}

}  // namespace

namespace {
std::atomic<int64_t> g_tessellations{0};
}  // namespace

int64_t tessellation_count() { return g_tessellations.load(std::memory_order_relaxed); }

bool tessellation_is_copy(const Scene& scene, const Shape& shape) {
    if (shape.type != ShapeType::kMesh || shape.mesh < 0 || shape.mesh >= int(scene.meshes.size()))
        return false;
    const Mesh& m = scene.meshes[size_t(shape.mesh)];
    return scene.settings.normals == NormalMode::kFromFile &&
           m.normals.size() == m.positions.size() && shape.world_from_object == Mat4::identity();
}

Mesh tessellate(const Scene& scene, const Shape& shape, const TessellationOptions& options) {
    g_tessellations.fetch_add(1, std::memory_order_relaxed);
    Mesh m;
    switch (shape.type) {
        case ShapeType::kMesh:
            if (shape.mesh >= 0 && shape.mesh < int(scene.meshes.size())) m = scene.meshes[shape.mesh];
            if (scene.settings.normals != NormalMode::kFromFile || m.normals.size() != m.positions.size())
                compute_vertex_normals(m, scene.settings.normals, scene.settings.crease_angle_deg);
            break;
        case ShapeType::kSphere:
            m = sphere_mesh(shape.center, shape.radius, options.sphere_slices, options.sphere_stacks);
            break;
        case ShapeType::kQuad:
            m.name = "quad";
            append_quad(m, shape.center - shape.u * 0.5f - shape.v * 0.5f, shape.u, shape.v);
            break;
        case ShapeType::kBox:
            m = box_mesh(shape.box_min, shape.box_max);
            break;
        case ShapeType::kQuadric:
            m = quadric_mesh(shape, options);
            break;
        case ShapeType::kDisk:
            m = disk_mesh(shape, options);
            break;
        case ShapeType::kPolygon:
            m = polygon_mesh(shape);
            break;
        case ShapeType::kBezier:
            m = bezier_mesh(shape, options);
            break;
    }
    const Mat4& xf = shape.world_from_object;
    if (xf == Mat4::identity()) return m;
    Mat4 inv;
    if (!invert(xf, &inv)) inv = Mat4::identity();
    for (Vec3f& p : m.positions) p = transform_point(xf, p);
    for (Vec3f& n : m.normals) n = normalize(transform_normal(inv, n));
    // A mirroring transform (negative determinant) flips the winding; restore counter-clockwise.
    float det = dot(cross(transform_vector(xf, {1, 0, 0}), transform_vector(xf, {0, 1, 0})),
                    transform_vector(xf, {0, 0, 1}));
    if (det < 0)
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
    return m;
}

}  // namespace candela::scene
