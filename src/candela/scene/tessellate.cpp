#include "candela/scene/tessellate.h"

#include <cmath>

#include "candela/scene/mesh_ops.h"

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

}  // namespace

Mesh tessellate(const Scene& scene, const Shape& shape, const TessellationOptions& options) {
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
