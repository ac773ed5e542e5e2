// Texture sampling as GL 2.1 §3.8.8 defines it for GL_REPEAT wrapping: GL_LINEAR (bilinear) and
// GL_LINEAR_MIPMAP_LINEAR (trilinear) over a box-filtered mip-map pyramid. Texels are linear RGBA.
// Levels are stored in GL order, row 0 at the BOTTOM, so texcoord (0,0) is the bottom-left texel
// corner; scene::Texture (row 0 at the top) is flipped once when the pyramid is built.
// Texcoords are in texture units (1 = the whole texture); the level of detail is
// λ = log2 ρ with ρ = max(|∂(u·w, v·h)/∂x|, |∂(u·w, v·h)/∂y|) (GL 2.1 eq. 3.18–3.20, per pixel).
#pragma once

#include <vector>

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::raster {

struct MipLevel {
    int width = 0, height = 0;
    std::vector<Vec4f> texels;  // width·height, row 0 at the bottom
    const Vec4f& at(int x, int y) const { return texels[size_t(y) * width + x]; }
};

struct MipTexture {
    std::vector<MipLevel> levels;  // [0] = the full image; one level when not mip-mapped
    bool empty() const { return levels.empty() || levels[0].texels.empty(); }
};

// Level 0 is the texture; each further level halves each dimension (floor, at least 1) and each
// texel is the mean of the 2×2 (or 2×1, 1×2 at a size-1 side) texels it covers; an odd size drops
// its last row/column from the average (a box filter, not GL's exact but unspecified choice).
MipTexture build_mip_texture(const scene::Texture& texture, bool mipmapped);

// GL_LINEAR with GL_REPEAT on one level.
Vec4f sample_bilinear(const MipLevel& level, Vec2f uv);

// GL_LINEAR for λ ≤ 0 (magnification) or with one level; GL_LINEAR_MIPMAP_LINEAR otherwise.
Vec4f sample_texture(const MipTexture& texture, Vec2f uv, float lod);

// λ from the screen-space derivatives of the texcoord (texture units per pixel).
float texture_lod(const MipTexture& texture, float dudx, float dvdx, float dudy, float dvdy);

}  // namespace candela::raster
