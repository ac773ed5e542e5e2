// Baking a procedural checkerboard (scene::Checker) into a texture image for the rasterizer; the
// ray tracers evaluate scene::checker_color exactly instead.
#pragma once

#include "candela/scene/scene.h"

namespace candela::io {

// The checkerboard as an image over uv [0,1]²: 16 texels per square, at least 16 and at most
// 4096 a side; path "<checker>", linear RGBA with alpha 1, row 0 at v = 1.
scene::Texture bake_checker(const scene::Checker& c);

}  // namespace candela::io
