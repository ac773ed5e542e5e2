#include "candela/trace/path.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/trace/bsdf/lambert.h"
#include "candela/trace/bsdf/sampling.h"
#include "candela/trace/camera.h"
#include "candela/trace/lights.h"
#include "candela/trace/local.h"
#include "candela/trace/sampler.h"

namespace candela::trace {

namespace {

constexpr int kTile = 16;

// What the random numbers at a path vertex are for (sampler.h's node_dimension, node = bounce+1).
enum Purpose : uint64_t { kBsdf = 1, kRoulette = 2, kLightSelect = 3, kLightSample = 16 };

class Tracer {
public:
    Tracer(const scene::Scene& scene, const accel::Intersector& accel,
           PathStrategy strategy = PathStrategy::kMis)
        : scene_(scene),
          accel_(accel),
          lights_(scene),
          max_depth_(std::max(0, scene.settings.path.max_depth)),
          roulette_depth_(std::max(0, scene.settings.path.roulette_depth)),
          nee_(strategy != PathStrategy::kBsdf),
          bsdf_hits_(strategy != PathStrategy::kLight) {}

    // The radiance arriving along `ray` from the first surface it hits.
    Vec3f radiance(accel::Ray ray, const PixelSampler& rng) const {
        Vec3f L, beta(1);
        float bsdf_pdf = 0;  // the last bounce's pdf; 0 = camera ray (no MIS)
        for (int depth = 0;; ++depth) {
            accel::Hit hit;
            if (!accel_.intersect(ray, &hit)) {
                L += beta * lights_.environment(normalize(ray.d)) *
                     emitted_weight(bsdf_pdf, lights_.pdf_environment(normalize(ray.d)));
                break;
            }
            const Vec3f d = normalize(ray.d);
            const scene::Material* m = material(hit.shape);
            if (m && max_component(m->ke) > 0) {
                float light_pdf = 0;  // 0: not a light NEE can sample
                const int li = lights_.light_of_shape(hit.shape);
                if (li >= 0 && bsdf_pdf > 0)
                    light_pdf = lights_.pdf(size_t(li), ray.o, d, hit.p, hit.ng,
                                            hit.t * length(ray.d));
                L += beta * m->ke * emitted_weight(bsdf_pdf, light_pdf);
            }
            if (depth >= max_depth_) break;

            // Normals on the side the ray arrives from.
            const Vec3f ng = dot(hit.ng, d) < 0 ? hit.ng : -hit.ng;
            Vec3f n = dot(hit.ns, d) < 0 ? hit.ns : -hit.ns;
            if (!(dot(n, ng) > 0)) n = ng;
            const Vec3f kd = (m ? m->kd : Vec3f(0.8f)) * texture_color(scene_, m, hit.uv);
            const Lambert bsdf{kd};
            if (!(max_component(kd) > 0)) break;
            const uint64_t node = uint64_t(depth) + 1;

            L += beta * direct(hit, n, ng, bsdf, node, rng);

            const LambertSample s = bsdf.sample(n, rng.uniform2(node_dimension(node, kBsdf)));
            if (!(s.pdf > 0) || !(dot(s.wi, ng) > 0)) break;
            beta = beta * s.f * (dot(s.wi, n) / s.pdf);
            bsdf_pdf = s.pdf;

            if (depth + 1 >= roulette_depth_) {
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
    // The MIS weight of emission found by a BSDF-sampled ray whose light-sampling pdf is
    // `light_pdf` (0: NEE cannot sample it): 1 for camera rays and unsampled emitters.
    float emitted_weight(float bsdf_pdf, float light_pdf) const {
        if (!(bsdf_pdf > 0) || !(light_pdf > 0)) return 1;
        if (!nee_) return 1;
        if (!bsdf_hits_) return 0;
        return power_heuristic(bsdf_pdf, light_pdf);
    }

    // Next-event estimation: every delta light, and one emitter chosen by power (trace/lights.h),
    // MIS-weighted against the BSDF's pdf.
    Vec3f direct(const accel::Hit& hit, Vec3f n, Vec3f ng, const Lambert& bsdf, uint64_t node,
                 const PixelSampler& rng) const {
        Vec3f c;
        for (const DeltaLight& l : lights_.deltas()) {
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
            if (!(cos_s > 0) || !(dot(ng, wi) > 0)) continue;
            if (accel_.occluded(shadow, shadow.t_max)) continue;
            c += bsdf.f(n, wi) * e * cos_s;
        }
        if (!nee_ || !lights_.has_emitters()) return c;
        const LightSample ls = lights_.sample(hit.p, rng.uniform(node_dimension(node, kLightSelect)),
                                              rng.uniform2(node_dimension(node, kLightSample)));
        if (!(ls.pdf > 0) || !(max_component(ls.le) > 0)) return c;
        const float cos_s = dot(n, ls.wi);
        if (!(cos_s > 0) || !(dot(ng, ls.wi) > 0)) return c;
        const accel::Ray shadow = ls.infinite ? accel::spawn_ray(hit.p, ng, ls.wi)
                                              : accel::spawn_ray_to(hit.p, ng, ls.p);
        if (accel_.occluded(shadow, shadow.t_max)) return c;
        const float w = bsdf_hits_ ? power_heuristic(ls.pdf, bsdf.pdf(n, ls.wi)) : 1.0f;
        c += bsdf.f(n, ls.wi) * ls.le * (cos_s * w / ls.pdf);
        return c;
    }

    const scene::Scene& scene_;
    const accel::Intersector& accel_;
    LightSet lights_;
    int max_depth_, roulette_depth_;
    bool nee_, bsdf_hits_;  // the estimators PathStrategy enables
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
        const Tracer tracer(scene, *accel, options_.strategy);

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
