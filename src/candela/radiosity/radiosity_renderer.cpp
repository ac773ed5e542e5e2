#include "candela/radiosity/radiosity_renderer.h"

#include <chrono>
#include <cstdio>
#include <string>

#include "candela/core/error.h"
#include "candela/core/progress.h"
#include "candela/radiosity/adaptive.h"
#include "candela/radiosity/display.h"
#include "candela/radiosity/hierarchical.h"

namespace candela::radiosity {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class RadiositySession final : public render::Session {
public:
    RadiositySession(const scene::Scene& scene, std::shared_ptr<const SolutionFile> solution,
                     render::Aov aov)
        : scene_(scene), solution_(std::move(solution)), aov_(aov) {}

    int64_t work(const render::View&, int) const override { return 1; }

    void render(const render::View& view, int first, int, film::Frame& frame,
                Progress* progress) override {
        if (first != 0) return;
        frame.reset(view.width, view.height);
        const SolutionFile& file = *solution_;
        frame.film = aov_ == render::Aov::kWireframe
                         ? render_display_wireframe(file.display, file.elements, view.camera,
                                                    scene_.background, view.width, view.height,
                                                    view.spp)
                         : render_display(file.display, view.camera, scene_.background,
                                          view.width, view.height, view.spp);
        frame.width = frame.film.width;  // the wireframe view is twice as wide
        frame.height = frame.film.height;
        frame.samples = std::max(1, view.spp);
        if (progress) progress->advance();
    }

private:
    const scene::Scene& scene_;
    std::shared_ptr<const SolutionFile> solution_;
    render::Aov aov_;
};

class RadiosityMethod final : public render::Method {
public:
    explicit RadiosityMethod(std::shared_ptr<const SolutionFile> baked) : baked_(std::move(baked)) {}

    std::unique_ptr<render::Session> prepare(const scene::Scene& scene,
                                             const render::Settings& settings) const override {
        if (settings.aov != render::Aov::kNone && settings.aov != render::Aov::kWireframe)
            throw Error("--aov: the radiosity method shows only \"wireframe\"");
        std::shared_ptr<const SolutionFile> solution = baked_;
        if (!solution) {
            solution = std::make_shared<const SolutionFile>(
                std::move(bake(scene, bake_options(settings)).file));
        }
        return std::make_unique<RadiositySession>(scene, std::move(solution), settings.aov);
    }

private:
    std::shared_ptr<const SolutionFile> baked_;
};

}  // namespace

BakeOptions bake_options(const render::Settings& settings) {
    BakeOptions bo;
    bo.solve.max_iterations = settings.radiosity.iterations;
    bo.mesh.adaptive_levels = settings.radiosity.adaptive_levels;
    if (settings.radiosity.adaptive_threshold > 0)
        bo.mesh.adaptive_threshold = settings.radiosity.adaptive_threshold;
    bo.solve.progress = settings.progress;
    bo.solve.team = settings.team;
    return bo;
}

BakeResult bake(const scene::Scene& scene, const BakeOptions& options) {
    BakeResult r;
    if (options.mesh.adaptive_levels > 0 && options.solve.solver == SolverKind::kHierarchical)
        throw Error("adaptive subdivision needs the progressive, jacobi or gauss-seidel solver; "
                    "the hierarchical solver refines its own quadtrees");
    auto t0 = std::chrono::steady_clock::now();
    Mesh mesh = build_mesh(scene, options.mesh);
    r.mesh_seconds = seconds_since(t0);
    r.patches = static_cast<int>(mesh.patches.size());
    std::vector<Element> elements;
    std::vector<Vec3f> radiance;
    if (options.solve.solver == SolverKind::kHierarchical) {
        HierarchicalOptions ho;
        ho.form_factors = options.solve.form_factors;
        ho.threshold = options.solve.threshold;
        ho.max_iterations = options.solve.max_iterations;
        HierarchicalSolution hs = solve_hierarchical(mesh, ho);
        elements = std::move(hs.elements);
        radiance = std::move(hs.radiance);
        r.iterations = hs.iterations;
        r.residual = hs.residual;
        r.form_factor_seconds = hs.form_factor_seconds;
        r.solve_seconds = hs.solve_seconds;
    } else {
        AdaptiveReport ar;
        Solution s = options.mesh.adaptive_levels > 0
                         ? solve_adaptive(mesh, options.solve, options.mesh, &ar)
                         : solve(mesh, options.solve);
        r.adaptive_split = std::move(ar.split);
        elements = mesh.elements;
        radiance = std::move(s.radiance);
        r.iterations = s.iterations;
        r.residual = s.residual;
        r.form_factor_seconds = s.form_factor_seconds;
        r.solve_seconds = s.solve_seconds;
    }
    r.elements = static_cast<int>(elements.size());
    r.file.display = make_display_mesh(elements, radiance, mesh.scale);
    r.file.elements = std::move(elements);
    r.file.element_radiance = std::move(radiance);
    char buf[256];
    std::snprintf(buf, sizeof buf, "solver %s form_factors %s", solver_name(options.solve.solver),
                  method_name(options.solve.form_factors.method));
    r.file.info.push_back(buf);
    std::snprintf(buf, sizeof buf, "patches %d elements %d iterations %d residual %.3g", r.patches,
                  r.elements, r.iterations, r.residual);
    r.file.info.push_back(buf);
    if (options.mesh.adaptive_levels > 0) {
        std::snprintf(buf, sizeof buf, "adaptive levels %d threshold %g split",
                      options.mesh.adaptive_levels, options.mesh.adaptive_threshold);
        std::string line = buf;
        for (int n : r.adaptive_split) {
            line += ' ';
            line += std::to_string(n);
        }
        r.file.info.push_back(line);
    }
    std::snprintf(buf, sizeof buf, "seconds mesh %.3f form_factors %.3f solve %.3f",
                  r.mesh_seconds, r.form_factor_seconds, r.solve_seconds);
    r.file.info.push_back(buf);
    if (!scene.source_path.empty()) r.file.info.push_back("scene " + scene.source_path);
    return r;
}

std::unique_ptr<render::Method> make_radiosity_method() {
    return std::make_unique<RadiosityMethod>(nullptr);
}

std::unique_ptr<render::Method> make_radiosity_method(std::shared_ptr<const SolutionFile> baked) {
    return std::make_unique<RadiosityMethod>(std::move(baked));
}

}  // namespace candela::radiosity
