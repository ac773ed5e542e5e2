#include "candela/trace/environment.h"

#include <algorithm>
#include <cmath>

namespace candela::trace {

Vec2f environment_uv(Vec3f d, float rotation_deg) {
    const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
    float u = 0.5f + (std::atan2(d.x, -d.z) + radians(rotation_deg)) / (2 * kPi);
    u -= std::floor(u);
    if (!(u < 1)) u = 0;
    const float v = std::min(theta / kPi, std::nextafter(1.0f, 0.0f));
    return {u, v};
}

Vec3f environment_direction(Vec2f uv, float rotation_deg) {
    const float theta = uv.y * kPi;
    const float phi = (uv.x - 0.5f) * 2 * kPi - radians(rotation_deg);
    const float s = std::sin(theta);
    return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

const scene::Texture* environment_texture(const scene::Scene& scene) {
    const int t = scene.environment.texture;
    if (t < 0 || t >= int(scene.textures.size())) return nullptr;
    const scene::Texture& tex = scene.textures[size_t(t)];
    if (tex.width <= 0 || tex.height <= 0 || tex.rgba.size() < size_t(tex.width) * tex.height * 4)
        return nullptr;
    return &tex;
}

Vec3f texel(const scene::Texture& t, Vec2f uv) {
    const int x = std::clamp(int(uv.x * float(t.width)), 0, t.width - 1);
    const int y = std::clamp(int(uv.y * float(t.height)), 0, t.height - 1);
    const float* p = &t.rgba[(size_t(y) * t.width + x) * 4];
    return {p[0], p[1], p[2]};
}

Vec3f environment_radiance(const scene::Scene& scene, Vec3f dir) {
    const scene::Texture* t = environment_texture(scene);
    if (!t) return scene.background;
    return texel(*t, environment_uv(normalize(dir), scene.environment.rotation_deg)) *
           scene.environment.intensity;
}

}  // namespace candela::trace
