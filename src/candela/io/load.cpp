#include "candela/io/load.h"

#include <algorithm>
#include <filesystem>

#include "candela/core/error.h"
#include "candela/io/gltf.h"
#include "candela/io/obj.h"

namespace candela::io {

scene::Light default_light(const scene::Camera& camera) {
    Vec3f forward = normalize(camera.look_at - camera.position);
    Vec3f right = normalize(cross(forward, camera.up));
    Vec3f up = cross(right, forward);
    scene::Light l;
    l.type = scene::LightType::kDirectional;
    // From a point above and to the right of the eye: the light travels forward, down and left.
    l.direction = normalize(forward - up * 0.5f - right * 0.5f);
    l.ambient = Vec3f(0);
    l.diffuse = l.specular = Vec3f(1);
    return l;
}

scene::Scene load_scene(const std::string& path, const std::vector<std::string>& methods) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".json") return read_scene_json(path, methods);
    if (ext == ".obj") {
        scene::Scene s = load_obj(path);
        s.camera = scene::frame_bounds(s.world_bounds());
        s.lights.push_back(default_light(s.camera));
        s.global_ambient = Vec3f(0.2f);
        return s;
    }
    if (ext == ".gltf" || ext == ".glb") return load_gltf(path);
    throw Error(path, 0, 0,
                "unknown scene file type \"" + ext + "\" (expected .json, .obj, .gltf or .glb)");
}

}  // namespace candela::io
