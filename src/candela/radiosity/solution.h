// A radiosity solution as plain data: what `candela bake` computes and writes (io/
// radiosity_solution.h reads and writes it) and what the radiosity method displays, solved in
// its prepare or handed in baked (radiosity_renderer.h).
#pragma once

#include <string>
#include <vector>

#include "candela/radiosity/display.h"
#include "candela/radiosity/mesh.h"

namespace candela::radiosity {

struct SolutionFile {
    std::vector<std::string> info;  // "key value…" lines, without the leading "info "
    DisplayMesh display;
    std::vector<Element> elements;  // poly, normal, centroid, area filled in; patch = -1
    std::vector<Vec3f> element_radiance;
};

}  // namespace candela::radiosity
