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

#include "candela/film/film.h"
#include "candela/renderer.h"
#include "candela/scene/scene.h"

namespace candela::raster {

enum class Shading { kFlat, kGouraud, kPhong };

// options.width/height/spp override the scene's settings when > 0.
film::Film render_scene(const scene::Scene& scene, Shading shading, const RenderOptions& options);

class RasterRenderer : public Renderer {
public:
    explicit RasterRenderer(Shading shading) : shading_(shading) {}
    film::Film render(const scene::Scene& scene, const RenderOptions& options) override {
        return render_scene(scene, shading_, options);
    }
    Shading shading() const { return shading_; }

private:
    Shading shading_;
};

std::unique_ptr<Renderer> make_flat_renderer();
std::unique_ptr<Renderer> make_gouraud_renderer();
std::unique_ptr<Renderer> make_phong_renderer();

}  // namespace candela::raster
