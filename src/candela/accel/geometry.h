// The surfaces the acceleration structures intersect: plain structs, world space unless a shape
// carries its own transform (spheres and quadrics stay exact under any affine transform by
// intersecting in object space). A Geometry is built once per render from a scene::Scene
// (build_geometry) and may be extended with the shapes the scene format does not have yet
// (append_*). Every shape carries `shape`, the id reported in Hit::shape (the scene::Shape index
// when built from a scene).
#pragma once

#include <cstdint>
#include <vector>

#include "candela/core/math.h"
#include "candela/scene/bezier.h"
#include "candela/scene/scene.h"

namespace candela::accel {

// Indexed triangles in world space. normals/uvs are empty or one per position.
struct TriangleMesh {
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;
    std::vector<Vec2f> uvs;
    std::vector<uint32_t> indices;  // 3 per triangle, counter-clockwise front faces
    int shape = -1;
    size_t triangle_count() const { return indices.size() / 3; }
};

// A sphere in object space, placed by an affine transform (so ellipsoids too). uv as
// scene/tessellate: u = azimuth/2π from +x towards −z about +y, v = 1 − θ/π from the +y pole.
struct Sphere {
    Mat4 world_from_object;
    Mat4 object_from_world;
    Vec3f center{0, 0, 0};
    float radius = 1;
    int shape = -1;
    // When world_from_object is a similarity (rotation, uniform scale, translation; the common
    // case) the sphere is a sphere in world space too: intersect it there, without transforming
    // every ray. set_transform() decides.
    bool similarity = false;
    Vec3f world_center{0, 0, 0};
    float world_radius = 1;
};

// The implicit quadric  A x² + B y² + C z² + D xy + E xz + F yz + G x + H y + I z + J = 0  in
// object space, clipped to the object-space box `clip`. The normal is the gradient (for the named
// constructors: outward). uv: u = atan2(y, x)/2π in [0, 1), v = (z − clip.lo.z)/(clip extent z).
struct Quadric {
    Mat4 world_from_object;
    Mat4 object_from_world;
    float c[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};  // A B C D E F G H I J
    Bounds3f clip;
    int shape = -1;
};

// Named quadrics (object space, axis +z). Each returns a Quadric with the identity transform;
// set world_from_object with set_transform().
Quadric make_ellipsoid(Vec3f radii);
Quadric make_cylinder(float radius, float z_min, float z_max);
Quadric make_cone(float base_radius, float height);              // base at z = 0, apex at z = h
Quadric make_paraboloid(float radius, float z_max);              // z = z_max·(x² + y²)/r²
Quadric make_hyperboloid(float a, float c, float z_min, float z_max);  // x²/a² + y²/a² − z²/c² = 1
void set_transform(Quadric& q, const Mat4& world_from_object);
void set_transform(Sphere& s, const Mat4& world_from_object);

// A disk (annulus when inner_radius > 0) in world space; uv: u = angle/2π about the normal from
// the `tangent` axis, v = (radius − r)/(radius − inner_radius), as pbrt's Disk.
struct Disk {
    Vec3f center{0, 0, 0};
    Vec3f normal{0, 0, 1};
    Vec3f tangent{1, 0, 0};  // orthogonal to normal; made so by append_disk
    float radius = 1;
    float inner_radius = 0;
    int shape = -1;
};

// An infinite plane through `point`; uv = ((p − point)·u_axis, (p − point)·v_axis), world units.
// Planes are unbounded, so every intersector tests them apart from its hierarchy.
struct Plane {
    Vec3f point{0, 0, 0};
    Vec3f normal{0, 1, 0};
    Vec3f u_axis{1, 0, 0}, v_axis{0, 0, -1};
    int shape = -1;
};

// A planar polygon, convex or concave (simple or not: the even–odd rule decides inside), vertices
// in Geometry::polygon_vertices[first, first + count). Normal from Newell's method, so
// counter-clockwise vertices face the viewer. uv maps p to (p − origin)·(u_dual, v_dual) where
// u_edge, v_edge span the plane (a rectangle's edges give uv in [0,1]²).
struct Polygon {
    uint32_t first = 0, count = 0;
    Vec3f normal{0, 0, 1};
    Vec3f origin{0, 0, 0};
    Vec3f u_edge{1, 0, 0}, v_edge{0, 1, 0};
    int shape = -1;
};

// A bicubic Bézier patch, world space: P(u,v) = Σ_r Σ_c B_c(u) B_r(v) cp[4r + c]. The normal is
// ∂P/∂u × ∂P/∂v.
struct BezierPatch {
    Vec3f cp[16];
    int shape = -1;
};

struct Geometry {
    std::vector<TriangleMesh> meshes;
    std::vector<Sphere> spheres;
    std::vector<Quadric> quadrics;
    std::vector<Disk> disks;
    std::vector<Plane> planes;
    std::vector<Polygon> polygons;
    std::vector<Vec3f> polygon_vertices;
    std::vector<BezierPatch> patches;
    // Back-face culling, by shape id (Hit::shape): where cull_back_faces[shape] is set, a ray that
    // meets the shape's back face (d · ng > 0) passes through it, in every query of every
    // structure (make_intersector). Empty (the common case): nothing is culled, at no cost.
    std::vector<uint8_t> cull_back_faces;

    size_t triangle_count() const;
    Bounds3f bounds() const;  // of every bounded shape (planes excluded)
};

// The scene's shapes: meshes become world-space triangle meshes with the vertex normals the
// rasterizer uses (scene::tessellate, so shading agrees), spheres stay spheres, quads become
// 4-gons and boxes six of them (uv per face as scene/tessellate). Shapes whose material sets
// cull_back_faces (glTF doubleSided false) are culled (Geometry::cull_back_faces).
Geometry build_geometry(const scene::Scene& scene);

// Appending shapes. The polygon overload takes world-space vertices (at least 3, planar). The
// rectangle has corners corner, corner + u, corner + u + v, corner + v (normal u × v, uv in [0,1]²).
void append_polygon(Geometry& g, const std::vector<Vec3f>& vertices, int shape = -1);
void append_rectangle(Geometry& g, Vec3f corner, Vec3f u, Vec3f v, int shape = -1);
void append_disk(Geometry& g, Vec3f center, Vec3f normal, float radius, float inner_radius = 0,
                 int shape = -1);
void append_plane(Geometry& g, Vec3f point, Vec3f normal, int shape = -1);
void append_quadric(Geometry& g, Quadric q, int shape = -1);
void append_sphere(Geometry& g, Vec3f center, float radius, const Mat4& world_from_object = {},
                   int shape = -1);
void append_bezier_patch(Geometry& g, const Vec3f cp[16], int shape = -1);
// The Utah teapot (32 patches, Newell's data, z up) mapped by world_from_object.
void append_teapot(Geometry& g, const Mat4& world_from_object = {}, int shape = -1);

// Bézier evaluation shared by the intersector and the tests: position and both derivatives
// (scene/bezier.h, with the intersector's basis).
using scene::bezier_eval;

}  // namespace candela::accel
