// Hierarchical radiosity (Hanrahan, Salzman & Aupperle 1991). Each patch of the mesh is the root
// of a quadtree (mesh.h split4); energy moves along links between nodes at whatever level the
// refinement oracle finds accurate enough, so an n-element solution needs O(n) links instead of
// the O(n²) form factors of the matrix and progressive solvers.
//
//  * Refine(p, q) (HSA91 §3, "BF refinement" §4.1): with the unoccluded estimate
//    F̃ = cos θ_p cos θ_q A_q / (π r² + A_q) between centroids, the pair is linked when the
//    radiance it could carry, ρ_p · B_q · F̃ (max over RGB), is below ε_BF times the brightest
//    emission, or when both nodes are at the minimum area; otherwise the larger node is split
//    and its children refined against the other.
//  * A link stores F_{p←q} = F_{dA(c_p) → q}, the exact point-to-polygon factor (form_factor.h)
//    at p's centroid, times the fraction of `visibility_rays` stratified rays from c_p to q that
//    arrive (the visibility estimate of HSA91 §5).
//  * Solve: gather Bg_p = ρ_p Σ_links F B_q at every node, then push–pull — gathered radiance
//    pushed down to the leaves, B = E + Bg summed on the way, area-averaged back up — repeated
//    until the change in power is below `threshold`. Then the links are rebuilt with the new B
//    (the oracle now sees bright reflectors too), at most `refinements` times or until no node
//    was split.
#pragma once

#include <vector>

#include "candela/radiosity/form_factor.h"
#include "candela/radiosity/mesh.h"

namespace candela::radiosity {

struct HierarchicalOptions {
    FormFactorOptions form_factors;  // unused but for the record; links are analytic × visibility
    float bf_epsilon = 2e-3f;        // ε_BF, relative to the brightest emission
    float min_area = 0;              // A_ε, world units²; 0 = total area × 2e-5
    int visibility_rays = 4;         // per link (rounded to a square)
    float threshold = 1e-3f;         // change in power / emitted power that ends a solve
    int max_iterations = 0;          // gather sweeps per solve; 0 = until converged
    int refinements = 3;             // refine–solve rounds after the first
};

struct HierarchicalSolution {
    std::vector<Element> elements;  // the leaves (Element::patch = their root patch)
    std::vector<Vec3f> radiance;    // per leaf
    size_t links = 0;
    size_t nodes = 0;
    int iterations = 0;             // gather sweeps, all rounds
    double max_row_sum = 0;         // the largest Σ F over a leaf's links and its ancestors'
                                    // (≈ 1 in a closed scene; a check on the link factors)
    float residual = 0;
    double form_factor_seconds = 0;  // refinement and link form factors
    double solve_seconds = 0;        // total
};

HierarchicalSolution solve_hierarchical(const Mesh& mesh, const HierarchicalOptions& options = {});

}  // namespace candela::radiosity
