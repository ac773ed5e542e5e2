#include "candela/accel/geometry.h"

#include <algorithm>
#include <cmath>

#include "candela/accel/shapes.h"
#include "candela/scene/polygon.h"
#include "candela/scene/teapot_data.h"
#include "candela/scene/tessellate.h"

namespace candela::accel {

namespace {

Mat4 inverse_or_identity(const Mat4& m) {
    Mat4 inv;
    if (!invert(m, &inv)) inv = Mat4::identity();
    return inv;
}

}  // namespace

size_t Geometry::triangle_count() const {
    size_t n = 0;
    for (const TriangleMesh& m : meshes) n += m.triangle_count();
    return n;
}

Bounds3f Geometry::bounds() const {
    Bounds3f b;
    for (const TriangleMesh& m : meshes)
        for (uint32_t i : m.indices) b.extend(m.positions[i]);
    for (const Sphere& s : spheres) b.extend(bounds_of(s));
    for (const Quadric& q : quadrics) b.extend(bounds_of(q));
    for (const Disk& d : disks) b.extend(bounds_of(d));
    for (const Polygon& p : polygons)
        for (uint32_t i = 0; i < p.count; ++i) b.extend(polygon_vertices[p.first + i]);
    for (const BezierPatch& p : patches)
        for (const Vec3f& q : p.cp) b.extend(q);
    return b;
}

void set_transform(Quadric& q, const Mat4& world_from_object) {
    q.world_from_object = world_from_object;
    q.object_from_world = inverse_or_identity(world_from_object);
}

void set_transform(Sphere& s, const Mat4& world_from_object) {
    s.world_from_object = world_from_object;
    s.object_from_world = inverse_or_identity(world_from_object);
    // A similarity: no projective row, and columns of the 3x3 part orthogonal and of one length.
    const Mat4& m = world_from_object;
    const Vec3f c0{m(0, 0), m(1, 0), m(2, 0)}, c1{m(0, 1), m(1, 1), m(2, 1)},
        c2{m(0, 2), m(1, 2), m(2, 2)};
    const float l0 = length(c0), l1 = length(c1), l2 = length(c2);
    const float tol = 1e-5f * std::max({l0, l1, l2});
    s.similarity = m(3, 0) == 0 && m(3, 1) == 0 && m(3, 2) == 0 && m(3, 3) == 1 && l0 > 0 &&
                   std::fabs(l1 - l0) <= tol && std::fabs(l2 - l0) <= tol &&
                   std::fabs(dot(c0, c1)) <= tol * l0 && std::fabs(dot(c0, c2)) <= tol * l0 &&
                   std::fabs(dot(c1, c2)) <= tol * l0;
    s.world_center = transform_point(m, s.center);
    s.world_radius = s.radius * l0;
}

Quadric make_ellipsoid(Vec3f r) {
    Quadric q;
    q.c[0] = 1 / (r.x * r.x);
    q.c[1] = 1 / (r.y * r.y);
    q.c[2] = 1 / (r.z * r.z);
    q.c[9] = -1;
    q.clip = {-r, r};
    return q;
}

Quadric make_cylinder(float radius, float z_min, float z_max) {
    Quadric q;
    q.c[0] = 1;
    q.c[1] = 1;
    q.c[9] = -radius * radius;
    q.clip = {{-radius, -radius, z_min}, {radius, radius, z_max}};
    return q;
}

Quadric make_cone(float r, float h) {
    // x² + y² − k²(h − z)² = 0 with k = r/h.
    Quadric q;
    float k2 = (r / h) * (r / h);
    q.c[0] = 1;
    q.c[1] = 1;
    q.c[2] = -k2;
    q.c[8] = 2 * k2 * h;
    q.c[9] = -k2 * h * h;
    q.clip = {{-r, -r, 0}, {r, r, h}};
    return q;
}

Quadric make_paraboloid(float r, float z_max) {
    // x² + y² − (r²/z_max)·z = 0.
    Quadric q;
    q.c[0] = 1;
    q.c[1] = 1;
    q.c[8] = -(r * r) / z_max;
    q.clip = {{-r, -r, 0}, {r, r, z_max}};
    return q;
}

Quadric make_hyperboloid(float a, float c, float z_min, float z_max) {
    Quadric q;
    q.c[0] = 1 / (a * a);
    q.c[1] = 1 / (a * a);
    q.c[2] = -1 / (c * c);
    q.c[9] = -1;
    float zm = std::max(std::fabs(z_min), std::fabs(z_max));
    float rmax = a * std::sqrt(1 + zm * zm / (c * c));
    q.clip = {{-rmax, -rmax, z_min}, {rmax, rmax, z_max}};
    return q;
}

void append_quadric(Geometry& g, Quadric q, int shape) {
    q.shape = shape;
    q.object_from_world = inverse_or_identity(q.world_from_object);
    g.quadrics.push_back(q);
}

void append_sphere(Geometry& g, Vec3f center, float radius, const Mat4& world_from_object,
                   int shape) {
    Sphere s;
    s.center = center;
    s.radius = radius;
    s.shape = shape;
    set_transform(s, world_from_object);
    g.spheres.push_back(s);
}

void append_polygon(Geometry& g, const std::vector<Vec3f>& v, int shape) {
    if (v.size() < 3) return;
    // Newell's method for the plane normal of a possibly non-convex polygon.
    const Vec3f n = normalize(scene::newell_normal(v));
    if (dot(n, n) == 0) return;  // zero area
    Polygon p;
    p.first = uint32_t(g.polygon_vertices.size());
    p.count = uint32_t(v.size());
    p.normal = n;
    p.shape = shape;
    // uv over the bounding rectangle in the plane, aligned with the first edge.
    Vec3f tu = v[1] - v[0];
    tu = normalize(tu - n * dot(tu, n));
    if (dot(tu, tu) == 0) tu = normalize(cross(n, std::fabs(n.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0}));
    Vec3f tv = cross(n, tu);
    float lu = INFINITY, hu = -INFINITY, lv = INFINITY, hv = -INFINITY;
    for (const Vec3f& q : v) {
        float a = dot(q - v[0], tu), b = dot(q - v[0], tv);
        lu = std::min(lu, a); hu = std::max(hu, a);
        lv = std::min(lv, b); hv = std::max(hv, b);
    }
    p.origin = v[0] + tu * lu + tv * lv;
    p.u_edge = tu * (hu - lu);
    p.v_edge = tv * (hv - lv);
    g.polygon_vertices.insert(g.polygon_vertices.end(), v.begin(), v.end());
    g.polygons.push_back(p);
}

void append_rectangle(Geometry& g, Vec3f corner, Vec3f u, Vec3f v, int shape) {
    size_t before = g.polygons.size();
    append_polygon(g, {corner, corner + u, corner + u + v, corner + v}, shape);
    if (g.polygons.size() == before) return;
    Polygon& p = g.polygons.back();
    p.origin = corner;
    p.u_edge = u;
    p.v_edge = v;
}

void append_disk(Geometry& g, Vec3f center, Vec3f normal, float radius, float inner_radius,
                 int shape) {
    Disk d;
    d.center = center;
    d.normal = normalize(normal);
    if (dot(d.normal, d.normal) == 0) return;
    Vec3f a = std::fabs(d.normal.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
    d.tangent = normalize(a - d.normal * dot(a, d.normal));
    d.radius = radius;
    d.inner_radius = inner_radius;
    d.shape = shape;
    g.disks.push_back(d);
}

void append_plane(Geometry& g, Vec3f point, Vec3f normal, int shape) {
    Plane p;
    p.point = point;
    p.normal = normalize(normal);
    if (dot(p.normal, p.normal) == 0) return;
    Vec3f a = std::fabs(p.normal.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
    p.u_axis = normalize(a - p.normal * dot(a, p.normal));
    p.v_axis = cross(p.normal, p.u_axis);
    p.shape = shape;
    g.planes.push_back(p);
}

void append_bezier_patch(Geometry& g, const Vec3f cp[16], int shape) {
    BezierPatch p;
    for (int i = 0; i < 16; ++i) p.cp[i] = cp[i];
    p.shape = shape;
    g.patches.push_back(p);
}

void append_teapot(Geometry& g, const Mat4& world_from_object, int shape) {
    for (int i = 0; i < scene::teapot::kPatchCount; ++i) {
        Vec3f cp[16];
        for (int j = 0; j < 16; ++j) {
            const float* v = scene::teapot::kVertices[scene::teapot::kPatches[i][j] - 1];
            cp[j] = transform_point(world_from_object, {v[0], v[1], v[2]});
        }
        append_bezier_patch(g, cp, shape);
    }
}

Geometry build_geometry(const scene::Scene& scene) {
    Geometry g;
    for (size_t i = 0; i < scene.shapes.size(); ++i) {
        const scene::Shape& s = scene.shapes[i];
        const int id = int(i);
        switch (s.type) {
            case scene::ShapeType::kMesh:
            case scene::ShapeType::kBox: {
                // Boxes as twelve triangles: exact (planar faces) and watertight along the edges.
                scene::Mesh m = scene::tessellate(scene, s);
                TriangleMesh t;
                t.positions = std::move(m.positions);
                t.normals = std::move(m.normals);
                t.uvs = std::move(m.uvs);
                t.indices = std::move(m.indices);
                t.shape = id;
                g.meshes.push_back(std::move(t));
                break;
            }
            case scene::ShapeType::kSphere:
                append_sphere(g, s.center, s.radius, s.world_from_object, id);
                break;
            case scene::ShapeType::kQuad: {
                const Mat4& m = s.world_from_object;
                Vec3f c0 = transform_point(m, s.center - s.u * 0.5f - s.v * 0.5f);
                Vec3f cu = transform_point(m, s.center + s.u * 0.5f - s.v * 0.5f);
                Vec3f cv = transform_point(m, s.center - s.u * 0.5f + s.v * 0.5f);
                append_rectangle(g, c0, cu - c0, cv - c0, id);
                break;
            }
            case scene::ShapeType::kQuadric: {
                Quadric q;
                const float r = s.radius, h = s.height;
                switch (s.quadric) {
                    case scene::QuadricType::kCylinder: q = make_cylinder(r, 0, h); break;
                    case scene::QuadricType::kCone: q = make_cone(r, h); break;
                    case scene::QuadricType::kParaboloid: q = make_paraboloid(r, h); break;
                    case scene::QuadricType::kHyperboloid: {
                        const float a = s.waist;
                        const float c =
                            (h * 0.5f) / std::sqrt(std::max(r * r / (a * a) - 1, 1e-12f));
                        q = make_hyperboloid(a, c, -h * 0.5f, h * 0.5f);
                        break;
                    }
                    case scene::QuadricType::kEllipsoid:
                        q = make_ellipsoid({s.radii.x, s.radii.z, s.radii.y});
                        break;
                }
                set_transform(q, s.world_from_object * scene::quadric_frame(s));
                append_quadric(g, q, id);
                break;
            }
            case scene::ShapeType::kDisk: {
                // Exact under rigid motions and uniform scales; a non-uniform scale gives the
                // disk the radius of its mapped tangent (documented in docs/scene-format.md).
                const Mat4& m = s.world_from_object;
                Mat4 inv = inverse_or_identity(m);
                Vec3f n = normalize(s.normal);
                Vec3f a = std::fabs(n.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
                Vec3f t = normalize(a - n * dot(a, n));
                float k = length(transform_vector(m, t));
                append_disk(g, transform_point(m, s.center), transform_normal(inv, n),
                            s.radius * k, s.inner_radius * k, id);
                break;
            }
            case scene::ShapeType::kPolygon: {
                std::vector<Vec3f> v;
                for (Vec3f p : s.points) v.push_back(transform_point(s.world_from_object, p));
                append_polygon(g, v, id);
                break;
            }
            case scene::ShapeType::kBezier:
                for (size_t k = 0; k + 16 <= s.points.size(); k += 16) {
                    Vec3f cp[16];
                    for (int j = 0; j < 16; ++j)
                        cp[j] = transform_point(s.world_from_object, s.points[k + j]);
                    append_bezier_patch(g, cp, id);
                }
                break;
        }
        const bool in_range = s.material >= 0 && size_t(s.material) < scene.materials.size();
        if (in_range && scene.materials[size_t(s.material)].cull_back_faces) {
            g.cull_back_faces.resize(scene.shapes.size(), 0);
            g.cull_back_faces[i] = 1;
        }
    }
    return g;
}

}  // namespace candela::accel
