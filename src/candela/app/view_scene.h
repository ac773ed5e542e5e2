// What `candela view` shows and edits: its own copy of the scene, the prepared session of every
// method shown so far, and the edits of the panel and the keys (materials, lights, fog, the
// highlight model). A session's scene is immutable once prepared (render/session.h), so an edit
// changes the copy and drops every session; the next frame prepares the method again, which for
// the rasterizer is a copy of the shapes' materials and for the ray tracers a BVH build (the
// radiosity solution is solved again). No window here, so that the tests can drive it.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "candela/app/trackball.h"
#include "candela/render/session.h"
#include "candela/scene/scene.h"

namespace candela::app {

class ViewScene {
public:
    ViewScene(scene::Scene scene, const render::Settings& settings);

    const scene::Scene& scene() const { return scene_; }
    const render::Settings& settings() const { return settings_; }
    // The session of `method`, prepared on first use (and after an edit).
    render::Session& session(const std::string& method);
    bool prepared(const std::string& method) const { return sessions_.count(method) > 0; }
    // Prepares radiosity again, stopping progressive refinement after `shots` shots (0: until
    // converged): the viewer shows the solution building up the first time (docs/viewer.md).
    render::Session& radiosity_after(int shots);
    // Forgets the session of `method` (a radiosity solution left half built up).
    void drop(const std::string& method) { sessions_.erase(method); }
    // Counts edits: a frame drawn at an older version is out of date.
    int64_t version() const { return version_; }

    // A material as the panel edits it (kd, ks, shininess in [0, 128], GGX roughness in [0, 1]).
    // A material of BsdfModel::kAuto derives its physical face from the classic coefficients when
    // the session is prepared, so an edit of kd reaches every method.
    void set_material(int index, const scene::Material& material);
    // A light's colour × intensity goes to its diffuse and specular terms (and an area light's
    // emission); position as given. Indices out of range are ignored.
    void set_light(int index, const scene::Light& light);
    // Turns light `index` about `pivot` by the world rotation q: its position and directions,
    // and an area light's quad shape with it (the `l` drag).
    void turn_light(int index, Quat world_rotation, Vec3f pivot);
    // Fog on or off. On: the scene's own fog, or when it has none a linear fog in the background
    // colour from `near` to `far` (world units from the eye; the viewer passes 0.5 and 2 times
    // the distance to look_at).
    void set_fog(bool on, float near, float far);
    bool fog() const { return scene_.fog.mode != scene::Fog::Mode::kNone; }
    void set_highlight(scene::Highlight h);

private:
    void edited();

    scene::Scene scene_;
    render::Settings settings_;
    scene::Fog scene_fog_;  // the scene's own fog, restored by set_fog(true)
    std::map<std::string, std::unique_ptr<render::Session>> sessions_;
    int64_t version_ = 0;
};

// The rotation `view_rotation` (view coordinates of a camera whose world_from_view orientation is
// `orientation`) in world coordinates: orientation · view_rotation · orientation⁻¹.
Quat world_rotation(Quat orientation, Quat view_rotation);

// The methods whose films are linear radiance beyond [0, 1] (saved as EXR besides the PNG by the
// key s): every method but the three OpenGL rasterizing ones, which clamp as OpenGL does.
bool hdr_method(const std::string& method);

}  // namespace candela::app
