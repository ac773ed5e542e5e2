// One pass of camera samples for the progressive methods (the path tracer, photon mapping):
// samples [first, end) of every pixel of a view, each a jittered camera ray whose radiance the
// method gives, splatted into the frame by film::splat_pass. Jitter: Sobol's pixel pair
// (stratified by construction at every power of two), or for the independent sampler one stratum
// of an nx × ny grid per sample of the frame's spp; every number keyed by (seed, pixel, sample,
// dimension) (trace/sampler.h). The sampler and the reconstruction filter are settings.path's.
#pragma once

#include <algorithm>
#include <cmath>

#include "candela/film/splat.h"
#include "candela/render/session.h"
#include "candela/trace/camera.h"
#include "candela/trace/sampler.h"

namespace candela::trace {

// radiance(ray, rng) → Vec3f, the radiance along a camera ray with the sampler of its (pixel,
// sample) key. Returns splat_pass's answer: false when the pass was cancelled.
template <class Radiance>
bool camera_pass(const render::View& view, const scene::RenderSettings& settings,
                 const CameraRays& camera, int first, int end, film::Frame& frame,
                 Progress* progress, const Radiance& radiance) {
    const int w = view.width;
    const int spp = std::max(1, view.spp);
    const uint64_t seed = settings.seed;
    const scene::PathSettings& ps = settings.path;
    const scene::SamplerKind sampler = ps.sampler;
    const film::Filter filter{ps.filter, ps.filter_radius > 0 ? ps.filter_radius : 0.5f};
    const int nx = std::max(1, int(std::sqrt(double(spp))));
    const int ny = (spp + nx - 1) / nx;
    const SampleDimension pixel_dimension(kDimPixel);
    return film::splat_pass(
        frame, filter, first, end,
        [&](int x, int y, int k0, int k1, const film::Splatter& splat) {
            const PixelSampler::PixelKey pixel_key(seed, size_t(y) * w + x);
            // The position in the pixel of sample k; the next sample's is drawn before this one
            // is traced, so that its hashes run alongside.
            auto jitter = [&](int k) {
                const PixelSampler rng(pixel_key, uint64_t(k), sampler);
                if (sampler == scene::SamplerKind::kSobol) return rng.uniform2(pixel_dimension);
                if (spp <= 1) return Vec2f{0.5f, 0.5f};
                return stratum_point(k, nx, ny, rng.uniform2(pixel_dimension));
            };
            Vec2f j_next = jitter(k0);
            for (int k = k0; k < k1; ++k) {
                const PixelSampler rng(pixel_key, uint64_t(k), sampler);
                const Vec2f j = j_next;
                if (k + 1 < k1) j_next = jitter(k + 1);
                const float sx = float(x) + j.x, sy = float(y) + j.y;
                splat(sx, sy, radiance(camera.ray(sx, sy), rng));
            }
        },
        progress);
}

}  // namespace candela::trace
