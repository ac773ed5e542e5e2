// The rasterizer's lower layer: GL-style triangle rasterization of clip-space vertices into a
// Framebuffer, with all state passed explicitly (no globals; tinyrenderer's rasterize() without
// them). Both the scene renderer (raster/renderer.h) and the fixed-function GL façade (raster/gl/)
// sit on it.
//
// Pipeline (GL 2.1 §2.11–§3.10): outcodes and homogeneous clipping (clip.h: near/far always,
// x/y only outside a guard band; the viewport scissors), perspective divide, viewport transform
// to window coordinates (y up, depth range [0,1]), snapping to 24.8 fixed point, back-face culling
// by the window-space winding (counter-clockwise = front unless front_ccw is false), binning into
// square tiles, then per tile — one task each, so no locks and results independent of the thread
// count — the triangles of that tile in submission order: integer edge functions with a top-left
// fill rule (an edge exactly through a sample belongs to the triangle only if it is a left edge,
// or a horizontal top edge, "top" meaning +y), GL_LESS depth test before any shading, perspective-
// correct attributes (barycentrics weighted by 1/w; Heckbert & Moreton 1991), texture (GL_MODULATE:
// the texel multiplies the whole colour), fog, and the write.
//
// Colour comes from the shade model: kFlat takes the colour of the provoking (last) vertex of the
// original triangle (or DrawCall::face_color), kSmooth interpolates vertex colours, kPerPixel
// lights every fragment with shading::light_point from the interpolated eye position and the
// renormalized interpolated normal (Phong 1975), clamped to [0,1]. Back faces (window winding)
// take Vertex::color[1] / the back material and −n when two_sided is set.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "candela/core/progress.h"
#include "candela/raster/framebuffer.h"
#include "candela/raster/texture.h"
#include "candela/raster/vertex.h"
#include "candela/scene/scene.h"
#include "candela/shading/lighting.h"

namespace candela::raster {

enum class ShadeModel { kFlat, kSmooth, kPerPixel };
enum class CullFace { kNone, kBack, kFront, kFrontAndBack };
enum class Blend { kNone, kAdd, kAlpha };  // kAdd: GL_ONE, GL_ONE; kAlpha: SRC_ALPHA, 1−SRC_ALPHA

struct FogState {
    scene::Fog fog;           // mode kNone = fog off
    bool per_vertex = false;  // Vertex::fog is the fog factor (true) or the fog coordinate |z_eye|
};

// Per-pixel lighting inputs (ShadeModel::kPerPixel), all in eye space.
struct PixelLighting {
    shading::LightModel model;
    std::span<const shading::GLLight> lights;
    shading::GLMaterial material[2];  // [0] front, [1] back (used when two_sided)
};

struct RasterState {
    ShadeModel shade_model = ShadeModel::kSmooth;
    CullFace cull = CullFace::kNone;
    bool front_ccw = true;   // glFrontFace(GL_CCW)
    bool two_sided = false;  // back faces use color[1] / material[1] and the negated normal
    bool depth_test = true;  // GL_LESS; with the test off, depth is not written (as in GL)
    bool depth_write = true;
    Blend blend = Blend::kNone;
    FogState fog;
    const MipTexture* texture = nullptr;      // nullptr = texturing off
    const PixelLighting* lighting = nullptr;  // required for kPerPixel
    int tile_size = 64;                       // pixels; tiles are the unit of parallel work
};

struct DrawCall {
    std::span<const Vertex> vertices;
    std::span<const uint32_t> indices;  // 3 per triangle
    // Optional per-triangle flat colours ([0] front, [1] back) for kFlat, replacing the provoking
    // vertex's colour (e.g. lighting computed at the centroid). Empty = provoking vertex.
    std::span<const Vec4f> face_color[2];
};

struct DrawStats {
    int64_t triangles = 0;  // submitted
    int64_t culled = 0;     // back-face (or front-face) culled
    int64_t clipped = 0;    // needed clipping (crossed near/far or the guard band)
};

// What draw_triangles writes: a depth buffer and one colour buffer, either RGBA per sample in the
// Framebuffer's layout or, for one sample per pixel, RGB straight into an image whose row 0 is the
// TOP (a film::Film's rgb, so the scene renderer needs no resolve pass). The RGB target stores no
// alpha; no blend mode reads the destination alpha, so its RGB is the RGBA target's, bit for bit.
struct RenderTarget {
    int width = 0, height = 0, spp = 1;
    const SampleOffset* offsets = nullptr;  // spp entries
    float* depth = nullptr;                 // ((y·width + x)·spp + s), y up, window depth
    Vec4f* rgba = nullptr;                  // same layout; or
    Vec3f* rgb_top_down = nullptr;          // spp == 1: pixel (x, y) at [(height−1−y)·width + x]
};
RenderTarget render_target(Framebuffer& fb);

// Working memory of draw_triangles (window coordinates of the vertices, the per-tile bins, the
// pieces of clipped triangles). A draw given one keeps its buffers there for the next, so that a
// warm frame allocates (and page-faults) nothing. One per concurrent draw.
class DrawScratch {
public:
    DrawScratch();
    ~DrawScratch();
    DrawScratch(const DrawScratch&) = delete;
    DrawScratch& operator=(const DrawScratch&) = delete;
    struct Impl;
    Impl& impl() { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

// Rasterizes the triangles into fb (colour and depth). progress, when given, advances once per
// tile; cancelled() is polled before each tile (a cancelled draw leaves unfinished tiles as they
// were). Indices out of range are skipped.
DrawStats draw_triangles(Framebuffer& fb, const DrawCall& draw, const RasterState& state,
                         Progress* progress = nullptr);
// The same into any target, with reusable working memory.
DrawStats draw_triangles(const RenderTarget& target, const DrawCall& draw,
                         const RasterState& state, DrawScratch& scratch,
                         Progress* progress = nullptr);

// Number of tiles draw_triangles uses for this framebuffer (for sizing progress bars).
int64_t tile_count(const Framebuffer& fb, const RasterState& state);
int64_t tile_count(int width, int height, const RasterState& state);

}  // namespace candela::raster
