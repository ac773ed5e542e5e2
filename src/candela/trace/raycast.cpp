#include "candela/trace/raycast.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/shading/lighting.h"

namespace candela::trace {

Aov parse_aov(const std::string& name) {
    if (name == "none" || name.empty()) return Aov::kNone;
    if (name == "normal") return Aov::kNormal;
    if (name == "depth") return Aov::kDepth;
    if (name == "primitive") return Aov::kPrimitive;
    if (name == "uv") return Aov::kUv;
    if (name == "cost") return Aov::kCost;
    throw Error("unknown AOV \"" + name + "\" (available: normal, depth, primitive, uv, cost)");
}

namespace {

constexpr int kTile = 16;

Vec3f id_color(uint32_t a, uint32_t b) {
    // A hash (Wang) to a bright-ish colour, stable across runs.
    uint32_t h = a * 0x9E3779B9u ^ (b + 0x7F4A7C15u);
    h = (h ^ 61) ^ (h >> 16);
    h *= 9;
    h ^= h >> 4;
    h *= 0x27d4eb2d;
    h ^= h >> 15;
    return {0.2f + 0.8f * float(h & 255) / 255.0f, 0.2f + 0.8f * float((h >> 8) & 255) / 255.0f,
            0.2f + 0.8f * float((h >> 16) & 255) / 255.0f};
}

// Black → blue → green → yellow → red → white.
Vec3f heat(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    const Vec3f stops[] = {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}, {1, 1, 1}};
    float s = x * 5;
    int i = std::min(int(s), 4);
    return lerp(stops[i], stops[i + 1], s - float(i));
}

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

        const scene::Camera& cam = scene.camera;
        const float aspect = cam.aspect > 0 ? cam.aspect : float(w) / float(h);
        const Mat4 eye_from_world = cam.eye_from_world();
        Mat4 world_from_eye;
        if (!invert(eye_from_world, &world_from_eye)) throw Error("camera: singular view matrix");
        Mat4 world_from_clip;
        if (!invert(cam.clip_from_eye(aspect) * eye_from_world, &world_from_clip))
            throw Error("camera: singular projection");

        std::vector<shading::GLLight> lights;
        for (const scene::Light& l : scene.lights) lights.push_back(shading::to_gl_light(l, eye_from_world));
        shading::LightModel model;
        model.global_ambient = scene.global_ambient;
        model.local_viewer = scene.settings.local_viewer;
        model.highlight = scene.settings.highlight;
        std::vector<shading::GLMaterial> materials;
        for (const scene::Material& m : scene.materials) materials.push_back(shading::to_gl_material(m));
        const shading::GLMaterial default_material;

        const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
        Progress progress("raycast", int64_t(tiles_x) * tiles_y, ro.progress);
        parallel_for(int64_t(tiles_x) * tiles_y, [&](int64_t tile) {
            if (cancelled()) return;
            const int x0 = int(tile % tiles_x) * kTile, y0 = int(tile / tiles_x) * kTile;
            for (int y = y0; y < std::min(y0 + kTile, h); ++y) {
                for (int x = x0; x < std::min(x0 + kTile, w); ++x) {
                    const size_t i = size_t(y) * w + x;
                    const float nx = 2 * (float(x) + 0.5f) / float(w) - 1;
                    const float ny = 1 - 2 * (float(y) + 0.5f) / float(h);
                    const Vec3f a = transform_point(world_from_clip, {nx, ny, -1});
                    const Vec3f b = transform_point(world_from_clip, {nx, ny, 1});
                    const accel::Ray ray(a, b - a, 0, 1);
                    accel::Hit hit;
                    const bool found = accel->intersect(ray, &hit);
                    cost[i] = hit.nodes_visited + hit.prims_tested;
                    if (!found) continue;
                    const Vec3f p_eye = transform_point(eye_from_world, hit.p);
                    Vec3f n_eye = normalize(transform_normal(world_from_eye, hit.ns));
                    film.depth[i] = -p_eye.z;
                    film.normal[i] = hit.ns;
                    int mi = hit.shape >= 0 && hit.shape < int(scene.shapes.size())
                                 ? scene.shapes[hit.shape].material
                                 : -1;
                    const scene::Material* sm =
                        mi >= 0 && mi < int(scene.materials.size()) ? &scene.materials[mi] : nullptr;
                    const shading::GLMaterial* gm = sm ? &materials[mi] : &default_material;
                    // GL two-sided lighting: back faces (seen from the eye) take the back
                    // material and the reversed normal.
                    const bool back = dot(hit.ng, ray.d) > 0;
                    if (back && (scene.settings.two_sided_lighting || (sm && sm->two_sided))) {
                        n_eye = -n_eye;
                        if (sm && sm->back >= 0 && sm->back < int(materials.size()))
                            gm = &materials[sm->back];
                    }
                    Vec4f c = shading::clamp_color(
                        shading::light_point(model, lights, *gm, p_eye, n_eye));
                    Vec3f rgb = c.xyz();
                    if (scene.fog.mode != scene::Fog::Mode::kNone) {
                        float f = shading::fog_factor(scene.fog, std::fabs(p_eye.z));
                        rgb = rgb * f + scene.fog.color * (1 - f);
                    }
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
                        case Aov::kCost: break;  // after the loop, over the whole image
                    }
                }
            }
            progress.advance();
        });
        progress.finish();

        if (aov == Aov::kDepth) {
            float dmax = 0;
            for (float d : film.depth)
                if (std::isfinite(d)) dmax = std::max(dmax, d);
            for (size_t i = 0; i < film.rgb.size(); ++i)
                film.rgb[i] = std::isfinite(film.depth[i]) && dmax > 0
                                  ? Vec3f(film.depth[i] / dmax)
                                  : Vec3f(0.0f);
        } else if (aov == Aov::kCost) {
            uint32_t cmax = 1;
            for (uint32_t c : cost) cmax = std::max(cmax, c);
            for (size_t i = 0; i < film.rgb.size(); ++i) film.rgb[i] = heat(float(cost[i]) / float(cmax));
        }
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
