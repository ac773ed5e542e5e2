#include "candela/radiosity/adaptive.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "candela/core/error.h"
#include "candela/core/progress.h"

namespace candela::radiosity {

namespace {

constexpr float kSameFacingCos = 0.9f;  // as the display's welding (display.cpp)

float longest_edge(const Polygon& poly) {
    float l = 0;
    for (int k = 0; k < poly.n; ++k) l = std::max(l, length(poly.p[(k + 1) % poly.n] - poly.p[k]));
    return l;
}

// Element edges (id = element · 4 + corner) binned by the grid cells their bounds overlap.
class EdgeGrid {
public:
    explicit EdgeGrid(float cell) : inv_(1.0f / cell) {}
    int64_t coord(float v) const { return static_cast<int64_t>(std::floor(v * inv_)); }
    static uint64_t key(int64_t x, int64_t y, int64_t z) {
        constexpr uint64_t m = (1u << 21) - 1;
        return (uint64_t(x) & m) | ((uint64_t(y) & m) << 21) | ((uint64_t(z) & m) << 42);
    }
    void insert(Vec3f lo, Vec3f hi, uint32_t id) {
        for (int64_t z = coord(lo.z); z <= coord(hi.z); ++z)
            for (int64_t y = coord(lo.y); y <= coord(hi.y); ++y)
                for (int64_t x = coord(lo.x); x <= coord(hi.x); ++x) cells_[key(x, y, z)].push_back(id);
    }
    const std::vector<uint32_t>* at(Vec3f p) const {
        auto it = cells_.find(key(coord(p.x), coord(p.y), coord(p.z)));
        return it == cells_.end() ? nullptr : &it->second;
    }

private:
    float inv_;
    std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

}  // namespace

std::vector<uint8_t> elements_to_split(const Mesh& mesh, std::span<const Vec3f> radiance,
                                       float threshold, float min_element_size) {
    const size_t ne = mesh.elements.size();
    std::vector<uint8_t> split(ne, 0);
    if (ne == 0 || radiance.size() < ne) return split;
    // Reflected luminance per element, and the scene's largest.
    std::vector<float> y(ne);
    float top = 0;
    for (size_t e = 0; e < ne; ++e) {
        const Patch& patch = mesh.patches[mesh.elements[e].patch];
        y[e] = luminance(radiance[e] - patch.emission);
        if (std::isfinite(y[e])) top = std::max(top, y[e]);
    }
    if (!(top > 0)) return split;
    const float limit = threshold * top;
    const float eps = 1e-5f * mesh.scale;
    // Halves at least min_element_size long, and never below the welding tolerance's reach.
    const float min_split = std::max(2 * min_element_size, 1e2f * eps) * (1 - 1e-3f);
    std::vector<float> sizes;
    sizes.reserve(ne);
    for (const Element& el : mesh.elements) sizes.push_back(std::sqrt(el.area));
    std::nth_element(sizes.begin(), sizes.begin() + ne / 2, sizes.end());
    EdgeGrid grid(std::max(sizes[ne / 2], eps * 16));
    for (size_t e = 0; e < ne; ++e) {
        const Polygon& poly = mesh.elements[e].poly;
        for (int k = 0; k < poly.n; ++k) {
            Vec3f a = poly.p[k], b = poly.p[(k + 1) % poly.n];
            grid.insert(min(a, b) - Vec3f(eps), max(a, b) + Vec3f(eps), uint32_t(e * 4 + k));
        }
    }
    // An edge's midpoint lying on another element's edge (same facing) makes the two
    // neighbours: equal edges find each other, a small element's edge finds the larger one's.
    for (size_t e = 0; e < ne; ++e) {
        const Element& el = mesh.elements[e];
        for (int k = 0; k < el.poly.n; ++k) {
            const Vec3f m = (el.poly.p[k] + el.poly.p[(k + 1) % el.poly.n]) * 0.5f;
            const std::vector<uint32_t>* ids = grid.at(m);
            if (!ids) continue;
            for (uint32_t id : *ids) {
                const size_t f = id / 4;
                if (f == e) continue;
                const Element& other = mesh.elements[f];
                if (dot(other.normal, el.normal) <= kSameFacingCos) continue;
                const int j = int(id % 4);
                const Vec3f a = other.poly.p[j], d = other.poly.p[(j + 1) % other.poly.n] - a;
                const float len2 = dot(d, d);
                if (!(len2 > 0)) continue;
                const float t = dot(m - a, d) / len2;
                if (t <= 0 || t >= 1 || length(m - a - d * t) > 2 * eps) continue;
                if (!(std::fabs(y[e] - y[f]) > limit)) continue;
                split[e] = split[e] || longest_edge(el.poly) >= min_split;
                split[f] = split[f] || longest_edge(other.poly) >= min_split;
            }
        }
    }
    return split;
}

int split_elements(Mesh& mesh, std::span<const uint8_t> split) {
    std::vector<Element> out;
    out.reserve(mesh.elements.size() +
                3 * size_t(std::count(split.begin(), split.end(), uint8_t(1))));
    int count = 0;
    for (size_t p = 0; p < mesh.patches.size(); ++p) {
        Patch& patch = mesh.patches[p];
        const int first = static_cast<int>(out.size());
        for (int e = patch.first_element; e < patch.first_element + patch.element_count; ++e) {
            const Element& el = mesh.elements[e];
            if (size_t(e) >= split.size() || !split[e]) {
                out.push_back(el);
                continue;
            }
            Polygon pieces[4];
            split4(el.poly, pieces);
            for (const Polygon& piece : pieces) {
                Element child;
                child.poly = piece;
                child.normal = el.normal;
                child.centroid = centroid(piece);
                child.area = area(piece);
                child.patch = static_cast<int>(p);
                child.buried = el.buried;
                if (child.area > 0) out.push_back(child);
            }
            ++count;
        }
        patch.first_element = first;
        patch.element_count = static_cast<int>(out.size()) - first;
    }
    mesh.elements = std::move(out);
    return count;
}

Solution solve_adaptive(Mesh& mesh, const SolveOptions& options, const MeshOptions& mesh_options,
                        AdaptiveReport* report) {
    if (options.solver == SolverKind::kHierarchical)
        throw Error("adaptive subdivision works with the progressive, jacobi and gauss-seidel "
                    "solvers; the hierarchical solver refines its own quadtrees");
    AdaptiveReport local;
    AdaptiveReport& r = report ? *report : local;
    r = {};
    double ff_seconds = 0, seconds = 0;
    Solution sol;
    for (int level = 0;; ++level) {
        sol = solve(mesh, options);
        ++r.solves;
        ff_seconds += sol.form_factor_seconds;
        seconds += sol.solve_seconds;
        if (level >= mesh_options.adaptive_levels || cancelled()) break;
        std::vector<uint8_t> marked = elements_to_split(
            mesh, sol.radiance, mesh_options.adaptive_threshold, mesh_options.min_element_size);
        const int n = split_elements(mesh, marked);
        if (n == 0) break;
        r.split.push_back(n);
    }
    sol.form_factor_seconds = ff_seconds;
    sol.solve_seconds = seconds;
    return sol;
}

}  // namespace candela::radiosity
