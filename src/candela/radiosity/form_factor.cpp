#include "candela/radiosity/form_factor.h"

#include <bit>
#include <cmath>

#include "candela/accel/intersector.h"
#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/radiosity/hemicube.h"
#include "candela/trace/sampler.h"

namespace candela::radiosity {

namespace {

constexpr int64_t kChunk = 64;  // elements per parallel task

// Sutherland–Hodgman: the part of `in` with dot(p − x, n) ≥ 0.
int clip_to_hemisphere(const Polygon& in, Vec3f x, Vec3f n, Vec3f out[8]) {
    int m = 0;
    for (int k = 0; k < in.n; ++k) {
        Vec3f a = in.p[k], b = in.p[(k + 1) % in.n];
        float da = dot(a - x, n), db = dot(b - x, n);
        if (da >= 0) out[m++] = a;
        if ((da >= 0) != (db >= 0)) out[m++] = a + (b - a) * (da / (da - db));
    }
    return m;
}

}  // namespace

FormFactorMethod parse_form_factor_method(const std::string& name) {
    if (name == "hemicube") return FormFactorMethod::kHemicube;
    if (name == "raycast" || name == "ray-cast") return FormFactorMethod::kRayCast;
    if (name == "analytic") return FormFactorMethod::kAnalytic;
    throw Error("unknown form-factor method \"" + name + "\" (available: hemicube, raycast, analytic)");
}

const char* method_name(FormFactorMethod method) {
    switch (method) {
        case FormFactorMethod::kHemicube: return "hemicube";
        case FormFactorMethod::kRayCast: return "raycast";
        case FormFactorMethod::kAnalytic: return "analytic";
    }
    return "?";
}

float point_to_polygon(Vec3f x, Vec3f n, const Polygon& poly) {
    // Only the polygon's front side radiates towards x.
    if (dot(normal(poly), x - poly.p[0]) <= 0) return 0;
    Vec3f v[8];
    int m = clip_to_hemisphere(poly, x, n, v);
    if (m < 3) return 0;
    double sum = 0;
    for (int k = 0; k < m; ++k) {
        Vec3f r0 = normalize(v[k] - x), r1 = normalize(v[(k + 1) % m] - x);
        Vec3f c = cross(r0, r1);
        float s = length(c);
        if (s <= 0) continue;
        float gamma = std::atan2(s, dot(r0, r1));  // the angle the edge subtends at x
        sum += double(gamma) * dot(n, c) / s;
    }
    return static_cast<float>(std::fabs(sum) / (2.0 * kPi));
}

FormFactors::FormFactors(const Mesh& mesh, const FormFactorOptions& options)
    : mesh_(mesh), options_(options) {
    options_.points = std::max(1, options_.points);
    options_.ray_samples = std::max(1, options_.ray_samples);
    if (options_.method == FormFactorMethod::kHemicube) {
        hemicube_ = std::make_unique<Hemicube>(mesh, options_.hemicube_resolution);
    } else {
        // Visibility against the patches (the same surfaces as the elements, fewer triangles).
        accel::Geometry g;
        accel::TriangleMesh tm;
        for (size_t p = 0; p < mesh.patches.size(); ++p) {
            const Polygon& poly = mesh.patches[p].poly;
            uint32_t base = static_cast<uint32_t>(tm.positions.size());
            for (int k = 0; k < poly.n; ++k) tm.positions.push_back(poly.p[k]);
            for (int k = 1; k + 1 < poly.n; ++k)
                tm.indices.insert(tm.indices.end(), {base, base + k, base + k + 1});
        }
        g.meshes.push_back(std::move(tm));
        accel_ = accel::make_intersector(accel::Kind::kBvh, std::move(g));
        const int side =
            std::max(1, static_cast<int>(std::lround(std::sqrt(float(options_.ray_samples)))));
        cells_.reserve(mesh.patches.size());
        for (const Patch& patch : mesh.patches) cells_.push_back(cells(patch.poly, side));
    }
}

FormFactors::~FormFactors() = default;

float FormFactors::ray_cast(Vec3f x, Vec3f n, int p, uint32_t seed) const {
    const Patch& patch = mesh_.patches[p];
    double sum = 0;
    const std::vector<Polygon>& cells = cells_[p];
    for (size_t k = 0; k < cells.size(); ++k) {
        const Polygon& cell = cells[k];
        const float da = area(cell);
        Vec3f y = point_at(cell, trace::hash01(seed, uint32_t(k), 1),
                           trace::hash01(seed, uint32_t(k), 2));
        Vec3f d = y - x;
        float r2 = dot(d, d);
        if (!(r2 > 0)) continue;
        float r = std::sqrt(r2);
        float cx = dot(n, d) / r, cy = -dot(patch.normal, d) / r;
        if (cx <= 0 || cy <= 0) continue;
        accel::Ray ray = accel::spawn_ray_to(x, n, y);
        if (accel_->occluded(ray, ray.t_max)) continue;
        // Wallace et al. 1989, eq. 8: the cell as a disc facing x. The disc underestimates by
        // 1/(1 + ΔA/πr²), so closer than 8 cell sizes the cell's exact factor is used instead.
        sum += r2 < 64 * da ? point_to_polygon(x, n, cell) : cx * cy * da / (kPi * r2 + da);
    }
    return static_cast<float>(sum);
}

void FormFactors::points(const Polygon& poly, std::vector<std::pair<Vec3f, float>>* out) const {
    out->clear();
    std::vector<Polygon> c = cells(poly, options_.points);
    float total = 0;
    for (const Polygon& q : c) total += area(q);
    for (const Polygon& q : c) out->emplace_back(centroid(q), total > 0 ? area(q) / total : 0);
}

bool FormFactors::unoccluded(Vec3f x, Vec3f n, int p) const {
    const Patch& patch = mesh_.patches[p];
    for (int k = -1; k < patch.poly.n; ++k) {
        Vec3f y = k < 0 ? patch.centroid : lerp(patch.poly.p[k], patch.centroid, 0.01f);
        if (dot(y - x, n) <= 0) continue;
        accel::Ray ray = accel::spawn_ray_to(x, n, y);
        if (accel_->occluded(ray, ray.t_max)) return false;
    }
    return true;
}

float FormFactors::point_to_patch(Vec3f x, Vec3f n, int p) const {
    if (options_.method == FormFactorMethod::kAnalytic && unoccluded(x, n, p))
        return point_to_polygon(x, n, mesh_.patches[p].poly);
    uint32_t seed = uint32_t(p) * 9781u ^ std::bit_cast<uint32_t>(x.x) ^
                    std::bit_cast<uint32_t>(x.y) * 3u ^ std::bit_cast<uint32_t>(x.z) * 7u;
    return ray_cast(x, n, p, seed);
}

void FormFactors::row(int p, std::span<float> out) const {
    std::fill(out.begin(), out.end(), 0.0f);
    const Patch& patch = mesh_.patches[p];
    if (hemicube_) {
        std::vector<std::pair<Vec3f, float>> pts;
        points(patch.poly, &pts);
        for (const auto& [x, w] : pts) hemicube_->accumulate(x, patch.normal, w, out);
    } else {
        const int64_t ne = static_cast<int64_t>(mesh_.elements.size());
        parallel_for((ne + kChunk - 1) / kChunk, [&](int64_t c) {
            std::vector<std::pair<Vec3f, float>> pts;
            for (int64_t e = c * kChunk; e < std::min(ne, (c + 1) * kChunk); ++e) {
                const Element& el = mesh_.elements[e];
                if (el.patch == p) continue;
                // Nothing passes between surfaces that face away from each other.
                bool ahead = false, facing = false;
                for (int k = 0; k < el.poly.n; ++k)
                    ahead |= dot(el.poly.p[k] - patch.centroid, patch.normal) > 0;
                for (int k = 0; k < patch.poly.n; ++k)
                    facing |= dot(patch.poly.p[k] - el.centroid, el.normal) > 0;
                if (!ahead || !facing) continue;
                double sum = 0;
                points(el.poly, &pts);
                for (size_t k = 0; k < pts.size(); ++k) {
                    const auto& [x, w] = pts[k];
                    if (options_.method == FormFactorMethod::kAnalytic &&
                        unoccluded(x, el.normal, p)) {
                        sum += w * point_to_polygon(x, el.normal, patch.poly);
                    } else {
                        sum += w * ray_cast(x, el.normal, p,
                                            uint32_t(e) * 7919u + uint32_t(p) * 104729u +
                                                uint32_t(k));
                    }
                }
                // Reciprocity: F_{p→e} = (A_e / A_p) F_{e→p}.
                out[e] = static_cast<float>(sum) * el.area / patch.area;
            }
        });
    }
    for (int e = patch.first_element; e < patch.first_element + patch.element_count; ++e)
        out[e] = 0;
}

}  // namespace candela::radiosity
