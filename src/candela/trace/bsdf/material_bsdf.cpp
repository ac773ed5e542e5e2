#include "candela/trace/bsdf/material_bsdf.h"

#include <algorithm>
#include <cmath>

#include "candela/core/error.h"
#include "candela/trace/local.h"

namespace candela::trace {

namespace {

// Scales a and b by one factor so that a + b ≤ 1 in every channel.
void conserve(Vec3f* a, Vec3f* b) {
    const float m = max_component(*a + *b);
    if (m > 1) {
        *a = *a / m;
        *b = *b / m;
    }
}

PhongBxdf phong(Vec3f kd, Vec3f ks, float exponent, bool blinn) {
    conserve(&kd, &ks);
    return PhongBxdf{kd, ks, std::max(0.0f, exponent), blinn};
}

}  // namespace

Vec3f texture_rgb(const scene::Scene& scene, int index, Vec2f uv) {
    return texture_lookup(scene, index, uv);  // trace/local.h: the one scene-texture lookup
}

MaterialBsdfs::MaterialBsdfs(const scene::Scene& scene) : scene_(scene) {
    merl_.resize(scene.materials.size());
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const scene::Material& m = scene.materials[i];
        if (m.model != scene::BsdfModel::kMeasured) continue;
        const int t = m.measured_brdf;
        if (t < 0 || t >= int(scene.measured_brdfs.size()))
            throw Error("material \"" + m.name + "\": model \"measured\" without its table");
        // Materials sharing a table share its conversion.
        for (size_t j = 0; j < i; ++j) {
            if (merl_[j] && scene.materials[j].measured_brdf == t) merl_[i] = merl_[j];
        }
        if (!merl_[i])
            merl_[i] = std::make_shared<const Merl>(scene.measured_brdfs[size_t(t)].raw);
    }
    uniform_.resize(scene.materials.size());
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const scene::Material& m = scene.materials[i];
        if (m.has_checker || m.diffuse_texture >= 0 || m.base_color_texture >= 0 ||
            m.metallic_roughness_texture >= 0 || m.transmission_texture >= 0)
            continue;
        uniform_[i] = build(&m, Vec2f{0, 0});
    }
}

namespace {

// The mesh's own tangent (glTF TANGENT: xyz, w = ±1 the bitangent's sign) interpolated at the hit,
// world space; false where the hit is not on a mesh with tangents.
bool mesh_tangent(const scene::Scene& scene, const accel::Hit& hit, Vec3f* t, float* sign) {
    if (hit.shape < 0 || hit.shape >= int(scene.shapes.size())) return false;
    const scene::Shape& shape = scene.shapes[size_t(hit.shape)];
    if (shape.type != scene::ShapeType::kMesh || shape.mesh < 0 ||
        shape.mesh >= int(scene.meshes.size()))
        return false;
    const scene::Mesh& mesh = scene.meshes[size_t(shape.mesh)];
    if (mesh.tangents.size() != mesh.positions.size() || hit.primitive >= mesh.triangle_count())
        return false;
    const uint32_t* idx = &mesh.indices[size_t(hit.primitive) * 3];
    if (idx[0] >= mesh.positions.size() || idx[1] >= mesh.positions.size() ||
        idx[2] >= mesh.positions.size())
        return false;
    // Barycentric coordinates of the hit point in the world-space triangle.
    const Mat4& w = shape.world_from_object;
    const Vec3f p0 = transform_point(w, mesh.positions[idx[0]]);
    const Vec3f e1 = transform_point(w, mesh.positions[idx[1]]) - p0;
    const Vec3f e2 = transform_point(w, mesh.positions[idx[2]]) - p0;
    const Vec3f q = hit.p - p0;
    const float d00 = dot(e1, e1), d01 = dot(e1, e2), d11 = dot(e2, e2);
    const float d20 = dot(q, e1), d21 = dot(q, e2), den = d00 * d11 - d01 * d01;
    if (!(std::fabs(den) > 0)) return false;
    const float b1 = (d11 * d20 - d01 * d21) / den, b2 = (d00 * d21 - d01 * d20) / den;
    const float b0 = 1 - b1 - b2;
    const Vec4f& t0 = mesh.tangents[idx[0]];
    const Vec4f& t1 = mesh.tangents[idx[1]];
    const Vec4f& t2 = mesh.tangents[idx[2]];
    const Vec3f local{t0.x * b0 + t1.x * b1 + t2.x * b2, t0.y * b0 + t1.y * b1 + t2.y * b2,
                      t0.z * b0 + t1.z * b1 + t2.z * b2};
    *t = transform_vector(w, local);
    *sign = t0.w < 0 ? -1.0f : 1.0f;
    return true;
}

}  // namespace

Vec3f MaterialBsdfs::mapped_normal(const scene::Material* m, const accel::Hit& hit,
                                   Vec3f n) const {
    if (!m || m->normal_texture < 0 || m->normal_texture >= int(scene_.textures.size())) return n;
    Vec3f tangent = hit.dpdu;
    float sign = 0;  // 0: the bitangent follows ∂p/∂v
    mesh_tangent(scene_, hit, &tangent, &sign);
    Vec3f t = tangent - n * dot(tangent, n);
    if (!(dot(t, t) > 1e-20f)) return n;
    t = normalize(t);
    const Vec3f ng = dot(hit.ng, n) < 0 ? -hit.ng : hit.ng;  // on n's side
    Vec3f b;
    if (sign != 0) {
        // glTF: bitangent = cross(normal, tangent)·w with the outward normal, whichever side n is.
        const Vec3f n_outward = dot(hit.ng, n) < 0 ? -n : n;
        b = cross(n_outward, t) * sign;
    } else {
        b = cross(n, t);
        if (dot(b, hit.dpdv) < 0) b = -b;
    }
    const Vec3f c =
        texture_rgb(scene_, m->normal_texture, m->normal_uv.apply(hit.uv)) * 2 - Vec3f(1);
    const Vec3f mapped = t * (c.x * m->normal_scale) + b * (c.y * m->normal_scale) + n * c.z;
    if (!(dot(mapped, mapped) > 0)) return n;
    const Vec3f out = normalize(mapped);
    return dot(out, ng) > 0 ? out : n;
}

Bsdf MaterialBsdfs::build(const scene::Material* m, Vec2f uv) const {
    Bsdf b;
    if (!m) return b;
    const bool blinn = scene_.settings.highlight == scene::Highlight::kBlinnPhong;
    auto kd = [&] { return m->kd * texture_color(scene_, m, uv); };
    switch (m->model) {
        case scene::BsdfModel::kAuto:
            if (max_component(m->kt) > 0) {
                DielectricBxdf d;
                d.eta = m->ior;
                d.ggx.alpha = 0;
                d.tint = m->kt;
                b.model = d;
            } else if (max_component(m->kr) > 0) {
                Vec3f r = m->kr, c = kd();
                conserve(&r, &c);
                b.model = MirrorDiffuseBxdf{r, c};
            } else if (max_component(m->ks) > 0) {
                b.model = phong(kd(), m->ks, m->shininess, blinn);
            } else {
                b.model = LambertBxdf{kd()};
            }
            break;
        case scene::BsdfModel::kLambert:
            b.model = LambertBxdf{kd()};
            break;
        case scene::BsdfModel::kPhong:
            b.model = phong(kd(), m->ks, m->shininess, false);
            break;
        case scene::BsdfModel::kBlinnPhong:
            b.model = phong(kd(), m->ks, m->shininess, true);
            break;
        case scene::BsdfModel::kConductor: {
            ConductorBxdf c;
            c.ggx.alpha = roughness_to_alpha(m->roughness);
            c.fresnel = {ConductorFresnel::Kind::kComplex, m->eta, m->k};
            b.model = c;
            break;
        }
        case scene::BsdfModel::kDielectric: {
            DielectricBxdf d;
            d.eta = m->ior;
            d.ggx.alpha = roughness_to_alpha(m->roughness);
            d.tint = max_component(m->kt) > 0 ? m->kt : Vec3f(1);
            b.model = d;
            break;
        }
        case scene::BsdfModel::kMetallicRoughness: {
            const Vec3f base = m->base_color * texture_rgb(scene_, m->base_color_texture,
                                                           m->base_color_uv.apply(uv));
            float metallic = m->metallic, roughness = m->roughness;
            if (m->metallic_roughness_texture >= 0) {
                const Vec3f mr = texture_rgb(scene_, m->metallic_roughness_texture,
                                             m->metallic_roughness_uv.apply(uv));
                roughness *= mr.y;
                metallic *= mr.z;
            }
            float transmission = m->transmission;
            if (m->transmission_texture >= 0)
                transmission *=
                    texture_rgb(scene_, m->transmission_texture, m->transmission_uv.apply(uv)).x;
            const float ior = m->ior == 1 ? 1.5f : m->ior;
            b.model = MetallicRoughnessBxdf::make(base, metallic, roughness, transmission, ior);
            break;
        }
        case scene::BsdfModel::kMeasured: {
            const size_t i = size_t(m - scene_.materials.data());
            const Merl* t = i < merl_.size() ? merl_[i].get() : nullptr;
            if (t) {
                b.model = MeasuredBxdf{t};
            } else {
                b.model = LambertBxdf{kd()};
            }
            break;
        }
    }
    return b;
}

}  // namespace candela::trace
