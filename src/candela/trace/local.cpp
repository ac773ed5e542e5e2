#include "candela/trace/local.h"

#include <algorithm>
#include <cmath>

#include "candela/scene/texture_filter.h"

namespace candela::trace {

namespace {

// A rotation and a translation: orthonormal 3×3 part (to float rounding), no projective row.
bool rigid(const Mat4& m) {
    if (!(m(3, 0) == 0 && m(3, 1) == 0 && m(3, 2) == 0 && m(3, 3) == 1)) return false;
    constexpr float kTolerance = 1e-5f;
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
            const float d = m(0, i) * m(0, j) + m(1, i) * m(1, j) + m(2, i) * m(2, j);
            if (!(std::fabs(d - (i == j ? 1.0f : 0.0f)) <= kTolerance)) return false;
        }
    }
    return true;
}

}  // namespace

LocalShading::LocalShading(const scene::Scene& s, const Mat4& efw)
    : scene(&s), eye_from_world(efw) {
    if (!invert(eye_from_world, &world_from_eye)) world_from_eye = Mat4::identity();
    world_frame = rigid(eye_from_world);
    frame_from_world = world_frame ? Mat4::identity() : eye_from_world;
    model.global_ambient = s.global_ambient;
    model.local_viewer = s.settings.local_viewer;
    model.highlight = s.settings.highlight;
    if (world_frame) {
        model.eye = transform_point(world_from_eye, {0, 0, 0});
        model.view_axis = normalize(transform_vector(world_from_eye, {0, 0, 1}));
    }
    for (const scene::Light& l : s.lights) {
        shading::GLLight g = shading::to_gl_light(l, frame_from_world);
        lights.push_back(g);
        shading::GLLight a = g;
        a.diffuse = a.specular = Vec3f(0);
        ambient.push_back(a);
        g.ambient = Vec3f(0);
        lit.push_back(g);
    }
    for (const scene::Material& m : s.materials)
        materials.push_back(shading::to_gl_material(m, s.textures));
    const int n_materials = int(s.materials.size());
    no_shape.turn_back = s.settings.two_sided_lighting;
    for (const scene::Shape& sh : s.shapes) {
        ShapeMaterial sm;
        const int mi = sh.material >= 0 && sh.material < n_materials ? sh.material : -1;
        const scene::Material* m = mi >= 0 ? &s.materials[size_t(mi)] : nullptr;
        sm.front = sm.back = mi;
        sm.turn_back = s.settings.two_sided_lighting || (m && m->two_sided) ||
                       (m && max_component(m->kt) > 0);
        if (m && m->back >= 0 && m->back < n_materials) sm.back = m->back;
        shape_materials.push_back(sm);
    }
}

Vec3f local_unshadowed(const LocalShading& ls, const SurfacePoint& sp) {
    return shading::light_point(ls.model, ls.lights, *sp.gl, sp.p, sp.n).xyz();
}

Vec3f texture_lookup(const scene::Scene& scene, int texture, Vec2f uv) {
    if (texture < 0 || texture >= int(scene.textures.size())) return Vec3f(1);
    return scene::texture_lookup(scene.textures[size_t(texture)], uv);
}

Vec3f texture_color(const scene::Scene& scene, const scene::Material* m, Vec2f uv) {
    if (!m) return Vec3f(1);
    const Vec2f st = m->diffuse_uv.apply(uv);
    if (m->has_checker) return scene::checker_color(m->checker, st);
    return texture_lookup(scene, m->diffuse_texture, st);
}

Vec3f emission_color(const scene::Scene& scene, const scene::Material* m, Vec2f uv) {
    if (!m) return Vec3f(0);
    if (m->emissive_texture < 0) return m->ke;
    return m->ke * texture_lookup(scene, m->emissive_texture, m->emissive_uv.apply(uv));
}

Vec3f apply_fog(const scene::Fog& fog, Vec3f rgb, float eye_distance) {
    if (fog.mode == scene::Fog::Mode::kNone) return rgb;
    const float f = shading::fog_factor(fog, eye_distance);
    return rgb * f + fog.color * (1 - f);
}

}  // namespace candela::trace
