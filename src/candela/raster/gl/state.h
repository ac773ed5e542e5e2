// The GL state machine behind the façade (internal to raster/gl/): everything glGet can return,
// the vertices of the glBegin/glEnd pair being recorded, and the batch of primitives not yet
// handed to the rasterizer. glEnd only records a primitive with a snapshot of the state its
// vertex stage reads (VertexSetup); primitives with the same rasterizer state are batched, and a
// batch is flushed — vertex stage in parallel over all its vertices, assembly, rasterization —
// when that state changes and before anything reads or clears the framebuffer.
// Eye space is GL's (the eye at the origin looking down −z).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "candela/core/math.h"
#include "candela/raster/framebuffer.h"
#include "candela/raster/gl/gl.h"
#include "candela/raster/rasterizer.h"
#include "candela/raster/texture.h"
#include "candela/raster/vertex.h"
#include "candela/shading/lighting.h"

namespace candela::gl {

constexpr int kMaxLights = 8;
// Mesa's limits (src/mesa/main/config.h), so that stack errors happen where they do in Mesa.
constexpr int kMaxModelviewDepth = 32;
constexpr int kMaxProjectionDepth = 32;
constexpr int kMaxTextureDepth = 10;
constexpr int kMaxTextureSize = 16384;  // GL_MAX_TEXTURE_SIZE, also the largest viewport
constexpr int kMaxTextureLevels = 15;   // log2(kMaxTextureSize) + 1

// One glVertex as recorded between glBegin and glEnd: the current attributes at that moment.
struct RecordedVertex {
    Vec4f position;  // object space
    Vec3f normal;
    Vec4f color;
    Vec4f texcoord;
    uint32_t material;  // index into material_snapshots, then (batched) into batch_materials
    uint32_t setup;     // (batched) index into batch_setups
};

// What the vertex stage of one primitive reads, fixed at its glEnd.
struct VertexSetup {
    Mat4 modelview, projection, texture;
    bool texture_identity = true;
    Mat4 normal_from_object;  // the inverse of the model-view; normals map with its transpose
    bool lighting = false, two_side = false, normalize = false, rescale = false;
    float rescale_factor = 1;
    std::vector<shading::GLLight> lights;  // the enabled ones, in eye space
    shading::LightModel model;
    bool color_material = false;
    int color_material_faces = 0;  // bit 0 front, bit 1 back
    shading::ColorMaterial color_material_mode = shading::ColorMaterial::kNone;
    // GL_REPLACE on a complete texture: the fragment colour becomes 1 where the texture has the
    // component, so that the rasterizer's GL_MODULATE gives the texel itself.
    bool replace_rgb = false, replace_alpha = false;
    bool flat = false;
    GLint viewport[4];
};

// One glBegin/glEnd in a batch: its vertices batch_recorded[first, first + count).
struct BatchedPrimitive {
    GLenum mode;
    uint32_t first, count;
    uint32_t setup;
};

struct TextureObject {
    struct Level {
        int width = 0, height = 0;
        GLint internal_format = 0;
        std::vector<Vec4f> texels;  // row 0 at the bottom (GL order)
    };
    std::array<Level, kMaxTextureLevels> levels;
    GLenum min_filter = GL_NEAREST_MIPMAP_LINEAR, mag_filter = GL_LINEAR;
    GLenum wrap_s = GL_REPEAT, wrap_t = GL_REPEAT;
    Vec4f border{0, 0, 0, 0};
    bool dirty = true;           // `sampler` must be rebuilt
    raster::MipTexture sampler;  // what the rasterizer samples; empty when incomplete
};

struct Context::State {
    State(int width, int height);

    // ---- errors
    GLenum error = GL_NO_ERROR;
    void set_error(GLenum e) {
        if (error == GL_NO_ERROR) error = e;
    }

    // ---- enables
    bool lighting = false, normalize = false, rescale_normal = false, color_material = false;
    bool depth_test = false, cull_face = false, fog = false, texture_2d = false, dither = true;

    // ---- lighting
    std::array<shading::GLLight, kMaxLights> lights;
    std::array<bool, kMaxLights> light_enabled{};
    shading::GLMaterial material[2];  // [0] front, [1] back
    Vec3f global_ambient{0.2f, 0.2f, 0.2f};
    bool local_viewer = false, two_side = false;
    GLenum color_control = GL_SINGLE_COLOR;
    GLenum color_material_face = GL_FRONT_AND_BACK, color_material_mode = GL_AMBIENT_AND_DIFFUSE;
    GLenum shade_model = GL_SMOOTH;

    // ---- rasterization
    GLenum front_face = GL_CCW, cull_mode = GL_BACK;
    bool depth_mask = true;
    GLint viewport[4];
    Vec4f clear_color{0, 0, 0, 0};
    float clear_depth = 1;
    GLenum fog_mode = GL_EXP;
    float fog_density = 1, fog_start = 0, fog_end = 1;
    Vec4f fog_color{0, 0, 0, 0};
    GLint pack_alignment = 4, unpack_alignment = 4;
    GLenum tex_env_mode = GL_MODULATE;

    // ---- matrices: stacks[0] model-view, [1] projection, [2] texture; back() is the top
    std::vector<Mat4> stacks[3];
    int matrix_mode = 0;

    // ---- current attributes
    Vec4f color{1, 1, 1, 1};
    Vec3f normal{0, 0, 1};
    Vec4f texcoord{0, 0, 0, 1};

    // ---- textures (0 is the default texture object)
    std::map<GLuint, TextureObject> textures;
    GLuint bound_texture = 0;
    GLuint next_texture_name = 1;

    // ---- glBegin/glEnd
    bool in_begin = false;
    GLenum begin_mode = 0;
    std::vector<RecordedVertex> recorded;
    std::vector<std::array<shading::GLMaterial, 2>> material_snapshots;
    bool material_changed = true;  // glMaterial since the last snapshot

    // ---- the batch not yet rasterized
    raster::Framebuffer fb;
    std::vector<RecordedVertex> batch_recorded;
    std::vector<BatchedPrimitive> batch_primitives;
    std::vector<VertexSetup> batch_setups;
    std::vector<std::array<shading::GLMaterial, 2>> batch_materials;
    raster::RasterState batch_state;
    bool batch_open = false;
    // Scratch of flush().
    std::vector<raster::Vertex> batch_vertices;
    std::vector<uint32_t> batch_indices, assembled;
    raster::DrawScratch draw_scratch;

    std::string strings[3];  // vendor, renderer, version

    Mat4& top() { return stacks[matrix_mode].back(); }
    void flush();  // the batch's vertex stage, assembly and rasterization
    // The rasterizer state the current GL state means (texture: the bound complete texture).
    raster::RasterState raster_state();
    // The bound texture's sampler when GL_TEXTURE_2D is on and the texture is complete.
    const raster::MipTexture* active_texture();
    void end_primitive();  // glEnd: batches the recorded vertices with their VertexSetup
};

// GL_COLOR_MATERIAL: copies the current colour into the tracked material properties.
void update_color_material(Context::State& s);
shading::ColorMaterial color_material_mode(const Context::State& s);

// The current thread's context state, or nullptr.
Context::State* current_state();

}  // namespace candela::gl
