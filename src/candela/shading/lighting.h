// The local lighting equation of OpenGL 2.1 §2.14.1, the one implementation used by the rasterizer
// (per vertex or per fragment) and, later, by the ray tracers' local term:
//
//   c = e_m + a_m·a_s + Σ_i att_i·spot_i·[a_m·a_i + (n·VP_i)₊·d_m·d_i + f_i·(n·ĥ_i)₊^s·s_m·s_i]
//
// All vectors are in one frame of the caller's choosing (eye space for GL). `n` is used exactly as
// given: GL does not renormalize it unless GL_NORMALIZE is on, and its length scales the diffuse
// and specular dot products. Directions point away from the surface (VP_i: to the light).
// The result is not clamped; GL clamps per vertex (clamp_color) before interpolation.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::shading {

// A light as GL stores it after glLightfv: position and spot direction already in the shading frame.
struct GLLight {
    Vec4f position{0, 0, 1, 0};      // w = 0: directional, xyz = direction towards the light
    Vec3f ambient{0, 0, 0};
    Vec3f diffuse{1, 1, 1};
    Vec3f specular{1, 1, 1};
    Vec3f spot_direction{0, 0, -1};  // need not be unit length; normalized when used
    float spot_exponent = 0;
    float spot_cutoff_deg = 180;
    float kc = 1, kl = 0, kq = 0;
};

struct GLMaterial {
    Vec3f ambient{0.2f, 0.2f, 0.2f};
    Vec3f diffuse{0.8f, 0.8f, 0.8f};
    Vec3f specular{0, 0, 0};
    Vec3f emission{0, 0, 0};
    float shininess = 0;
    float alpha = 1;  // the diffuse alpha, which becomes the vertex alpha
};

struct LightModel {
    Vec3f global_ambient{0.2f, 0.2f, 0.2f};
    bool local_viewer = false;     // false: the viewer is at (0,0,+inf) of the frame, i.e. V = view_axis
    Vec3f eye{0, 0, 0};            // the eye position when local_viewer is true
    Vec3f view_axis{0, 0, 1};      // direction towards the infinite viewer (eye space: +z)
    scene::Highlight highlight = scene::Highlight::kBlinnPhong;
};

// The colour leaving point `p` with normal `n` (RGB, unclamped) and the material's alpha.
Vec4f light_point(const LightModel& model, std::span<const GLLight> lights, const GLMaterial& m,
                  Vec3f p, Vec3f n);

// The spot factor of GL 2.1 eq. 2.4, the one cone test of every method: for c = −VP·ŝ (the
// cosine between the spot direction and the direction from the light to the point), false
// outside the cone (c < cos cutoff), where the light gives nothing; inside, *spot = c₊^e (1 for
// e = 0: GL's 0⁰ = 1). The exponent is GL's, in [0, 128].
inline bool spot_factor(float c, float cos_cutoff, float exponent, float* spot) {
    if (c < cos_cutoff) return false;
    *spot = exponent == 0 ? 1.0f : std::pow(std::max(c, 0.0f), exponent);
    return true;
}

// The contribution of one light alone, without emission and global ambient (for tests, and for
// the ray tracers which multiply each light by its shadow factor).
// Inline: the ray tracers call it once per light at every hit.
inline Vec3f light_contribution(const LightModel& model, const GLLight& L, const GLMaterial& m,
                                Vec3f p, Vec3f n) {
    Vec3f vp;
    float att = 1;
    if (L.position.w != 0) {
        // w = 1 (every point light) and GL's default attenuation (1, 0, 0) at a finite distance
        // skip a division each: x·(1/1) = x, and 1 + 0·dist + 0·dist² = 1 exactly.
        Vec3f lp = L.position.w == 1 ? L.position.xyz() : L.position.xyz() / L.position.w;
        Vec3f d = lp - p;
        float dist = length(d);
        vp = dist > 0 ? d / dist : Vec3f{};
        if (!(L.kc == 1 && L.kl == 0 && L.kq == 0 && std::isfinite(dist))) {
            float denom = L.kc + L.kl * dist + L.kq * dist * dist;
            att = denom > 0 ? 1.0f / denom : 0.0f;
        }
    } else {
        vp = normalize(L.position.xyz());
    }

    float spot = 1;
    if (L.spot_cutoff_deg != 180) {
        // GL 2.1 eq. 2.4: (-VP · ŝ)₊^e inside the cone, 0 outside.
        float c = dot(-vp, normalize(L.spot_direction));
        float cos_cutoff = std::cos(radians(L.spot_cutoff_deg));
        if (!spot_factor(c, cos_cutoff, L.spot_exponent, &spot)) spot = 0;
    }
    float k = att * spot;
    if (k == 0) return Vec3f{};

    Vec3f color = m.ambient * L.ambient;
    float ndotl = dot(n, vp);
    if (ndotl > 0) {
        color += m.diffuse * L.diffuse * ndotl;
        // No highlight to add (a matte material or a light without specular colour): the term
        // below would be 0 · spec, with spec in [0, 1], so skipping it changes no bit.
        const Vec3f ks = m.specular * L.specular;
        if (ks == Vec3f(0)) return color * k;
        Vec3f v = model.local_viewer ? normalize(model.eye - p) : model.view_axis;
        float s;
        if (model.highlight == scene::Highlight::kBlinnPhong) {
            s = dot(n, normalize(vp + v));
        } else {
            // Phong 1975: R = 2(n·l)n − l, the mirror of the light direction about n.
            Vec3f r = n * (2 * ndotl) - vp;
            s = dot(r, v);
        }
        // GL defines 0^0 = 1 (a shininess of 0 gives a constant highlight on the lit side).
        float spec = m.shininess == 0 ? 1.0f : (s > 0 ? std::pow(s, m.shininess) : 0.0f);
        color += ks * spec;
    }
    return color * k;
}

// Emission plus the global ambient term: e_m + a_m·a_s.
inline Vec3f emission_and_ambient(const LightModel& model, const GLMaterial& m) {
    return m.emission + m.ambient * model.global_ambient;
}

inline Vec4f clamp_color(Vec4f c) {
    return {std::clamp(c.x, 0.0f, 1.0f), std::clamp(c.y, 0.0f, 1.0f), std::clamp(c.z, 0.0f, 1.0f),
            std::clamp(c.w, 0.0f, 1.0f)};
}

// GL_COLOR_MATERIAL: which material property tracks the current colour.
enum class ColorMaterial { kNone, kAmbient, kDiffuse, kSpecular, kEmission, kAmbientAndDiffuse };
GLMaterial apply_color_material(GLMaterial m, ColorMaterial mode, Vec4f color);

// From the scene's vocabulary to GL's. Lights are moved into the frame `frame_from_world` maps to
// (the camera's eye_from_world for the rasterizer), exactly as glLightfv does with the model-view.
// Area lights become GL lights at their centre: spots of cutoff 90° and exponent 1 facing
// u × v, or point lights if two-sided (scene::Light).
GLLight to_gl_light(const scene::Light& light, const Mat4& frame_from_world);
GLMaterial to_gl_material(const scene::Material& m);
// The same for a scene's material: GL has one emission colour per material, so an emissive
// texture (glTF's emissiveTexture, which modulates ke) contributes its mean colour.
GLMaterial to_gl_material(const scene::Material& m, const std::vector<scene::Texture>& textures);

// Fog blend factor f in [0,1] (GL 2.1 §3.10): 1 = no fog. c = f·c_fragment + (1−f)·c_fog.
float fog_factor(const scene::Fog& fog, float distance);

}  // namespace candela::shading
