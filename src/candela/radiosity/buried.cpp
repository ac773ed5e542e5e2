#include "candela/radiosity/buried.h"

#include <cmath>
#include <memory>
#include <vector>

#include "candela/accel/geometry.h"
#include "candela/accel/intersector.h"

namespace candela::radiosity {

namespace {

// The mesh's patches as triangles (their corners in order: triangle normals are the patches').
std::unique_ptr<accel::Intersector> patch_intersector(const Mesh& mesh) {
    accel::Geometry g;
    accel::TriangleMesh tm;
    for (const Patch& patch : mesh.patches) {
        const uint32_t base = static_cast<uint32_t>(tm.positions.size());
        for (int k = 0; k < patch.poly.n; ++k) tm.positions.push_back(patch.poly.p[k]);
        for (int k = 1; k + 1 < patch.poly.n; ++k)
            tm.indices.insert(tm.indices.end(), {base, base + uint32_t(k), base + uint32_t(k) + 1});
    }
    g.meshes.push_back(std::move(tm));
    return accel::make_intersector(accel::Kind::kBvh, std::move(g));
}

bool buried(const accel::Intersector& accel, const Element& e, float eps) {
    const Vec3f n = e.normal;
    const Vec3f t = normalize(std::fabs(n.x) < 0.9f ? cross(n, Vec3f(1, 0, 0))
                                                     : cross(n, Vec3f(0, 1, 0)));
    const Vec3f b = cross(n, t);
    const Vec3f o = e.centroid + n * eps;
    auto back_face = [&](Vec3f d) {
        accel::Ray ray;
        ray.o = o;
        ray.d = d;
        ray.t_max = INFINITY;
        accel::Hit hit;
        return accel.intersect(ray, &hit) && dot(hit.ng, d) > 0;
    };
    if (!back_face(n)) return false;
    const float s = std::sqrt(3.0f) / 2, c = 0.5f;  // 60° from the normal
    for (int k = 0; k < 8; ++k) {
        const float phi = float(k) * (kPi / 4);
        if (!back_face(normalize(n * c + (t * std::cos(phi) + b * std::sin(phi)) * s)))
            return false;
    }
    return true;
}

}  // namespace

int isolate_buried_elements(Mesh& mesh) {
    if (mesh.elements.empty()) return 0;
    const auto accel = patch_intersector(mesh);
    const float eps = 1e-4f * mesh.scale;
    std::vector<bool> gone(mesh.elements.size());
    int buried_count = 0;
    for (size_t i = 0; i < mesh.elements.size(); ++i)
        if (buried(*accel, mesh.elements[i], eps)) gone[i] = true, ++buried_count;
    if (buried_count == 0) return 0;
    Mesh out;
    out.scale = mesh.scale;
    for (const Patch& patch : mesh.patches) {
        bool whole = true;
        for (int k = 0; k < patch.element_count; ++k)
            whole = whole && !gone[size_t(patch.first_element + k)];
        if (whole) {
            Patch p = patch;
            p.first_element = static_cast<int>(out.elements.size());
            for (int k = 0; k < patch.element_count; ++k) {
                Element e = mesh.elements[size_t(patch.first_element + k)];
                e.patch = static_cast<int>(out.patches.size());
                out.elements.push_back(e);
            }
            out.patches.push_back(p);
            continue;
        }
        for (int k = 0; k < patch.element_count; ++k) {
            Element e = mesh.elements[size_t(patch.first_element + k)];
            Patch p = patch;
            if (gone[size_t(patch.first_element + k)]) {
                // Kept (light maps and the display cover the whole surface) but inert.
                p.reflectance = Vec3f(0);
                p.emission = Vec3f(0);
                e.buried = true;
            }
            p.poly = e.poly;
            p.centroid = e.centroid;
            p.area = e.area;
            p.first_element = static_cast<int>(out.elements.size());
            p.element_count = 1;
            e.patch = static_cast<int>(out.patches.size());
            out.elements.push_back(e);
            out.patches.push_back(p);
        }
    }
    mesh = std::move(out);
    return buried_count;
}

}  // namespace candela::radiosity
