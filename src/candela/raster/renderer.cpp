#include "candela/raster/renderer.h"

#include <cmath>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/huge_pages.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/raster/framebuffer.h"
#include "candela/raster/rasterizer.h"
#include "candela/scene/tessellate.h"
#include "candela/shading/lighting.h"

namespace candela::raster {

namespace {

constexpr int64_t kVertexChunk = 8192;
constexpr int64_t kRowBand = 16;  // rows per task of the clears and the depth pass

// Eye-space distance along −z of window depth d, inverting the projection's z and w rows (which
// do not depend on x and y for perspective and orthographic matrices).
float eye_distance(const Mat4& clip_from_eye, float d) {
    float zn = 2.0f * d - 1.0f;
    float z = (zn * clip_from_eye(3, 3) - clip_from_eye(2, 3)) /
              (clip_from_eye(2, 2) - zn * clip_from_eye(3, 2));
    return -z;
}

// M·(v, w), the same operations in the same order as core's operator*(Mat4, Vec4f), inlined.
inline Vec4f mul_point(const Mat4& a, Vec3f v, float w) {
    Vec4f r;
    for (int row = 0; row < 4; ++row)
        r[row] = a.m[0][row] * v.x + a.m[1][row] * v.y + a.m[2][row] * v.z + a.m[3][row] * w;
    return r;
}

// transform_normal of core, inlined.
inline Vec3f mul_normal(const Mat4& inv, Vec3f n) {
    return {inv.m[0][0] * n.x + inv.m[0][1] * n.y + inv.m[0][2] * n.z,
            inv.m[1][0] * n.x + inv.m[1][1] * n.y + inv.m[1][2] * n.z,
            inv.m[2][0] * n.x + inv.m[2][1] * n.y + inv.m[2][2] * n.z};
}

// Calls body(first, last) for bands of rows [first, last) of an image `height` rows tall.
template <class F>
void for_row_bands(int height, const F& body) {
    parallel_for((height + kRowBand - 1) / kRowBand, [&](int64_t b) {
        int first = static_cast<int>(b * kRowBand);
        body(first, std::min(height, first + static_cast<int>(kRowBand)));
    });
}

}  // namespace

PreparedScene::PreparedScene(const scene::Scene& scene)
    : lights(scene.lights), settings(scene.settings), fog(scene.fog),
      background(scene.background) {
    model.global_ambient = scene.global_ambient;
    model.local_viewer = settings.local_viewer;
    model.eye = Vec3f{0, 0, 0};
    model.view_axis = Vec3f{0, 0, 1};
    model.highlight = settings.highlight;

    std::vector<int> texture_slot(scene.textures.size(), -2);  // −2: not built yet
    const scene::Material default_material;
    const int nmat = static_cast<int>(scene.materials.size());
    for (const scene::Shape& shape : scene.shapes) {
        PreparedShape ps;
        if (scene::tessellation_is_copy(scene, shape))
            ps.mesh = &scene.meshes[size_t(shape.mesh)];
        else
            ps.owned = scene::tessellate(scene, shape);
        const scene::Mesh& mesh = ps.mesh ? *ps.mesh : ps.owned;
        if (mesh.indices.empty() || mesh.positions.empty()) {
            ++skipped_shapes;
            continue;
        }
        const bool in_range = shape.material >= 0 && shape.material < nmat;
        const scene::Material& mat = in_range ? scene.materials[shape.material] : default_material;
        ps.two_sided = settings.two_sided_lighting || mat.two_sided;
        ps.cull_back = mat.cull_back_faces;
        ps.uv = mat.diffuse_uv;
        const scene::Material& back_mat =
            (mat.back >= 0 && mat.back < nmat) ? scene.materials[mat.back] : mat;
        ps.material[0] = shading::to_gl_material(mat, scene.textures);
        ps.material[1] =
            ps.two_sided ? shading::to_gl_material(back_mat, scene.textures) : ps.material[0];
        if (mat.diffuse_texture >= 0 &&
            mat.diffuse_texture < static_cast<int>(scene.textures.size())) {
            int& slot = texture_slot[mat.diffuse_texture];
            if (slot == -2) {
                MipTexture t = build_mip_texture(scene.textures[mat.diffuse_texture],
                                                 settings.textures_mipmapped);
                slot = -1;
                if (!t.empty()) {
                    slot = static_cast<int>(textures.size());
                    textures.push_back(std::move(t));
                }
            }
            ps.texture = slot;
        }
        shapes.push_back(std::move(ps));
    }
    for (PreparedShape& ps : shapes)
        if (!ps.mesh) ps.mesh = &ps.owned;
}

struct Rasterizer::Buffers {
    std::vector<shading::GLLight> lights;  // the frame's, in eye space
    LargeVector<Vertex> verts;
    std::vector<Vec4f> face_front, face_back;
    LargeVector<float> depth;  // the film target's depth buffer (spp = 1), window depth, y up
    Framebuffer fb;            // the multisample target (spp > 1)
    DrawScratch scratch;
};

Rasterizer::Rasterizer() : buffers_(std::make_unique<Buffers>()) {}
Rasterizer::~Rasterizer() = default;

int64_t Rasterizer::work(const PreparedScene& ps, int width, int height) {
    RasterState state;
    state.cull = ps.settings.cull_back_faces ? CullFace::kBack : CullFace::kNone;
    return tile_count(std::max(width, 1), std::max(height, 1), state) *
           (static_cast<int64_t>(ps.shapes.size()) + ps.skipped_shapes);
}

namespace {

// What the vertex stage of one frame needs, shape after shape.
struct FrameSetup {
    Mat4 eye_from_world, world_from_eye, clip_from_eye;
    std::span<const shading::GLLight> lights;  // eye space
    const shading::LightModel* model = nullptr;
    const scene::Fog* fog = nullptr;
    bool fog_per_vertex = false;
    Shading shading = Shading::kPhong;
};

// Transforms the mesh's vertices into `verts` and, for flat and Gouraud shading, lights each once
// (front and, when two-sided, back).
void vertex_stage(const FrameSetup& f, const scene::Mesh& mesh, const PixelLighting& lighting,
                  bool two_sided, const scene::UvTransform& uv_transform, Vertex* verts) {
    const size_t n = mesh.positions.size();
    const bool has_normals = mesh.normals.size() == n;
    const bool has_uvs = mesh.uvs.size() == n;
    const bool light_vertices = f.shading != Shading::kPhong;
    const bool fogged = f.fog->mode != scene::Fog::Mode::kNone;
    const Vec3f* positions = mesh.positions.data();
    const Vec3f* normals = mesh.normals.data();
    const Vec2f* uvs = mesh.uvs.data();
    parallel_for(static_cast<int64_t>((n + kVertexChunk - 1) / kVertexChunk), [&](int64_t c) {
        size_t end = std::min(n, size_t(c + 1) * kVertexChunk);
        for (size_t i = size_t(c) * kVertexChunk; i < end; ++i) {
            Vertex& v = verts[i];
            Vec3f pe = mul_point(f.eye_from_world, positions[i], 1.0f).xyz();
            v.eye_pos = pe;
            v.clip = mul_point(f.clip_from_eye, pe, 1.0f);
            v.eye_normal = has_normals ? mul_normal(f.world_from_eye, normals[i]) : Vec3f{0, 0, 1};
            v.uv = has_uvs ? uv_transform.apply(uvs[i]) : Vec2f{};
            // Per fragment the fog coordinate is −z_eye: linear, so it interpolates (and clips)
            // exactly, and equal to Mesa's |z_eye| at every visible fragment (all have z_eye ≤
            // −near). Interpolating |z_eye| itself, as Mesa does, goes wrong on triangles
            // reaching behind the eye. Per vertex: GL's f(|z_eye|).
            v.fog = fogged && f.fog_per_vertex ? shading::fog_factor(*f.fog, std::fabs(pe.z))
                                               : -pe.z;
            if (light_vertices) {
                v.color[0] = shading::clamp_color(shading::light_point(
                    *f.model, f.lights, lighting.material[0], pe, v.eye_normal));
                v.color[1] = two_sided ? shading::clamp_color(shading::light_point(
                                             *f.model, f.lights, lighting.material[1], pe,
                                             -v.eye_normal))
                                       : v.color[0];
            } else {
                v.color[0] = v.color[1] = Vec4f{1, 1, 1, 1};
            }
        }
    });
}

// Flat shading at the centroid: one colour per triangle (front and back), lit at the mean of its
// vertices with their mean normal.
void centroid_colors(const FrameSetup& f, const scene::Mesh& mesh, const PixelLighting& lighting,
                     bool two_sided, const Vertex* verts, Vec4f* face_front, Vec4f* face_back) {
    const size_t n = mesh.positions.size();
    const size_t nt = mesh.indices.size() / 3;
    const uint32_t* indices = mesh.indices.data();
    parallel_for(static_cast<int64_t>((nt + kVertexChunk - 1) / kVertexChunk), [&](int64_t c) {
        size_t end = std::min(nt, size_t(c + 1) * kVertexChunk);
        for (size_t t = size_t(c) * kVertexChunk; t < end; ++t) {
            const uint32_t* id = &indices[t * 3];
            if (id[0] >= n || id[1] >= n || id[2] >= n) continue;
            const Vertex &a = verts[id[0]], &b = verts[id[1]], &d = verts[id[2]];
            Vec3f p = (a.eye_pos + b.eye_pos + d.eye_pos) / 3.0f;
            Vec3f nn = normalize(a.eye_normal + b.eye_normal + d.eye_normal);
            face_front[t] = shading::clamp_color(
                shading::light_point(*f.model, f.lights, lighting.material[0], p, nn));
            face_back[t] = two_sided ? shading::clamp_color(shading::light_point(
                                           *f.model, f.lights, lighting.material[1], p, -nn))
                                     : face_front[t];
        }
    });
}

// The film's depth: the eye-space distance of each pixel's nearest sample (window depth `depth`,
// spp per pixel, rows bottom up), +inf where nothing was drawn; the film's rows run top down.
void depth_to_film(const float* depth, int width, int height, int spp, const Mat4& clip_from_eye,
                   film::Film& film) {
    for_row_bands(height, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            float* out = &film.depth[size_t(height - 1 - y) * width];
            const float* in = depth + size_t(y) * width * spp;
            for (int x = 0; x < width; ++x) {
                float d = in[size_t(x) * spp];
                for (int s = 1; s < spp; ++s) d = std::min(d, in[size_t(x) * spp + s]);
                out[x] = d < 1.0f ? eye_distance(clip_from_eye, d) : INFINITY;
            }
        }
    });
}

}  // namespace

RenderTarget Rasterizer::clear_target(int width, int height, int spp, Vec3f bg, film::Film& film) {
    Buffers& buf = *buffers_;
    const size_t npix = size_t(width) * height;
    film.width = width;
    film.height = height;
    film.rgb.resize(npix);
    film.depth.resize(npix);
    film.normal.clear();
    film.albedo.clear();
    RenderTarget target;
    if (spp == 1) {
        buf.depth.resize(npix);
        for_row_bands(height, [&](int y0, int y1) {
            std::fill(film.rgb.begin() + size_t(y0) * width, film.rgb.begin() + size_t(y1) * width,
                      bg);
            std::fill(buf.depth.begin() + size_t(y0) * width,
                      buf.depth.begin() + size_t(y1) * width, 1.0f);
        });
        static const SampleOffset kCentre = sample_pattern(1)[0];
        target.width = width;
        target.height = height;
        target.spp = 1;
        target.offsets = &kCentre;
        target.depth = buf.depth.data();
        target.rgb_top_down = film.rgb.data();
    } else {
        if (buf.fb.width != width || buf.fb.height != height || buf.fb.spp != spp)
            buf.fb = Framebuffer(width, height, spp, Vec4f(bg, 1.0f));
        else
            buf.fb.clear(Vec4f(bg, 1.0f));
        target = render_target(buf.fb);
    }
    return target;
}

void Rasterizer::render(const PreparedScene& ps, const scene::Camera& camera, Shading shading,
                        int width, int height, int spp, film::Film& film, Progress* progress) {
    const scene::RenderSettings& set = ps.settings;
    width = std::max(width, 1);
    height = std::max(height, 1);
    spp = std::clamp(spp, 1, kMaxSamples);
    Buffers& buf = *buffers_;
    // The frame's lights, moved into eye space by its camera (as glLightfv after gluLookAt).
    FrameSetup f;
    f.eye_from_world = camera.eye_from_world();
    if (!invert(f.eye_from_world, &f.world_from_eye)) f.world_from_eye = Mat4::identity();
    f.clip_from_eye = camera.clip_from_eye(static_cast<float>(width) / static_cast<float>(height));
    buf.lights.clear();
    for (const scene::Light& l : ps.lights)
        buf.lights.push_back(shading::to_gl_light(l, f.eye_from_world));
    f.lights = buf.lights;
    f.model = &ps.model;
    f.fog = &ps.fog;
    f.fog_per_vertex = set.fog_per_vertex;
    f.shading = shading;

    // The target, cleared: with one sample per pixel the film itself (RGB, row 0 at the top)
    // and a depth buffer; with more, the multisample framebuffer, resolved at the end.
    const RenderTarget target = clear_target(width, height, spp, ps.background, film);

    RasterState state;
    state.shade_model = shading == Shading::kFlat      ? ShadeModel::kFlat
                        : shading == Shading::kGouraud ? ShadeModel::kSmooth
                                                       : ShadeModel::kPerPixel;
    state.fog.fog = ps.fog;
    state.fog.per_vertex = set.fog_per_vertex;

    const int64_t tiles = tile_count(width, height, state);
    if (progress) progress->advance(tiles * ps.skipped_shapes);

    for (const PreparedShape& shape : ps.shapes) {
        if (cancelled()) break;
        const scene::Mesh& mesh = *shape.mesh;
        PixelLighting lighting;
        lighting.model = ps.model;
        lighting.lights = f.lights;
        lighting.material[0] = shape.material[0];
        lighting.material[1] = shape.material[1];
        state.two_sided = shape.two_sided;
        state.lighting = &lighting;
        state.texture = shape.texture >= 0 ? &ps.textures[shape.texture] : nullptr;

        const size_t n = mesh.positions.size();
        if (buf.verts.size() < n) buf.verts.resize(n);
        state.cull = set.cull_back_faces || shape.cull_back ? CullFace::kBack : CullFace::kNone;
        vertex_stage(f, mesh, lighting, shape.two_sided, shape.uv, buf.verts.data());
        DrawCall draw;
        draw.vertices = std::span<const Vertex>(buf.verts.data(), n);
        draw.indices = mesh.indices;
        if (shading == Shading::kFlat && set.flat_color_at == scene::FlatColorAt::kCentroid) {
            const size_t nt = mesh.indices.size() / 3;
            if (buf.face_front.size() < nt) {
                buf.face_front.resize(nt);
                buf.face_back.resize(nt);
            }
            centroid_colors(f, mesh, lighting, shape.two_sided, buf.verts.data(),
                            buf.face_front.data(), buf.face_back.data());
            draw.face_color[0] = std::span<const Vec4f>(buf.face_front.data(), nt);
            draw.face_color[1] = std::span<const Vec4f>(buf.face_back.data(), nt);
        }
        draw_triangles(target, draw, state, buf.scratch, progress);
    }

    // With more samples, colour is box-filtered into the film; depth either way.
    if (spp > 1) resolve(buf.fb, film);
    depth_to_film(spp == 1 ? buf.depth.data() : buf.fb.depth.data(), width, height, spp,
                  f.clip_from_eye, film);
}

namespace {

// A prepared scene and the rasterizer that keeps its buffers from frame to frame.
class RasterSession final : public render::Session {
public:
    RasterSession(const scene::Scene& scene, const render::Settings& settings, Shading shading)
        : prepared_(scene), shading_(shading) {
        if (settings.aov != render::Aov::kNone)
            throw Error("--aov: the rasterizing methods show no AOVs (the ray-traced ones do)");
    }

    int64_t work(const render::View& view, int) const override {
        return Rasterizer::work(prepared_, view.width, view.height);
    }

    void render(const render::View& view, int first, int, film::Frame& frame,
                Progress* progress) override {
        if (first != 0) return;  // the multisample pattern takes every sample at once
        frame.reset(view.width, view.height);
        rasterizer_.render(prepared_, view.camera, shading_, view.width, view.height, view.spp,
                           frame.film, progress);
        if (!cancelled()) frame.samples = std::max(1, view.spp);
    }

private:
    PreparedScene prepared_;
    Rasterizer rasterizer_;
    Shading shading_;
};

using RasterMethod = render::SessionMethod<RasterSession, Shading>;

}  // namespace

film::Film render_scene(const scene::Scene& scene, Shading shading,
                        const render::Settings& settings) {
    return RasterMethod(shading).render(scene, settings);
}

std::unique_ptr<render::Method> make_raster_method(Shading shading) {
    return std::make_unique<RasterMethod>(shading);
}

}  // namespace candela::raster
