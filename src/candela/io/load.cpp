#include "candela/io/load.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "candela/core/error.h"
#include "candela/io/gltf.h"
#include "candela/io/mitsuba.h"
#include "candela/io/obj.h"
#include "candela/io/pbrt.h"
#include "candela/io/ply.h"
#include "candela/scene/tessellate.h"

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

int add_model_lights(scene::Scene& scene) {
    int added = 0;
    for (size_t si = 0; si < scene.shapes.size(); ++si) {
        const scene::Shape& sh = scene.shapes[si];
        if (sh.material < 0 || sh.material >= int(scene.materials.size())) continue;
        const scene::Material& m = scene.materials[size_t(sh.material)];
        if (!(max_component(m.ke) > 0) || m.emissive_texture >= 0) continue;
        const scene::Mesh mesh = scene::tessellate(scene, sh);
        double area = 0;
        Vec3f centroid, normal;
        for (size_t t = 0; t < mesh.triangle_count(); ++t) {
            Vec3f p[3];
            for (int k = 0; k < 3; ++k) {
                const uint32_t i = mesh.indices[3 * t + size_t(k)];
                if (i >= mesh.positions.size()) continue;
                p[k] = transform_point(sh.world_from_object, mesh.positions[i]);
            }
            const Vec3f n2 = cross(p[1] - p[0], p[2] - p[0]);  // 2·area along the normal
            const float a = 0.5f * length(n2);
            if (!(a > 0)) continue;
            area += a;
            centroid += (p[0] + p[1] + p[2]) * (a / 3);
            normal += n2 * 0.5f;
        }
        if (!(area > 0)) continue;
        const float a = float(area);
        scene::Light l;
        l.type = scene::LightType::kArea;
        l.stand_in = true;
        l.shape = int(si);
        l.position = centroid / a;
        l.emission = m.ke;
        l.ambient = Vec3f(0);
        l.diffuse = l.specular = m.ke * (a / kPi);
        l.kc = 0;
        l.kl = 0;
        l.kq = 1;
        l.two_sided = m.emission_two_sided || !(length(normal) >= 0.5f * a);
        // u, v: a square of the emitter's area in its mean plane, u × v along the normal.
        const Vec3f n = length(normal) > 0 ? normalize(normal) : Vec3f(0, 1, 0);
        const Vec3f t = normalize(std::fabs(n.x) < 0.9f ? cross(n, Vec3f(1, 0, 0))
                                                         : cross(n, Vec3f(0, 1, 0)));
        const float side = std::sqrt(a);
        l.u = t * side;
        l.v = cross(n, t) * side;
        scene.lights.push_back(l);
        ++added;
    }
    if (added == 0) scene.lights.push_back(default_light(scene.camera));
    return added;
}

scene::Scene load_scene(const std::string& path, const std::vector<std::string>& methods,
                        const LoadOptions& options) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".json") return read_scene_json(path, methods);
    if (ext == ".pbrt") return load_pbrt(path, options);
    if (ext == ".xml") return load_mitsuba(path, options);
    if (ext == ".obj" || ext == ".ply") {
        scene::Scene s = ext == ".obj" ? load_obj(path) : load_ply(path);
        s.camera = scene::frame_bounds(s.world_bounds());
        add_model_lights(s);
        s.global_ambient = Vec3f(0.2f);
        return s;
    }
    if (ext == ".gltf" || ext == ".glb") {
        scene::Scene s = load_gltf(path);
        if (s.shapes.empty())
            throw Error(path, 0, 0,
                        "no geometry to render: expected a mesh primitive of mode TRIANGLES "
                        "in the default scene's nodes");
        return s;
    }
    throw Error(path, 0, 0,
                "unknown scene file type \"" + ext + "\" (expected .json, .obj, .ply, .pbrt, .xml, .gltf or .glb)");
}

}  // namespace candela::io
