// From a scene::Material and a hit's uv to the BSDF the path tracer uses (bsdf.h). The explicit
// models read the material's physical face (scene.h: model, base_color, metallic, roughness, eta,
// k, transmission, measured, the PBR textures); BsdfModel::kAuto derives one from the classic
// coefficients (docs/scene-format.md, "Materials under the path tracer"):
//   kt > 0           smooth dielectric of index `ior`, refraction tinted by kt
//   else kr > 0      a perfect mirror of reflectance kr, plus kd/π as a Lambertian layer if kd > 0
//                    (one lobe per sample, chosen by luminance)
//   else ks > 0      normalized Phong (settings.highlight = phong) or Blinn-Phong (blinn-phong,
//                    the default) with exponent `shininess` over kd/π
//   else             Lambert, kd/π
// kd is modulated by the diffuse texture or checkerboard; base_color by base_color_texture;
// roughness and metallic by metallic_roughness_texture's G and B; transmission by
// transmission_texture's R — each looked up under its texture's sampler at the reference's
// UvTransform of uv (glTF KHR_texture_transform). Where kd + ks (or kd + kr)
// exceeds 1 in a channel both are scaled down by the same factor so that no surface reflects
// more than it receives. Explicit models:
//   lambert            kd
//   phong, blinn-phong kd, ks, shininess (whatever settings.highlight says)
//   conductor          eta, k, roughness (alpha = roughness²; a mirror below alpha 1e-3)
//   dielectric         ior, roughness; refraction tinted by kt if kt > 0, else clear
//   metallic-roughness base_color, metallic, roughness, transmission, ior (ior = 1, the scene
//                      default, reads as glTF's 1.5)
//   measured           the MERL table at `measured`, loaded once when MaterialBsdfs is built
// Normal maps (PBRT ch. 10, "Normal Mapping"): normal_texture holds a tangent-space normal, rgb in
// [0, 1] → [−1, 1], x and y scaled by normal_scale (glTF 2.0 §3.9.3). The tangent is the mesh's own
// (Mesh::tangents, interpolated at the hit's barycentric coordinates, bitangent = n × t · w as glTF
// defines it) where it has them, else the hit's ∂p/∂u with the bitangent n × t turned to agree with
// ∂p/∂v; either is made orthogonal to the shading normal.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "candela/accel/ray.h"
#include "candela/scene/scene.h"
#include "candela/trace/bsdf/bsdf.h"
#include "candela/trace/bsdf/measured/merl.h"

namespace candela::trace {

class MaterialBsdfs {
public:
    // Loads every measured material's table; throws candela::Error for a bad file.
    explicit MaterialBsdfs(const scene::Scene& scene);

    // The BSDF of material m (null: the GL default material, Lambert 0.8) at texture coordinate
    // uv. A material without textures has one BSDF everywhere, built once with the scene.
    Bsdf make(const scene::Material* m, Vec2f uv) const {
        if (const Bsdf* b = uniform(m)) return *b;
        return build(m, uv);
    }
    // The BSDF built once for an untextured material m (what make() returns everywhere on it),
    // or null: the caller builds it with make().
    const Bsdf* uniform(const scene::Material* m) const {
        const scene::Material* first = scene_.materials.data();
        if (m && !std::less<>()(m, first) && std::less<>()(m, first + uniform_.size())) {
            const std::optional<Bsdf>& b = uniform_[size_t(m - first)];
            if (b) return &*b;
        }
        return nullptr;
    }

    // The shading normal after m's normal map, for the unit shading normal n on the geometric
    // normal's side; n itself where there is no map, no tangent, or the mapped normal would
    // leave the geometric normal's hemisphere.
    Vec3f shading_normal(const scene::Material* m, const accel::Hit& hit, Vec3f n) const {
        if (!m || m->normal_texture < 0) return n;
        return mapped_normal(m, hit, n);
    }

private:
    Bsdf build(const scene::Material* m, Vec2f uv) const;
    Vec3f mapped_normal(const scene::Material* m, const accel::Hit& hit, Vec3f n) const;

    const scene::Scene& scene_;
    std::vector<std::shared_ptr<const Merl>> merl_;  // per material; null unless kMeasured
    std::vector<std::optional<Bsdf>> uniform_;        // per material; empty where textured
};

// The bilinear, repeating lookup of texture `index` (1 where there is none), as local.h's
// texture_color reads the diffuse texture.
Vec3f texture_rgb(const scene::Scene& scene, int index, Vec2f uv);

}  // namespace candela::trace
