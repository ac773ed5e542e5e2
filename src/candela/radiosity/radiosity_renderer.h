// The `radiosity` method: mesh the scene, solve (progressive refinement by default), and draw the
// view-independent solution with the rasterizer — or, given RenderOptions::solution, draw a
// solution baked earlier (`candela bake`) without solving again. RenderOptions::iterations > 0
// stops progressive refinement after that many shots (for the classic 1, 2, 24, 100 sequence).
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
    MeshOptions mesh;
    SolveOptions solve;
};

struct BakeResult {
    SolutionFile file;  // display mesh, elements, provenance lines
    int elements = 0, patches = 0, iterations = 0;
    float residual = 0;
    double mesh_seconds = 0, form_factor_seconds = 0, solve_seconds = 0;
};

// Meshes and solves the scene (any solver, hierarchical included) and builds the display mesh.
BakeResult bake(const scene::Scene& scene, const BakeOptions& options);

std::unique_ptr<Renderer> make_radiosity_renderer();

}  // namespace candela::radiosity
