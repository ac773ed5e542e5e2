// Radiosity solvers over a patch/element mesh (mesh.h), RGB throughout, radiance units.
//
// Element e gathers from every patch q:  B_e = E_e + ρ_e Σ_q F_{e→q} B_q,  B_q = Σ_{e∈q} A_e B_e
// / A_q, with F_{e→q} = F_{q→e} A_q / A_e (Cohen, Greenberg, Immel & Brock 1986, eq. 5), so one
// matrix of patch-to-element factors serves every solver:
//  * Jacobi and Gauss–Seidel gathering on the full matrix (Cohen & Greenberg 1985): all rows
//    computed first (in parallel), then sweeps until the change in power falls below the
//    threshold. Gauss–Seidel updates patches in place, patch by patch.
//  * Progressive refinement (Cohen, Chen, Wallace & Greenberg 1988): repeatedly the patch with
//    the most unshot power ΔB_p A_p shoots it to every element, ΔB_e = ρ_e ΔB_p F_{p→e} A_p / A_e
//    (eq. 2 with reciprocity), one row of form factors per shot (computed when first needed and
//    kept). The display adds the ambient term ρ_e·A, A = R Σ ΔB_p A_p / Σ A_p with
//    R = 1/(1 − ρ_avg), ρ_avg the area-weighted mean reflectance (eqs. 4–6). Converged when the
//    unshot power is below `threshold` of the emitted power.
//  * Hierarchical radiosity (hierarchical.h) has its own mesh of links and is driven from there.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "candela/radiosity/form_factor.h"
#include "candela/radiosity/mesh.h"
#include "candela/render/team.h"

namespace candela::radiosity {

enum class SolverKind { kJacobi, kGaussSeidel, kProgressive, kHierarchical };

// "jacobi", "gauss-seidel", "progressive", "hierarchical"; throws candela::Error naming them.
SolverKind parse_solver(const std::string& name);
const char* solver_name(SolverKind kind);

struct SolveOptions {
    SolverKind solver = SolverKind::kProgressive;
    FormFactorOptions form_factors;
    float threshold = 1e-3f;  // unshot (progressive) or change (Jacobi, G–S) / emitted power
    int max_iterations = 0;   // shots or sweeps; 0 = until converged (at most 100 000)
    bool ambient = true;      // progressive: add the ambient term to the displayed radiance
    bool progress = false;    // a progress bar on stderr
    // Several processes (render/team.h, MPI ranks): the form factors are split by patch ranges,
    // each rank computing the rows of its contiguous share of the patches, and the rows are
    // exchanged (all-gathered), so every rank holds the matrix one process would compute and
    // solves it itself, to the same bits. The progressive solver then computes every row up
    // front instead of the shooters' alone. Null: one process.
    render::Team* team = nullptr;
};

struct Solution {
    std::vector<Vec3f> radiance;       // per element, as displayed (ambient included)
    std::vector<Vec3f> unshot;         // per patch (progressive), radiance units
    int iterations = 0;                // shots or sweeps done
    float residual = 0;                // unshot or last change, as a fraction of emitted power
    double form_factor_seconds = 0;
    double solve_seconds = 0;          // total, form factors included
};

// The patch-to-element form factor matrix, rows computed on demand (thread-safe per row: a
// row is computed once). Memory: patches × elements floats.
class FormFactorMatrix {
public:
    FormFactorMatrix(const Mesh& mesh, const FormFactorOptions& options);
    const std::vector<float>& row(int p);
    // Every row, in parallel; with a team of several ranks each rank computes its share of the
    // patches' rows and every rank gets all of them (SolveOptions::team).
    void compute_all(bool progress = false, render::Team* team = nullptr);
    bool computed(size_t p) const { return !rows_[p].empty(); }
    double seconds() const { return seconds_; }
    const FormFactors& form_factors() const { return ff_; }

private:
    const Mesh& mesh_;
    FormFactors ff_;
    std::vector<std::vector<float>> rows_;
    double seconds_ = 0;
};

Solution solve_jacobi(const Mesh& mesh, FormFactorMatrix& F, const SolveOptions& options,
                      bool gauss_seidel = false);
Solution solve_progressive(const Mesh& mesh, FormFactorMatrix& F, const SolveOptions& options);

// Dispatches on options.solver for the matrix solvers (kHierarchical: see hierarchical.h).
Solution solve(const Mesh& mesh, const SolveOptions& options);

// Total power leaving the surfaces with radiance B per element: Σ A_e B_e (summed over RGB).
double power(const Mesh& mesh, const std::vector<Vec3f>& element_radiance);

}  // namespace candela::radiosity
