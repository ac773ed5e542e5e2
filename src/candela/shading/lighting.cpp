#include "candela/shading/lighting.h"

#include <algorithm>
#include <cmath>

namespace candela::shading {

Vec4f light_point(const LightModel& model, std::span<const GLLight> lights, const GLMaterial& m,
                  Vec3f p, Vec3f n) {
    Vec3f c = emission_and_ambient(model, m);
    for (const GLLight& L : lights) c += light_contribution(model, L, m, p, n);
    return {c, m.alpha};
}

GLMaterial apply_color_material(GLMaterial m, ColorMaterial mode, Vec4f color) {
    Vec3f c = color.xyz();
    switch (mode) {
        case ColorMaterial::kNone: break;
        case ColorMaterial::kAmbient: m.ambient = c; break;
        case ColorMaterial::kDiffuse: m.diffuse = c; m.alpha = color.w; break;
        case ColorMaterial::kSpecular: m.specular = c; break;
        case ColorMaterial::kEmission: m.emission = c; break;
        case ColorMaterial::kAmbientAndDiffuse:
            m.ambient = c;
            m.diffuse = c;
            m.alpha = color.w;
            break;
    }
    return m;
}

GLLight to_gl_light(const scene::Light& l, const Mat4& frame_from_world) {
    GLLight g;
    g.ambient = l.ambient;
    g.diffuse = l.diffuse;
    g.specular = l.specular;
    g.kc = l.kc;
    g.kl = l.kl;
    g.kq = l.kq;
    switch (l.type) {
        case scene::LightType::kDirectional:
            g.position = Vec4f(transform_vector(frame_from_world, -l.direction), 0.0f);
            break;
        case scene::LightType::kSpot:
            g.position = Vec4f(transform_point(frame_from_world, l.position), 1.0f);
            g.spot_direction = transform_vector(frame_from_world, l.spot_direction);
            g.spot_cutoff_deg = l.spot_cutoff_deg;
            g.spot_exponent = l.spot_exponent;
            break;
        case scene::LightType::kPoint:
            g.position = Vec4f(transform_point(frame_from_world, l.position), 1.0f);
            break;
        case scene::LightType::kArea:
            // Front side only: a spot of cutoff 90° and exponent 1 along u × v, the cosine lobe
            // of a small Lambertian emitter; a two-sided one lights all round, as a point light.
            g.position = Vec4f(transform_point(frame_from_world, l.position), 1.0f);
            if (!l.two_sided) {
                g.spot_direction = normalize(transform_vector(frame_from_world, cross(l.u, l.v)));
                g.spot_cutoff_deg = 90;
                g.spot_exponent = 1;
            }
            break;
    }
    return g;
}

GLMaterial to_gl_material(const scene::Material& m) {
    GLMaterial g;
    g.ambient = m.ka;
    g.diffuse = m.kd;
    g.specular = m.ks;
    g.emission = m.ke;
    g.shininess = m.shininess;
    g.alpha = m.alpha;
    return g;
}

GLMaterial to_gl_material(const scene::Material& m, const std::vector<scene::Texture>& textures) {
    GLMaterial g = to_gl_material(m);
    if (m.emissive_texture >= 0 && m.emissive_texture < static_cast<int>(textures.size())) {
        const std::vector<float>& px = textures[m.emissive_texture].rgba;
        double sum[3] = {0, 0, 0};
        for (size_t i = 0; i + 3 < px.size(); i += 4)
            for (int c = 0; c < 3; ++c) sum[c] += px[i + c];
        const double n = double(std::max<size_t>(1, px.size() / 4));
        g.emission *= Vec3f(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
    }
    return g;
}

float fog_factor(const scene::Fog& fog, float z) {
    float f = 1;
    switch (fog.mode) {
        case scene::Fog::Mode::kNone: return 1;
        case scene::Fog::Mode::kLinear:
            f = fog.end != fog.start ? (fog.end - z) / (fog.end - fog.start) : 1.0f;
            break;
        case scene::Fog::Mode::kExp: f = std::exp(-fog.density * z); break;
        case scene::Fog::Mode::kExp2: {
            float dz = fog.density * z;
            f = std::exp(-dz * dz);
            break;
        }
    }
    return std::clamp(f, 0.0f, 1.0f);
}

}  // namespace candela::shading
