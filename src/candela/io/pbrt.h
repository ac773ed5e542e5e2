// pbrt-v4 scene files (a subset; docs/import.md lists what is read and how each thing maps).
// Syntax: pbrt's tokenizer (# comments, quoted strings, [ ] lists), Include/Import, typed
// parameter lists. Transforms and named coordinate systems, the perspective and orthographic
// cameras, film, sampler, integrator "path", shapes (trianglemesh, plymesh, sphere, disk,
// bilinearmesh, loopsubdiv), object instances, materials (diffuse, coateddiffuse, conductor,
// dielectric, thindielectric, mix, named), imagemap/checkerboard/constant textures on
// reflectances, blackbody and named spectra (pbrt_spectra.h) and lights (point, spot, distant,
// infinite with constant L or an image map (pbrt_envmap.h), diffuse area lights) map onto
// Candela's scene. What maps only approximately is a warning and a line of
// Scene::approximations.
//
// pbrt's camera space is left-handed (x right, y up, looking down +z), Candela's right-handed:
// where the scene's camera transform keeps handedness, pbrt's image is the mirror image of what
// a right-handed camera at the same place sees. The loader keeps pbrt's image: it mirrors the
// whole world about the x = 0 plane of pbrt's world (x → −x) and places Candela's camera in the
// mirrored world, and it keeps the side each surface faces (emission, the inside of glass) as
// pbrt defines it (winding reversed where the mirror or pbrt's ReverseOrientation and
// handedness rules call for it).
//
// Anything Candela cannot honour (an unknown directive, shape, material or light, a parameter
// it does not read or a value it cannot represent) is a candela::Error at file:line:col; with
// LoadOptions::lenient each kind is one warning instead and the thing is skipped. Bad input
// (wrong parameter types, unbalanced AttributeEnd, missing files) is always an error.
#pragma once

#include <string>
#include <string_view>

#include "candela/io/load.h"
#include "candela/scene/scene.h"

namespace candela::io {

scene::Scene load_pbrt(const std::string& path, const LoadOptions& options = {});

// The same from text in memory; `path` names it in messages and its folder resolves relative
// file names (Include, plymesh).
scene::Scene parse_pbrt(std::string_view text, const std::string& path,
                        const LoadOptions& options = {});

}  // namespace candela::io
