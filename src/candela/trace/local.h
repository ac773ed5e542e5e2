// The local term of the ray-traced renderers: the OpenGL lighting equation of shading/ (the code
// the rasterizer runs) evaluated at a ray hit, in eye space (or, for a rigid camera, in world
// space with the same result: LocalShading), with per-light shadow factors:
//
//   I_local = e_m + a_m·a_s + Σ_i [ a_m·a_i·att_i·spot_i  +  S_i ⊙ I_i(diffuse + specular) ]
//
// (Whitted 1980, eq. 2 with Phong's local model replaced by GL's). S_i is an RGB factor in [0, 1]:
// 0 where light i is blocked, kt-tinted behind transparent occluders; a light's own ambient term
// is not shadowed. The result is clamped per channel as GL clamps a lit colour, then modulated by
// the surface's diffuse texture or checkerboard (GL_MODULATE), as the rasterizer does.
#pragma once

#include <span>
#include <vector>

#include "candela/accel/ray.h"
#include "candela/scene/scene.h"
#include "candela/shading/lighting.h"

namespace candela::trace {

// Per render: the scene's lights and materials in GL form, lights in the shading frame.
//
// The shading frame is eye space, where GL evaluates its lighting, or world space when the
// camera's eye_from_world is rigid (a rotation and a translation, as gluLookAt builds it): the
// equation takes only dot products and lengths of differences, which a rigid motion keeps, so
// world space gives GL's eye-space result to float rounding without transforming every hit. The
// viewer keeps GL's conventions there: the local viewer at the eye, the infinite one along the
// eye's +z axis.
struct LocalShading {
    const scene::Scene* scene = nullptr;
    Mat4 eye_from_world, world_from_eye;
    bool world_frame = false;   // shading in world space (a rigid camera)
    Mat4 frame_from_world;      // the identity, or eye_from_world
    shading::LightModel model;  // eye and view axis in the shading frame
    std::vector<shading::GLLight> lights;      // as glLightfv stores them, in the shading frame
    std::vector<shading::GLLight> lit;         // the same without their ambient terms
    std::vector<shading::GLLight> ambient;     // only their ambient terms
    std::vector<shading::GLMaterial> materials;
    shading::GLMaterial default_material;
    // Per scene shape, what surface_point decides from its material (indices into
    // scene.materials and materials, −1: the GL default): the front material, whether a hit on
    // the back turns round (two-sided lighting or a transmissive material), and the material
    // there (its `back` material, else the front one). `no_shape` for hits outside the table.
    struct ShapeMaterial {
        int front = -1, back = -1;
        bool turn_back = false;
    };
    std::vector<ShapeMaterial> shape_materials;
    ShapeMaterial no_shape;

    LocalShading(const scene::Scene& scene, const Mat4& eye_from_world);
};

// What a hit needs for shading: its material in both vocabularies and the point and normal in the
// shading frame. GL two-sided lighting (the scene's or the material's), and any transmissive
// material (kt > 0, seen from inside), turn back faces round: the back material and the reversed
// normal.
struct SurfacePoint {
    const scene::Material* material = nullptr;  // null: the GL default material
    const shading::GLMaterial* gl = nullptr;
    Vec3f p, n;         // in the shading frame (LocalShading::frame_from_world)
    bool back = false;  // the ray arrived at the back of the geometric normal
};

inline SurfacePoint surface_point(const LocalShading& ls, const accel::Hit& hit, Vec3f ray_d) {
    SurfacePoint sp;
    if (ls.world_frame) {
        sp.p = hit.p;
        sp.n = hit.ns;
    } else {
        sp.p = transform_point(ls.eye_from_world, hit.p);
        sp.n = normalize(transform_normal(ls.world_from_eye, hit.ns));
    }
    const LocalShading::ShapeMaterial& sm =
        hit.shape >= 0 && size_t(hit.shape) < ls.shape_materials.size()
            ? ls.shape_materials[size_t(hit.shape)]
            : ls.no_shape;
    sp.back = dot(hit.ng, ray_d) > 0;
    int mi = sm.front;
    if (sp.back && sm.turn_back) {
        sp.n = -sp.n;
        mi = sm.back;
    }
    sp.material = mi >= 0 ? &ls.scene->materials[size_t(mi)] : nullptr;
    sp.gl = mi >= 0 ? &ls.materials[size_t(mi)] : &ls.default_material;
    return sp;
}

// The local term with no shadows at all (exactly shading::light_point).
Vec3f local_unshadowed(const LocalShading& ls, const SurfacePoint& sp);

// The material of scene shape `shape`; null for no shape (−1, or out of range) or a shape without
// a valid material (the GL default material).
inline const scene::Material* material_of(const scene::Scene& scene, int shape) {
    if (shape < 0 || shape >= int(scene.shapes.size())) return nullptr;
    const int mi = scene.shapes[size_t(shape)].material;
    if (mi < 0 || mi >= int(scene.materials.size())) return nullptr;
    return &scene.materials[size_t(mi)];
}

// Whether the material's colour depends on uv (a diffuse texture or a checkerboard), so that a hit
// on it needs its uv (accel::Intersector::complete_hit after intersect_surface).
inline bool textured(const scene::Material* m) {
    return m && (m->has_checker || m->diffuse_texture >= 0);
}

// The diffuse texture or checkerboard colour at uv (1 where the material has none; uv through the
// material's diffuse_uv first), and the local colour clamped and modulated by it.
Vec3f texture_color(const scene::Scene& scene, const scene::Material* m, Vec2f uv);
// The lookup of scene.textures[texture] at uv under its sampler (1 for no texture):
// scene::texture_lookup (scene/texture_filter.h). The caller applies the reference's UvTransform.
Vec3f texture_lookup(const scene::Scene& scene, int texture, Vec2f uv);
// The emitted radiance at uv: ke, modulated by the emissive texture (glTF, through emissive_uv)
// where there is one.
Vec3f emission_color(const scene::Scene& scene, const scene::Material* m, Vec2f uv);
inline Vec3f finish_local(const scene::Scene& scene, const SurfacePoint& sp, Vec2f uv, Vec3f lit) {
    Vec3f c = clamp01(lit);
    if (textured(sp.material)) c = c * texture_color(scene, sp.material, uv);
    return c;
}

// GL fog over the eye-space distance |z_eye|, as the rasterizer applies it per fragment.
Vec3f apply_fog(const scene::Fog& fog, Vec3f rgb, float eye_distance);

}  // namespace candela::trace
