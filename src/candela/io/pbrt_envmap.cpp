#include "candela/io/pbrt_envmap.h"

#include <algorithm>
#include <cmath>

namespace candela::io {

Vec3f equal_area_square_to_sphere(Vec2f p) {
    const float u = 2 * p.x - 1, v = 2 * p.y - 1;
    const float up = std::fabs(u), vp = std::fabs(v);
    const float signed_distance = 1 - (up + vp);
    const float d = std::fabs(signed_distance);
    const float r = 1 - d;
    const float phi = (r == 0 ? 1 : (vp - up) / r + 1) * kPi / 4;
    const float z = std::copysign(1 - r * r, signed_distance);
    const float cos_phi = std::copysign(std::cos(phi), u);
    const float sin_phi = std::copysign(std::sin(phi), v);
    const float s = r * std::sqrt(std::max(0.0f, 2 - r * r));
    return Vec3f(cos_phi * s, sin_phi * s, z);
}

Vec2f equal_area_sphere_to_square(Vec3f d) {
    const float x = std::fabs(d.x), y = std::fabs(d.y), z = std::fabs(d.z);
    const float r = std::sqrt(std::max(0.0f, 1 - z));
    const float a = std::max(x, y);
    float b = std::min(x, y);
    b = a == 0 ? 0 : b / a;
    float phi = std::atan(b) * 2 / kPi;
    if (x < y) phi = 1 - phi;
    float v = phi * r;
    float u = r - v;
    if (d.z < 0) {
        std::swap(u, v);
        u = 1 - u;
        v = 1 - v;
    }
    u = std::copysign(u, d.x);
    v = std::copysign(v, d.y);
    return Vec2f(0.5f * (u + 1), 0.5f * (v + 1));
}

Vec3f latlong_direction(Vec2f uv) {
    const float phi = (uv.x - 0.5f) * 2 * kPi, theta = uv.y * kPi;
    return Vec3f(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
}

namespace {

// Bilinear lookup at (s, t) ∈ [0, 1]², t = 0 the first row; clamped at the edges.
Vec3f bilinear(const scene::Texture& t, float s, float tt) {
    const float x = s * float(t.width) - 0.5f, y = tt * float(t.height) - 0.5f;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const float fx = x - float(x0), fy = y - float(y0);
    auto at = [&](int i, int j) {
        i = std::clamp(i, 0, t.width - 1);
        j = std::clamp(j, 0, t.height - 1);
        const float* p = &t.rgba[(size_t(j) * size_t(t.width) + size_t(i)) * 4];
        return Vec3f(p[0], p[1], p[2]);
    };
    return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) +
           (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
}

}  // namespace

scene::Texture resample_environment(const scene::Texture& source, EnvironmentLayout layout,
                                    const Mat4& light_from_world) {
    scene::Texture out;
    out.path = source.path;
    out.height = layout == EnvironmentLayout::kEqualAreaOctahedral ? source.width : source.height;
    out.width = 2 * out.height;
    out.rgba.assign(size_t(out.width) * size_t(out.height) * 4, 1.0f);
    for (int j = 0; j < out.height; ++j)
        for (int i = 0; i < out.width; ++i) {
            const Vec2f uv((float(i) + 0.5f) / float(out.width), (float(j) + 0.5f) / float(out.height));
            const Vec3f w = normalize(transform_vector(light_from_world, latlong_direction(uv)));
            Vec2f st;
            if (layout == EnvironmentLayout::kEqualAreaOctahedral) {
                st = equal_area_sphere_to_square(w);
            } else {
                float phi = std::atan2(w.y, w.x);
                if (phi < 0) phi += 2 * kPi;
                st = Vec2f(phi / (2 * kPi), std::acos(std::clamp(w.z, -1.0f, 1.0f)) / kPi);
            }
            const Vec3f c = bilinear(source, st.x, st.y);
            float* p = &out.rgba[(size_t(j) * size_t(out.width) + size_t(i)) * 4];
            p[0] = c.x;
            p[1] = c.y;
            p[2] = c.z;
        }
    return out;
}

}  // namespace candela::io
