// The baked radiosity solution on disk (`candela bake` writes it, `candela render -m radiosity
// --solution FILE` reads it): a line-oriented text file, documented in docs/radiosity.md.
// It lives in io/ because only io/ touches the file system; its type is radiosity's plain data
// (radiosity/solution.h), which app/ hands to the radiosity method.
//
//   candela-radiosity 1
//   # comment lines anywhere
//   info <key> <value> ...          (free-form provenance lines: solver, elements, time, …)
//   vertices <N>
//   <x> <y> <z> <r> <g> <b>         N lines: display vertex, world space, nodal radiance
//   triangles <M>
//   <i> <j> <k>                     M lines: counter-clockwise, 0-based vertex indices
//   elements <K>
//   <n> <x0 y0 z0> … <x(n-1) …> <r> <g> <b>   K lines: n = 3 or 4 corners, element radiance
//
// Radiance is linear Rec.709 RGB in the scene's units (what ke means). The view-independent
// display needs only vertices and triangles; elements keep the unaveraged solution (for light
// maps and for checking).
#pragma once

#include <string>
#include <vector>

#include "candela/radiosity/solution.h"

namespace candela::radiosity {

// Throw candela::Error naming the path (and line) on failure.
void write_solution(const std::string& path, const SolutionFile& solution);
SolutionFile read_solution(const std::string& path);

}  // namespace candela::radiosity
