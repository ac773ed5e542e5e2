// Scene loading by file extension: `.json` is a Candela scene (scene_json.h), `.pbrt` a pbrt-v4
// scene (pbrt.h), `.xml` a Mitsuba 3 scene (mitsuba.h), `.obj` a bare Wavefront model (obj.h) or `.ply` a bare PLY mesh (ply.h) that renders as it is: it gets a camera framing its bounds, the lights
// of add_model_lights and GL's default global ambient (0.2). `.gltf`/`.glb` is a glTF 2.0 model
// (gltf.h) with its own cameras and lights, or the same defaults when it has none. Anything else
// throws candela::Error naming the file.
#pragma once

#include <string>
#include <vector>

#include "candela/io/scene_json.h"
#include "candela/scene/scene.h"

namespace candela::io {

// How foreign scene formats (.pbrt, .xml) treat what Candela cannot honour: an error (the default), or
// with `lenient` one warning per kind, skipping it.
struct LoadOptions {
    bool lenient = false;
};

scene::Scene load_scene(const std::string& path,
                        const std::vector<std::string>& methods = {},
                        const LoadOptions& options = {});

// The light a bare model without emitters gets: directional, white diffuse and specular,
// travelling from behind and above the camera's right shoulder towards what it looks at.
scene::Light default_light(const scene::Camera& camera);

// The lights of a bare model (OBJ, or glTF without KHR_lights_punctual), after its camera is set.
// A model with emitters (shapes whose material has ke > 0 without an emissive texture) lights
// itself: the global methods integrate the emitters, and the local methods and Whitted, which
// cannot, get one stand-in Light::kArea per emitter (stand_in = true, shape = the emitter):
// at its area centroid, facing its area-weighted mean normal, with GL diffuse = specular
// = ke·A/π and inverse-square attenuation (kc = 0, kq = 1) — the direct light of a small
// Lambertian emitter of radiance ke and area A, π·I·cosθ/d² (DESIGN.md "Light units"); an
// emitter whose normals cancel (|Σ n·A| < A/2: a closed or curved mesh) or that emits from both
// faces lights all round, as a point light. A model without emitters gets default_light.
// Returns the number of stand-ins added.
int add_model_lights(scene::Scene& scene);

}  // namespace candela::io
