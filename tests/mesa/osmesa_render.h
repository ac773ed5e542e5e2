// The OpenGL reference for the tests and the benchmark: a Candela scene drawn by Mesa's
// fixed-function pipeline through OSMesa (off-screen, software). Test-only code; the candela
// library never links OpenGL.
//
// The GL state is set to mean what the scene means (GL 2.1 §2.14): the projection is
// camera.clip_from_eye(aspect), the model-view is camera.eye_from_world() and the geometry is the
// world-space output of scene::tessellate, so lights given to glLightfv after the model-view is
// loaded are fixed in the world. Directional lights get position (−direction, 0). Materials,
// spot cone, attenuation, global ambient, local viewer, two-sided lighting, fog, back-face culling
// and the background colour follow the scene; GL_NORMALIZE is on.
//
// What GL cannot express: per-fragment (Phong) shading — ShadeModel::kSmooth (Gouraud) is the
// closest Mesa can do, and the benchmark's "Phong" row for Mesa is that; the R·V highlight
// (Highlight::kPhong); the centroid colour for flat shading; fog per vertex. Not set here (yet):
// textures, blending of materials with alpha < 1, supersampling (spp). Those settings are ignored,
// so compare only scenes without them. Lights beyond GL_MAX_LIGHTS (8) are dropped.
//
// Mesa driver: OSMesa in Mesa 22.3 is a gallium front end; GALLIUM_DRIVER=llvmpipe (the default
// when Mesa was built with LLVM, as on Debian 12) or GALLIUM_DRIVER=softpipe picks the rasterizer,
// LP_NUM_THREADS the llvmpipe thread count. Context::renderer() reports which one is in use.
//
// Images are 8-bit RGBA, row 0 at the top (as film::Film), the values GL wrote, unencoded.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "candela/scene/scene.h"
#include "candela/scene/tessellate.h"

namespace candela::mesa {

enum class ShadeModel { kFlat, kSmooth };  // glShadeModel(GL_FLAT / GL_SMOOTH)

struct Image {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;  // width·height·4, row 0 at the top
    const uint8_t* at(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

// An OSMesa RGBA context with a 24-bit depth buffer, drawing into memory it owns, made current on
// construction. One per thread; throws candela::Error when OSMesa cannot create it.
class Context {
public:
    Context(int width, int height);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    void make_current();
    // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)", "4.5 (Compatibility
    // Profile) Mesa 22.3.6".
    std::string renderer() const;
    std::string version() const;
    // glFinish, then the colour buffer flipped so that row 0 is the top.
    Image read_image() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int width_ = 0, height_ = 0;
};

// The scene's geometry as Mesa draws it: one batch per shape, uploaded to buffer objects once
// (the geometry stays resident, as it does for Candela's rasterizer), so that drawing a frame is
// glClear + per batch {glMaterial, pointers, glDrawElements}. Needs a current context; the buffers
// belong to it.
class GLScene {
public:
    GLScene(const scene::Scene& scene, const scene::TessellationOptions& tessellation = {});
    ~GLScene();
    GLScene(const GLScene&) = delete;
    GLScene& operator=(const GLScene&) = delete;

    // All GL state for the scene except per-batch materials: viewport, matrices, lights, light
    // model, fog, depth test, shade model, clear colour. Call once per frame setup, not per frame.
    void apply_state(ShadeModel shade, int width, int height) const;
    // Clears and draws every batch. Does not wait for Mesa (call glFinish, or read_image).
    void draw() const;
    // With a single batch, binds its material and arrays once so that draw_bound() is only
    // glClear + glDrawElements (the benchmark's timed loop).
    void bind_single() const;
    void draw_bound() const;
    size_t triangle_count() const;

private:
    struct Batch {
        unsigned vbo = 0, ibo = 0;  // GL buffer names
        size_t vertex_count = 0, index_count = 0;
        int material = -1;
    };
    void bind_batch(const Batch& b) const;
    const scene::Scene& scene_;
    std::vector<Batch> batches_;
};

// Convenience for tests: one frame of `scene` at width×height in a fresh context.
// `draw_seconds`, when given, receives the time of glClear + draw + glFinish.
Image render(const scene::Scene& scene, ShadeModel shade, int width, int height,
             const scene::TessellationOptions& tessellation = {}, double* draw_seconds = nullptr);

// glFinish, for callers that time draw_bound() themselves.
void finish();

}  // namespace candela::mesa
