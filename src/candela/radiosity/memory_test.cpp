#include "candela/radiosity/memory.h"

#include <gtest/gtest.h>

#include "candela/io/load.h"
#include "candela/radiosity/mesh.h"

namespace candela::radiosity {
namespace {

const std::string kCornell = std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json";

// count_mesh counts what build_mesh makes, without making it: the same elements, and the patches
// before isolate_buried_elements gives each patch that holds a buried element one patch per
// element (buried.h; in the Cornell box the floor and walls under and behind the two blocks).
TEST(RadiosityMemory, CountMeshMatchesBuildMesh) {
    const scene::Scene scene = io::load_scene(kCornell);
    for (const MeshOptions& o : {MeshOptions{}, MeshOptions{0.3f, 0.07f}}) {
        const MeshCounts c = count_mesh(scene, o);
        const Mesh m = build_mesh(scene, o);
        EXPECT_LE(c.patches, m.patches.size()) << o.patch_size;
        EXPECT_EQ(c.elements, m.elements.size()) << o.patch_size;
        EXPECT_GT(c.elements, c.patches);
    }
}

// The form factors are a row of elements floats per shooting patch: every patch for Jacobi, at
// most --max-iterations of them for progressive refinement, none for the hierarchical solver.
TEST(RadiosityMemory, FormFactorStorageFollowsTheSolver) {
    const scene::Scene scene = io::load_scene(kCornell);
    BakeOptions o;
    o.mesh.patch_size = 0.3f;
    o.mesh.element_size = 0.07f;
    o.solve.solver = SolverKind::kJacobi;
    const MemoryNeed jacobi = estimate_memory(scene, o);
    const MeshCounts m = count_mesh(scene, o.mesh);
    EXPECT_EQ(jacobi.form_factor_bytes, m.patches * m.elements * sizeof(float));
    o.solve.solver = SolverKind::kProgressive;
    o.solve.max_iterations = 10;
    EXPECT_EQ(estimate_memory(scene, o).form_factor_bytes, 10 * m.elements * sizeof(float));
    o.solve.solver = SolverKind::kHierarchical;
    EXPECT_EQ(estimate_memory(scene, o).form_factor_bytes, 0u);
    EXPECT_GT(jacobi.total(), jacobi.form_factor_bytes + m.elements * sizeof(Element));
    EXPECT_NE(jacobi.describe().find(std::to_string(m.patches) + " patches"), std::string::npos)
        << jacobi.describe();
}

// A tiny element size: the estimate grows as the square of the element count, at once, without
// meshing (about 1.5 × 10^9 form factors).
TEST(RadiosityMemory, TinyElementsAreEstimatedNotMeshed) {
    const scene::Scene scene = io::load_scene(kCornell);
    BakeOptions o;
    o.mesh.element_size = 0.002f;
    const MemoryNeed need = estimate_memory(scene, o);
    EXPECT_GT(need.elements, 1'000'000u);
    EXPECT_GT(need.form_factor_bytes, uint64_t(1) << 32);  // > 4 GiB
}

}  // namespace
}  // namespace candela::radiosity
