#include "candela/radiosity/solver.h"

#include <chrono>
#include <cmath>
#include <cstring>

#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"

namespace candela::radiosity {

namespace {

constexpr int kMaxIterations = 100000;
constexpr int64_t kChunk = 256;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

float sum3(Vec3f v) { return v.x + v.y + v.z; }

double emitted_power(const Mesh& mesh) {
    double p = 0;
    for (const Patch& patch : mesh.patches) p += double(sum3(patch.emission)) * patch.area;
    return p;
}

}  // namespace

SolverKind parse_solver(const std::string& name) {
    if (name == "jacobi") return SolverKind::kJacobi;
    if (name == "gauss-seidel" || name == "gauss_seidel") return SolverKind::kGaussSeidel;
    if (name == "progressive") return SolverKind::kProgressive;
    if (name == "hierarchical") return SolverKind::kHierarchical;
    throw Error("unknown radiosity solver \"" + name +
                "\" (available: progressive, jacobi, gauss-seidel, hierarchical)");
}

const char* solver_name(SolverKind kind) {
    switch (kind) {
        case SolverKind::kJacobi: return "jacobi";
        case SolverKind::kGaussSeidel: return "gauss-seidel";
        case SolverKind::kProgressive: return "progressive";
        case SolverKind::kHierarchical: return "hierarchical";
    }
    return "?";
}

double power(const Mesh& mesh, const std::vector<Vec3f>& b) {
    double p = 0;
    for (size_t e = 0; e < mesh.elements.size() && e < b.size(); ++e)
        p += double(sum3(b[e])) * mesh.elements[e].area;
    return p;
}

FormFactorMatrix::FormFactorMatrix(const Mesh& mesh, const FormFactorOptions& options)
    : mesh_(mesh), ff_(mesh, options), rows_(mesh.patches.size()) {}

const std::vector<float>& FormFactorMatrix::row(int p) {
    std::vector<float>& r = rows_[p];
    if (r.empty()) {
        auto t0 = std::chrono::steady_clock::now();
        r.resize(mesh_.elements.size());
        ff_.row(p, r);
        seconds_ += seconds_since(t0);
    }
    return r;
}

void FormFactorMatrix::compute_all(bool progress_bar, render::Team* team) {
    auto t0 = std::chrono::steady_clock::now();
    const int64_t np = static_cast<int64_t>(rows_.size());
    const bool shared = team && team->size() > 1;
    const render::IndexRange mine =
        shared ? render::share_of(np, team->rank(), team->size()) : render::IndexRange{0, np};
    Progress progress("form factors", mine.end - mine.begin, progress_bar);
    parallel_for(mine.end - mine.begin, [&](int64_t k) {
        const int64_t p = mine.begin + k;
        std::vector<float>& r = rows_[p];
        if (r.empty() && !cancelled()) {
            std::vector<float> tmp(mesh_.elements.size());
            ff_.row(static_cast<int>(p), tmp);
            r = std::move(tmp);
        }
        progress.advance();
    });
    progress.finish();
    if (shared) {
        // Each row of this rank's share: a flag (computed, or left out by a cancel), then its
        // floats; every rank's share in rank order is every row in patch order.
        const size_t ne = mesh_.elements.size();
        std::vector<uint8_t> bytes;
        bytes.reserve(size_t(mine.end - mine.begin) * (1 + ne * sizeof(float)));
        for (int64_t p = mine.begin; p < mine.end; ++p) {
            const std::vector<float>& r = rows_[size_t(p)];
            bytes.push_back(r.empty() ? 0 : 1);
            const auto* f = reinterpret_cast<const uint8_t*>(r.data());
            if (!r.empty()) bytes.insert(bytes.end(), f, f + ne * sizeof(float));
        }
        const std::vector<std::vector<uint8_t>> parts = team->all_gather(bytes);
        for (int rank = 0; rank < team->size(); ++rank) {
            const render::IndexRange theirs = render::share_of(np, rank, team->size());
            const std::vector<uint8_t>& part = parts[size_t(rank)];
            size_t at = 0;
            for (int64_t p = theirs.begin; p < theirs.end; ++p) {
                if (at >= part.size()) throw Error("form factors: a rank sent too few rows");
                const bool computed = part[at++] != 0;
                if (!computed) continue;
                if (at + ne * sizeof(float) > part.size())
                    throw Error("form factors: a rank's row ends early");
                std::vector<float>& r = rows_[size_t(p)];
                r.resize(ne);
                std::memcpy(r.data(), part.data() + at, ne * sizeof(float));
                at += ne * sizeof(float);
            }
        }
    }
    seconds_ += seconds_since(t0);
}

Solution solve_jacobi(const Mesh& mesh, FormFactorMatrix& F, const SolveOptions& options,
                      bool gauss_seidel) {
    auto t0 = std::chrono::steady_clock::now();
    const size_t np = mesh.patches.size(), ne = mesh.elements.size();
    F.compute_all(options.progress, options.team);
    std::vector<const float*> rows(np, nullptr);  // null where a cancelled run left a row out
    for (size_t q = 0; q < np; ++q) rows[q] = F.computed(q) ? F.row(int(q)).data() : nullptr;
    Solution sol;
    std::vector<Vec3f>& b = sol.radiance;
    b.resize(ne);
    std::vector<Vec3f> bp(np);
    for (size_t p = 0; p < np; ++p) {
        bp[p] = mesh.patches[p].emission;
        for (int e = 0; e < mesh.patches[p].element_count; ++e)
            b[mesh.patches[p].first_element + e] = mesh.patches[p].emission;
    }
    auto patch_radiance = [&](size_t p) {
        const Patch& patch = mesh.patches[p];
        Vec3f s;
        for (int e = patch.first_element; e < patch.first_element + patch.element_count; ++e)
            s += b[e] * mesh.elements[e].area;
        return s / patch.area;
    };
    // B_e = E_e + (ρ_e / A_e) Σ_q F_{q→e} A_q B_q  (gathering, reciprocity applied).
    auto gather = [&](size_t e) {
        Vec3f g;
        for (size_t q = 0; q < np; ++q) {
            float f = rows[q] ? rows[q][e] : 0.0f;
            if (f != 0) g += bp[q] * (f * mesh.patches[q].area);
        }
        const Element& el = mesh.elements[e];
        const Patch& patch = mesh.patches[el.patch];
        return patch.emission + patch.reflectance * g / el.area;
    };
    const double emitted = std::max(emitted_power(mesh), 1e-30);
    const int max_it = options.max_iterations > 0 ? options.max_iterations : kMaxIterations;
    std::vector<Vec3f> next(ne);
    for (sol.iterations = 0; sol.iterations < max_it && !cancelled();) {
        double change = 0;
        if (gauss_seidel) {
            for (size_t p = 0; p < np; ++p) {
                const Patch& patch = mesh.patches[p];
                for (int e = patch.first_element; e < patch.first_element + patch.element_count;
                     ++e) {
                    Vec3f v = gather(e);
                    Vec3f d = v - b[e];
                    change += (std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z)) *
                              mesh.elements[e].area;
                    b[e] = v;
                }
                bp[p] = patch_radiance(p);
            }
        } else {
            parallel_for((int64_t(ne) + kChunk - 1) / kChunk, [&](int64_t c) {
                for (size_t e = c * kChunk; e < std::min(ne, size_t(c + 1) * kChunk); ++e)
                    next[e] = gather(e);
            });
            for (size_t e = 0; e < ne; ++e) {
                Vec3f d = next[e] - b[e];
                change += (std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z)) *
                          mesh.elements[e].area;
            }
            b.swap(next);
            for (size_t p = 0; p < np; ++p) bp[p] = patch_radiance(p);
        }
        ++sol.iterations;
        sol.residual = static_cast<float>(change / emitted);
        if (sol.residual < options.threshold) break;
    }
    sol.form_factor_seconds = F.seconds();
    sol.solve_seconds = seconds_since(t0);
    return sol;
}

Solution solve_progressive(const Mesh& mesh, FormFactorMatrix& F, const SolveOptions& options) {
    auto t0 = std::chrono::steady_clock::now();
    // Over several ranks, every row up front, split by patch ranges (SolveOptions::team).
    if (options.team && options.team->size() > 1) F.compute_all(options.progress, options.team);
    const size_t np = mesh.patches.size(), ne = mesh.elements.size();
    Solution sol;
    std::vector<Vec3f> b(ne);
    std::vector<Vec3f>& unshot = sol.unshot;
    unshot.resize(np);
    double total_area = 0;
    Vec3f rho_area;
    for (size_t p = 0; p < np; ++p) {
        const Patch& patch = mesh.patches[p];
        unshot[p] = patch.emission;
        for (int e = 0; e < patch.element_count; ++e) b[patch.first_element + e] = patch.emission;
        total_area += patch.area;
        rho_area += patch.reflectance * patch.area;
    }
    const double emitted = std::max(emitted_power(mesh), 1e-30);
    const int max_it = options.max_iterations > 0 ? options.max_iterations : kMaxIterations;
    Progress progress("radiosity", max_it, options.progress && options.max_iterations > 0);
    auto unshot_fraction = [&](int* argmax) {
        double total = 0, best = -1;
        for (size_t p = 0; p < np; ++p) {
            double w = double(sum3(unshot[p])) * mesh.patches[p].area;
            total += w;
            if (w > best) best = w, *argmax = static_cast<int>(p);
        }
        return total / emitted;
    };
    int shooter = 0;
    sol.residual = static_cast<float>(unshot_fraction(&shooter));
    while (sol.iterations < max_it && sol.residual >= options.threshold && !cancelled()) {
        const Patch& src = mesh.patches[shooter];
        const std::vector<float>& row = F.row(shooter);
        const Vec3f db = unshot[shooter];
        unshot[shooter] = Vec3f{};
        // A patch that sees no receiving face (a light hidden behind another) lights nothing:
        // its power leaves the scene without counting as a shot.
        double row_sum = 0;
        for (float f : row) row_sum += f;
        if (row_sum <= 0) {
            sol.residual = static_cast<float>(unshot_fraction(&shooter));
            continue;
        }
        // Cohen et al. 1988, eq. 2 with F_{e→p} A_e = F_{p→e} A_p.
        for (size_t e = 0; e < ne; ++e) {
            const float f = row[e];
            if (f == 0) continue;
            const Element& el = mesh.elements[e];
            const Patch& dst = mesh.patches[el.patch];
            Vec3f inc = dst.reflectance * db * (f * src.area / el.area);
            b[e] += inc;
            unshot[el.patch] += inc * (el.area / dst.area);
        }
        ++sol.iterations;
        progress.advance();
        sol.residual = static_cast<float>(unshot_fraction(&shooter));
    }
    progress.finish();
    sol.radiance = b;
    if (options.ambient && total_area > 0) {
        // Cohen et al. 1988, eqs. 4–6: the not-yet-shot power spread as an ambient radiance.
        Vec3f rho_avg = rho_area / static_cast<float>(total_area);
        Vec3f sum_unshot;
        for (size_t p = 0; p < np; ++p) sum_unshot += unshot[p] * mesh.patches[p].area;
        Vec3f r{1 / (1 - rho_avg.x), 1 / (1 - rho_avg.y), 1 / (1 - rho_avg.z)};
        Vec3f ambient = r * sum_unshot / static_cast<float>(total_area);
        for (size_t e = 0; e < ne; ++e)
            sol.radiance[e] += mesh.patches[mesh.elements[e].patch].reflectance * ambient;
    }
    sol.form_factor_seconds = F.seconds();
    sol.solve_seconds = seconds_since(t0);
    return sol;
}

Solution solve(const Mesh& mesh, const SolveOptions& options) {
    auto t0 = std::chrono::steady_clock::now();
    FormFactorMatrix F(mesh, options.form_factors);
    Solution sol;
    switch (options.solver) {
        case SolverKind::kJacobi: sol = solve_jacobi(mesh, F, options, false); break;
        case SolverKind::kGaussSeidel: sol = solve_jacobi(mesh, F, options, true); break;
        case SolverKind::kProgressive: sol = solve_progressive(mesh, F, options); break;
        case SolverKind::kHierarchical:
            throw Error("solve(): the hierarchical solver is radiosity::solve_hierarchical");
    }
    sol.solve_seconds = seconds_since(t0);
    return sol;
}

}  // namespace candela::radiosity
