#include "candela/trace/lights.h"

#include <algorithm>
#include <cmath>

#include "candela/trace/bsdf/sampling.h"
#include "candela/trace/environment.h"

namespace candela::trace {

namespace {

// The sphere's uniform scale under `m`, or 0 if m scales unevenly or shears.
float uniform_scale(const Mat4& m) {
    const Vec3f a = transform_vector(m, {1, 0, 0}), b = transform_vector(m, {0, 1, 0}),
                c = transform_vector(m, {0, 0, 1});
    const float la = length(a), lb = length(b), lc = length(c);
    const float tol = 1e-4f * std::max(la, std::max(lb, lc));
    if (std::fabs(la - lb) > tol || std::fabs(la - lc) > tol) return 0;
    if (std::fabs(dot(a, b)) > tol * la || std::fabs(dot(a, c)) > tol * la ||
        std::fabs(dot(b, c)) > tol * la)
        return 0;
    return la;
}

// A reference point this close to a sphere (|p − c|² ≤ r²·kOnSphere) — on its surface up to
// rounding, where the cone degenerates to a half-space — samples it by area, as from inside.
constexpr float kOnSphere = 1.0001f;

// The cone of directions from `ref` subtending a sphere (pbrt-v4 §6.2.4): 1 − cosθmax, with the
// Taylor expansion sin²θmax/2 where cosθmax rounds to 1.
float one_minus_cos_max(float sin2_max) {
    if (sin2_max < 0.00068523f) return sin2_max / 2;
    return 1 - std::sqrt(std::max(0.0f, 1 - sin2_max));
}

}  // namespace

LightSet::LightSet(const scene::Scene& scene) : scene_(scene) {
    light_of_shape_.assign(scene.shapes.size(), -1);
    for (size_t si = 0; si < scene.shapes.size(); ++si) {
        const scene::Shape& s = scene.shapes[si];
        if (s.material < 0 || s.material >= int(scene.materials.size())) continue;
        const Vec3f ke = scene.materials[size_t(s.material)].ke;
        if (!(max_component(ke) > 0)) continue;
        // Emission that varies over the surface (an emissive texture) is not sampled: such
        // surfaces (glTF emissive maps: glowing labels, screens) are found by BSDF rays alone.
        if (scene.materials[size_t(s.material)].emissive_texture >= 0) continue;
        Emitter e;
        e.shape = int(si);
        e.le = ke;
        e.two_sided = scene.materials[size_t(s.material)].emission_two_sided;
        if (s.type == scene::ShapeType::kQuad) {
            e.kind = EmitterKind::kQuad;
            const Vec3f c = transform_point(s.world_from_object, s.center);
            e.u = transform_vector(s.world_from_object, s.u);
            e.v = transform_vector(s.world_from_object, s.v);
            e.corner = c - e.u * 0.5f - e.v * 0.5f;
            const Vec3f uv = cross(e.u, e.v);
            e.area = length(uv);
            if (!(e.area > 0)) continue;
            e.n = uv / e.area;
        } else if (s.type == scene::ShapeType::kSphere) {
            const float k = uniform_scale(s.world_from_object);
            if (!(k > 0) || !(s.radius > 0)) continue;
            e.kind = EmitterKind::kSphere;
            e.center = transform_point(s.world_from_object, s.center);
            e.radius = s.radius * k;
            e.area = 4 * kPi * e.radius * e.radius;
        } else if (s.type == scene::ShapeType::kMesh) {
            if (s.mesh < 0 || s.mesh >= int(scene.meshes.size())) continue;
            const scene::Mesh& m = scene.meshes[size_t(s.mesh)];
            e.kind = EmitterKind::kMesh;
            e.first = uint32_t(tri_v0_.size());
            std::vector<float> areas;
            for (size_t t = 0; t < m.triangle_count(); ++t) {
                const uint32_t i0 = m.indices[3 * t], i1 = m.indices[3 * t + 1],
                               i2 = m.indices[3 * t + 2];
                if (i0 >= m.positions.size() || i1 >= m.positions.size() ||
                    i2 >= m.positions.size())
                    continue;
                const Vec3f p0 = transform_point(s.world_from_object, m.positions[i0]);
                const Vec3f e1 = transform_point(s.world_from_object, m.positions[i1]) - p0;
                const Vec3f e2 = transform_point(s.world_from_object, m.positions[i2]) - p0;
                const float a = 0.5f * length(cross(e1, e2));
                if (!(a > 0)) continue;
                tri_v0_.push_back(p0);
                tri_e1_.push_back(e1);
                tri_e2_.push_back(e2);
                tri_n_.push_back(normalize(cross(e1, e2)));
                areas.push_back(a);
                e.area += a;
            }
            e.count = uint32_t(tri_v0_.size()) - e.first;
            if (e.count == 0 || !(e.area > 0)) continue;
            if (e.count == 2 && as_parallelogram(e.first, &e)) {
                // Sampled as a quad: uniform over the same area, one linear map of u (no
                // triangle choice, no square root), which keeps a stratified u stratified.
                e.kind = EmitterKind::kQuad;
                tri_v0_.resize(e.first), tri_e1_.resize(e.first), tri_e2_.resize(e.first);
                tri_n_.resize(e.first);
            } else {
                e.cdf = uint32_t(mesh_triangles_.size());
                mesh_triangles_.emplace_back(areas);
            }
        } else {
            continue;
        }
        e.power = (e.two_sided ? 2 : 1) * kPi * e.area * luminance(e.le);
        light_of_shape_[si] = int(emitters_.size());
        emitters_.push_back(e);
    }

    // The environment: its power is that of its mean radiance onto the scene's bounding sphere.
    const Bounds3f b = scene.world_bounds();
    const float r = b.empty() ? 1.0f : std::max(1e-3f, 0.5f * length(b.diagonal()));
    env_map_ = environment_texture(scene);
    env_intensity_ = scene.environment.intensity;
    env_rotation_ = scene.environment.rotation_deg;
    float mean = 0;
    if (env_map_) {
        const int w = env_map_->width, h = env_map_->height;
        std::vector<float> f(size_t(w) * h);
        double sum = 0, weight = 0;
        for (int y = 0; y < h; ++y) {
            const float sin_theta = std::sin((float(y) + 0.5f) / float(h) * kPi);
            for (int x = 0; x < w; ++x) {
                const float* p = &env_map_->rgba[(size_t(y) * w + x) * 4];
                const float l = std::max(0.0f, luminance({p[0], p[1], p[2]})) * env_intensity_;
                f[size_t(y) * w + x] = l * sin_theta;
                sum += double(l) * sin_theta;
                weight += sin_theta;
            }
        }
        env_dist_ = Distribution2D(f, w, h);
        mean = weight > 0 ? float(sum / weight) : 0.0f;
        if (!(env_dist_.integral() > 0)) env_map_ = nullptr, mean = 0;
    } else {
        mean = luminance(scene.background);
    }
    if (mean > 0) {
        Emitter e;
        e.kind = EmitterKind::kEnvironment;
        e.le = env_map_ ? Vec3f(0) : scene.background;
        e.power = kPi * r * r * 4 * kPi * mean;
        environment_ = int(emitters_.size());
        emitters_.push_back(e);
    }

    std::vector<float> powers;
    for (const Emitter& e : emitters_) powers.push_back(e.power);
    select_ = AliasTable(powers);

    for (const scene::Light& l : scene.lights) {
        if (l.type == scene::LightType::kArea) continue;  // its quad is an emitter already
        DeltaLight d;
        d.type = l.type;
        d.position = l.position;
        d.direction = normalize(l.direction);
        d.intensity = l.diffuse * kPi;
        d.spot = l.type == scene::LightType::kSpot && l.spot_cutoff_deg < 180;
        d.spot_direction = normalize(l.spot_direction);
        d.spot_cos = std::cos(radians(l.spot_cutoff_deg));
        d.spot_exponent = l.spot_exponent;
        deltas_.push_back(d);
    }
}

// Whether triangles first and first + 1 of the triangle arrays make a parallelogram — two
// triangles with one edge in common (the same two vertices, bit for bit) whose other vertices
// mirror each other about its midpoint, within rounding (a quad of an OBJ split along a
// diagonal, the Cornell box's lamp) — and if so its corner (the first triangle's vertex off the
// shared edge), edge vectors u, v and unit normal n into *e. Uniform points over the
// parallelogram are uniform points over the two triangles, the area (their sum) unchanged.
bool LightSet::as_parallelogram(uint32_t first, Emitter* e) const {
    Vec3f a[3], b[3];
    for (int t = 0; t < 2; ++t) {
        Vec3f* v = t == 0 ? a : b;
        const uint32_t k = first + uint32_t(t);
        v[0] = tri_v0_[k];
        v[1] = tri_v0_[k] + tri_e1_[k];
        v[2] = tri_v0_[k] + tri_e2_[k];
    }
    int shared = 0, a_off = -1, b_off = 3;  // b_off: 0 + 1 + 2 less the shared ones
    for (int i = 0; i < 3; ++i) {
        bool in_b = false;
        for (int j = 0; j < 3; ++j)
            if (a[i] == b[j]) {
                in_b = true;
                b_off -= j;
            }
        if (in_b) {
            ++shared;
        } else {
            a_off = i;
        }
    }
    if (shared != 2 || a_off < 0 || b_off < 0 || b_off > 2) return false;
    const Vec3f corner = a[a_off], s1 = a[(a_off + 1) % 3], s2 = a[(a_off + 2) % 3];
    const Vec3f u = s1 - corner, v = s2 - corner;
    // The far vertex at corner + u + v: the diagonals' midpoints coincide, to rounding.
    const Vec3f miss = (corner + b[b_off]) - (s1 + s2);
    const float scale = std::max({length(u), length(v), length(corner)});
    if (!(length(miss) <= 1e-5f * scale)) return false;
    const Vec3f uv = cross(u, v);
    if (!(length(uv) > 0)) return false;
    e->corner = corner;
    e->u = u;
    e->v = v;
    e->n = normalize(uv);
    return true;
}

LightSample LightSet::sample(Vec3f ref, float u_select, Vec2f u) const {
    if (emitters_.empty()) return {};
    // One emitter (the Cornell box's lamp) is always bin 0 of the table: no draw.
    const size_t i = emitters_.size() == 1 ? 0 : select_.sample(u_select);
    LightSample s = sample_emitter(i, ref, u);
    s.pdf *= select_.probability(i);
    s.light = int(i);
    return s;
}

// Inlined into sample_emitter, on the path tracer's every vertex.
[[gnu::always_inline]] inline void LightSet::area_point(const Emitter& e, Vec2f u, Vec3f* p,
                                                        Vec3f* n) const {
    switch (e.kind) {
        case EmitterKind::kQuad:
            *p = e.corner + e.u * u.x + e.v * u.y;
            *n = e.n;
            return;
        case EmitterKind::kMesh: {
            // A triangle in proportion to its area by u.x, then a uniform point in it (uniform
            // over the mesh's area) by what the choice left of u.x and u.y — so that a 2D
            // stratified u stays stratified over the triangles (for a quad's two halves, the
            // alias table splits u.x at ½ as a CDF does). Uniform barycentrics: pbrt-v4
            // §6.5.4, the square-root warp.
            float ux = 0;
            const size_t k = e.first + mesh_triangles_[e.cdf].sample(u.x, &ux);
            const float su = std::sqrt(ux);
            const float b1 = 1 - su, b2 = u.y * su;
            *p = tri_v0_[k] + tri_e1_[k] * b1 + tri_e2_[k] * b2;
            *n = tri_n_[k];
            return;
        }
        case EmitterKind::kSphere:
            *n = uniform_sphere(u);
            *p = e.center + *n * e.radius;
            return;
        case EmitterKind::kEnvironment:
            *p = *n = Vec3f{};
            return;
    }
}

void LightSet::sample_area(size_t i, Vec2f u, Vec3f* p, Vec3f* n) const {
    area_point(emitters_[i], u, p, n);
}

LightSample LightSet::sample_emitter(size_t i, Vec3f ref, Vec2f u) const {
    LightSample s;
    const Emitter& e = emitters_[i];
    Vec3f p, n;  // a point on a finite emitter and its normal; the area pdf 1/A
    float area = e.area;
    switch (e.kind) {
        case EmitterKind::kQuad:
        case EmitterKind::kMesh:
            area_point(e, u, &p, &n);
            break;
        case EmitterKind::kSphere: {
            const Vec3f to_c = e.center - ref;
            const float dc2 = dot(to_c, to_c), r2 = e.radius * e.radius;
            if (dc2 <= r2 * kOnSphere) {  // inside or on it: by area (the back, from inside)
                area_point(e, u, &p, &n);
                break;
            }
            // pbrt-v4 §6.2.4: θ uniform in cosine within the cone, then the point on the sphere
            // that direction reaches first (angle α from the centre's view).
            const float sin2_max = r2 / dc2, sin_max = std::sqrt(sin2_max);
            const float omc = one_minus_cos_max(sin2_max);
            float cos_t = 1 - omc * u.x;  // (cosθmax − 1)·u + 1
            float sin2_t = 1 - cos_t * cos_t;
            if (sin2_max < 0.00068523f) {
                sin2_t = sin2_max * u.x;
                cos_t = std::sqrt(1 - sin2_t);
            }
            const float cos_a =
                sin2_t / sin_max + cos_t * std::sqrt(std::max(0.0f, 1 - sin2_t / sin2_max));
            const float sin_a = std::sqrt(std::max(0.0f, 1 - cos_a * cos_a));
            const float phi = 2 * kPi * u.y;
            const Frame f(normalize(to_c));
            n = -f.to_world({sin_a * std::cos(phi), sin_a * std::sin(phi), cos_a});
            p = e.center + n * e.radius;
            const Vec3f d = p - ref;
            const float dl = length(d);
            if (!(dl > 0)) return s;
            s.wi = d / dl;
            s.p = p;
            s.le = e.le;
            s.pdf = 1 / (2 * kPi * omc);
            return s;
        }
        case EmitterKind::kEnvironment: {
            s.infinite = true;
            if (!env_map_) {
                s.wi = uniform_sphere(u);
                s.le = e.le;
                s.pdf = 1 / (4 * kPi);
                return s;
            }
            float pdf_uv = 0;
            const Vec2f uv = env_dist_.sample(u, &pdf_uv);
            const float sin_t = std::sin(uv.y * kPi);
            if (!(pdf_uv > 0) || !(sin_t > 0)) return s;
            // Radiance and pdf from the direction itself, so that they equal what an escaping
            // BSDF ray along it gets (MIS) even where rounding moves it across a texel edge.
            s.wi = environment_direction(uv, env_rotation_);
            const Vec2f uv_w = environment_uv(s.wi, env_rotation_);
            const float sin_w = std::sin(uv_w.y * kPi);
            if (!(sin_w > 0)) return s;
            s.le = texel(*env_map_, uv_w) * env_intensity_;
            s.pdf = env_dist_.pdf(uv_w) / (2 * kPi * kPi * sin_w);
            return s;
        }
    }
    const Vec3f d = p - ref;
    const float d2 = dot(d, d);
    if (!(d2 > 0)) return s;
    s.wi = d / std::sqrt(d2);
    const float cos_l = std::fabs(dot(n, s.wi));
    if (!(cos_l > 0)) return s;
    s.p = p;
    s.le = emits_towards(e.two_sided, n, -s.wi) ? e.le : Vec3f(0);
    s.pdf = d2 / (cos_l * area);
    return s;
}

float LightSet::pdf(size_t i, Vec3f ref, Vec3f wi, Vec3f /*p*/, Vec3f ng, float dist) const {
    if (i >= emitters_.size()) return 0;
    const Emitter& e = emitters_[i];
    float pdf = 0;
    if (e.kind == EmitterKind::kEnvironment) return pdf_environment(wi);
    if (e.kind == EmitterKind::kSphere) {
        const Vec3f to_c = e.center - ref;
        const float dc2 = dot(to_c, to_c), r2 = e.radius * e.radius;
        if (dc2 > r2 * kOnSphere) {
            pdf = 1 / (2 * kPi * one_minus_cos_max(r2 / dc2));
            return pdf * pdf_select(i);
        }
    }
    const float cos_l = std::fabs(dot(ng, wi));
    if (!(cos_l > 0) || !(e.area > 0)) return 0;
    pdf = dist * dist / (cos_l * e.area);
    return pdf * pdf_select(i);
}

float LightSet::pdf_environment(Vec3f wi) const {
    if (environment_ < 0) return 0;
    const float sel = pdf_select(size_t(environment_));
    if (!env_map_) return sel / (4 * kPi);
    const Vec2f uv = environment_uv(wi, env_rotation_);
    const float sin_t = std::sin(uv.y * kPi);
    if (!(sin_t > 0)) return 0;
    return sel * env_dist_.pdf(uv) / (2 * kPi * kPi * sin_t);
}

Vec3f LightSet::environment(Vec3f wi) const {
    if (!env_map_) return scene_.background;
    return texel(*env_map_, environment_uv(wi, env_rotation_)) * env_intensity_;
}

}  // namespace candela::trace
