#include "candela/trace/raycast.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/progress.h"
#include "candela/film/tiles.h"
#include "candela/trace/camera.h"
#include "candela/trace/environment.h"
#include "candela/trace/local.h"

namespace candela::trace {

namespace {

class RaycastSession final : public render::Session {
public:
    RaycastSession(const scene::Scene& scene, const render::Settings& settings,
                   const RaycastOptions& options)
        : scene_(scene),
          aov_(settings.aov != Aov::kNone ? settings.aov : options.aov),
          accel_(accel::make_intersector(settings.accel.value_or(options.accel),
                                         accel::build_geometry(scene))) {
        if (aov_ == Aov::kWireframe || aov_ == Aov::kDepthTree || aov_ == Aov::kPhotons)
            throw Error(std::string("--aov ") +
                        (aov_ == Aov::kWireframe   ? "wireframe: only the radiosity method"
                         : aov_ == Aov::kPhotons ? "photons: only the photon method"
                                                   : "depth-tree: only the whitted method") +
                        " shows it");
    }

    int64_t work(const render::View& view, int) const override {
        return film::TileGrid(view.width, view.height).count();
    }

    void render(const render::View& view, int first, int, film::Frame& frame,
                Progress* progress) override {
        if (first != 0) return;  // one ray per pixel: one pass
        const scene::Scene& scene = scene_;
        const int w = view.width, h = view.height;
        film::Film& film = frame.start_image(w, h, scene.background);
        std::vector<uint32_t> cost(size_t(w) * h, 0);
        const Aov aov = aov_;
        const accel::Intersector* accel = accel_.get();

        const CameraRays camera(view.camera, w, h);
        const LocalShading ls(scene, camera.eye_from_world());

        film::for_each_tile(w, h, [&](const film::Tile& t) {
            for (int y = t.y0; y < t.y1; ++y) {
                for (int x = t.x0; x < t.x1; ++x) {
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
                    if (aov == Aov::kNone) film.rgb[i] = rgb;
                    hit_aov(aov, hit.ns, hit.uv, hit.shape, hit.primitive, &film.rgb[i]);
                }
            }
            if (progress) progress->advance();
        });
        if (cancelled()) return;

        finish_image_aov(aov, cost, film);
        frame.samples = std::max(1, view.spp);
    }

private:
    const scene::Scene& scene_;
    Aov aov_;
    std::unique_ptr<accel::Intersector> accel_;
};

}  // namespace

std::unique_ptr<render::Method> make_raycast_method() { return make_raycast_method(RaycastOptions{}); }

std::unique_ptr<render::Method> make_raycast_method(const RaycastOptions& options) {
    return std::make_unique<render::SessionMethod<RaycastSession, RaycastOptions>>(options);
}

}  // namespace candela::trace
