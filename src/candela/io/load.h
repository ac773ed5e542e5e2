// Scene loading by file extension: `.json` is a Candela scene (scene_json.h), `.obj` a bare
// Wavefront model (obj.h) that renders as it is: it gets a camera framing its bounds, one white
// directional light from over the viewer's right shoulder and GL's default global ambient (0.2).
// `.gltf`/`.glb` is a glTF 2.0 model (gltf.h) with its own cameras and lights, or the same
// defaults when it has none. Anything else throws candela::Error naming the file.
#pragma once

#include <string>
#include <vector>

#include "candela/io/scene_json.h"
#include "candela/scene/scene.h"

namespace candela::io {

scene::Scene load_scene(const std::string& path,
                        const std::vector<std::string>& methods = {});

// The light a bare OBJ gets: directional, white diffuse and specular, travelling from behind and
// above the camera's right shoulder towards what it looks at.
scene::Light default_light(const scene::Camera& camera);

}  // namespace candela::io
