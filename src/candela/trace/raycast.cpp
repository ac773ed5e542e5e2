#include "candela/trace/raycast.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/trace/camera.h"
#include "candela/trace/environment.h"
#include "candela/trace/local.h"

namespace candela::trace {

namespace {

constexpr int kTile = 16;

class RaycastRenderer final : public Renderer {
public:
    explicit RaycastRenderer(const RaycastOptions& o) : options_(o) {}

    film::Film render(const scene::Scene& scene, const RenderOptions& ro) override {
        const int w = ro.width > 0 ? ro.width : scene.settings.width;
        const int h = ro.height > 0 ? ro.height : scene.settings.height;
        film::Film film(w, h, scene.background);
        film.depth.assign(size_t(w) * h, INFINITY);
        film.normal.assign(size_t(w) * h, Vec3f{});
        if (w <= 0 || h <= 0) return film;
        std::vector<uint32_t> cost(size_t(w) * h, 0);

        const accel::Kind kind = ro.accel.empty() ? options_.accel : accel::parse_kind(ro.accel);
        const Aov aov = ro.aov.empty() ? options_.aov : parse_aov(ro.aov);
        auto accel = accel::make_intersector(kind, accel::build_geometry(scene));

        const CameraRays camera(scene.camera, w, h);
        const LocalShading ls(scene, camera.eye_from_world());

        const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
        Progress progress("raycast", int64_t(tiles_x) * tiles_y, ro.progress);
        parallel_for(int64_t(tiles_x) * tiles_y, [&](int64_t tile) {
            if (cancelled()) return;
            const int x0 = int(tile % tiles_x) * kTile, y0 = int(tile / tiles_x) * kTile;
            for (int y = y0; y < std::min(y0 + kTile, h); ++y) {
                for (int x = x0; x < std::min(x0 + kTile, w); ++x) {
                    const size_t i = size_t(y) * w + x;
                    const accel::Ray ray = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
                    accel::Hit hit;
                    const bool found = accel->intersect(ray, &hit);
                    cost[i] = hit.nodes_visited + hit.prims_tested;
                    if (!found) {
                        if (aov == Aov::kNone) film.rgb[i] = environment_radiance(scene, ray.d);
                        continue;
                    }
                    const SurfacePoint sp = surface_point(ls, hit, ray.d);
                    const float z_eye = transform_point(camera.eye_from_world(), hit.p).z;
                    film.depth[i] = -z_eye;
                    film.normal[i] = hit.ns;
                    Vec3f rgb = finish_local(scene, sp, hit.uv, local_unshadowed(ls, sp));
                    rgb = apply_fog(scene.fog, rgb, std::fabs(z_eye));
                    switch (aov) {
                        case Aov::kNone: film.rgb[i] = rgb; break;
                        case Aov::kNormal: film.rgb[i] = hit.ns * 0.5f + Vec3f(0.5f); break;
                        case Aov::kPrimitive:
                            film.rgb[i] = id_color(uint32_t(hit.shape + 1), hit.primitive);
                            break;
                        case Aov::kUv:
                            film.rgb[i] = {hit.uv.x - std::floor(hit.uv.x),
                                           hit.uv.y - std::floor(hit.uv.y), 0};
                            break;
                        case Aov::kDepth:
                        case Aov::kCost:
                        case Aov::kDepthTree: break;  // after the loop, over the whole image
                    }
                }
            }
            progress.advance();
        });
        progress.finish();

        finish_image_aov(aov, cost, film);
        return film;
    }

private:
    RaycastOptions options_;
};

}  // namespace

std::unique_ptr<Renderer> make_raycast_renderer() { return make_raycast_renderer(RaycastOptions{}); }

std::unique_ptr<Renderer> make_raycast_renderer(const RaycastOptions& options) {
    return std::make_unique<RaycastRenderer>(options);
}

}  // namespace candela::trace
