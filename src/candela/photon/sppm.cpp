#include "candela/photon/sppm.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/photon/photon.h"
#include "candela/photon/photon_map.h"
#include "candela/photon/photon_tracer.h"
#include "candela/trace/camera.h"
#include "candela/trace/lights.h"
#include "candela/trace/local.h"
#include "candela/trace/sampler.h"

namespace candela::photon {

void sppm_update(SppmPixel* px, float m, Vec3f phi, float alpha) {
    if (!(m > 0)) return;
    const float n = px->n + alpha * m;
    const float ratio = n / (px->n + m);
    px->n = n;
    px->r2 *= ratio;
    px->tau = (px->tau + phi) * ratio;
}

namespace {

using trace::PixelSampler;

constexpr uint64_t kSppmSalt = 0x5350504D50415353ull;  // "SPPMPASS"
constexpr int64_t kPhotonsPerRange = 4096;  // fixed ranges of photon indices, any thread count

// A camera path's vertex at depth d: node d + 1 (sampler.h), these purposes.
enum CameraDimension : uint64_t {
    kCamBsdf = 1,
    kCamLobe = 2,
    kCamLightSelect = 3,
    kCamLightSample = 4,
    kCamSplit = 5
};

// Where one pixel's camera ray of one pass met its first non-delta surface.
struct VisiblePoint {
    Vec3f p;
    Vec3f beta;  // the camera path's throughput through the delta bounces before it
    trace::SurfaceBsdf bsdf{Vec3f(0, 0, 1), Vec3f(0, 0, 1), trace::Bsdf{}};
    bool valid = false;
};

class SppmSession final : public render::Session {
public:
    SppmSession(const scene::Scene& scene, const render::Settings& settings,
                const SppmOptions& options)
        : scene_(scene),
          settings_(render::resolve(scene, settings)),
          accel_(accel::make_intersector(settings.accel.value_or(options.accel),
                                         accel::build_geometry(scene))),
          lights_(scene),
          emitters_(scene),
          tracer_(scene, *accel_, settings_.sppm.max_depth),
          max_depth_(std::max(0, settings_.sppm.max_depth)),
          photons_(std::max(1, settings_.sppm.photons)),
          alpha_(std::clamp(settings_.sppm.alpha, 1e-3f, 1.0f)) {
        if (settings.aov != render::Aov::kNone)
            throw Error(
                "--aov: the sppm method shows no AOV pictures (the raycast and whitted "
                "methods draw them; -m photon --aov photons draws a photon map)");
        const Bounds3f b = scene.world_bounds();
        const float diag = b.empty() ? 1.0f : std::max(1e-3f, length(b.diagonal()));
        r0_ = settings_.sppm.radius > 0 ? settings_.sppm.radius : diag / 200;
    }

    bool progressive() const override { return true; }

    // Per pass: the camera pass and the photon pass.
    int64_t work(const render::View&, int samples) const override { return 2 * int64_t(samples); }

    void render(const render::View& view, int first, int end, film::Frame& frame,
                Progress* progress) override {
        const int w = view.width, h = view.height;
        const size_t n = size_t(w) * size_t(h);
        // The statistics live here, not in the frame: a pass that does not continue the frame
        // the session rendered last replays the passes before it (the same bits, keyed by index).
        const bool continues = first > 0 && &frame == frame_ && first == done_ && same_view(view);
        if (!continues) {
            pixels_.assign(n, SppmPixel{0, r0_ * r0_, Vec3f()});
            direct_.assign(n, Vec3f());
            done_ = 0;
            view_ = view;
            frame_ = &frame;
            for (int k = 0; k < first; ++k)
                if (!iteration(view, k, nullptr)) return restart();
        }
        const std::vector<SppmPixel> pixels_before = pixels_;
        const std::vector<Vec3f> direct_before = direct_;
        const int done_before = done_;
        for (int k = first; k < end; ++k) {
            if (!iteration(view, k, progress)) {
                pixels_ = pixels_before;  // cancelled: the frame keeps the passes before
                direct_ = direct_before;
                done_ = done_before;
                if (!continues) restart();
                return;
            }
            done_ = k + 1;
        }
        if (first == 0) frame.reset(w, h);
        frame.sum.resize(n);
        frame.weight.assign(n, 1.0f);
        const float inv_k = 1.0f / float(std::max(1, done_));
        for (size_t i = 0; i < n; ++i) {
            const SppmPixel& px = pixels_[i];
            const Vec3f indirect = px.r2 > 0 ? px.tau * (inv_k / (kPi * px.r2)) : Vec3f();
            frame.sum[i] = direct_[i] * inv_k + indirect;
        }
        frame.samples = done_;
    }

private:
    bool same_view(const render::View& v) const {
        const scene::Camera &a = v.camera, &b = view_.camera;
        return v.width == view_.width && v.height == view_.height && v.spp == view_.spp &&
               a.projection == b.projection && a.position == b.position && a.look_at == b.look_at &&
               a.up == b.up && a.fov_y_deg == b.fov_y_deg && a.ortho_height == b.ortho_height &&
               a.aspect == b.aspect && a.z_near == b.z_near && a.z_far == b.z_far;
    }
    void restart() { frame_ = nullptr, done_ = 0; }

    // Pass k: the camera pass, then the photon pass. False when cancelled.
    bool iteration(const render::View& view, int k, Progress* progress) {
        camera_pass(view, k);
        if (cancelled()) return false;
        if (progress) progress->advance();
        photon_pass(k);
        if (cancelled()) return false;
        if (progress) progress->advance();
        return true;
    }

    // One camera ray per pixel: its direct term into direct_, its visible point into points_.
    void camera_pass(const render::View& view, int k) {
        const int w = view.width, h = view.height;
        const int spp = std::max(1, view.spp);
        const trace::CameraRays camera(view.camera, w, h);
        const scene::SamplerKind sampler = settings_.path.sampler;
        const int nx = std::max(1, int(std::sqrt(double(spp))));
        const int ny = (spp + nx - 1) / nx;
        points_.resize(size_t(w) * size_t(h));
        parallel_for(h, [&](int64_t y) {
            for (int x = 0; x < w; ++x) {
                const size_t i = size_t(y) * size_t(w) + size_t(x);
                // The path tracer's jitter of sample k (trace/camera_pass.h).
                const PixelSampler rng(PixelSampler::PixelKey(settings_.seed, i), uint64_t(k),
                                       sampler);
                Vec2f j{0.5f, 0.5f};
                if (sampler == scene::SamplerKind::kSobol) {
                    j = rng.uniform2(trace::kDimPixel);
                } else if (spp > 1) {
                    j = trace::stratum_point(k % spp, nx, ny, rng.uniform2(trace::kDimPixel));
                }
                direct_[i] +=
                    trace_camera(camera.ray(float(x) + j.x, float(y) + j.y), rng, &points_[i]);
            }
        });
    }

    // Emission seen along the camera path and next-event estimation at its visible point.
    Vec3f trace_camera(accel::Ray ray, const PixelSampler& rng, VisiblePoint* vp) const {
        vp->valid = false;
        Vec3f L, beta(1);
        for (int depth = 0;; ++depth) {
            accel::Hit hit;
            if (!accel_->intersect(ray, &hit)) {
                L += beta * lights_.environment(normalize(ray.d));
                break;
            }
            const Vec3f d = normalize(ray.d);
            const scene::Material* m = trace::material_of(scene_, hit.shape);
            if (trace::sees_emission(m, hit.ng, d))
                L += beta * trace::emission_color(scene_, m, hit.uv);
            if (depth >= max_depth_) break;
            const SurfacePoint sp = surface_at(scene_, tracer_.bsdfs(), hit, d);
            const uint64_t node = uint64_t(depth) + 1;
            bool through_delta = false;
            if (!sp.bsdf.all_delta()) {
                // Its non-delta lobes' light is next-event estimation's (direct) and, at the
                // visible point, the photons' (everything else).
                const float u_select =
                    lights_.emitter_count() > 1
                        ? rng.uniform(trace::node_dimension(node, kCamLightSelect))
                        : 0.0f;
                L += beta * next_event(lights_, *accel_, hit.p, sp, u_select,
                                       rng.uniform2(trace::node_dimension(node, kCamLightSample)));
                // A surface with a delta lobe beside them (a mirror over a diffuse layer) is the
                // visible point with probability ½, or else the path goes on through its delta
                // lobe (when its lobe sample picks it): each twice as heavy, so both parts are
                // counted without bias.
                const bool mixed = sp.bsdf.bsdf.has_delta();
                if (!mixed || rng.uniform(trace::node_dimension(node, kCamSplit)) < 0.5f) {
                    vp->p = hit.p;
                    vp->beta = mixed ? beta * 2.0f : beta;
                    vp->bsdf = sp.bsdf;
                    vp->valid = true;
                    break;
                }
                through_delta = true;
            }
            const float u1 = sp.bsdf.uses_lobe_sample()
                                 ? rng.uniform(trace::node_dimension(node, kCamLobe))
                                 : 0.0f;
            const trace::BsdfSample s =
                sp.bsdf.sample(u1, rng.uniform2(trace::node_dimension(node, kCamBsdf)));
            const float cos_i = dot(s.wi, sp.n);
            if (!s.valid() || !(max_component(s.f) > 0) || !(cos_i * dot(s.wi, sp.ng) > 0)) break;
            if (through_delta) {
                if (!s.delta()) break;
                beta = beta * 2.0f;
            }
            beta = beta * s.f * (std::fabs(cos_i) / s.pdf);
            ray = accel::spawn_ray(hit.p, sp.ng, s.wi);
        }
        return L;
    }

    // photons_ photons of pass k, then every visible point's gather and the SPPM update.
    void photon_pass(int k) {
        const uint64_t seed =
            trace::mix64((settings_.seed ^ kSppmSalt) + uint64_t(k) * 0x9E3779B97F4A7C15ull);
        const int64_t count = photons_;
        const int64_t ranges = (count + kPhotonsPerRange - 1) / kPhotonsPerRange;
        std::vector<std::vector<Photon>> out(static_cast<size_t>(ranges));
        if (!emitters_.empty()) {
            parallel_for(ranges, [&](int64_t r) {
                const int64_t i0 = r * kPhotonsPerRange,
                              i1 = std::min(count, i0 + kPhotonsPerRange);
                std::vector<Photon>& mine = out[size_t(r)];
                for (int64_t i = i0; i < i1; ++i) {
                    const EmittedPhoton ph = emitters_.emit(seed, uint64_t(i), uint64_t(count));
                    if (!ph.valid) continue;
                    tracer_.walk(ph, PixelSampler(seed, uint64_t(i), 0),
                                 [&](Vec3f p, Vec3f wi, Vec3f power, int bounces, int) {
                                     if (bounces > 0) mine.push_back({p, wi, power});
                                     return true;
                                 });
                }
            });
        }
        size_t total = 0;
        for (const auto& v : out) total += v.size();
        std::vector<Photon> all;
        all.reserve(total);
        for (const auto& v : out) all.insert(all.end(), v.begin(), v.end());
        const PhotonMap map(std::move(all));
        const int64_t n = int64_t(points_.size());
        constexpr int64_t kPixelsPerRange = 256;
        parallel_for((n + kPixelsPerRange - 1) / kPixelsPerRange, [&](int64_t r) {
            thread_local std::vector<uint32_t> found;
            for (int64_t i = r * kPixelsPerRange; i < std::min(n, (r + 1) * kPixelsPerRange); ++i) {
                const VisiblePoint& vp = points_[size_t(i)];
                SppmPixel& px = pixels_[size_t(i)];
                if (!vp.valid) continue;
                map.within(vp.p, std::sqrt(px.r2), &found);
                Vec3f phi;
                float m = 0;
                for (uint32_t idx : found) {
                    const Photon& ph = map.photons()[idx];
                    const Vec3f f = vp.bsdf.f(ph.wi);
                    if (!(max_component(f) > 0)) continue;
                    phi += f * ph.power;
                    m += 1;
                }
                sppm_update(&px, m, vp.beta * phi, alpha_);
            }
        });
    }

    const scene::Scene& scene_;
    scene::RenderSettings settings_;
    std::unique_ptr<accel::Intersector> accel_;
    trace::LightSet lights_;
    PhotonEmitters emitters_;
    PhotonTracer tracer_;
    int max_depth_;
    int64_t photons_;
    float alpha_;
    float r0_ = 1;

    // The frame being rendered: its view, the passes done, the per-pixel statistics and direct
    // sums, and the visible points of the current pass.
    render::View view_;
    const film::Frame* frame_ = nullptr;
    int done_ = 0;
    std::vector<SppmPixel> pixels_;
    std::vector<Vec3f> direct_;
    std::vector<VisiblePoint> points_;
};

}  // namespace

std::unique_ptr<render::Method> make_sppm_method() { return make_sppm_method(SppmOptions{}); }

std::unique_ptr<render::Method> make_sppm_method(const SppmOptions& options) {
    return std::make_unique<render::SessionMethod<SppmSession, SppmOptions>>(options);
}

}  // namespace candela::photon
