// The `radiosity` method: mesh the scene, solve (progressive refinement by default), and draw the
// view-independent solution with the rasterizer — or, given RenderOptions::solution, draw a
// solution baked earlier (`candela bake`) without solving again. RenderOptions::iterations > 0
// stops progressive refinement after that many shots (for the classic 1, 2, 24, 100 sequence);
// RenderOptions::adaptive_levels > 0 refines the elements adaptively (adaptive.h) before drawing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "candela/radiosity/mesh.h"
#include "candela/io/radiosity_solution.h"
#include "candela/radiosity/solver.h"
#include "candela/renderer.h"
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

// Meshes and solves the scene (any solver, hierarchical included) and builds the display mesh.
BakeResult bake(const scene::Scene& scene, const BakeOptions& options);

std::unique_ptr<Renderer> make_radiosity_renderer();

}  // namespace candela::radiosity
