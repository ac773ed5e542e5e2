#include "candela/trace/path.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/trace/bsdf/bsdf.h"
#include "candela/trace/bsdf/material_bsdf.h"
#include "candela/trace/bsdf/sampling.h"
#include "candela/trace/camera.h"
#include "candela/trace/local.h"
#include "candela/trace/sampler.h"

namespace candela::trace {

namespace {

constexpr int kTile = 16;
constexpr int kRouletteDepth = 3;  // bounces before Russian roulette starts

// What the random numbers at a path vertex are for (sampler.h's node_dimension, node = bounce+1).
enum Purpose : uint64_t { kBsdf = 1, kRoulette = 2, kBsdfLobe = 3, kAreaLight = 16 };

// An emissive quad to sample: world space.
struct AreaLight {
    Vec3f corner, u, v, n;  // corner + a·u + b·v, a, b in [0, 1]; n = unit u×v
    float area = 0;
    Vec3f le;  // radiance: the quad material's ke
    int shape = -1;
};

struct DeltaLight {
    scene::LightType type = scene::LightType::kPoint;
    Vec3f position, direction;  // direction: the way a directional light travels (unit)
    Vec3f intensity;            // π·I
    Vec3f spot_direction;       // unit
    float spot_cos = -1, spot_exponent = 0;
    bool spot = false;
};

class Tracer {
public:
    Tracer(const scene::Scene& scene, const accel::Intersector& accel)
        : scene_(scene),
          accel_(accel),
          bsdfs_(scene),
          max_depth_(std::max(0, scene.settings.whitted.max_depth)) {
        light_of_shape_.assign(scene.shapes.size(), -1);
        for (const scene::Light& l : scene.lights) {
            if (l.type == scene::LightType::kArea) {
                if (l.shape < 0 || l.shape >= int(scene.shapes.size())) continue;
                const scene::Shape& s = scene.shapes[size_t(l.shape)];
                if (s.type != scene::ShapeType::kQuad) continue;
                AreaLight a;
                const Vec3f c = transform_point(s.world_from_object, s.center);
                a.u = transform_vector(s.world_from_object, s.u);
                a.v = transform_vector(s.world_from_object, s.v);
                a.corner = c - a.u * 0.5f - a.v * 0.5f;
                const Vec3f uv = cross(a.u, a.v);
                a.area = length(uv);
                if (!(a.area > 0)) continue;
                a.n = uv / a.area;
                const scene::Material* m = material(l.shape);
                a.le = m ? m->ke : Vec3f(0);
                if (!(max_component(a.le) > 0)) continue;
                a.shape = l.shape;
                light_of_shape_[size_t(l.shape)] = int(areas_.size());
                areas_.push_back(a);
                continue;
            }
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

    // The radiance arriving along `ray` from the first surface it hits.
    Vec3f radiance(accel::Ray ray, const PixelSampler& rng) const {
        Vec3f L, beta(1);
        float bsdf_pdf = 0;  // the last bounce's pdf; 0 = camera ray (no MIS)
        for (int depth = 0;; ++depth) {
            accel::Hit hit;
            if (!accel_.intersect(ray, &hit)) {
                L += beta * scene_.background;
                break;
            }
            const Vec3f d = normalize(ray.d);
            const scene::Material* m = material(hit.shape);
            if (m && max_component(m->ke) > 0) {
                float w = 1;
                const int li = light_of(hit.shape);
                if (li >= 0 && bsdf_pdf > 0) {
                    const AreaLight& a = areas_[size_t(li)];
                    const float dist = hit.t * length(ray.d);
                    const float cos_l = std::fabs(dot(a.n, d));
                    const float light_pdf = cos_l > 0 ? dist * dist / (cos_l * a.area) : 0;
                    w = power_heuristic(bsdf_pdf, light_pdf);
                }
                L += beta * m->ke * w;
            }
            if (depth >= max_depth_) break;

            // Normals on the side the ray arrives from.
            const Vec3f ng = dot(hit.ng, d) < 0 ? hit.ng : -hit.ng;
            Vec3f n = dot(hit.ns, d) < 0 ? hit.ns : -hit.ns;
            if (!(dot(n, ng) > 0)) n = ng;
            // The BSDF's frame is the outward shading normal (n on the side the ray arrives
            // from, turned back if the ray hit the back), so a dielectric knows inside from out.
            const bool front = dot(hit.ng, d) < 0;
            const Vec3f n_out = bsdfs_.shading_normal(m, hit, front ? n : -n);  // normal map
            n = front ? n_out : -n_out;
            const SurfaceBsdf bsdf(n_out, -d, bsdfs_.make(m, hit.uv));
            const uint64_t node = uint64_t(depth) + 1;

            if (!bsdf.all_delta()) L += beta * direct(hit, n, ng, bsdf, node, rng);

            const BsdfSample s = bsdf.sample(rng.uniform(node_dimension(node, kBsdfLobe)),
                                             rng.uniform2(node_dimension(node, kBsdf)));
            // A reflected wi must leave on the arriving side of both normals, a transmitted one
            // on the other side of both.
            const float cos_i = dot(s.wi, n);
            if (!s.valid() || !(max_component(s.f) > 0) || !(cos_i * dot(s.wi, ng) > 0)) break;
            beta = beta * s.f * (std::fabs(cos_i) / s.pdf);
            bsdf_pdf = s.delta() ? 0 : s.pdf;  // after a delta bounce an emitter counts fully

            if (depth + 1 >= kRouletteDepth) {
                const float survive = std::min(1.0f, max_component(beta));
                if (!(survive > 0)) break;
                if (survive < 1) {
                    if (rng.uniform(node_dimension(node, kRoulette)) >= survive) break;
                    beta = beta / survive;
                }
            }
            ray = accel::spawn_ray(hit.p, ng, s.wi);
        }
        return L;
    }

private:
    const scene::Material* material(int shape) const {
        if (shape < 0 || shape >= int(scene_.shapes.size())) return nullptr;
        const int mi = scene_.shapes[size_t(shape)].material;
        if (mi < 0 || mi >= int(scene_.materials.size())) return nullptr;
        return &scene_.materials[size_t(mi)];
    }
    int light_of(int shape) const {
        return shape >= 0 && shape < int(light_of_shape_.size()) ? light_of_shape_[size_t(shape)]
                                                                 : -1;
    }

    // Next-event estimation: every delta light, and one sample on every area light, MIS-weighted
    // against the BSDF's pdf.
    Vec3f direct(const accel::Hit& hit, Vec3f n, Vec3f ng, const SurfaceBsdf& bsdf, uint64_t node,
                 const PixelSampler& rng) const {
        Vec3f c;
        for (const DeltaLight& l : deltas_) {
            Vec3f wi, e;
            accel::Ray shadow;
            if (l.type == scene::LightType::kDirectional) {
                wi = -l.direction;
                e = l.intensity;
                shadow = accel::spawn_ray(hit.p, ng, wi);
            } else {
                const Vec3f to = l.position - hit.p;
                const float d2 = dot(to, to);
                if (!(d2 > 0)) continue;
                wi = to / std::sqrt(d2);
                float spot = 1;
                if (l.spot) {
                    const float cs = dot(-wi, l.spot_direction);
                    if (cs < l.spot_cos) continue;
                    spot = l.spot_exponent > 0 ? std::pow(std::max(cs, 0.0f), l.spot_exponent) : 1;
                }
                e = l.intensity * (spot / d2);
                shadow = accel::spawn_ray_to(hit.p, ng, l.position);
            }
            const float cos_s = dot(n, wi);
            if (!(cos_s * dot(ng, wi) > 0)) continue;  // both normals agree on wi's side
            const Vec3f f = bsdf.f(wi);
            if (!(max_component(f) > 0)) continue;
            if (accel_.occluded(shadow, shadow.t_max)) continue;
            c += f * e * std::fabs(cos_s);
        }
        for (size_t i = 0; i < areas_.size(); ++i) {
            const AreaLight& a = areas_[i];
            const Vec2f u = rng.uniform2(node_dimension(node, kAreaLight + i));
            const Vec3f q = a.corner + a.u * u.x + a.v * u.y;
            const Vec3f to = q - hit.p;
            const float d2 = dot(to, to);
            if (!(d2 > 0)) continue;
            const Vec3f wi = to / std::sqrt(d2);
            const float cos_s = dot(n, wi), cos_l = std::fabs(dot(a.n, wi));
            if (!(cos_s * dot(ng, wi) > 0) || !(cos_l > 0)) continue;
            const Vec3f f = bsdf.f(wi);
            if (!(max_component(f) > 0)) continue;
            const accel::Ray shadow = accel::spawn_ray_to(hit.p, ng, q);
            if (accel_.occluded(shadow, shadow.t_max)) continue;
            const float light_pdf = d2 / (cos_l * a.area);  // solid angle
            const float w = power_heuristic(light_pdf, bsdf.pdf(wi));
            c += f * a.le * (std::fabs(cos_s) * w / light_pdf);
        }
        return c;
    }

    const scene::Scene& scene_;
    const accel::Intersector& accel_;
    MaterialBsdfs bsdfs_;
    int max_depth_;
    std::vector<AreaLight> areas_;
    std::vector<DeltaLight> deltas_;
    std::vector<int> light_of_shape_;  // shape → index in areas_, or −1
};

class PathRenderer final : public Renderer {
public:
    explicit PathRenderer(const PathOptions& o) : options_(o) {}

    film::Film render(const scene::Scene& scene, const RenderOptions& ro) override {
        const int w = ro.width > 0 ? ro.width : scene.settings.width;
        const int h = ro.height > 0 ? ro.height : scene.settings.height;
        film::Film film(std::max(w, 0), std::max(h, 0), scene.background);
        if (w <= 0 || h <= 0) return film;
        film.depth.assign(size_t(w) * h, INFINITY);
        film.normal.assign(size_t(w) * h, Vec3f{});

        const accel::Kind kind = ro.accel.empty() ? options_.accel : accel::parse_kind(ro.accel);
        const int spp = std::max(1, ro.spp > 0 ? ro.spp : scene.settings.spp);
        const uint64_t seed = scene.settings.seed;
        auto accel = accel::make_intersector(kind, accel::build_geometry(scene));
        const CameraRays camera(scene.camera, w, h);
        const Tracer tracer(scene, *accel);

        // Stratified jitter over an nx × ny grid of the pixel.
        const int nx = std::max(1, int(std::sqrt(double(spp))));
        const int ny = (spp + nx - 1) / nx;
        const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
        Progress progress("path", int64_t(tiles_x) * tiles_y, ro.progress);
        parallel_for(int64_t(tiles_x) * tiles_y, [&](int64_t tile) {
            if (cancelled()) return;
            const int x0 = int(tile % tiles_x) * kTile, y0 = int(tile / tiles_x) * kTile;
            const int x1 = std::min(x0 + kTile, w), y1 = std::min(y0 + kTile, h);
            for (int y = y0; y < y1; ++y) {
                for (int x = x0; x < x1; ++x) {
                    const size_t i = size_t(y) * w + x;
                    Vec3f c;
                    for (int k = 0; k < spp; ++k) {
                        const PixelSampler rng(seed, i, uint64_t(k));
                        Vec2f j{0.5f, 0.5f};
                        if (spp > 1) {
                            const Vec2f u = rng.uniform2(kDimPixel);
                            j = {(float(k % nx) + u.x) / float(nx),
                                 (float(k / nx) + u.y) / float(ny)};
                        }
                        c += tracer.radiance(camera.ray(float(x) + j.x, float(y) + j.y), rng);
                    }
                    film.rgb[i] = c / float(spp);

                    const accel::Ray ray = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
                    accel::Hit hit;
                    if (!accel->intersect(ray, &hit)) continue;
                    film.depth[i] = -transform_point(camera.eye_from_world(), hit.p).z;
                    film.normal[i] = hit.ns;
                }
            }
            progress.advance();
        });
        progress.finish();
        return film;
    }

private:
    PathOptions options_;
};

}  // namespace

std::unique_ptr<Renderer> make_path_renderer() { return make_path_renderer(PathOptions{}); }

std::unique_ptr<Renderer> make_path_renderer(const PathOptions& options) {
    return std::make_unique<PathRenderer>(options);
}

}  // namespace candela::trace
