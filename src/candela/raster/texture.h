// Texture sampling as GL 2.1 §3.8.8 defines it: the six minification filters (GL_NEAREST,
// GL_LINEAR and the four mip-map filters) and the two magnification filters, with GL_REPEAT,
// GL_CLAMP_TO_EDGE, GL_CLAMP (border colour) or GL_MIRRORED_REPEAT wrapping, over a mip-map
// pyramid (box-filtered here, or given level by level by the GL façade). Texels are linear RGBA.
// The defaults (GL_LINEAR_MIPMAP_LINEAR / GL_LINEAR, GL_REPEAT) are the scene renderer's.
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

// The wrap modes and filters are the scene's (scene/scene.h), so that a scene texture's sampler
// reaches the rasterizer unchanged; the wrap itself is scene::wrap_texel, shared with trace/.
using scene::TextureFilter;
using scene::TextureWrap;

struct MipTexture {
    std::vector<MipLevel> levels;  // [0] = the full image; one level when not mip-mapped
    // A mip-map min filter with a single level samples level 0 with the filter's own texel filter
    // (the scene renderer's unmipmapped textures); GL calls that texture incomplete, and the
    // façade does not draw with it.
    TextureFilter min_filter = TextureFilter::kLinearMipmapLinear;
    TextureFilter mag_filter = TextureFilter::kLinear;  // kNearest or kLinear
    TextureWrap wrap_s = TextureWrap::kRepeat, wrap_t = TextureWrap::kRepeat;
    Vec4f border{0, 0, 0, 0};  // GL_TEXTURE_BORDER_COLOR, used by TextureWrap::kClamp
    bool empty() const { return levels.empty() || levels[0].texels.empty(); }
};

// Level 0 is the texture; each further level halves each dimension (floor, at least 1) and each
// texel is the mean of the 2×2 (or 2×1, 1×2 at a size-1 side) texels it covers; an odd size drops
// its last row/column from the average (a box filter, not GL's exact but unspecified choice).
// The filters and wrap modes are the texture's sampler.
MipTexture build_mip_texture(const scene::Texture& texture, bool mipmapped);

// GL_LINEAR with GL_REPEAT on one level.
Vec4f sample_bilinear(const MipLevel& level, Vec2f uv);

// One level with GL_NEAREST or GL_LINEAR (a mip-map filter means its texel filter) and the
// texture's wrap modes.
Vec4f sample_level(const MipTexture& texture, int level, TextureFilter filter, Vec2f uv);

// The texture's magnification filter for λ ≤ c, its minification filter otherwise (GL 2.1
// §3.8.8–3.8.9; c = ½ for a GL_LINEAR magnification with a GL_NEAREST_MIPMAP_* minification).
Vec4f sample_texture(const MipTexture& texture, Vec2f uv, float lod);

// λ from the screen-space derivatives of the texcoord (texture units per pixel).
float texture_lod(const MipTexture& texture, float dudx, float dvdx, float dudy, float dvdy);

}  // namespace candela::raster
