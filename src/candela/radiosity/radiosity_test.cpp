// Radiosity solvers (furnace, progressive against the full matrix, hierarchical against both),
// meshing, display (nodal averaging, T-vertices), the solution file and the renderer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "candela/app/methods.h"
#include "candela/core/error.h"
#include "candela/io/load.h"
#include "candela/io/radiosity_solution.h"
#include "candela/radiosity/display.h"
#include "candela/radiosity/hierarchical.h"
#include "candela/radiosity/mesh.h"
#include "candela/radiosity/radiosity_renderer.h"
#include "candela/radiosity/solver.h"
#include "support/test_radiosity.h"

namespace candela::radiosity {
namespace {

using testing::quad;

// The inside of a w × 1 × 1 box; face 1 (the top) may glow alone.
Mesh box(Vec3f emission_all, Vec3f rho, bool light_on_top, float patch, float element) {
    Mesh mesh;
    const Vec3f c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                        {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    // floor (y=0), ceiling (y=1), back (z=0), front (z=1), left (x=0), right (x=1)
    const int faces[6][4] = {{0, 4, 5, 1}, {3, 2, 6, 7}, {0, 1, 2, 3},
                             {4, 7, 6, 5}, {0, 3, 7, 4}, {1, 5, 6, 2}};
    const Vec3f colour[6] = {rho, rho, rho, rho, rho * Vec3f(1, 0.3f, 0.3f),
                             rho * Vec3f(0.3f, 1, 0.3f)};
    for (int f = 0; f < 6; ++f) {
        Vec3f e = emission_all;
        if (light_on_top && f == 1) e = Vec3f(1.0f);
        Polygon q = quad(c[faces[f][0]], c[faces[f][1]], c[faces[f][2]], c[faces[f][3]]);
        add_surface(mesh, q, e, light_on_top ? colour[f] : rho, patch, element);
    }
    finish_mesh(mesh);
    return mesh;
}

SolveOptions options(SolverKind kind, FormFactorMethod m = FormFactorMethod::kAnalytic) {
    SolveOptions o;
    o.solver = kind;
    o.form_factors.method = m;
    o.form_factors.points = 2;
    o.form_factors.ray_samples = 16;
    o.form_factors.hemicube_resolution = 128;
    o.threshold = 1e-5f;
    o.ambient = false;
    return o;
}

// Area-weighted mean radiance of each patch.
std::vector<Vec3f> patch_means(const Mesh& mesh, const std::vector<Vec3f>& b) {
    std::vector<Vec3f> out(mesh.patches.size());
    for (size_t e = 0; e < mesh.elements.size(); ++e)
        out[mesh.elements[e].patch] +=
            b[e] * (mesh.elements[e].area / mesh.patches[mesh.elements[e].patch].area);
    return out;
}

TEST(Radiosity, FurnaceEveryMatrixSolver) {
    // A closed box of uniform ρ and emission E: B = E/(1 − ρ) everywhere.
    const float rho = 0.6f;
    Mesh mesh = box(Vec3f(1.0f), Vec3f(rho), false, 0.5f, 0.25f);
    for (SolverKind kind :
         {SolverKind::kJacobi, SolverKind::kGaussSeidel, SolverKind::kProgressive}) {
        for (FormFactorMethod m : {FormFactorMethod::kAnalytic, FormFactorMethod::kHemicube}) {
            // The hemicube's point samples break reciprocity A_p F_pe = A_e F_ep a little per
            // element (Cohen & Greenberg 1985 §6), so it is held to 3 % there; its rows still
            // sum to 1, so the total power is as tight as the analytic method's.
            const bool hemicube = m == FormFactorMethod::kHemicube;
            Solution s = solve(mesh, options(kind, m));
            for (const Vec3f& b : s.radiance)
                ASSERT_NEAR(b.y, 1 / (1 - rho), (hemicube ? 0.03 : 0.01) / (1 - rho))
                    << solver_name(kind) << " with " << method_name(m);
            EXPECT_NEAR(power(mesh, s.radiance) / (3 * mesh.total_area()), 1 / (1 - rho),
                        0.01 / (1 - rho));
        }
    }
}

TEST(Radiosity, FurnaceHierarchical) {
    const float rho = 0.6f;
    Mesh mesh = box(Vec3f(1.0f), Vec3f(rho), false, 0, 0);
    // Everything glows, so BF refinement works hardest here: ε_BF = 0.2 %, A_ε = 1 % of a face.
    HierarchicalOptions o;
    o.threshold = 1e-5f;
    o.bf_epsilon = 2e-3f;
    o.min_area = 0.01f;
    HierarchicalSolution s = solve_hierarchical(mesh, o);
    ASSERT_FALSE(s.radiance.empty());
    EXPECT_LT(s.max_row_sum, 1.01);
    for (const Vec3f& b : s.radiance) ASSERT_NEAR(b.x, 1 / (1 - rho), 0.015 / (1 - rho));
}

TEST(Radiosity, ProgressiveConvergesToFullMatrix) {
    Mesh mesh = box({}, Vec3f(0.7f), true, 0.5f, 0.25f);
    Solution full = solve(mesh, options(SolverKind::kJacobi));
    Solution gs = solve(mesh, options(SolverKind::kGaussSeidel));
    Solution prog = solve(mesh, options(SolverKind::kProgressive));
    EXPECT_LT(gs.iterations, full.iterations);  // Gauss–Seidel converges faster than Jacobi
    for (size_t e = 0; e < mesh.elements.size(); ++e)
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(prog.radiance[e][c], full.radiance[e][c], 2e-3f * (1 + full.radiance[e][c]));
            EXPECT_NEAR(gs.radiance[e][c], full.radiance[e][c], 2e-3f * (1 + full.radiance[e][c]));
        }
    // The ambient term makes an early progressive image closer in total to the converged one.
    SolveOptions early = options(SolverKind::kProgressive);
    early.max_iterations = 3;
    double without = power(mesh, solve(mesh, early).radiance);
    early.ambient = true;
    double with = power(mesh, solve(mesh, early).radiance);
    double converged = power(mesh, full.radiance);
    EXPECT_LT(std::fabs(with - converged), std::fabs(without - converged));
    EXPECT_NEAR(with, converged, 0.1 * converged);
}

TEST(Radiosity, HierarchicalAgreesWithProgressive) {
    Mesh mesh = box({}, Vec3f(0.7f), true, 0.5f, 0.125f);
    Solution prog = solve(mesh, options(SolverKind::kProgressive));
    HierarchicalOptions o;
    o.threshold = 1e-5f;
    o.bf_epsilon = 4e-3f;
    o.min_area = 0.004f;
    HierarchicalSolution hs = solve_hierarchical(mesh, o);
    // Compare per patch (the hierarchy's roots are the mesh's patches).
    std::vector<Vec3f> a = patch_means(mesh, prog.radiance), b(mesh.patches.size());
    for (size_t i = 0; i < hs.elements.size(); ++i)
        b[hs.elements[i].patch] += hs.radiance[i] * (hs.elements[i].area /
                                                     mesh.patches[hs.elements[i].patch].area);
    double err = 0, mean = 0;
    for (size_t p = 0; p < a.size(); ++p) {
        if (mesh.patches[p].emission.x > 0) continue;
        err += std::fabs(a[p].y - b[p].y);
        mean += a[p].y;
    }
    EXPECT_LT(err / mean, 0.05) << "mean relative difference per patch";
    EXPECT_GT(hs.elements.size(), mesh.patches.size());  // it refined somewhere
    EXPECT_GT(hs.links, 0u);
}

TEST(Radiosity, MeshMergesTrianglePairsIntoQuads) {
    scene::Scene scene;
    scene.materials.push_back({});
    scene::Shape q;
    q.type = scene::ShapeType::kQuad;
    q.u = {2, 0, 0};
    q.v = {0, 0, -1};
    scene.shapes.push_back(q);
    MeshOptions o;
    o.patch_size = 0.5f;
    o.element_size = 0.25f;
    Mesh mesh = build_mesh(scene, o);
    ASSERT_EQ(mesh.patches.size(), 8u);  // 4 × 2 quads, not triangles
    EXPECT_EQ(mesh.elements.size(), 32u);
    for (const Patch& p : mesh.patches) {
        EXPECT_EQ(p.poly.n, 4);
        EXPECT_NEAR(p.area, 0.25f, 1e-5f);
        EXPECT_NEAR(p.normal.y, 1.0f, 1e-5f);
    }
    EXPECT_NEAR(mesh.total_area(), 2.0f, 1e-4f);
}

TEST(Radiosity, DisplayAveragesAtNodesAndInsertsTVertices) {
    // A unit square of radiance 1 beside a square cut into 2 × 2 elements of radiance 3: the
    // middle of their shared edge is a T-vertex of the big one.
    Mesh mesh;
    add_surface(mesh, quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}), {}, Vec3f(0.5f));
    add_surface(mesh, quad({1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}), {}, Vec3f(0.5f), 0, 0.5f);
    finish_mesh(mesh);
    std::vector<Vec3f> b(mesh.elements.size(), Vec3f(3.0f));
    b[0] = Vec3f(1.0f);
    DisplayMesh d = make_display_mesh(mesh.elements, b, mesh.scale);
    EXPECT_EQ(d.t_vertices, 1);
    EXPECT_EQ(d.positions.size(), 11u);  // 4 + 3 × 3 − the 2 shared corners
    double area = 0;
    for (size_t t = 0; t < d.indices.size(); t += 3) {
        Vec3f p0 = d.positions[d.indices[t]], p1 = d.positions[d.indices[t + 1]],
              p2 = d.positions[d.indices[t + 2]];
        Vec3f n = cross(p1 - p0, p2 - p0);
        EXPECT_GT(n.z, 0) << "front faces keep their orientation";
        area += 0.5 * length(n);
    }
    EXPECT_NEAR(area, 2.0, 1e-5);
    for (size_t v = 0; v < d.positions.size(); ++v) {
        Vec3f p = d.positions[v];
        float expect = p.x < 0.5f ? 1.0f : p.x > 1.5f ? 3.0f : p.x > 1.25f ? 3.0f : 0;
        if (p.x == 1.0f) expect = (p.y == 0.5f) ? 3.0f : (1.0f + 0.25f * 3.0f) / 1.25f;
        if (expect > 0) {
            EXPECT_NEAR(d.radiance[v].x, expect, 1e-5f) << p.x << ", " << p.y;
        }
    }
}

TEST(Radiosity, SolutionFileRoundTrips) {
    Mesh mesh = box({}, Vec3f(0.5f), true, 0, 0.5f);
    SolutionFile f;
    f.info.push_back("solver test");
    f.element_radiance.assign(mesh.elements.size(), Vec3f(0.25f, 0.5f, 1.0f / 3));
    f.elements = mesh.elements;
    f.display = make_display_mesh(mesh.elements, f.element_radiance, mesh.scale);
    std::string path = (std::filesystem::temp_directory_path() / "candela_rad_test.rad").string();
    write_solution(path, f);
    SolutionFile g = read_solution(path);
    std::remove(path.c_str());
    ASSERT_EQ(g.info.size(), 1u);
    EXPECT_EQ(g.info[0], "solver test");
    ASSERT_EQ(g.display.positions.size(), f.display.positions.size());
    EXPECT_EQ(g.display.indices, f.display.indices);
    ASSERT_EQ(g.elements.size(), f.elements.size());
    for (size_t e = 0; e < g.elements.size(); ++e) {
        EXPECT_NEAR(g.elements[e].area, f.elements[e].area, 1e-6f);
        EXPECT_NEAR(g.element_radiance[e].z, 1.0f / 3, 1e-6f);
    }
    EXPECT_THROW(read_solution(path), Error);
}

// A short file claiming 2^28 triangles (the most a count may be) is an error at its end, without
// allocating for the count (fuzz_radiosity_solution found a 3 GB allocation;
// tests/fuzz/regressions).
TEST(Radiosity, SolutionCountsDoNotAllocateAhead) {
    std::string path = (std::filesystem::temp_directory_path() / "candela_rad_count.rad").string();
    {
        std::ofstream out(path);
        out << "candela-radiosity 1\nvertices 1\n0 0 0 1 1 1\ntriangles 268435456\n0 0 0\n";
    }
    try {
        read_solution(path);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("unexpected end of file"), std::string::npos)
            << e.what();
    }
    std::remove(path.c_str());
}

TEST(Radiosity, RendersTheCornellBoxWithColourBleeding) {
    scene::Scene scene = io::load_scene(CANDELA_SOURCE_DIR "/scenes/cornell-box.json");
    BakeResult r = bake(scene, testing::cornell_bake_options());
    EXPECT_GT(r.elements, 100);
    EXPECT_LT(r.residual, 0.01f);
    film::Film film = render_display(r.file.display, scene, 64, 64, 1);
    // The white back wall's left part is redder than its right part (red wall on the left).
    Vec3f left, right;
    for (int y = 16; y < 48; ++y) {
        left += film.at(18, y);
        right += film.at(46, y);
    }
    EXPECT_GT(left.x / left.y, right.x / right.y);
    EXPECT_GT(right.y / right.x, left.y / left.x);
    EXPECT_GT(left.y, 0.0f);
}

}  // namespace
}  // namespace candela::radiosity
