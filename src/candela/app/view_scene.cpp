#include "candela/app/view_scene.h"

#include <cmath>

#include "candela/app/methods.h"

namespace candela::app {

ViewScene::ViewScene(scene::Scene scene, const render::Settings& settings)
    : scene_(std::move(scene)), settings_(settings), scene_fog_(scene_.fog) {}

render::Session& ViewScene::session(const std::string& method) {
    auto it = sessions_.find(method);
    if (it == sessions_.end())
        it = sessions_.emplace(method, make_method(method)->prepare(scene_, settings_)).first;
    return *it->second;
}

render::Session& ViewScene::radiosity_after(int shots) {
    render::Settings s = settings_;
    s.radiosity.iterations = shots;
    sessions_.erase("radiosity");
    auto session = make_method("radiosity")->prepare(scene_, s);
    return *sessions_.emplace("radiosity", std::move(session)).first->second;
}

void ViewScene::edited() {
    sessions_.clear();  // they refer to the scene being changed: drop them first
    ++version_;
}

void ViewScene::set_material(int index, const scene::Material& material) {
    if (index < 0 || index >= static_cast<int>(scene_.materials.size())) return;
    edited();
    scene_.materials[size_t(index)] = material;
}

void ViewScene::set_light(int index, const scene::Light& light) {
    if (index < 0 || index >= static_cast<int>(scene_.lights.size())) return;
    edited();
    scene_.lights[size_t(index)] = light;
}

void ViewScene::turn_light(int index, Quat q, Vec3f pivot) {
    if (index < 0 || index >= static_cast<int>(scene_.lights.size())) return;
    const double angle = rotation_angle(q);
    if (!(angle > 0)) return;
    edited();
    const Vec3d axis{q.x, q.y, q.z};
    const auto turn = [&](Vec3f v) {
        const Vec3d r = rotate(q, Vec3d{v.x, v.y, v.z});
        return Vec3f{float(r.x), float(r.y), float(r.z)};
    };
    scene::Light& l = scene_.lights[size_t(index)];
    l.position = pivot + turn(l.position - pivot);
    l.direction = turn(l.direction);
    l.spot_direction = turn(l.spot_direction);
    l.u = turn(l.u);
    l.v = turn(l.v);
    if (l.type == scene::LightType::kArea && l.shape >= 0 &&
        l.shape < static_cast<int>(scene_.shapes.size())) {
        // The quad that is the light, turned about the pivot with it (w ≥ 0: q and −q are the
        // same rotation; rotation_angle is of the shorter way).
        const double s = q.w < 0 ? -1 : 1;
        const Vec3f a{float(s * axis.x), float(s * axis.y), float(s * axis.z)};
        scene::Shape& shape = scene_.shapes[size_t(l.shape)];
        shape.world_from_object = translate(pivot) * rotate(float(angle), a) *
                                  translate(-pivot) * shape.world_from_object;
    }
}

void ViewScene::set_fog(bool on, float near, float far) {
    if (on == fog()) return;
    edited();
    if (!on) {
        scene_.fog.mode = scene::Fog::Mode::kNone;
    } else if (scene_fog_.mode != scene::Fog::Mode::kNone) {
        scene_.fog = scene_fog_;
    } else {
        scene_.fog.mode = scene::Fog::Mode::kLinear;
        scene_.fog.color = scene_.background;
        scene_.fog.start = near;
        scene_.fog.end = far > near ? far : near + 1;
    }
}

void ViewScene::set_highlight(scene::Highlight h) {
    if (h == scene_.settings.highlight) return;
    edited();
    scene_.settings.highlight = h;
}

Quat world_rotation(Quat orientation, Quat view_rotation) {
    return normalized(orientation * view_rotation * conjugate(orientation));
}

bool hdr_method(const std::string& method) {
    return method != "flat" && method != "gouraud" && method != "phong";
}

}  // namespace candela::app
