// Mitsuba 3 XML scene files (a subset; docs/import.md lists what is read and how each thing
// maps). Parsed with pugixml. `<scene version>`, `<default>` and `$name` substitution,
// `<include>`, ids and `<ref>` (resolved after the whole file is read, as Mitsuba does); the
// perspective sensor with its hdrfilm, rfilter and sampler; the path integrator; shapes obj, ply,
// sphere, rectangle, cube, disk; BSDFs diffuse, conductor, roughconductor, dielectric,
// roughdielectric, plastic, twosided; emitters area, point, spot, directional, envmap, constant.
// Spectra (`<spectrum value="λ:v, ...">`) become RGB as Mitsuba 3's RGB variants make them
// (core/spectrum.h).
//
// Mitsuba's camera space (x left, y up, looking down +z) and Candela's (x right, y up, looking
// down −z) differ by a rotation of 180° about y, so a sensor's to_world places Candela's camera
// without mirroring anything. Mitsuba's front faces (emission) are Candela's (counter-clockwise).
//
// What Candela cannot honour (an unknown plugin, a parameter the loader does not read, a value it
// cannot represent) is a candela::Error at file:line:col; with LoadOptions::lenient each kind is
// one warning instead and the thing is skipped. Bad input (malformed XML, a wrong property type,
// an unknown ref id, a missing include or mesh file) is always an error. What maps only
// approximately is listed, one line each, in Scene::approximations (and warned once).
#pragma once

#include <string>
#include <string_view>

#include "candela/io/load.h"
#include "candela/scene/scene.h"

namespace candela::io {

scene::Scene load_mitsuba(const std::string& path, const LoadOptions& options = {});

// The same from text in memory; `path` names it in messages and its folder resolves relative
// file names (include, meshes, maps).
scene::Scene parse_mitsuba(std::string_view text, const std::string& path,
                           const LoadOptions& options = {});

}  // namespace candela::io
