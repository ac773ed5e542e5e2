#include "candela/photon/photon.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/film/filter.h"
#include "candela/film/splat.h"
#include "candela/film/tiles.h"
#include "candela/photon/photon_tracer.h"
#include "candela/shading/lighting.h"
#include "candela/trace/bsdf/bsdf.h"
#include "candela/trace/bsdf/material_bsdf.h"
#include "candela/trace/bsdf/sampling.h"
#include "candela/trace/camera.h"
#include "candela/trace/camera_pass.h"
#include "candela/trace/distribution.h"
#include "candela/trace/environment.h"
#include "candela/trace/lights.h"
#include "candela/trace/local.h"
#include "candela/trace/sampler.h"

namespace candela::photon {

using trace::PixelSampler;
using trace::SurfaceBsdf;

namespace {

// Salts of the photons' seeds: the global and the caustic photons are different photons.
constexpr uint64_t kGlobalSalt = 0x50484F544F4E4731ull;   // "PHOTONG1"
constexpr uint64_t kCausticSalt = 0x50484F544F4E4331ull;  // "PHOTONC1"

// What the numbers of a photon are for: emission (dimensions 0–3), then per bounce b the
// purposes below at node_dimension(b + 1, purpose).
enum EmitDimension : uint64_t {
    kEmitSelect = 0,
    kEmitPosition = 1,
    kEmitDirection = 2,
    kEmitSide = 3
};
// A camera path's vertex at depth d: node d + 1 (sampler.h), these purposes; gather ray j's
// direction at kGather + 2j, its lobe at kGather + 2j + 1.
enum CameraDimension : uint64_t {
    kCamBsdf = 1, kCamLobe = 2, kCamLightSelect = 3, kCamLightSample = 4, kGather = 16
};

// Photons per parallel range: ranges are fixed by index, whatever the thread count.
constexpr int64_t kPhotonsPerRange = 4096;

// A direction about unit `axis` with cos θ uniform in [cos_max, 1].
Vec3f uniform_cone(Vec3f axis, float cos_max, Vec2f u) {
    const float c = 1 - u.x * (1 - cos_max), s = std::sqrt(std::max(0.0f, 1 - c * c));
    const float phi = 2 * kPi * u.y;
    return normalize(trace::Frame(axis).to_world({s * std::cos(phi), s * std::sin(phi), c}));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Emission.

struct PhotonEmitters::Impl {
    enum class Kind : uint8_t { kQuad, kSphere, kMesh, kEnvironment, kPoint, kSpot, kDirectional };
    struct Source {
        Kind kind = Kind::kQuad;
        Vec3f power;              // RGB Φ
        size_t emitter = 0;       // quad, sphere, mesh, environment: its index in `lights`
        bool two_sided = false;   // quad, sphere, mesh: emits from both faces
        trace::DeltaLight delta;  // point, spot, directional
    };
    trace::LightSet lights;  // the path tracer's emitters, sampled by area (sample_area)
    std::vector<Source> sources;
    trace::AliasTable select;
    Vec3f center;
    float radius = 1;

    explicit Impl(const scene::Scene& scene) : lights(scene) {
        for (size_t i = 0; i < lights.emitters().size(); ++i) {
            const trace::Emitter& e = lights.emitters()[i];
            Source s;
            s.emitter = i;
            switch (e.kind) {
                case trace::EmitterKind::kQuad:
                case trace::EmitterKind::kMesh:
                case trace::EmitterKind::kSphere:
                    // π·A·Le from the front face; twice that from both (trace/lights.h). What
                    // a two-sided sphere sends inwards stays inside it, and still counts.
                    s.kind = e.kind == trace::EmitterKind::kQuad   ? Kind::kQuad
                             : e.kind == trace::EmitterKind::kMesh ? Kind::kMesh
                                                                   : Kind::kSphere;
                    s.power = e.le * ((e.two_sided ? 2 : 1) * kPi * e.area);
                    s.two_sided = e.two_sided;
                    break;
                case trace::EmitterKind::kEnvironment:
                    s.kind = Kind::kEnvironment;  // its power once the radius is known
                    break;
            }
            sources.push_back(s);
        }
        const Bounds3f b = scene.world_bounds();
        center = b.empty() ? Vec3f(0) : b.center();
        radius = b.empty() ? 1.0f : std::max(1e-3f, 0.5f * length(b.diagonal()));
        for (Source& s : sources)
            if (s.kind == Kind::kEnvironment)
                s.power = environment_integral(scene) * (kPi * radius * radius);
        for (const trace::DeltaLight& l : lights.deltas()) {
            Source s;
            s.delta = l;
            if (l.type == scene::LightType::kDirectional) {
                s.kind = Kind::kDirectional;
                s.power = l.intensity * (kPi * radius * radius);
            } else if (l.spot) {
                s.kind = Kind::kSpot;
                s.power = l.intensity * spot_solid_angle(l);
            } else {
                s.kind = Kind::kPoint;
                s.power = l.intensity * (4 * kPi);
            }
            if (!(max_component(s.power) > 0)) continue;
            sources.push_back(s);
        }
        std::vector<float> w;
        for (const Source& s : sources) w.push_back(std::max(0.0f, luminance(s.power)));
        select = trace::AliasTable(w);
    }

    // ∫ L dω over the sphere of the environment (trace/environment.h): 4π·background, or the
    // map's texels (piecewise constant, as LightSet samples them), dω = 2π²·sinθ du dv.
    static Vec3f environment_integral(const scene::Scene& scene) {
        const scene::Texture* map = trace::environment_texture(scene);
        if (!map) return scene.background * (4 * kPi);
        const int w = map->width, h = map->height;
        double sum[3] = {0, 0, 0};
        for (int y = 0; y < h; ++y) {
            // ∫ sinθ dv over the row: (cos θ0 − cos θ1)/π.
            const double band =
                (std::cos(double(y) / h * kPi) - std::cos(double(y + 1) / h * kPi)) / kPi;
            for (int x = 0; x < w; ++x) {
                const float* t = &map->rgba[(size_t(y) * w + x) * 4];
                for (int c = 0; c < 3; ++c) sum[c] += double(std::max(0.0f, t[c])) * band / w;
            }
        }
        const double k = 2 * double(kPi) * kPi * scene.environment.intensity;
        return Vec3f(float(sum[0] * k), float(sum[1] * k), float(sum[2] * k));
    }

    // ∫ spot(ω) dω over the cone, spot = max(cos, 0)^e within the cutoff (shading::spot_factor).
    static float spot_solid_angle(const trace::DeltaLight& l) {
        const float c = std::clamp(l.spot_cos, -1.0f, 1.0f);
        if (l.spot_exponent == 0) return 2 * kPi * (1 - c);
        const float m = std::max(c, 0.0f), e = l.spot_exponent;
        return 2 * kPi * (1 - std::pow(m, e + 1)) / (e + 1);
    }

    EmittedPhoton emit(uint64_t seed, uint64_t index, uint64_t count) const {
        EmittedPhoton ph;
        if (sources.empty() || count == 0) return ph;
        const PixelSampler rng(seed, index, 0, scene::SamplerKind::kIndependent);
        const size_t i = sources.size() == 1 ? 0 : select.sample(rng.uniform(kEmitSelect));
        const float p_select = sources.size() == 1 ? 1.0f : select.probability(i);
        if (!(p_select > 0)) return ph;
        const Source& s = sources[i];
        const Vec2f up = rng.uniform2(kEmitPosition), ud = rng.uniform2(kEmitDirection);
        Vec3f weight(1);  // the direction's share where it is not sampled in proportion to Φ
        switch (s.kind) {
            case Kind::kQuad:
            case Kind::kMesh:
            case Kind::kSphere: {
                Vec3f n;
                lights.sample_area(s.emitter, up, &ph.o, &n);
                // The front face emits (a sphere's outside); a two-sided emitter each face
                // with probability ½.
                if (s.two_sided && rng.uniform(kEmitSide) < 0.5f) n = -n;
                ph.n = n;
                ph.d = normalize(trace::Frame(n).to_world(trace::sample_cosine_hemisphere(ud)));
                break;
            }
            case Kind::kEnvironment: {
                // A direction by the environment's own importance sampling (LightSet), the photon
                // travelling the other way, from a uniform point of the disc of radius R across
                // it behind the scene: Φ = π·R²·L/pdf for this one (π·R²·∫L dω on average).
                const trace::LightSample ls = lights.sample_emitter(s.emitter, center, ud);
                if (!(ls.pdf > 0) || !(max_component(ls.le) > 0)) return ph;
                ph.d = -ls.wi;
                const Vec2f disk = trace::concentric_disk_polynomial(up);
                ph.o = center + trace::Frame(ph.d).to_world({disk.x * radius, disk.y * radius, 0}) -
                       ph.d * (radius * 1.01f);
                ph.power = ls.le * (kPi * radius * radius / (ls.pdf * p_select * float(count)));
                ph.valid = max_component(ph.power) > 0;
                return ph;
            }
            case Kind::kPoint:
                ph.o = s.delta.position;
                ph.d = trace::uniform_sphere(ud);
                break;
            case Kind::kSpot: {
                ph.o = s.delta.position;
                const float c = std::clamp(s.delta.spot_cos, -1.0f, 1.0f);
                ph.d = uniform_cone(s.delta.spot_direction, c, ud);
                float spot = 0;
                if (!shading::spot_factor(dot(ph.d, s.delta.spot_direction), s.delta.spot_cos,
                                          s.delta.spot_exponent, &spot))
                    spot = 0;
                // Φ · spot(ω)/pdf(ω) / ∫spot: pdf = 1 / (2π(1 − c)).
                weight = Vec3f(spot * 2 * kPi * (1 - c) / spot_solid_angle(s.delta));
                break;
            }
            case Kind::kDirectional: {
                const Vec3f d = s.delta.direction;
                const Vec2f disk = trace::concentric_disk_polynomial(up);
                ph.o = center + trace::Frame(d).to_world({disk.x * radius, disk.y * radius, 0}) -
                       d * (radius * 1.01f);
                ph.d = d;
                break;
            }
        }
        ph.power = s.power * weight / (p_select * float(count));
        ph.valid = max_component(ph.power) > 0;
        return ph;
    }
};

PhotonEmitters::PhotonEmitters(const scene::Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
PhotonEmitters::~PhotonEmitters() = default;

EmittedPhoton PhotonEmitters::emit(uint64_t seed, uint64_t index, uint64_t count) const {
    return impl_->emit(seed, index, count);
}

Vec3f PhotonEmitters::power() const {
    Vec3f sum;
    for (const Impl::Source& s : impl_->sources) sum += s.power;
    return sum;
}

bool PhotonEmitters::empty() const { return impl_->sources.empty(); }

// ---------------------------------------------------------------------------------------------
// The photon pass.

namespace {

std::vector<Photon> trace_photons(const PhotonEmitters& emitters, const PhotonTracer& tracer,
                                  uint64_t seed, int64_t count, bool caustic, render::Team* team) {
    if (count <= 0 || emitters.empty()) return {};
    const int64_t ranges = (count + kPhotonsPerRange - 1) / kPhotonsPerRange;
    // This process's ranges: all of them, or its rank's contiguous share. They are traced a
    // batch at a time into per-range buffers (kept between batches), whose photons are appended
    // to the map's array in range order. The array is reserved for the photons still to come at
    // the rate seen so far (+10 %), so that it is allocated about once: 10^7 stored photons take
    // ~1.1 × 37 bytes each at the peak, not the per-range buffers and a doubling array besides.
    const render::IndexRange mine_r =
        team ? render::share_of(ranges, team->rank(), team->size()) : render::IndexRange{0, ranges};
    const int64_t my_ranges = mine_r.end - mine_r.begin;
    constexpr int64_t kRangesPerBatch = 64;
    std::vector<std::vector<Photon>> out(
        static_cast<size_t>(std::max<int64_t>(0, std::min(my_ranges, kRangesPerBatch))));
    std::vector<Photon> all;
    for (int64_t b0 = 0; b0 < my_ranges; b0 += kRangesPerBatch) {
        const int64_t b1 = std::min(my_ranges, b0 + kRangesPerBatch);
        parallel_for(b1 - b0, [&](int64_t k) {
            const int64_t r = mine_r.begin + b0 + k;
            const int64_t i0 = r * kPhotonsPerRange;
            const int64_t i1 = std::min(count, i0 + kPhotonsPerRange);
            std::vector<Photon>& mine = out[size_t(k)];
            mine.clear();
            for (int64_t i = i0; i < i1; ++i) {
                const EmittedPhoton ph = emitters.emit(seed, uint64_t(i), uint64_t(count));
                if (!ph.valid) continue;
                tracer.trace(ph,
                             PixelSampler(seed, uint64_t(i), 0, scene::SamplerKind::kIndependent),
                             caustic, &mine);
            }
        });
        size_t batch = 0;
        for (int64_t k = 0; k < b1 - b0; ++k) batch += out[size_t(k)].size();
        if (all.size() + batch > all.capacity()) {
            const double per_range = double(all.size() + batch) / double(b1);
            all.reserve(
                std::max(all.size() + batch, size_t(per_range * double(my_ranges) * 1.1)));
        }
        for (int64_t k = 0; k < b1 - b0; ++k)
            all.insert(all.end(), out[size_t(k)].begin(), out[size_t(k)].end());
    }
    if (!team || team->size() <= 1) return all;
    // The ranks' photons in rank order: the concatenation of every range in range order.
    static_assert(std::is_trivially_copyable_v<Photon>);
    std::vector<uint8_t> bytes(all.size() * sizeof(Photon));
    if (!bytes.empty()) std::memcpy(bytes.data(), all.data(), bytes.size());
    const std::vector<std::vector<uint8_t>> parts = team->all_gather(bytes);
    size_t n = 0;
    for (const auto& part : parts) n += part.size() / sizeof(Photon);
    all.resize(n);
    size_t at = 0;
    for (const auto& part : parts) {
        if (!part.empty())
            std::memcpy(reinterpret_cast<uint8_t*>(all.data()) + at, part.data(), part.size());
        at += part.size();
    }
    return all;
}

}  // namespace

PhotonMaps build_photon_maps(const scene::Scene& scene, const accel::Intersector& accel,
                             const scene::RenderSettings& settings, render::Team* team) {
    const scene::PhotonSettings& ps = settings.photon;
    const PhotonEmitters emitters(scene);
    const PhotonTracer tracer(scene, accel, ps.max_depth);
    PhotonMaps maps;
    maps.global = PhotonMap(
        trace_photons(emitters, tracer, settings.seed ^ kGlobalSalt, ps.photons, false, team));
    maps.caustic = PhotonMap(
        trace_photons(emitters, tracer, settings.seed ^ kCausticSalt, ps.caustic_photons, true, team));
    return maps;
}

// ---------------------------------------------------------------------------------------------
// The camera pass.

namespace {

class PhotonIntegrator {
public:
    PhotonIntegrator(const scene::Scene& scene, const accel::Intersector& accel,
                     const scene::RenderSettings& settings, render::Team* team)
        : scene_(scene),
          accel_(accel),
          lights_(scene),
          bsdfs_(scene),
          maps_(build_photon_maps(scene, accel, settings, team)),
          max_depth_(std::max(0, settings.photon.max_depth)),
          k_(std::max(1, settings.photon.k)),
          gather_rays_(std::max(0, settings.photon.gather_rays)) {
        const Bounds3f b = scene.world_bounds();
        const float diag = b.empty() ? 1.0f : std::max(1e-3f, length(b.diagonal()));
        r_global_ = 0.1f * diag;
        r_caustic_ = 0.05f * diag;
    }

    const PhotonMaps& maps() const { return maps_; }

    // The radiance arriving along `ray`.
    Vec3f radiance(accel::Ray ray, const PixelSampler& rng) const {
        Vec3f L, beta(1);
        for (int depth = 0;; ++depth) {
            accel::Hit hit;
            if (!accel_.intersect(ray, &hit)) {
                L += beta * lights_.environment(normalize(ray.d));
                break;
            }
            const Vec3f d = normalize(ray.d);
            const scene::Material* m = trace::material_of(scene_, hit.shape);
            if (trace::sees_emission(m, hit.ng, d))
                L += beta * trace::emission_color(scene_, m, hit.uv);
            if (depth >= max_depth_) break;
            const SurfacePoint sp = surface_at(scene_, bsdfs_, hit, d);
            const uint64_t node = uint64_t(depth) + 1;
            if (!sp.bsdf.all_delta()) {
                Vec3f c = direct_light(hit.p, sp, rng, node);
                c += maps_.caustic.radiance(hit.p, sp.bsdf, k_, r_caustic_);
                c += gather(hit.p, sp, rng, node);
                L += beta * c;
                if (!sp.bsdf.bsdf.has_delta()) break;
            }
            // Through a delta lobe only: the other lobes' light is the estimate above.
            const float u1 = sp.bsdf.uses_lobe_sample()
                                 ? rng.uniform(trace::node_dimension(node, kCamLobe))
                                 : 0.0f;
            const trace::BsdfSample s =
                sp.bsdf.sample(u1, rng.uniform2(trace::node_dimension(node, kCamBsdf)));
            const float cos_i = dot(s.wi, sp.n);
            if (!s.valid() || !s.delta() || !(max_component(s.f) > 0) ||
                !(cos_i * dot(s.wi, sp.ng) > 0))
                break;
            beta = beta * s.f * (std::fabs(cos_i) / s.pdf);
            ray = accel::spawn_ray(hit.p, sp.ng, s.wi);
        }
        return L;
    }

private:
    // Next-event estimation (photon_tracer.h): every delta light and one emitter chosen by power.
    Vec3f direct_light(Vec3f p, const SurfacePoint& sp, const PixelSampler& rng,
                       uint64_t node) const {
        const float u_select = lights_.emitter_count() > 1
                                   ? rng.uniform(trace::node_dimension(node, kCamLightSelect))
                                   : 0.0f;
        return next_event(lights_, accel_, p, sp, u_select,
                          rng.uniform2(trace::node_dimension(node, kCamLightSample)));
    }

    // Indirect light by final gathering: BSDF-sampled rays (cosine-distributed on a Lambertian
    // surface), each carried through delta bounces to a non-specular surface whose global-map
    // estimate it brings back. Emission and escapes found this way are direct light (NEE's) or
    // caustics (the caustic map's) and are not counted.
    Vec3f gather(Vec3f p, const SurfacePoint& sp, const PixelSampler& rng, uint64_t node) const {
        if (gather_rays_ == 0 || maps_.global.empty()) return {};
        Vec3f sum;
        for (int j = 0; j < gather_rays_; ++j) {
            const uint64_t dim = kGather + 2 * uint64_t(j);
            const float u1 = sp.bsdf.uses_lobe_sample()
                                 ? rng.uniform(trace::node_dimension(node, dim + 1))
                                 : 0.0f;
            const trace::BsdfSample s =
                sp.bsdf.sample(u1, rng.uniform2(trace::node_dimension(node, dim)));
            if (!s.valid() || s.delta()) continue;
            const float cos_i = dot(s.wi, sp.n);
            if (!(cos_i * dot(s.wi, sp.ng) > 0)) continue;
            const Vec3f t = s.f * (std::fabs(cos_i) / s.pdf);
            if (!(max_component(t) > 0)) continue;
            sum += t * gathered(accel::spawn_ray(p, sp.ng, s.wi), rng, node, uint64_t(j));
        }
        return sum / float(gather_rays_);
    }

    Vec3f gathered(accel::Ray ray, const PixelSampler& rng, uint64_t node, uint64_t j) const {
        Vec3f beta(1);
        for (int b = 0; b < max_depth_; ++b) {
            accel::Hit hit;
            if (!accel_.intersect(ray, &hit)) return {};
            const SurfacePoint sp = surface_at(scene_, bsdfs_, hit, normalize(ray.d));
            if (!sp.bsdf.all_delta())
                return beta * maps_.global.radiance(hit.p, sp.bsdf, k_, r_global_);
            const uint64_t key = (node * 4096 + j) * 64 + uint64_t(b) + 1;  // this chain's vertex
            const float u1 = sp.bsdf.uses_lobe_sample()
                                 ? rng.uniform(trace::node_dimension(key, kGather + 1) ^ 1)
                                 : 0.0f;
            const trace::BsdfSample s =
                sp.bsdf.sample(u1, rng.uniform2(trace::node_dimension(key, kGather) ^ 1));
            const float cos_i = dot(s.wi, sp.n);
            if (!s.valid() || !(max_component(s.f) > 0) || !(cos_i * dot(s.wi, sp.ng) > 0))
                return {};
            beta = beta * s.f * (std::fabs(cos_i) / s.pdf);
            ray = accel::spawn_ray(hit.p, sp.ng, s.wi);
        }
        return {};
    }

    const scene::Scene& scene_;
    const accel::Intersector& accel_;
    trace::LightSet lights_;
    trace::MaterialBsdfs bsdfs_;
    PhotonMaps maps_;
    int max_depth_, k_, gather_rays_;
    float r_global_ = 1, r_caustic_ = 1;
};

// A prepared scene: the acceleration structure, the lights, the BSDFs and both photon maps,
// built once; each view's passes go through film::splat_pass as the path tracer's do (its
// sampler and reconstruction filter are settings.path's).
class PhotonSession final : public render::Session {
public:
    PhotonSession(const scene::Scene& scene, const render::Settings& settings,
                  const PhotonOptions& options)
        : settings_(render::resolve(scene, settings)),
          accel_(accel::make_intersector(settings.accel.value_or(options.accel),
                                         accel::build_geometry(scene))),
          integrator_(scene, *accel_, settings_, settings.team),
          photons_aov_(settings.aov == render::Aov::kPhotons) {
        if (settings.aov != render::Aov::kNone && !photons_aov_)
            throw Error("--aov: the photon method shows only \"photons\" (its photon maps); the "
                        "other AOV pictures are the raycast and whitted methods'");
    }

    bool progressive() const override { return !photons_aov_; }

    int64_t work(const render::View& view, int samples) const override {
        return photons_aov_ ? 1 : film::TileGrid(view.width, view.height).count() * samples;
    }

    void render(const render::View& view, int first, int end, film::Frame& frame,
                Progress* progress) override {
        if (photons_aov_) {
            if (first == 0) photon_picture(view, frame);
            if (progress) progress->advance();
            return;
        }
        const trace::CameraRays camera(view.camera, view.width, view.height);
        if (first == 0) frame.reset(view.width, view.height);
        trace::camera_pass(view, settings_, camera, first, end, frame, progress,
                           [&](const accel::Ray& ray, const PixelSampler& rng) {
                               return integrator_.radiance(ray, rng);
                           });
    }

private:
    // `--aov photons`: the stored photons the camera sees, as the lectures draw a photon map —
    // each one a dot at its pixel, the global map's in its colour (power over the map's mean
    // photon power, a quarter each), the caustic map's in blue over it, on black. A photon is
    // seen when the segment from the eye to it is unoccluded (up to 1e-3 of its distance short).
    void photon_picture(const render::View& view, film::Frame& frame) const {
        const int w = view.width, h = view.height;
        film::Film& film = frame.start_image(w, h, Vec3f(0));
        const Mat4 eye_from_world = view.camera.eye_from_world();
        const Mat4 clip_from_world = view.camera.clip_from_eye(float(w) / float(h)) * eye_from_world;
        auto plot = [&](const PhotonMap& map, bool caustic) {
            Vec3f mean;
            for (const Photon& ph : map.photons()) mean += ph.power;
            const float scale = map.empty() ? 0.0f : 0.25f * float(map.size()) /
                                                         std::max(1e-30f, max_component(mean));
            for (const Photon& ph : map.photons()) {
                const Vec4f c = clip_from_world * Vec4f(ph.p, 1.0f);
                if (!(c.w > 0)) continue;
                const float nx = c.x / c.w, ny = c.y / c.w, nz = c.z / c.w;
                if (!(nx >= -1 && nx < 1 && ny >= -1 && ny < 1 && nz >= -1 && nz <= 1)) continue;
                const int px = std::min(w - 1, int((nx * 0.5f + 0.5f) * float(w)));
                const int py = std::min(h - 1, int((0.5f - ny * 0.5f) * float(h)));
                const Vec3f to = ph.p - view.camera.position;
                accel::Ray ray;
                ray.o = view.camera.position;
                ray.d = to;
                ray.t_min = 0;
                ray.t_max = 1 - 1e-3f;
                if (accel_->occluded(ray, ray.t_max)) continue;
                Vec3f& rgb = film.rgb[size_t(py) * w + px];
                rgb += caustic ? Vec3f(0.1f, 0.3f, 1.0f) * (scale * max_component(ph.power))
                               : ph.power * scale;
            }
        };
        plot(integrator_.maps().global, false);
        plot(integrator_.maps().caustic, true);
        frame.samples = std::max(1, view.spp);
    }

    scene::RenderSettings settings_;
    std::unique_ptr<accel::Intersector> accel_;
    PhotonIntegrator integrator_;
    bool photons_aov_ = false;
};

}  // namespace

std::unique_ptr<render::Method> make_photon_method() {
    return make_photon_method(PhotonOptions{});
}

std::unique_ptr<render::Method> make_photon_method(const PhotonOptions& options) {
    return std::make_unique<render::SessionMethod<PhotonSession, PhotonOptions>>(options);
}

}  // namespace candela::photon
