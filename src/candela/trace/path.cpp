#include "candela/trace/path.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/progress.h"
#include "candela/film/filter.h"
#include "candela/film/splat.h"
#include "candela/film/tiles.h"
#include "candela/trace/bsdf/bsdf.h"
#include "candela/trace/bsdf/material_bsdf.h"
#include "candela/trace/bsdf/sampling.h"
#include "candela/trace/camera.h"
#include "candela/trace/camera_pass.h"
#include "candela/trace/lights.h"
#include "candela/trace/local.h"
#include "candela/trace/sampler.h"

namespace candela::trace {

namespace {

// What the random numbers at a path vertex are for (sampler.h's node_dimension, node = bounce+1).
enum PathDimension : uint64_t {
    kBsdf = 1, kRoulette = 2, kLightSelect = 3, kBsdfLobe = 4, kLightSample = 16
};

// The dimensions of one path vertex, their hashes computed once per render (sampler.h).
struct VertexDimensions {
    SampleDimension bsdf, roulette, light_select, bsdf_lobe, light_sample;
    explicit VertexDimensions(uint64_t node)
        : bsdf(node_dimension(node, kBsdf)),
          roulette(node_dimension(node, kRoulette)),
          light_select(node_dimension(node, kLightSelect)),
          bsdf_lobe(node_dimension(node, kBsdfLobe)),
          light_sample(node_dimension(node, kLightSample)) {}
};

// The numbers a path vertex draws for next-event estimation and for its bounce. They depend on
// (pixel, sample, dimension) alone, never on the path, so the path loop draws them before it
// traces the ray that reaches the vertex: each draw is a chain of some sixty cycles of
// multiplications and table lookups (sampler.h), and drawn there it runs while the intersection
// test does, instead of stalling the light sample and the BSDF sample that wait for it. The same
// numbers, drawn earlier; the roulette's only where the vertex plays it.
struct VertexDraws {
    float light_select = 0;  // the emitter's choice, where there is more than one
    Vec2f light;             // the point on the emitter
    Vec2f bsdf;              // the bounce's direction
    float roulette = 0;
};

// Vertices past this many are rare enough (max_depth is 8 by default) to hash their dimensions
// when they are reached.
constexpr int kTabulatedNodes = 64;

class PathIntegrator {
public:
    PathIntegrator(const scene::Scene& scene, const accel::Intersector& accel,
           PathStrategy strategy = PathStrategy::kMis)
        : scene_(scene),
          accel_(accel),
          lights_(scene),
          bsdfs_(scene),
          max_depth_(std::max(0, scene.settings.path.max_depth)),
          roulette_depth_(std::max(0, scene.settings.path.roulette_depth)),
          nee_(strategy != PathStrategy::kBsdf),
          bsdf_hits_(strategy != PathStrategy::kLight) {
        for (int node = 0; node <= std::min(max_depth_, kTabulatedNodes); ++node)
            dimensions_.emplace_back(uint64_t(node));
    }

    // The radiance arriving along `ray` from the first surface it hits.
    Vec3f radiance(accel::Ray ray, const PixelSampler& rng) const {
        return trace(ray, rng, Vec3f(1), 0, 0);
    }

    // The light a Lambertian point (p, unit normal n on the side light leaves towards) of
    // reflectance kd reflects: the same estimate as at the first vertex of a camera path that hit
    // it (node 1), its BSDF kd/π — next-event estimation MIS-weighted against the BSDF, then
    // one bounce along the cosine-distributed direction from u (f·cosθ/pdf = kd) continued by
    // trace(). Its emission is the caller's.
    Vec3f reflected(Vec3f p, Vec3f n, Vec3f kd, Vec2f u, const PixelSampler& rng) const {
        if (max_depth_ < 1) return {};  // a path of depth 0 sees emission only
        const SurfaceBsdf bsdf(n, n, Bsdf{LambertBxdf{kd}});
        constexpr uint64_t kNode = 1;
        std::optional<VertexDimensions> scratch;
        const VertexDimensions& dims = dimensions(kNode, &scratch);
        const VertexDraws draws = draw(0, dims, rng, /*with_bsdf=*/false);  // the bounce is u
        Vec3f L = direct_light(p, n, n, bsdf, draws);
        const BsdfSample s = bsdf.sample(0, u);
        const float cos_i = dot(s.wi, n);
        if (!s.valid() || !(max_component(s.f) > 0) || !(cos_i > 0)) return L;
        Vec3f beta = s.f * (cos_i / s.pdf);
        if (!roulette(0, draws, &beta)) return L;
        return L + trace(accel::spawn_ray(p, n, s.wi), rng, beta, s.pdf, 1);
    }

private:
    // The path from `ray` on, its vertices at depth, depth + 1, ... (node = depth + 1), with
    // throughput beta and the pdf of the BSDF sample that chose `ray` (0: a camera ray, no MIS).
    Vec3f trace(accel::Ray ray, const PixelSampler& rng, Vec3f beta, float bsdf_pdf,
                int first_depth) const {
        Vec3f L;
        std::optional<VertexDimensions> scratch;
        Bsdf built;  // a textured material's BSDF at the hit
        for (int depth = first_depth;; ++depth) {
            const VertexDimensions* dims = nullptr;
            VertexDraws draws;
            if (depth < max_depth_) {  // the last vertex gathers emission only
                dims = &dimensions(uint64_t(depth) + 1, &scratch);
                draws = draw(depth, *dims, rng);
            }
            accel::Hit hit;
            if (!accel_.intersect(ray, &hit)) {
                L += beta * lights_.environment(normalize(ray.d)) *
                     emitted_weight(bsdf_pdf, lights_.pdf_environment(normalize(ray.d)));
                break;
            }
            const Vec3f d = normalize(ray.d);
            const scene::Material* m = material_of(scene_, hit.shape);
            if (sees_emission(m, hit.ng, d)) {
                float light_pdf = 0;  // 0: not a light NEE can sample
                const int li = lights_.light_of_shape(hit.shape);
                if (li >= 0 && bsdf_pdf > 0)
                    light_pdf = lights_.pdf(size_t(li), ray.o, d, hit.p, hit.ng,
                                            hit.t * length(ray.d));
                L += beta * emission_color(scene_, m, hit.uv) *
                     emitted_weight(bsdf_pdf, light_pdf);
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
            // An untextured material's BSDF is copied once, from the one built with the scene.
            const Bsdf* uniform = bsdfs_.uniform(m);
            const SurfaceBsdf bsdf(n_out, -d,
                                   uniform ? *uniform : (built = bsdfs_.make(m, hit.uv)));

            // The bounce is sampled before next-event estimation, whose shadow ray it does not
            // need: the path's own chain (sample, next ray, next hit) starts first.
            // u1 chooses a lobe; a one-lobe model ignores it, so it is not drawn.
            const float u1 = bsdf.uses_lobe_sample() ? rng.uniform(dims->bsdf_lobe) : 0.0f;
            const BsdfSample s = bsdf.sample(u1, draws.bsdf);

            if (!bsdf.all_delta()) L += beta * direct_light(hit.p, n, ng, bsdf, draws);
            // A reflected wi must leave on the arriving side of both normals, a transmitted one
            // on the other side of both.
            const float cos_i = dot(s.wi, n);
            if (!s.valid() || !(max_component(s.f) > 0) || !(cos_i * dot(s.wi, ng) > 0)) break;
            beta = beta * s.f * (std::fabs(cos_i) / s.pdf);
            bsdf_pdf = s.delta() ? 0 : s.pdf;  // after a delta bounce an emitter counts fully
            if (!roulette(depth, draws, &beta)) break;
            ray = accel::spawn_ray(hit.p, ng, s.wi);
        }
        return L;
    }

    // Russian roulette after the bounce at `depth`: false ends the path; a survivor's
    // throughput is divided by its survival probability.
    bool roulette(int depth, const VertexDraws& draws, Vec3f* beta) const {
        if (!plays_roulette(depth)) return true;
        const float survive = std::min(1.0f, max_component(*beta));
        if (!(survive > 0)) return false;
        if (survive < 1) {
            if (draws.roulette >= survive) return false;
            *beta = *beta / survive;
        }
        return true;
    }

    bool plays_roulette(int depth) const { return depth + 1 >= roulette_depth_; }

    // The draws of the vertex at `depth` (VertexDraws).
    // with_bsdf false: not the bounce's direction (the caller has its own).
    // Always inline (as direct_light): drawn before the vertex's ray is traced, its hashes
    // overlap the intersection only inside trace().
    [[gnu::always_inline]] VertexDraws draw(int depth, const VertexDimensions& dims,
                                            const PixelSampler& rng, bool with_bsdf = true) const {
        VertexDraws d;
        if (nee_ && lights_.has_emitters()) {
            // The emitter's choice is not drawn where there is only one (the Cornell box's lamp).
            if (lights_.emitter_count() > 1) d.light_select = rng.uniform(dims.light_select);
            d.light = rng.uniform2(dims.light_sample);
        }
        if (with_bsdf) d.bsdf = rng.uniform2(dims.bsdf);
        if (plays_roulette(depth)) d.roulette = rng.uniform(dims.roulette);
        return d;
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
    // Inlined into the path loop: its arguments by value cost more to pass than to use.
    [[gnu::always_inline]] Vec3f direct_light(Vec3f p, Vec3f n, Vec3f ng,
                                              const SurfaceBsdf& bsdf,
                                              const VertexDraws& draws) const {
        Vec3f c;
        for (const DeltaLight& l : lights_.deltas()) {
            Vec3f wi, e;
            accel::Ray shadow;
            if (!delta_light_towards(l, p, ng, &wi, &e, &shadow)) continue;
            const float cos_s = dot(n, wi);
            if (!(cos_s * dot(ng, wi) > 0)) continue;  // both normals agree on wi's side
            const Vec3f f = bsdf.f(wi);
            if (!(max_component(f) > 0)) continue;
            if (accel_.occluded(shadow, shadow.t_max)) continue;
            c += f * e * std::fabs(cos_s);
        }
        if (!nee_ || !lights_.has_emitters()) return c;
        const LightSample ls = lights_.sample(p, draws.light_select, draws.light);
        if (!(ls.pdf > 0) || !(max_component(ls.le) > 0)) return c;
        const float cos_s = dot(n, ls.wi);
        if (!(cos_s * dot(ng, ls.wi) > 0)) return c;  // both normals agree on wi's side
        float bsdf_pdf = 0;
        const Vec3f f = bsdf.f(ls.wi, &bsdf_pdf);
        if (!(max_component(f) > 0)) return c;
        const accel::Ray shadow = ls.infinite ? accel::spawn_ray(p, ng, ls.wi)
                                              : accel::spawn_ray_to(p, ng, ls.p);
        if (accel_.occluded(shadow, shadow.t_max)) return c;
        const float w = bsdf_hits_ ? power_heuristic(ls.pdf, bsdf_pdf) : 1.0f;
        c += f * ls.le * (std::fabs(cos_s) * w / ls.pdf);
        return c;
    }

    // The dimensions of vertex `node`: from the table, or hashed into *scratch past its end.
    const VertexDimensions& dimensions(uint64_t node,
                                       std::optional<VertexDimensions>* scratch) const {
        if (node < dimensions_.size()) return dimensions_[node];
        return scratch->emplace(node);
    }

    const scene::Scene& scene_;
    const accel::Intersector& accel_;
    std::vector<VertexDimensions> dimensions_;  // indexed by node
    LightSet lights_;
    MaterialBsdfs bsdfs_;
    int max_depth_, roulette_depth_;
    bool nee_, bsdf_hits_;  // the estimators PathStrategy enables
};

// A prepared scene: the acceleration structure, the light set and the BSDFs, built once; each
// view's passes go through film::splat_pass.
class PathSession final : public render::Session {
public:
    PathSession(const scene::Scene& scene, const render::Settings& settings,
                const PathOptions& options)
        : scene_(scene),
          settings_(render::resolve(scene, settings)),
          accel_(accel::make_intersector(settings.accel.value_or(options.accel),
                                         accel::build_geometry(scene))),
          tracer_(scene, *accel_, options.strategy) {
        if (settings.aov != render::Aov::kNone)
            throw Error("--aov: the path tracer writes its AOVs (depth, normal, albedo, spp) as "
                        "EXR channels; the AOV pictures are the raycast and whitted methods'");
    }

    bool progressive() const override { return true; }

    int64_t work(const render::View& view, int samples) const override {
        return film::TileGrid(view.width, view.height).count() * samples;
    }

    void render(const render::View& view, int first, int end, film::Frame& frame,
                Progress* progress) override {
        const int w = view.width, h = view.height;
        const CameraRays camera(view.camera, w, h);
        if (first == 0) {
            frame.reset(w, h);
            first_hits(camera, frame);
        }
        camera_pass(view, settings_, camera, first, end, frame, progress,
                    [&](const accel::Ray& ray, const PixelSampler& rng) {
                        return tracer_.radiance(ray, rng);
                    });
    }

private:
    // The AOVs of the first surface along each pixel's centre ray.
    void first_hits(const CameraRays& camera, film::Frame& frame) const {
        const int w = frame.width;
        const size_t n = size_t(w) * size_t(frame.height);
        frame.film.depth.assign(n, INFINITY);
        frame.film.normal.assign(n, Vec3f{});
        frame.film.albedo.assign(n, Vec3f{});
        film::for_each_tile(w, frame.height, [&](const film::Tile& t) {
            for (int y = t.y0; y < t.y1; ++y)
                for (int x = t.x0; x < t.x1; ++x) {
                    const size_t i = size_t(y) * w + x;
                    const accel::Ray ray = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
                    accel::Hit hit;
                    if (!accel_->intersect(ray, &hit)) continue;
                    frame.film.depth[i] = -transform_point(camera.eye_from_world(), hit.p).z;
                    frame.film.normal[i] = hit.ns;
                    const scene::Material* m = material_of(scene_, hit.shape);
                    frame.film.albedo[i] =
                        (m ? m->kd : Vec3f(0.8f)) * texture_color(scene_, m, hit.uv);
                }
        });
    }

    const scene::Scene& scene_;
    scene::RenderSettings settings_;
    std::unique_ptr<accel::Intersector> accel_;
    PathIntegrator tracer_;
};

}  // namespace

std::unique_ptr<render::Method> make_path_method() { return make_path_method(PathOptions{}); }

std::unique_ptr<render::Method> make_path_method(const PathOptions& options) {
    return std::make_unique<render::SessionMethod<PathSession, PathOptions>>(options);
}

struct DiffuseRadiance::Impl {
    Impl(const scene::Scene& scene, const accel::Intersector& accel, PathStrategy strategy)
        : tracer(scene, accel, strategy), sampler(scene.settings.path.sampler) {}
    PathIntegrator tracer;
    scene::SamplerKind sampler;
};

DiffuseRadiance::DiffuseRadiance(const scene::Scene& scene, const accel::Intersector& accel,
                                 PathStrategy strategy)
    : impl_(std::make_unique<Impl>(scene, accel, strategy)) {}

DiffuseRadiance::~DiffuseRadiance() = default;

Vec3f DiffuseRadiance::estimate(Vec3f p, Vec3f n, Vec3f kd, Vec3f ke, int samples, uint64_t seed,
                                uint64_t key) const {
    const int spp = std::max(1, samples);
    n = normalize(n);
    kd = max(kd, Vec3f(0));
    // As the camera's pixel jitter: Sobol's pair is stratified by construction; the independent
    // sampler jitters within one cell of an nx × ny grid per sample.
    const bool sobol = impl_->sampler == scene::SamplerKind::kSobol;
    const int nx = std::max(1, int(std::sqrt(double(spp))));
    const int ny = (spp + nx - 1) / nx;
    Vec3f sum;
    for (int k = 0; k < spp; ++k) {
        const PixelSampler rng(seed, key, uint64_t(k), impl_->sampler);
        Vec2f u = rng.uniform2(node_dimension(1, kBsdf));
        if (!sobol && spp > 1) u = stratum_point(k, nx, ny, u);
        sum += impl_->tracer.reflected(p, n, kd, u, rng);
    }
    return max(ke, Vec3f(0)) + sum / float(spp);
}

Vec3f diffuse_radiance(const scene::Scene& scene, const accel::Intersector& accel, Vec3f p,
                       Vec3f n, Vec3f kd, Vec3f ke, int samples, uint64_t seed, uint64_t key) {
    return DiffuseRadiance(scene, accel).estimate(p, n, kd, ke, samples, seed, key);
}

}  // namespace candela::trace
