// The `radiosity` method (render/session.h): prepare meshes the scene and solves it (progressive
// refinement by default) — or takes a solution baked earlier (`candela bake`, read by io/ and
// handed in) without solving again; every view is then the view-independent solution drawn by
// the rasterizer, one pass per frame. render::Settings::radiosity: iterations > 0 stops
// progressive refinement after that many shots (for the classic 1, 2, 24, 100 sequence);
// adaptive_levels > 0 refines the elements adaptively (adaptive.h) before drawing. The AOV
// wireframe shows the element mesh beside the shaded result.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "candela/radiosity/mesh.h"
#include "candela/radiosity/solution.h"
#include "candela/radiosity/solver.h"
#include "candela/render/session.h"
#include "candela/scene/scene.h"

namespace candela::radiosity {

struct BakeOptions {
    MeshOptions mesh;  // adaptive subdivision too (mesh.adaptive_levels, adaptive.h)
    SolveOptions solve;
};

struct BakeResult {
    SolutionFile file;  // display mesh, elements, provenance lines
    int elements = 0, patches = 0, iterations = 0;
    float residual = 0;
    std::vector<int> adaptive_split;  // elements split in each adaptive round (adaptive.h)
    double mesh_seconds = 0, form_factor_seconds = 0, solve_seconds = 0;
};

// The bake the `radiosity` method's prepare() runs for `settings` (settings.radiosity).
BakeOptions bake_options(const render::Settings& settings);

// Meshes and solves the scene (any solver, hierarchical included) and builds the display mesh.
BakeResult bake(const scene::Scene& scene, const BakeOptions& options);

std::unique_ptr<render::Method> make_radiosity_method();
// Displays `baked` (not null) instead of solving.
std::unique_ptr<render::Method> make_radiosity_method(std::shared_ptr<const SolutionFile> baked);

}  // namespace candela::radiosity
