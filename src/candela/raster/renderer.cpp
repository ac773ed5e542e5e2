#include "candela/raster/renderer.h"

#include <cmath>
#include <optional>
#include <vector>

#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/raster/framebuffer.h"
#include "candela/raster/rasterizer.h"
#include "candela/scene/tessellate.h"
#include "candela/shading/lighting.h"

namespace candela::raster {

namespace {

constexpr int64_t kVertexChunk = 8192;

// Eye-space distance along −z of window depth d, inverting the projection's z and w rows (which
// do not depend on x and y for perspective and orthographic matrices).
float eye_distance(const Mat4& clip_from_eye, float d) {
    float zn = 2.0f * d - 1.0f;
    float z = (zn * clip_from_eye(3, 3) - clip_from_eye(2, 3)) /
              (clip_from_eye(2, 2) - zn * clip_from_eye(3, 2));
    return -z;
}

}  // namespace

film::Film render_scene(const scene::Scene& scene, Shading shading, const RenderOptions& options) {
    const scene::RenderSettings& set = scene.settings;
    int width = options.width > 0 ? options.width : set.width;
    int height = options.height > 0 ? options.height : set.height;
    int spp = options.spp > 0 ? options.spp : set.spp;
    width = std::max(width, 1);
    height = std::max(height, 1);

    Framebuffer fb(width, height, spp, Vec4f(scene.background, 1.0f));

    const Mat4 eye_from_world = scene.camera.eye_from_world();
    Mat4 world_from_eye;
    if (!invert(eye_from_world, &world_from_eye)) world_from_eye = Mat4::identity();
    const Mat4 clip_from_eye =
        scene.camera.clip_from_eye(static_cast<float>(width) / static_cast<float>(height));

    std::vector<shading::GLLight> lights;
    lights.reserve(scene.lights.size());
    for (const scene::Light& l : scene.lights)
        lights.push_back(shading::to_gl_light(l, eye_from_world));
    shading::LightModel model;
    model.global_ambient = scene.global_ambient;
    model.local_viewer = set.local_viewer;
    model.eye = Vec3f{0, 0, 0};
    model.view_axis = Vec3f{0, 0, 1};
    model.highlight = set.highlight;

    RasterState state;
    state.shade_model = shading == Shading::kFlat      ? ShadeModel::kFlat
                        : shading == Shading::kGouraud ? ShadeModel::kSmooth
                                                       : ShadeModel::kPerPixel;
    state.cull = set.cull_back_faces ? CullFace::kBack : CullFace::kNone;
    state.fog.fog = scene.fog;
    state.fog.per_vertex = set.fog_per_vertex;
    const bool fogged = scene.fog.mode != scene::Fog::Mode::kNone;

    std::vector<std::optional<MipTexture>> textures(scene.textures.size());
    const scene::Material default_material;

    int64_t tiles = tile_count(fb, state);
    Progress progress("raster", tiles * static_cast<int64_t>(scene.shapes.size()),
                      options.progress);

    for (const scene::Shape& shape : scene.shapes) {
        if (cancelled()) break;
        scene::Mesh mesh = scene::tessellate(scene, shape);
        if (mesh.indices.empty() || mesh.positions.empty()) {
            progress.advance(tiles);
            continue;
        }
        const bool in_range =
            shape.material >= 0 && shape.material < static_cast<int>(scene.materials.size());
        const scene::Material& mat = in_range ? scene.materials[shape.material] : default_material;
        const bool two_sided = set.two_sided_lighting || mat.two_sided;
        const scene::Material& back_mat =
            (mat.back >= 0 && mat.back < static_cast<int>(scene.materials.size()))
                ? scene.materials[mat.back]
                : mat;
        PixelLighting lighting;
        lighting.model = model;
        lighting.lights = lights;
        lighting.material[0] = shading::to_gl_material(mat);
        lighting.material[1] = two_sided ? shading::to_gl_material(back_mat) : lighting.material[0];

        state.two_sided = two_sided;
        state.lighting = &lighting;
        state.texture = nullptr;
        if (mat.diffuse_texture >= 0 && mat.diffuse_texture < static_cast<int>(textures.size())) {
            auto& t = textures[mat.diffuse_texture];
            if (!t)
                t = build_mip_texture(scene.textures[mat.diffuse_texture], set.textures_mipmapped);
            if (!t->empty()) state.texture = &*t;
        }

        // Vertex stage: transform and (flat, Gouraud) light each vertex once.
        const size_t n = mesh.positions.size();
        const bool has_normals = mesh.normals.size() == n;
        const bool has_uvs = mesh.uvs.size() == n;
        const bool light_vertices = shading != Shading::kPhong;
        std::vector<Vertex> verts(n);
        parallel_for(static_cast<int64_t>((n + kVertexChunk - 1) / kVertexChunk), [&](int64_t c) {
            size_t end = std::min(n, size_t(c + 1) * kVertexChunk);
            for (size_t i = size_t(c) * kVertexChunk; i < end; ++i) {
                Vertex& v = verts[i];
                Vec3f pe = (eye_from_world * Vec4f(mesh.positions[i], 1.0f)).xyz();
                v.eye_pos = pe;
                v.clip = clip_from_eye * Vec4f(pe, 1.0f);
                v.eye_normal = has_normals ? transform_normal(world_from_eye, mesh.normals[i])
                                           : Vec3f{0, 0, 1};
                v.uv = has_uvs ? mesh.uvs[i] : Vec2f{};
                // Per fragment the fog coordinate is −z_eye: linear, so it interpolates (and
                // clips) exactly, and equal to Mesa's |z_eye| at every visible fragment (all
                // have z_eye ≤ −near). Interpolating |z_eye| itself, as Mesa does, goes wrong
                // on triangles reaching behind the eye. Per vertex: GL's f(|z_eye|).
                v.fog = fogged && set.fog_per_vertex
                            ? shading::fog_factor(scene.fog, std::fabs(pe.z))
                            : -pe.z;
                if (light_vertices) {
                    v.color[0] = shading::clamp_color(shading::light_point(
                        model, lights, lighting.material[0], pe, v.eye_normal));
                    v.color[1] = two_sided
                                     ? shading::clamp_color(shading::light_point(
                                           model, lights, lighting.material[1], pe, -v.eye_normal))
                                     : v.color[0];
                }
            }
        });

        DrawCall draw;
        draw.vertices = verts;
        draw.indices = mesh.indices;
        std::vector<Vec4f> face_front, face_back;
        if (shading == Shading::kFlat && set.flat_color_at == scene::FlatColorAt::kCentroid) {
            const size_t nt = mesh.indices.size() / 3;
            face_front.resize(nt);
            face_back.resize(nt);
            parallel_for(
                static_cast<int64_t>((nt + kVertexChunk - 1) / kVertexChunk), [&](int64_t c) {
                    size_t end = std::min(nt, size_t(c + 1) * kVertexChunk);
                    for (size_t t = size_t(c) * kVertexChunk; t < end; ++t) {
                        const uint32_t* id = &mesh.indices[t * 3];
                        if (id[0] >= n || id[1] >= n || id[2] >= n) continue;
                        const Vertex &a = verts[id[0]], &b = verts[id[1]], &d = verts[id[2]];
                        Vec3f p = (a.eye_pos + b.eye_pos + d.eye_pos) / 3.0f;
                        Vec3f nn = normalize(a.eye_normal + b.eye_normal + d.eye_normal);
                        face_front[t] = shading::clamp_color(
                            shading::light_point(model, lights, lighting.material[0], p, nn));
                        face_back[t] = two_sided ? shading::clamp_color(shading::light_point(
                                                       model, lights, lighting.material[1], p, -nn))
                                                 : face_front[t];
                    }
                });
            draw.face_color[0] = face_front;
            draw.face_color[1] = face_back;
        }
        draw_triangles(fb, draw, state, &progress);
    }
    progress.finish();

    film::Film film = resolve(fb);
    film.depth.assign(size_t(width) * height, INFINITY);
    parallel_for(height, [&](int64_t row) {
        int y = static_cast<int>(row);
        float* out = &film.depth[size_t(height - 1 - y) * width];
        for (int x = 0; x < width; ++x) {
            float d = 1.0f;
            for (int s = 0; s < fb.spp; ++s) d = std::min(d, fb.depth[fb.index(x, y, s)]);
            if (d < 1.0f) out[x] = eye_distance(clip_from_eye, d);
        }
    });
    return film;
}

std::unique_ptr<Renderer> make_flat_renderer() {
    return std::make_unique<RasterRenderer>(Shading::kFlat);
}
std::unique_ptr<Renderer> make_gouraud_renderer() {
    return std::make_unique<RasterRenderer>(Shading::kGouraud);
}
std::unique_ptr<Renderer> make_phong_renderer() {
    return std::make_unique<RasterRenderer>(Shading::kPhong);
}

}  // namespace candela::raster
