// The rasterizing renderers (flat, Gouraud, Phong shading): the upper layer that turns a
// scene::Scene into draw calls of the lower layer (rasterizer.h), the way an OpenGL program would.
//
// Conventions: lighting happens in eye space (lights moved there by the camera's eye_from_world,
// as glLightfv does after gluLookAt), with the OpenGL 2.1 equation of shading/lighting.h and the
// scene's light-model settings. Flat: one colour per triangle, that of the provoking (last) vertex
// (GL) or computed at the centroid with the mean vertex normal (settings.flat_color_at). Gouraud:
// per-vertex colours clamped to [0,1], interpolated perspective-correctly. Phong: eye position and
// normal interpolated, the normal renormalized, lit per fragment. Diffuse textures modulate the
// whole lit colour (GL_MODULATE, so ambient, specular and emission too — GL's behaviour, not a
// "kd only" model). Fog per fragment from |z_eye| (Mesa) unless settings.fog_per_vertex; the
// interpolated coordinate is −z_eye, which equals |z_eye| wherever a fragment can be visible and,
// unlike Mesa's per-vertex |z_eye|, stays right on triangles that reach behind the eye.
// Output: Film::rgb is the clamped GL colour, box-filtered over the spp samples, written as is
// (linear; the default clamp tone map, exposure 1, leaves it unchanged); Film::depth is the
// eye-space distance along −z of the nearest sample of each pixel, +inf where nothing was drawn.
#pragma once

#include <memory>
#include <vector>

#include "candela/film/film.h"
#include "candela/raster/texture.h"
#include "candela/render/session.h"
#include "candela/scene/scene.h"
#include "candela/shading/lighting.h"

namespace candela::raster {

enum class Shading { kFlat, kGouraud, kPhong };

struct RenderTarget;  // rasterizer.h

// A scene made ready to draw, once, the way an OpenGL program keeps its buffer objects: each
// shape's world-space triangle mesh (scene::tessellate), its GL materials and texture, the world-
// space lights, the light model. Frames drawn from it (Rasterizer) redo only the per-frame work:
// the lights moved into eye space by the frame's camera, the vertex stage, rasterization and the
// film. A mesh the tessellation would only copy is used in place: the scene must outlive it.
struct PreparedShape {
    // World space; triangles with out-of-range indices skip. The scene's own mesh where its
    // tessellation would be an unchanged copy (scene::tessellation_is_copy), else `owned`.
    const scene::Mesh* mesh = nullptr;
    scene::Mesh owned;
    shading::GLMaterial material[2];       // [0] front, [1] back (= front unless two-sided)
    bool two_sided = false;
    bool cull_back = false;  // the material's cull_back_faces (glTF doubleSided false)
    int texture = -1;                      // index into PreparedScene::textures, −1 = none
    scene::UvTransform uv;                 // the material's diffuse_uv, applied per vertex
};

struct PreparedScene {
    PreparedScene() = default;
    explicit PreparedScene(const scene::Scene& scene);
    PreparedScene(const PreparedScene&) = delete;  // shapes point at their own meshes
    PreparedScene& operator=(const PreparedScene&) = delete;
    PreparedScene(PreparedScene&&) = default;
    PreparedScene& operator=(PreparedScene&&) = default;

    std::vector<PreparedShape> shapes;     // only those with triangles
    int64_t skipped_shapes = 0;            // shapes without triangles (they count for progress)
    std::vector<MipTexture> textures;
    std::vector<scene::Light> lights;      // world space
    shading::LightModel model;
    scene::RenderSettings settings;
    scene::Fog fog;
    Vec3f background{0, 0, 0};
};

// Draws prepared scenes, keeping its buffers (vertices, depth, bins, scratch) from frame to
// frame, so that once warm a frame of the same size allocates nothing. Not thread-safe; one per
// concurrent render.
class Rasterizer {
public:
    Rasterizer();
    ~Rasterizer();
    Rasterizer(const Rasterizer&) = delete;
    Rasterizer& operator=(const Rasterizer&) = delete;

    // Renders the view of `camera`, width × height with spp samples per pixel, into `film`,
    // reusing its storage when the size matches. The result is render_scene's, bit for bit.
    // `progress` (may be null) advances by work() over the frame.
    void render(const PreparedScene& scene, const scene::Camera& camera, Shading shading,
                int width, int height, int spp, film::Film& film, Progress* progress = nullptr);
    static int64_t work(const PreparedScene& scene, int width, int height);

private:
    struct Buffers;
    // The frame's target of width × height × spp, cleared to bg (renders into `film` at 1 spp).
    RenderTarget clear_target(int width, int height, int spp, Vec3f bg, film::Film& film);
    std::unique_ptr<Buffers> buffers_;
};

// The `flat`, `gouraud` and `phong` methods (render/session.h): prepare tessellates the scene
// into a PreparedScene once; a session's frames are Rasterizer::render, one pass each.
std::unique_ptr<render::Method> make_raster_method(Shading shading);

// One frame from scratch: the method's prepare, then one frame of the scene's view.
film::Film render_scene(const scene::Scene& scene, Shading shading,
                        const render::Settings& settings = {});

}  // namespace candela::raster
