// radiosity_bench: how the radiosity solvers scale with the element count on the Cornell box
// (issue "Radiosity"). For each element size it meshes scenes/cornell-box.json and solves it
//  * progressively (Cohen et al. 1988, hemicube form factors, one row per shooting patch:
//    patches × elements factors — O(n²) in the limit of patches ∝ elements, O(n·patches) here),
//  * hierarchically (Hanrahan et al. 1991, BF refinement with A_ε = element size²: O(n) links),
// both to the same criterion (unshot / change in power < 0.1 % of the emitted power), and prints
// a markdown table; --csv FILE also writes the figures for bench/radiosity_plot.
//
//   radiosity_bench [--sizes 0.16,0.05,0.016] [--threads N] [--csv FILE] [--scene PATH]
//
// Times are wall clock (steady_clock) and process CPU time (std::clock, all threads).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/io/load.h"
#include "candela/radiosity/hierarchical.h"
#include "candela/radiosity/mesh.h"
#include "candela/radiosity/solver.h"

using namespace candela;

namespace {

struct Row {
    std::string solver;
    float element_size;
    size_t elements, patches, factors;  // factors: matrix entries computed / links
    int iterations;
    float residual;
    double ff_s, total_s, cpu_s;
};

std::vector<float> parse_sizes(const std::string& s) {
    std::vector<float> out;
    for (size_t i = 0; i < s.size();) {
        size_t j = s.find(',', i);
        out.push_back(std::strtof(s.substr(i, j == std::string::npos ? j : j - i).c_str(), nullptr));
        i = j == std::string::npos ? s.size() : j + 1;
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    std::string scene_path = CANDELA_SOURCE_DIR "/scenes/cornell-box.json", csv;
    std::vector<float> sizes = {0.16f, 0.05f, 0.016f};
    int threads = 0;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "radiosity_bench: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--sizes") sizes = parse_sizes(next());
        else if (a == "--threads") threads = std::atoi(next().c_str());
        else if (a == "--csv") csv = next();
        else if (a == "--scene") scene_path = next();
        else {
            std::fprintf(stderr, "usage: radiosity_bench [--sizes a,b,c] [--threads N] [--csv FILE] [--scene PATH]\n");
            return 2;
        }
    }
    set_thread_count(threads);
    try {
        scene::Scene scene = io::load_scene(scene_path);
        std::vector<Row> rows;
        for (float s : sizes) {
            radiosity::MeshOptions mo;
            mo.element_size = s;
            {
                auto t0 = std::chrono::steady_clock::now();
                std::clock_t c0 = std::clock();
                radiosity::Mesh mesh = radiosity::build_mesh(scene, mo);
                radiosity::SolveOptions so;  // progressive, hemicube 128, threshold 1e-3
                radiosity::Solution sol = radiosity::solve(mesh, so);
                double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
                rows.push_back({"progressive", s, mesh.elements.size(), mesh.patches.size(),
                                mesh.patches.size() * mesh.elements.size(), sol.iterations,
                                sol.residual, sol.form_factor_seconds, wall, cpu});
            }
            {
                auto t0 = std::chrono::steady_clock::now();
                std::clock_t c0 = std::clock();
                radiosity::Mesh mesh = radiosity::build_mesh(scene, mo);
                radiosity::HierarchicalOptions ho;
                ho.min_area = s * s;
                ho.threshold = 1e-3f;
                radiosity::HierarchicalSolution hs = radiosity::solve_hierarchical(mesh, ho);
                double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
                rows.push_back({"hierarchical", s, hs.elements.size(), mesh.patches.size(), hs.links,
                                hs.iterations, hs.residual, hs.form_factor_seconds, wall, cpu});
            }
            const Row& p = rows[rows.size() - 2];
            const Row& h = rows.back();
            std::fprintf(stderr, "size %g: progressive %zu elements %.2f s, hierarchical %zu leaves %.2f s\n",
                         s, p.elements, p.total_s, h.elements, h.total_s);
        }
        std::printf("| solver | element size | elements | patches | form factors / links | "
                    "iterations | unshot or change | form factors (s) | total wall (s) | CPU (s) |\n");
        std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
        for (const Row& r : rows)
            std::printf("| %s | %g | %zu | %zu | %zu | %d | %.2g | %.2f | %.2f | %.2f |\n",
                        r.solver.c_str(), r.element_size, r.elements, r.patches, r.factors,
                        r.iterations, r.residual, r.ff_s, r.total_s, r.cpu_s);
        if (!csv.empty()) {
            FILE* f = std::fopen(csv.c_str(), "w");
            if (!f) throw Error(csv + ": cannot write");
            std::fprintf(f, "solver,element_size,elements,patches,factors,iterations,residual,ff_s,total_s,cpu_s\n");
            for (const Row& r : rows)
                std::fprintf(f, "%s,%g,%zu,%zu,%zu,%d,%g,%.4f,%.4f,%.4f\n", r.solver.c_str(),
                             r.element_size, r.elements, r.patches, r.factors, r.iterations,
                             r.residual, r.ff_s, r.total_s, r.cpu_s);
            std::fclose(f);
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "radiosity_bench: %s\n", e.what());
        return 2;
    }
    return 0;
}
