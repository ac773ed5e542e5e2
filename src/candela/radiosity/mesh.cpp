#include "candela/radiosity/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "candela/radiosity/buried.h"
#include "candela/scene/tessellate.h"

namespace candela::radiosity {

namespace {

constexpr int kMaxCuts = 1024;  // per side, so that a tiny size cannot exhaust memory

int cuts(float length, float size) {
    if (!(size > 0)) return 1;
    return std::clamp(static_cast<int>(std::ceil(length / size - 1e-4f)), 1, kMaxCuts);
}

Vec3f bilinear(const Polygon& q, float s, float t) {
    return q.p[0] * ((1 - s) * (1 - t)) + q.p[1] * (s * (1 - t)) + q.p[2] * (s * t) +
           q.p[3] * ((1 - s) * t);
}

Polygon make_poly(Vec3f a, Vec3f b, Vec3f c) {
    Polygon p;
    p.p[0] = a, p.p[1] = b, p.p[2] = c;
    p.n = 3;
    return p;
}

Polygon make_poly(Vec3f a, Vec3f b, Vec3f c, Vec3f d) {
    Polygon p;
    p.p[0] = a, p.p[1] = b, p.p[2] = c, p.p[3] = d;
    p.n = 4;
    return p;
}

Vec3f newell(const Polygon& poly) {
    Vec3f n;
    for (int i = 0; i < poly.n; ++i) n += cross(poly.p[i], poly.p[(i + 1) % poly.n]);
    return n;
}

// Whether triangles a and b (counter-clockwise) share an edge and together make a planar convex
// quad; if so, writes it counter-clockwise.
bool merge_to_quad(const Polygon& a, const Polygon& b, Polygon* quad) {
    for (int i = 0; i < 3; ++i) {
        Vec3f x = a.p[i], y = a.p[(i + 1) % 3], w = a.p[(i + 2) % 3];
        for (int j = 0; j < 3; ++j) {
            if (!(b.p[j] == y && b.p[(j + 1) % 3] == x)) continue;
            Vec3f z = b.p[(j + 2) % 3];
            Polygon q = make_poly(x, z, y, w);
            Vec3f na = normalize(newell(a)), nb = normalize(newell(b));
            if (dot(na, nb) < 0.9999f) return false;
            Vec3f n = normalize(na + nb);
            for (int k = 0; k < 4; ++k) {
                Vec3f e0 = q.p[(k + 1) % 4] - q.p[k], e1 = q.p[(k + 2) % 4] - q.p[(k + 1) % 4];
                if (dot(cross(e0, e1), n) <= 0) return false;
            }
            *quad = q;
            return true;
        }
    }
    return false;
}

// The corners from the lexicographically smallest one on, in their order: two polygons with the
// same key are one surface with one facing, listed twice. (A polygon and its mirror image — the
// two sides of a thin sheet — have different keys.)
std::array<float, 13> surface_key(const Polygon& poly) {
    auto less = [](Vec3f a, Vec3f b) {
        return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
    };
    int first = 0;
    for (int k = 1; k < poly.n; ++k)
        if (less(poly.p[k], poly.p[first])) first = k;
    std::array<float, 13> key{};
    key[0] = float(poly.n);
    for (int k = 0; k < poly.n; ++k) {
        Vec3f p = poly.p[(first + k) % poly.n];
        key[1 + 3 * k] = p.x, key[2 + 3 * k] = p.y, key[3 + 3 * k] = p.z;
    }
    return key;
}

}  // namespace

float area(const Polygon& poly) { return 0.5f * length(newell(poly)); }
Vec3f normal(const Polygon& poly) { return normalize(newell(poly)); }

Vec3f centroid(const Polygon& poly) {
    if (poly.n == 3) return (poly.p[0] + poly.p[1] + poly.p[2]) / 3.0f;
    float a0 = length(cross(poly.p[1] - poly.p[0], poly.p[2] - poly.p[0]));
    float a1 = length(cross(poly.p[2] - poly.p[0], poly.p[3] - poly.p[0]));
    Vec3f c0 = (poly.p[0] + poly.p[1] + poly.p[2]) / 3.0f;
    Vec3f c1 = (poly.p[0] + poly.p[2] + poly.p[3]) / 3.0f;
    return a0 + a1 > 0 ? (c0 * a0 + c1 * a1) / (a0 + a1) : c0;
}

Vec3f point_at(const Polygon& poly, float s, float t) {
    if (poly.n == 4) return bilinear(poly, s, t);
    float r = std::sqrt(s);
    return poly.p[0] * (1 - r) + poly.p[1] * (r * (1 - t)) + poly.p[2] * (r * t);
}

void split4(const Polygon& q, Polygon out[4]) {
    if (q.n == 3) {
        Vec3f m01 = (q.p[0] + q.p[1]) * 0.5f, m12 = (q.p[1] + q.p[2]) * 0.5f,
              m20 = (q.p[2] + q.p[0]) * 0.5f;
        out[0] = make_poly(q.p[0], m01, m20);
        out[1] = make_poly(m01, q.p[1], m12);
        out[2] = make_poly(m20, m12, q.p[2]);
        out[3] = make_poly(m01, m12, m20);
        return;
    }
    Vec3f m01 = (q.p[0] + q.p[1]) * 0.5f, m12 = (q.p[1] + q.p[2]) * 0.5f,
          m23 = (q.p[2] + q.p[3]) * 0.5f, m30 = (q.p[3] + q.p[0]) * 0.5f;
    Vec3f c = bilinear(q, 0.5f, 0.5f);
    out[0] = make_poly(q.p[0], m01, c, m30);
    out[1] = make_poly(m01, q.p[1], m12, c);
    out[2] = make_poly(c, m12, q.p[2], m23);
    out[3] = make_poly(m30, c, m23, q.p[3]);
}

std::vector<Polygon> subdivide(const Polygon& q, float size) {
    std::vector<Polygon> out;
    if (q.n == 4) {
        int nu = cuts(std::max(length(q.p[1] - q.p[0]), length(q.p[2] - q.p[3])), size);
        int nv = cuts(std::max(length(q.p[3] - q.p[0]), length(q.p[2] - q.p[1])), size);
        out.reserve(size_t(nu) * nv);
        for (int j = 0; j < nv; ++j)
            for (int i = 0; i < nu; ++i) {
                float s0 = float(i) / nu, s1 = float(i + 1) / nu;
                float t0 = float(j) / nv, t1 = float(j + 1) / nv;
                out.push_back(make_poly(bilinear(q, s0, t0), bilinear(q, s1, t0),
                                        bilinear(q, s1, t1), bilinear(q, s0, t1)));
            }
        return out;
    }
    float longest = std::max({length(q.p[1] - q.p[0]), length(q.p[2] - q.p[1]),
                              length(q.p[0] - q.p[2])});
    int n = cuts(longest, size);
    auto at = [&](int i, int j) {
        return q.p[0] + (q.p[1] - q.p[0]) * (float(i) / n) + (q.p[2] - q.p[0]) * (float(j) / n);
    };
    out.reserve(size_t(n) * n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i + j < n; ++i) {
            out.push_back(make_poly(at(i, j), at(i + 1, j), at(i, j + 1)));
            if (i + j + 2 <= n) out.push_back(make_poly(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)));
        }
    return out;
}

std::vector<Polygon> cells(const Polygon& q, int n) {
    n = std::clamp(n, 1, kMaxCuts);
    if (q.n == 4) {
        std::vector<Polygon> out;
        out.reserve(size_t(n) * n);
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                float s0 = float(i) / n, s1 = float(i + 1) / n;
                float t0 = float(j) / n, t1 = float(j + 1) / n;
                out.push_back(make_poly(bilinear(q, s0, t0), bilinear(q, s1, t0),
                                        bilinear(q, s1, t1), bilinear(q, s0, t1)));
            }
        return out;
    }
    float longest = std::max({length(q.p[1] - q.p[0]), length(q.p[2] - q.p[1]),
                              length(q.p[0] - q.p[2])});
    return subdivide(q, longest / n * (1 + 1e-3f));
}

float Mesh::total_area() const {
    double a = 0;
    for (const Patch& p : patches) a += p.area;
    return static_cast<float>(a);
}

int add_surface(Mesh& mesh, const Polygon& poly, Vec3f emission, Vec3f reflectance,
                float patch_size, float element_size, int shape) {
    int first = static_cast<int>(mesh.patches.size());
    for (const Polygon& pp : subdivide(poly, patch_size)) {
        Patch patch;
        patch.poly = pp;
        patch.normal = normal(pp);
        patch.centroid = centroid(pp);
        patch.area = area(pp);
        patch.emission = emission;
        patch.reflectance = reflectance;
        patch.shape = shape;
        patch.first_element = static_cast<int>(mesh.elements.size());
        for (const Polygon& ep : subdivide(pp, element_size)) {
            Element e;
            e.poly = ep;
            e.normal = patch.normal;
            e.centroid = centroid(ep);
            e.area = area(ep);
            e.patch = static_cast<int>(mesh.patches.size());
            if (e.area > 0) mesh.elements.push_back(e);
        }
        patch.element_count = static_cast<int>(mesh.elements.size()) - patch.first_element;
        if (patch.area > 0 && patch.element_count > 0) mesh.patches.push_back(patch);
    }
    return first;
}

void finish_mesh(Mesh& mesh) {
    Bounds3f b;
    for (const Patch& p : mesh.patches)
        for (int k = 0; k < p.poly.n; ++k) b.extend(p.poly.p[k]);
    float d = b.empty() ? 1.0f : length(b.diagonal());
    mesh.scale = d > 0 ? d : 1.0f;
}

namespace {

// Every input polygon of build_mesh, in order, once: calls add(q, emission, reflectance,
// patch_size, element_size, shape) for each, the back of a two-sided emitter included.
template <class Add>
void for_each_surface(const scene::Scene& scene, const MeshOptions& options, Add&& add) {
    Bounds3f bounds = scene.world_bounds();
    float diag = bounds.empty() ? 1.0f : length(bounds.diagonal());
    if (!(diag > 0)) diag = 1;
    float patch_size = options.patch_size > 0 ? options.patch_size : diag / 10;
    float element_size = options.element_size > 0 ? options.element_size : patch_size / 4;
    const scene::Material default_material;
    // Polygons already meshed. A surface listed twice (McGuire's CornellBox-Original.obj gives
    // each box a "bottom" face whose relative indices name one of its side faces again) is meshed
    // once: two coincident copies would each receive the full form factor from a ray cast (and
    // shoot it again, doubling that surface's reflection), while a hemicube's item buffer gives
    // every pixel to the copy drawn first and nothing to the other, whose zero radiosity the
    // display's nodal averaging then mixes into the shared vertices at half weight.
    std::set<std::array<float, 13>> meshed;
    for (size_t s = 0; s < scene.shapes.size(); ++s) {
        const scene::Shape& shape = scene.shapes[s];
        const bool known =
            shape.material >= 0 && shape.material < static_cast<int>(scene.materials.size());
        const scene::Material& mat = known ? scene.materials[shape.material] : default_material;
        Vec3f rho = min(max(mat.kd, Vec3f(0)), Vec3f(0.999f));
        Vec3f e = max(mat.ke, Vec3f(0));
        scene::Mesh m = scene::tessellate(scene, shape);
        const size_t nt = m.indices.size() / 3;
        const size_t nv = m.positions.size();
        auto tri = [&](size_t t, Polygon* out) {
            const uint32_t* id = &m.indices[t * 3];
            if (id[0] >= nv || id[1] >= nv || id[2] >= nv) return false;
            *out = make_poly(m.positions[id[0]], m.positions[id[1]], m.positions[id[2]]);
            return area(*out) > 1e-12f * diag * diag;
        };
        // Emitters shoot as one patch per polygon (their elements still receive), as lights did
        // in Cohen et al. 1988: a small light split into patches would take several shots.
        const float psize = max_component(e) > 0 ? 0.0f : patch_size;
        for (size_t t = 0; t < nt; ++t) {
            Polygon a, b, q;
            if (!tri(t, &a)) continue;
            if (t + 1 < nt && tri(t + 1, &b) && merge_to_quad(a, b, &q))
                ++t;
            else
                q = a;
            if (!meshed.insert(surface_key(q)).second) continue;  // a copy: the first one stays
            add(q, e, rho, psize, element_size, static_cast<int>(s));
            // An emitter that emits from both faces is also meshed facing the other way (the
            // same emission and reflectance): patches are one-sided.
            if (mat.emission_two_sided && max_component(e) > 0) {
                Polygon back = q;
                for (int k = 0; k < q.n; ++k) back.p[k] = q.p[q.n - 1 - k];
                if (meshed.insert(surface_key(back)).second)
                    add(back, e, rho, psize, element_size, static_cast<int>(s));
            }
        }
    }
}

// How many pieces subdivide(q, size) makes, without making them.
size_t piece_count(const Polygon& q, float size) {
    if (q.n == 4) {
        const size_t nu = size_t(cuts(std::max(length(q.p[1] - q.p[0]), length(q.p[2] - q.p[3])), size));
        const size_t nv = size_t(cuts(std::max(length(q.p[3] - q.p[0]), length(q.p[2] - q.p[1])), size));
        return nu * nv;
    }
    const float longest = std::max({length(q.p[1] - q.p[0]), length(q.p[2] - q.p[1]),
                                    length(q.p[0] - q.p[2])});
    const size_t n = size_t(cuts(longest, size));
    return n * n;
}

}  // namespace

MeshCounts count_mesh(const scene::Scene& scene, const MeshOptions& options) {
    MeshCounts c;
    for_each_surface(scene, options,
                     [&](const Polygon& q, Vec3f, Vec3f, float patch_size, float element_size, int) {
                         for (const Polygon& pp : subdivide(q, patch_size)) {
                             if (!(area(pp) > 0)) continue;
                             ++c.patches;
                             c.elements += piece_count(pp, element_size);
                         }
                     });
    return c;
}

Mesh build_mesh(const scene::Scene& scene, const MeshOptions& options) {
    Mesh mesh;
    for_each_surface(scene, options,
                     [&](const Polygon& q, Vec3f e, Vec3f rho, float patch_size,
                         float element_size, int shape) {
                         add_surface(mesh, q, e, rho, patch_size, element_size, shape);
                     });
    finish_mesh(mesh);
    isolate_buried_elements(mesh);  // the floor under a box (buried.h)
    return mesh;
}

}  // namespace candela::radiosity
