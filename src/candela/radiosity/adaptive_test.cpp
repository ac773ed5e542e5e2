// Adaptive subdivision (adaptive.h): refinement follows a step in radiosity and nothing else;
// the display of a mesh with mixed element sizes has no cracks (T-vertices joined, with a
// checker that is shown to catch one); a furnace (uniform B) splits nothing; on the Cornell box
// the new elements go mainly to the floor's shadows and the refined solution is closer to a
// uniformly fine one than the coarse start.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/load.h"
#include "candela/radiosity/adaptive.h"
#include "candela/radiosity/display.h"
#include "candela/radiosity/mesh.h"
#include "candela/radiosity/solver.h"
#include "support/test_radiosity.h"

namespace candela::radiosity {
namespace {

using testing::quad;

// Display edges that are cracks: an edge used by one triangle only whose segment overlaps
// (collinear, same facing) another such edge — one side of a T-junction that the other side
// does not share — plus any edge used by more than two triangles. A true boundary (the rim of a
// surface, or a crease, where the neighbour faces another way) is not a crack.
int cracks(const DisplayMesh& d, float eps) {
    struct Use {
        int count = 0;
        Vec3f normal;
    };
    std::map<std::pair<uint32_t, uint32_t>, Use> edges;
    for (size_t t = 0; t < d.indices.size(); t += 3) {
        const uint32_t* v = &d.indices[t];
        Vec3f n = normalize(cross(d.positions[v[1]] - d.positions[v[0]],
                                  d.positions[v[2]] - d.positions[v[0]]));
        for (int k = 0; k < 3; ++k) {
            Use& u = edges[std::minmax(v[k], v[(k + 1) % 3])];
            ++u.count;
            u.normal = n;
        }
    }
    std::vector<std::pair<std::pair<uint32_t, uint32_t>, Vec3f>> open;
    int bad = 0;
    for (const auto& [e, u] : edges) {
        if (u.count > 2) ++bad;
        if (u.count == 1) open.push_back({e, u.normal});
    }
    for (size_t i = 0; i < open.size(); ++i) {
        const Vec3f a = d.positions[open[i].first.first], b = d.positions[open[i].first.second];
        const Vec3f ab = b - a;
        const float len2 = dot(ab, ab);
        for (size_t j = 0; j < open.size(); ++j) {
            if (i == j || dot(open[i].second, open[j].second) < 0.9f) continue;
            const Vec3f c = d.positions[open[j].first.first], e = d.positions[open[j].first.second];
            float tc = dot(c - a, ab) / len2, te = dot(e - a, ab) / len2;
            if (length(c - a - ab * tc) > eps || length(e - a - ab * te) > eps) continue;
            if (std::min(std::max(tc, te), 1.0f) - std::max(std::min(tc, te), 0.0f) > 1e-3f) {
                ++bad;
                break;
            }
        }
    }
    return bad;
}

double display_area(const DisplayMesh& d) {
    double a = 0;
    for (size_t t = 0; t < d.indices.size(); t += 3)
        a += 0.5 * length(cross(d.positions[d.indices[t + 1]] - d.positions[d.indices[t]],
                                d.positions[d.indices[t + 2]] - d.positions[d.indices[t]]));
    return a;
}

void expect_grouped_by_patch(const Mesh& mesh) {
    int next = 0;
    for (size_t p = 0; p < mesh.patches.size(); ++p) {
        const Patch& patch = mesh.patches[p];
        ASSERT_EQ(patch.first_element, next);
        double a = 0;
        for (int e = patch.first_element; e < patch.first_element + patch.element_count; ++e) {
            ASSERT_EQ(mesh.elements[e].patch, int(p));
            a += mesh.elements[e].area;
        }
        EXPECT_NEAR(a, patch.area, 1e-4 * patch.area) << "the elements tile their patch";
        next += patch.element_count;
    }
    EXPECT_EQ(size_t(next), mesh.elements.size());
}

TEST(Adaptive, CrackCheckerCatchesAnUnjoinedTVertex) {
    // [0,1]² as two triangles beside [1,2]×[0,1] fanned around a vertex at (1, 0.5): the left
    // square's edge x = 1 passes the right one's vertex without using it.
    DisplayMesh d;
    d.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0.5f, 0}, {2, 0, 0}, {2, 1, 0}};
    d.indices = {0, 1, 2, 0, 2, 3, 1, 5, 4, 5, 6, 4, 4, 6, 2};
    EXPECT_GE(cracks(d, 1e-5f), 1);
    d.indices = {0, 1, 4, 0, 4, 2, 0, 2, 3, 1, 5, 4, 5, 6, 4, 4, 6, 2};  // joined
    EXPECT_EQ(cracks(d, 1e-5f), 0);
}

TEST(Adaptive, SplitsOnlyAlongAStepAndTheDisplayStaysWatertight) {
    // The unit square in patches of 0.5 and elements of 0.25, radiance 1 left of x = 0.3 and
    // 0.2 right of it (by element centroid): three rounds refine a strip along the step.
    Mesh mesh;
    add_surface(mesh, quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}), {}, Vec3f(0.5f), 0.5f,
                0.25f);
    finish_mesh(mesh);
    auto field = [](const Mesh& m) {
        std::vector<Vec3f> b;
        for (const Element& el : m.elements) b.push_back(Vec3f(el.centroid.x < 0.3f ? 1.0f : 0.2f));
        return b;
    };
    float size = 0.25f;
    for (int round = 0; round < 3; ++round) {
        std::vector<uint8_t> marked = elements_to_split(mesh, field(mesh), 0.1f, 0);
        int n = 0;
        for (size_t e = 0; e < marked.size(); ++e) {
            if (!marked[e]) continue;
            ++n;
            // Only elements with an edge on the step's far side of their neighbour: within one
            // element of the step, and only the smallest ones (the strip's own).
            EXPECT_LT(std::fabs(mesh.elements[e].centroid.x - 0.3f), size) << "round " << round;
            EXPECT_NEAR(std::sqrt(mesh.elements[e].area), size, 1e-4f);
        }
        // The strip is two elements wide along the whole height.
        EXPECT_EQ(n, 2 * int(std::lround(1 / size))) << "round " << round;
        EXPECT_EQ(split_elements(mesh, marked), n);
        expect_grouped_by_patch(mesh);
        size /= 2;
    }
    EXPECT_EQ(mesh.elements.size(), 16u + 3 * (8 + 16 + 32));
    // min_element_size stops it: the smallest elements (1/32) may not make pieces of 1/64.
    EXPECT_EQ(split_elements(mesh, elements_to_split(mesh, field(mesh), 0.1f, 1.0f / 60)), 0);
    // A threshold above the step's contrast (0.8 of the brightest) splits nothing.
    EXPECT_EQ(split_elements(mesh, elements_to_split(mesh, field(mesh), 0.85f, 0)), 0);

    DisplayMesh d = make_display_mesh(mesh.elements, field(mesh), mesh.scale);
    EXPECT_GT(d.t_vertices, 0);
    EXPECT_EQ(cracks(d, 1e-5f), 0);
    EXPECT_NEAR(display_area(d), 1.0, 1e-4);
    for (size_t t = 0; t < d.indices.size(); t += 3) {
        Vec3f n = cross(d.positions[d.indices[t + 1]] - d.positions[d.indices[t]],
                        d.positions[d.indices[t + 2]] - d.positions[d.indices[t]]);
        ASSERT_GT(n.z, 0) << "every triangle keeps the front facing";
    }
    // Stricter on a plane: every edge is shared by exactly two triangles except on the rim.
    std::map<std::pair<uint32_t, uint32_t>, int> uses;
    for (size_t t = 0; t < d.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k)
            ++uses[std::minmax(d.indices[t + k], d.indices[t + (k + 1) % 3])];
    for (const auto& [e, n] : uses) {
        Vec3f a = d.positions[e.first], b = d.positions[e.second];
        auto on = [](float u, float w) { return std::fabs(u - w) < 1e-6f; };
        bool rim = (on(a.x, 0) && on(b.x, 0)) || (on(a.x, 1) && on(b.x, 1)) ||
                   (on(a.y, 0) && on(b.y, 0)) || (on(a.y, 1) && on(b.y, 1));
        EXPECT_EQ(n, rim ? 1 : 2) << "edge (" << a.x << ", " << a.y << ") – (" << b.x << ", "
                                  << b.y << ")";
    }
}

TEST(Adaptive, AQuadBetweenSmallerNeighboursIsFannedFromItsCentre) {
    // Three unit squares in a row, the outer two cut 2 × 2: the middle one has a T-vertex on
    // two opposite edges, so every corner touches one; a fan from a corner would drop one.
    Mesh mesh;
    add_surface(mesh, quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}), {}, Vec3f(0.5f), 0, 0.5f);
    add_surface(mesh, quad({1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}), {}, Vec3f(0.5f));
    add_surface(mesh, quad({2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {2, 1, 0}), {}, Vec3f(0.5f), 0, 0.5f);
    finish_mesh(mesh);
    std::vector<Vec3f> b(mesh.elements.size(), Vec3f(1.0f));
    b[4] = Vec3f(3.0f);  // the middle square
    DisplayMesh d = make_display_mesh(mesh.elements, b, mesh.scale);
    EXPECT_EQ(d.t_vertices, 2);
    EXPECT_EQ(cracks(d, 1e-5f), 0);
    EXPECT_NEAR(display_area(d), 3.0, 1e-4);
    // 9 + 9 corners of the outer squares + the middle one's centre.
    ASSERT_EQ(d.positions.size(), 19u);
    const Vec3f centre = d.positions.back();
    EXPECT_NEAR(centre.x, 1.5f, 1e-6f);
    EXPECT_NEAR(centre.y, 0.5f, 1e-6f);
    // Its radiance is the mean of the middle square's four corners (each (3·1 + 1·0.25)/1.25).
    EXPECT_NEAR(d.radiance.back().x, (3.0f + 0.25f) / 1.25f, 1e-5f);
}

SolveOptions progressive(FormFactorMethod method) {
    SolveOptions o;
    o.solver = SolverKind::kProgressive;
    o.form_factors.method = method;
    o.form_factors.hemicube_resolution = 64;
    o.threshold = 0.01f;
    return o;
}

TEST(Adaptive, FurnaceSplitsNothingALitBoxDoes) {
    // A closed unit box of ρ = 0.6 glowing E = 1 everywhere: B = E/(1 − ρ) on every element,
    // no contrast, no split. The same box lit by its ceiling only has corners to refine.
    auto box = [](bool furnace) {
        Mesh mesh;
        const Vec3f c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
        const int faces[6][4] = {{0, 4, 5, 1}, {3, 2, 6, 7}, {0, 1, 2, 3},
                                 {4, 7, 6, 5}, {0, 3, 7, 4}, {1, 5, 6, 2}};
        for (int f = 0; f < 6; ++f) {
            Vec3f e = furnace || f == 1 ? Vec3f(1.0f) : Vec3f(0.0f);
            add_surface(mesh, quad(c[faces[f][0]], c[faces[f][1]], c[faces[f][2]], c[faces[f][3]]),
                        e, Vec3f(0.6f), 0.5f, 0.25f);
        }
        finish_mesh(mesh);
        return mesh;
    };
    MeshOptions mo;
    mo.adaptive_levels = 2;
    mo.adaptive_threshold = 0.1f;
    SolveOptions so = progressive(FormFactorMethod::kAnalytic);
    so.form_factors.points = 2;
    so.threshold = 1e-4f;
    Mesh furnace = box(true);
    const size_t before = furnace.elements.size();
    AdaptiveReport r;
    Solution s = solve_adaptive(furnace, so, mo, &r);
    EXPECT_TRUE(r.split.empty());
    EXPECT_EQ(r.solves, 1);
    EXPECT_EQ(furnace.elements.size(), before);
    for (const Vec3f& b : s.radiance) ASSERT_NEAR(b.y, 1 / (1 - 0.6f), 0.02f / (1 - 0.6f));

    Mesh lit = box(false);
    solve_adaptive(lit, so, mo, &r);
    ASSERT_FALSE(r.split.empty());
    EXPECT_GT(lit.elements.size(), before);
    expect_grouped_by_patch(lit);
    SolveOptions h = so;
    h.solver = SolverKind::kHierarchical;
    EXPECT_THROW(solve_adaptive(lit, h, mo), Error);
}

// The element of `mesh`'s patch p that contains x (the nearest centroid if rounding puts x on
// no element).
// The element of `mesh` that holds point x of a surface of normal n (else the nearest one
// facing the same way): the meshes compared need not have the same patches (buried.h splits
// some of them).
int element_at(const Mesh& mesh, Vec3f n, Vec3f x) {
    int best = 0;
    float best_d = INFINITY;
    for (size_t e = 0; e < mesh.elements.size(); ++e) {
        const Element& el = mesh.elements[e];
        if (dot(el.normal, n) < 0.999f) continue;
        const float d = length(el.centroid - x);
        if (std::fabs(dot(x - el.poly.p[0], el.normal)) < 1e-4f) {
            bool inside = true;
            for (int k = 0; k < el.poly.n && inside; ++k)
                inside = dot(cross(el.poly.p[(k + 1) % el.poly.n] - el.poly.p[k], x - el.poly.p[k]),
                             el.normal) >= -1e-7f;
            if (inside) return int(e);
        }
        if (d < best_d) best_d = d, best = int(e);
    }
    return best;
}

// Area-weighted mean |ΔY| between `mesh`'s solution and the fine reference's, sampled at the
// reference's element centroids (emitters left out).
double mean_difference(const Mesh& mesh, const std::vector<Vec3f>& b, const Mesh& ref,
                       const std::vector<Vec3f>& ref_b) {
    double sum = 0, area = 0;
    for (size_t e = 0; e < ref.elements.size(); ++e) {
        const Element& el = ref.elements[e];
        if (max_component(ref.patches[el.patch].emission) > 0) continue;
        int f = element_at(mesh, el.normal, el.centroid);
        sum += std::fabs(luminance(b[f]) - luminance(ref_b[e])) * el.area;
        area += el.area;
    }
    return sum / area;
}

TEST(Adaptive, CornellBoxRefinesTheShadowsAndApproachesTheFineSolution) {
    scene::Scene scene = io::load_scene(CANDELA_SOURCE_DIR "/scenes/cornell-box.json");
    MeshOptions mo;
    mo.patch_size = 0.5f;
    mo.element_size = 0.25f;
    mo.adaptive_levels = 2;
    mo.adaptive_threshold = 0.1f;
    // Ray-cast form factors: a 64² hemicube's aliasing on the fine elements (0.06 m seen from
    // 2 m is about one pixel) is larger than the discretisation error measured here (mean |ΔY|
    // coarse 0.0149, adaptive 0.0160 with it; 0.0105 and 0.0095 at 128²).
    SolveOptions so = progressive(FormFactorMethod::kRayCast);
    so.form_factors.ray_samples = 8;  // half the default: the fine reference dominates the time
    const Mesh coarse = build_mesh(scene, mo);
    const Solution coarse_b = solve(coarse, so);
    Mesh adaptive = coarse;
    AdaptiveReport report;
    const Solution adaptive_b = solve_adaptive(adaptive, so, mo, &report);
    ASSERT_EQ(report.split.size(), 2u);
    expect_grouped_by_patch(adaptive);
    // The reference: every element as small as the finest adaptive ones.
    MeshOptions fine = mo;
    fine.element_size = mo.element_size / 4;
    // (Its patches are the coarse mesh's, but for those that hold elements buried under the
    // blocks: one patch per element there, radiosity/buried.h.)
    const Mesh ref = build_mesh(scene, fine);
    const Solution ref_b = solve(ref, so);

    // Where the new elements went: the floor (its shadows under the blocks) against the back
    // wall's upper half, which is lit smoothly (half the floor's area).
    auto count = [](const Mesh& m, auto&& where) {
        int n = 0;
        for (const Element& el : m.elements) n += where(el) ? 1 : 0;
        return n;
    };
    auto on_floor = [](const Element& el) { return el.normal.y > 0.9f && el.centroid.y < 0.05f; };
    auto back_upper = [](const Element& el) {
        return el.normal.z > 0.9f && el.centroid.z < -0.95f && el.centroid.y > 0.99f;
    };
    const int floor_new = count(adaptive, on_floor) - count(coarse, on_floor);
    const int back_new = count(adaptive, back_upper) - count(coarse, back_upper);
    EXPECT_GT(floor_new, 0);
    EXPECT_GT(floor_new, 2 * back_new) << "floor " << floor_new << ", back wall's top " << back_new;

    const double err_coarse = mean_difference(coarse, coarse_b.radiance, ref, ref_b.radiance);
    const double err_adaptive = mean_difference(adaptive, adaptive_b.radiance, ref, ref_b.radiance);
    // Measured 0.0058 → 0.0048: the unrefined elements (most of the area) are the coarse ones.
    EXPECT_LT(err_adaptive, 0.9 * err_coarse)
        << "mean |ΔY| to the fine solution: coarse " << err_coarse << ", adaptive " << err_adaptive;
    // ... with far fewer elements than the fine mesh.
    EXPECT_LT(adaptive.elements.size(), ref.elements.size() / 2);
    std::printf("[ adaptive ] elements coarse %zu adaptive %zu fine %zu; split %d, %d; "
                "floor +%d back-top +%d; mean |dY| coarse %.4f adaptive %.4f\n",
                coarse.elements.size(), adaptive.elements.size(), ref.elements.size(),
                report.split[0], report.split[1], floor_new, back_new, err_coarse, err_adaptive);

    // Its display joins every T-vertex.
    DisplayMesh d = make_display_mesh(adaptive.elements, adaptive_b.radiance, adaptive.scale);
    EXPECT_GT(d.t_vertices, 0);
    EXPECT_EQ(cracks(d, 1e-5f * adaptive.scale), 0);
}

}  // namespace
}  // namespace candela::radiosity
