#include "candela/radiosity/memory.h"

#include <algorithm>
#include <cstdio>

#include "candela/core/parallel.h"
#include "candela/radiosity/mesh.h"

namespace candela::radiosity {

namespace {

// The display mesh (display.h): four corners of position and colour an element, shared or not.
constexpr uint64_t kDisplayPerElement = 4 * (12 + 12);
// A hemicube pixel: RGBA float colour (the item buffer) and depth (raster/framebuffer.h).
constexpr uint64_t kHemicubePerPixel = 16 + 4;

std::string with_commas(uint64_t v) {
    const std::string digits = std::to_string(v);
    std::string s;
    for (size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) s += ',';
        s += digits[i];
    }
    return s;
}

// a·b·c without wrapping: saturates at 2^63.
uint64_t product(uint64_t a, uint64_t b, uint64_t c) {
    const double p = double(a) * double(b) * double(c);
    return p >= 9.2e18 ? uint64_t(1) << 63 : a * b * c;
}

}  // namespace

std::string MemoryNeed::describe() const {
    return with_commas(patches) + " patches, " + with_commas(elements) +
           " elements: form factors " + render::format_bytes(form_factor_bytes) + ", mesh " +
           render::format_bytes(mesh_bytes) + ", hemicubes " + render::format_bytes(hemicube_bytes);
}

MemoryNeed estimate_memory(const scene::Scene& scene, const BakeOptions& options) {
    MemoryNeed m;
    const MeshCounts c = count_mesh(scene, options.mesh);
    m.patches = c.patches;
    m.elements = c.elements;
    m.mesh_bytes = product(2, c.elements, sizeof(Element)) + product(1, c.patches, sizeof(Patch)) +
                   product(1, c.elements, kDisplayPerElement);
    if (options.solve.solver != SolverKind::kHierarchical) {
        uint64_t rows = c.patches;
        if (options.solve.solver == SolverKind::kProgressive && options.solve.max_iterations > 0)
            rows = std::min<uint64_t>(rows, uint64_t(options.solve.max_iterations));
        m.form_factor_bytes = product(rows, c.elements, sizeof(float));
    }
    if (options.solve.form_factors.method == FormFactorMethod::kHemicube) {
        const uint64_t res = uint64_t(std::max(2, options.solve.form_factors.hemicube_resolution));
        m.hemicube_bytes = product(3 * res, res, kHemicubePerPixel) * uint64_t(thread_count());
    }
    return m;
}

render::SceneEstimate estimate_render_memory(const scene::Scene& scene,
                                             const render::Settings& settings) {
    const MemoryNeed m = estimate_memory(scene, bake_options(settings));
    return {m.total(), "radiosity: " + m.describe()};
}

}  // namespace candela::radiosity
