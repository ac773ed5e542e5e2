// Reading Newell's Bézier patch files (the Utah teapot's format) into control points: the patch
// count, then per patch 16 1-based control-point indices, then the vertex count, then x, y, z per
// vertex; numbers separated by commas and/or white space.
#pragma once

#include <string>
#include <vector>

#include "candela/core/math.h"

namespace candela::io {

// The control points of every patch, 16 per patch (4 rows of 4), in file order. Throws Error
// (the file, the line, column 0) if the file cannot be read or does not follow the format.
std::vector<Vec3f> read_newell_patches(const std::string& path);

}  // namespace candela::io
