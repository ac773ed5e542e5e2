// Arbitrary output values of the ray-traced renderers: one quantity shown as an image in place of
// the colour (`--aov`), and the false-colour maps they use. normal: n·0.5 + 0.5 (world-space
// shading normal); depth: eye-space depth / the largest depth seen; primitive: a colour per shape
// and primitive id; uv: fractional parts of (u, v); cost: traversal nodes + primitives tested, as
// a heat map over the image's maximum; depth-tree (Whitted only): the depth of each pixel's ray
// tree, 0 (background) to the maximum depth, as a heat map.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "candela/core/math.h"
#include "candela/film/film.h"
#include "candela/render/settings.h"

namespace candela::trace {

using render::Aov;

// A bright-ish colour per (a, b), stable across runs.
Vec3f id_color(uint32_t a, uint32_t b);

// The per-hit AOVs: for normal, primitive and uv, *rgb becomes the AOV's colour of the hit
// (shading normal ns, texture coordinate uv, shape and primitive ids); other AOVs leave it.
void hit_aov(Aov aov, Vec3f ns, Vec2f uv, int shape, uint32_t primitive, Vec3f* rgb);

// Black → blue → green → yellow → red → white over x in [0, 1].
Vec3f heat(float x);

// The AOVs normalised over the whole image, applied once the image is done: depth (film.depth
// over its largest finite value) and cost (`cost` per pixel as a heat map over its maximum)
// replace film.rgb. Every other AOV is per pixel and written while rendering: nothing to do.
void finish_image_aov(Aov aov, std::span<const uint32_t> cost, film::Film& film);

}  // namespace candela::trace
