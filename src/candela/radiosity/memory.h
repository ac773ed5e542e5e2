// Radiosity's memory, estimated before meshing or solving (render/memory.h; `candela render -m
// radiosity` and `candela bake` check it against --max-memory): the patches and elements that
// build_mesh would make (count_mesh, radiosity/mesh.h) and the form-factor storage of the solver
// — the dominant term — read off the code:
//   - the mesh: sizeof(Patch) a patch, sizeof(Element) an element, twice (the mesh and the
//     solution's copy), and the display mesh, four corners of position and colour an element;
//   - the patch-to-element form factors (solver.h, FormFactorMatrix): a row of `elements` floats
//     per patch that shoots; Jacobi and Gauss–Seidel compute every row, progressive refinement
//     those it shoots: every patch, or at most --max-iterations of them;
//   - the hemicube's item buffer per thread: 3 res² pixels (top face and four half faces) of
//     colour and depth.
// Left out: the patches that isolate_buried_elements adds (buried.h; in the Cornell box they
// double the count, so a full matrix there is about twice the estimate), the hierarchical
// solver's links (it refines its own quadtrees as it goes) and the
// elements that adaptive subdivision adds after the first solve.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "candela/radiosity/radiosity_renderer.h"
#include "candela/render/memory.h"
#include "candela/render/settings.h"
#include "candela/scene/scene.h"

namespace candela::radiosity {

struct MemoryNeed {
    size_t patches = 0, elements = 0;
    uint64_t mesh_bytes = 0, form_factor_bytes = 0, hemicube_bytes = 0;
    uint64_t total() const { return mesh_bytes + form_factor_bytes + hemicube_bytes; }
    // "1,200 patches, 19,200 elements: form factors 88 MiB, mesh 4.1 MiB, hemicubes 2 MiB"
    std::string describe() const;
};

MemoryNeed estimate_memory(const scene::Scene& scene, const BakeOptions& options);

// The `radiosity` method's (make_radiosity_method) as render/memory.h's Footprint asks it:
// the solve its prepare() runs for `settings`.
render::SceneEstimate estimate_render_memory(const scene::Scene& scene,
                                             const render::Settings& settings);

}  // namespace candela::radiosity
