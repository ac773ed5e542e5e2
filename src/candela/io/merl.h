// Reading MERL measured BRDF files (.binary, the format of trace/bsdf/measured/merl.h) into scene
// data: io/ loads the tables of a scene's measured materials as it loads their textures.
#pragma once

#include <string>

#include "candela/scene/scene.h"

namespace candela::io {

// A missing, malformed or truncated file throws candela::Error naming the file and the byte
// offset where the data ran out or went wrong.
scene::MeasuredBrdf read_merl(const std::string& path);

}  // namespace candela::io
