// The lights of the physical renderers, built once per scene from scene::Scene:
//   - emitters: every quad, sphere and triangle-mesh shape whose material has ke > 0 is a light,
//     automatically — a Light::kArea entry is not needed (and adds nothing: its quad is the shape
//     already counted). An emitter emits from its front face, the side its geometric normal
//     points to (a quad's u × v, a triangle's counter-clockwise side, a sphere's outside), or from
//     both where its material says emission_two_sided (DESIGN.md "Emitters"; emits_towards). A
//     point sampled on the back of a one-sided emitter has zero radiance (its pdf is unchanged,
//     so that the estimators stay consistent with BSDF sampling). A quad is sampled uniformly by area;
//     a mesh by area over all its triangles (an alias table over the triangle areas, then a
//     uniform point in the triangle, Pharr, Jakob & Humphreys, "Physically Based Rendering", 4th
//     ed., §6.5.4) — or, where its two triangles make a parallelogram (a quad split along a
//     diagonal), as that quad: uniform by area, one linear map of the 2D sample;
//     a sphere by the solid angle it subtends, uniformly within its cone of directions (pbrt-v4
//     §6.2.4 "Sphere sampling"; by area from inside). A sphere under a non-uniform scale, and the
//     other analytic shapes (box, disk, quadrics, polygons, Bézier patches), are emitters found by
//     BSDF sampling only (light_of_shape = −1);
//   - the environment (trace/environment.h): the constant background, sampled uniformly over
//     the sphere, or the equirectangular map, importance-sampled by a 2D piecewise-constant
//     distribution of luminance·sinθ over its texels (pbrt-v4 §12.5.2 "ImageInfiniteLight");
//   - delta lights: point, spot and directional, with radiant intensity π·I (DESIGN.md "Light
//     units").
// Next-event estimation picks one emitter per sample with probability proportional to its power
// (an alias table, distribution.h — constant time however many lights): Φ = π·A·lum(Le) for an
// emitter of area A (2π·A·lum(Le) if two-sided), and π·R²·4π·lum(mean L) for the environment with R the radius of
// the scene's bounding sphere (pbrt §12.5, "Phi"). Delta lights are few and noise-free: the path
// tracer evaluates every one of them at every vertex instead of selecting among them, so its
// direct light from point, spot and directional lights stays the local model's exactly.
// All pdfs returned here are per unit solid angle at the reference point and include the
// selection probability, ready for the power heuristic.
#pragma once

#include <cstdint>
#include <vector>

#include "candela/accel/ray.h"
#include "candela/core/math.h"
#include "candela/scene/scene.h"
#include "candela/shading/lighting.h"
#include "candela/trace/distribution.h"

namespace candela::trace {

enum class EmitterKind : uint8_t { kQuad, kSphere, kMesh, kEnvironment };

// Whether an emitter with geometric normal n (unit or not) sends light along w (pointing away
// from it, towards whoever receives): its front face does, its back only if two-sided.
inline bool emits_towards(bool two_sided, Vec3f n, Vec3f w) { return two_sided || dot(n, w) > 0; }

// Whether a ray of direction d that hits a surface of material m (null: none) with geometric
// normal ng sees m's emission: m emits (ke > 0) and from the side the ray arrives on.
inline bool sees_emission(const scene::Material* m, Vec3f ng, Vec3f d) {
    return m && max_component(m->ke) > 0 && emits_towards(m->emission_two_sided, ng, -d);
}

struct Emitter {
    EmitterKind kind = EmitterKind::kQuad;
    bool two_sided = false;  // emits from both faces (Material::emission_two_sided)
    int shape = -1;
    Vec3f le;            // radiance (quads, spheres, meshes): the material's ke
    float area = 0;      // quad, mesh: total surface area; sphere: 4πr²
    float power = 0;     // what selection is proportional to
    Vec3f corner, u, v, n;  // quad: corner + a·u + b·v; n = unit u×v
    Vec3f center;        // sphere (world space)
    float radius = 0;
    uint32_t first = 0, count = 0;  // mesh: its triangles in LightSet's triangle arrays
    uint32_t cdf = 0;               // mesh: its triangle table (by area) in LightSet
};

struct DeltaLight {
    scene::LightType type = scene::LightType::kPoint;
    Vec3f position, direction;  // direction: the way a directional light travels (unit)
    Vec3f intensity;            // π·I
    Vec3f spot_direction;       // unit
    float spot_cos = -1, spot_exponent = 0;
    bool spot = false;
};

// The light a delta light sends towards a point p (geometric normal ng, for the shadow ray's
// offset): the unit direction wi towards it, the irradiance e at normal incidence (π·I for a
// directional light; π·I·spot/d² for a point or spot light — inverse square, GL's spot cone,
// DESIGN.md "Light units") and the shadow ray. False where it sends none (p at the light, or
// outside a spot's cone). The path tracer's and the photon method's next-event estimation.
[[gnu::always_inline]] inline bool delta_light_towards(const DeltaLight& l, Vec3f p, Vec3f ng,
                                                       Vec3f* wi, Vec3f* e, accel::Ray* shadow) {
    if (l.type == scene::LightType::kDirectional) {
        *wi = -l.direction;
        *e = l.intensity;
        *shadow = accel::spawn_ray(p, ng, *wi);
        return true;
    }
    const Vec3f to = l.position - p;
    const float d2 = dot(to, to);
    if (!(d2 > 0)) return false;
    *wi = to / std::sqrt(d2);
    float spot = 1;
    if (l.spot) {
        const float cs = dot(-*wi, l.spot_direction);
        if (!shading::spot_factor(cs, l.spot_cos, l.spot_exponent, &spot)) return false;
    }
    *e = l.intensity * (spot / d2);
    *shadow = accel::spawn_ray_to(p, ng, l.position);
    return true;
}

struct LightSample {
    Vec3f wi;              // unit, from the reference point towards the light
    Vec3f le;              // radiance arriving along −wi (unoccluded)
    Vec3f p;               // the point on the light; unused for the environment
    float pdf = 0;         // solid angle, including the selection probability; 0 = no sample
    bool infinite = false; // the environment: test occlusion along wi to infinity
    int light = -1;        // the emitter sampled
};

class LightSet {
public:
    explicit LightSet(const scene::Scene& scene);

    const std::vector<Emitter>& emitters() const { return emitters_; }
    const std::vector<DeltaLight>& deltas() const { return deltas_; }
    bool has_emitters() const { return !emitters_.empty(); }
    // With one emitter sample() chooses it whatever u_select is: a caller need not draw it.
    size_t emitter_count() const { return emitters_.size(); }

    // The probability that sample() picks emitter i.
    float pdf_select(size_t i) const { return select_.probability(i); }
    // Picks one emitter by power with u_select and samples a point/direction on it with u.
    LightSample sample(Vec3f ref, float u_select, Vec2f u) const;
    // The same for a given emitter; the pdf excludes the selection probability.
    LightSample sample_emitter(size_t i, Vec3f ref, Vec2f u) const;
    // A point p uniform by area on finite emitter i (quad, mesh, sphere) and its unit geometric
    // normal n (a sphere's outward), from u in [0,1)²: the point sample_emitter turns into a
    // direction, and where the photon method's photons leave.
    void sample_area(size_t i, Vec2f u, Vec3f* p, Vec3f* n) const;

    // The emitter index of a shape, or −1 if BSDF sampling alone finds it.
    int light_of_shape(int shape) const {
        return shape >= 0 && shape < int(light_of_shape_.size()) ? light_of_shape_[size_t(shape)]
                                                                 : -1;
    }
    // The pdf sample() has for the direction `wi` (unit) from `ref` that reaches emitter i at
    // `p` with geometric normal `ng` at distance `dist`.
    float pdf(size_t i, Vec3f ref, Vec3f wi, Vec3f p, Vec3f ng, float dist) const;
    // The pdf sample() has for an escaping direction (unit); 0 without an environment light.
    float pdf_environment(Vec3f wi) const;
    // The radiance of an escaping ray's direction (trace/environment.h).
    Vec3f environment(Vec3f wi) const;

private:
    bool as_parallelogram(uint32_t first, Emitter* e) const;
    void area_point(const Emitter& e, Vec2f u, Vec3f* p, Vec3f* n) const;  // sample_area

    const scene::Scene& scene_;
    std::vector<Emitter> emitters_;
    std::vector<DeltaLight> deltas_;
    std::vector<int> light_of_shape_;
    AliasTable select_;
    int environment_ = -1;  // index in emitters_
    // Mesh triangles in world space (v0, v1 − v0, v2 − v0, the unit normal) and, per mesh, the
    // table that picks one by area.
    std::vector<Vec3f> tri_v0_, tri_e1_, tri_e2_, tri_n_;
    std::vector<AliasTable> mesh_triangles_;  // indexed by Emitter::cdf
    const scene::Texture* env_map_ = nullptr;
    Distribution2D env_dist_;
    float env_intensity_ = 1, env_rotation_ = 0;
};

}  // namespace candela::trace
