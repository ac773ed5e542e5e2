// glBegin/glEnd: the vertices a primitive records, the per-vertex stage (transform, normal
// transform with GL_NORMALIZE/GL_RESCALE_NORMAL, lighting, clamping; GL 2.1 §2.11–§2.14), the
// assembly of the primitive into triangles whose last vertex is the provoking one, and the batch
// of triangles handed to the rasterizer (raster/rasterizer.h).
#include <algorithm>
#include <cmath>

#include "candela/core/parallel.h"
#include "candela/raster/clip.h"
#include "candela/raster/gl/state.h"

namespace candela::gl {

namespace {

constexpr size_t kVertexChunk = 8192;
constexpr size_t kFlushVertices = size_t(1) << 19;  // batches larger than this are drawn at once

inline Vec4f clamp4(Vec4f c) { return shading::clamp_color(c); }

raster::Vertex process_vertex(const VertexSetup& vs, const std::array<shading::GLMaterial, 2>* mats,
                              const RecordedVertex& r) {
    raster::Vertex v;
    Vec4f eye = vs.modelview * r.position;
    v.clip = vs.projection * eye;
    Vec3f p = eye.xyz();
    if (eye.w != 1 && eye.w != 0) p = p / eye.w;
    v.eye_pos = p;
    // Mesa's fog coordinate with GL_FRAGMENT_DEPTH: |z_eye| per vertex, interpolated.
    v.fog = std::fabs(eye.z);
    if (vs.texture_identity) {
        v.uv = Vec2f{r.texcoord.x, r.texcoord.y};
    } else {
        Vec4f t = vs.texture * r.texcoord;
        v.uv = t.w != 0 ? Vec2f{t.x / t.w, t.y / t.w} : Vec2f{t.x, t.y};
    }
    if (vs.lighting) {
        Vec3f n = transform_normal(vs.normal_from_object, r.normal);
        if (vs.normalize)
            n = normalize(n);
        else if (vs.rescale)
            n = n * vs.rescale_factor;
        v.eye_normal = n;
        const int faces = vs.two_side ? 2 : 1;
        for (int f = 0; f < faces; ++f) {
            shading::GLMaterial m = mats[r.material][f];
            if (vs.color_material && (vs.color_material_faces & (1 << f)))
                m = shading::apply_color_material(m, vs.color_material_mode, r.color);
            v.color[f] = clamp4(shading::light_point(vs.model, vs.lights, m, p, f ? -n : n));
        }
        if (!vs.two_side) v.color[1] = v.color[0];
    } else {
        v.eye_normal = r.normal;
        v.color[0] = v.color[1] = clamp4(r.color);
    }
    if (vs.replace_rgb || vs.replace_alpha) {
        for (Vec4f& c : v.color) {
            if (vs.replace_rgb) c.x = c.y = c.z = 1;
            if (vs.replace_alpha) c.w = 1;
        }
    }
    return v;
}

// The triangles of a primitive as index triples whose last vertex is the provoking one, in the
// order and with the diagonals llvmpipe uses (lp_setup_vbuf.c, last-vertex convention).
void assemble(GLenum mode, uint32_t n, std::vector<uint32_t>& out) {
    out.clear();
    auto tri = [&](uint32_t a, uint32_t b, uint32_t c) { out.insert(out.end(), {a, b, c}); };
    switch (mode) {
        case GL_TRIANGLES:
            for (uint32_t i = 2; i < n; i += 3) tri(i - 2, i - 1, i);
            break;
        case GL_TRIANGLE_STRIP:
            for (uint32_t i = 2; i < n; ++i) {
                if (i & 1)
                    tri(i - 1, i - 2, i);
                else
                    tri(i - 2, i - 1, i);
            }
            break;
        case GL_TRIANGLE_FAN:
            for (uint32_t i = 2; i < n; ++i) tri(0, i - 1, i);
            break;
        case GL_QUADS:
            // Along 1–3 with vertex 3 last; smooth quads are re-split by split_quads_as_llvmpipe.
            for (uint32_t i = 3; i < n; i += 4) {
                tri(i - 3, i - 2, i);
                tri(i - 2, i - 1, i);
            }
            break;
        case GL_QUAD_STRIP:
            for (uint32_t i = 3; i < n; i += 2) {
                tri(i - 3, i - 2, i);
                tri(i - 1, i - 3, i);
            }
            break;
        case GL_POLYGON:  // flat shading takes the first vertex
            for (uint32_t i = 2; i < n; ++i) tri(i - 1, i, 0);
            break;
        default:
            break;  // points and lines are not rasterized
    }
}

// The diagonal of a smoothly shaded quad shows in its interpolated colours, and llvmpipe has two:
// a batch it rasterizes directly splits each quad along 0–2 (lp_setup_vbuf.c, rect()), a batch that
// went through the draw module's clipper along 1–3 (draw_pipe.c). Its batches are 1024-vertex
// segments of the primitive (draw_pt_vsplit.c), clipped when any vertex lies outside the view
// volume; the same choice per segment reproduces its images.
void split_quads_as_llvmpipe(const raster::Vertex* v, uint32_t n, std::vector<uint32_t>& out) {
    constexpr uint32_t kSegment = 1024;
    const raster::GuardBand volume{1, 1};
    size_t t = 0;
    for (uint32_t seg = 0; seg < n; seg += kSegment) {
        const uint32_t end = std::min(n, seg + kSegment);
        bool clipped = false;
        for (uint32_t i = seg; i < end && !clipped; ++i)
            clipped = raster::outcode(v[i].clip, volume) != 0 || !(v[i].clip.w > 0);
        if (clipped) {
            t += size_t(end - seg) / 4 * 6;
            continue;
        }
        for (uint32_t i = seg + 3; i < end; i += 4, t += 6) {
            const uint32_t q[6] = {i - 3, i - 2, i - 1, i - 3, i - 1, i};
            std::copy(q, q + 6, out.begin() + static_cast<std::ptrdiff_t>(t));
        }
    }
}

inline bool finite(const Vec4f& c) {
    return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w);
}

bool same_state(const raster::RasterState& a, const raster::RasterState& b) {
    const scene::Fog &fa = a.fog.fog, &fb = b.fog.fog;
    return a.shade_model == b.shade_model && a.cull == b.cull && a.front_ccw == b.front_ccw &&
           a.two_sided == b.two_sided && a.depth_test == b.depth_test &&
           a.depth_write == b.depth_write && a.texture == b.texture && fa.mode == fb.mode &&
           (fa.mode == scene::Fog::Mode::kNone ||
            (fa.color == fb.color && fa.density == fb.density && fa.start == fb.start &&
             fa.end == fb.end));
}

}  // namespace

raster::RasterState Context::State::raster_state() {
    raster::RasterState r;
    r.shade_model =
        shade_model == GL_FLAT ? raster::ShadeModel::kFlat : raster::ShadeModel::kSmooth;
    r.cull = !cull_face              ? raster::CullFace::kNone
             : cull_mode == GL_FRONT ? raster::CullFace::kFront
             : cull_mode == GL_BACK  ? raster::CullFace::kBack
                                     : raster::CullFace::kFrontAndBack;
    r.front_ccw = front_face == GL_CCW;
    r.two_sided = lighting && two_side;
    r.depth_test = depth_test;
    r.depth_write = depth_mask;
    if (fog) {
        scene::Fog& f = r.fog.fog;
        f.mode = fog_mode == GL_LINEAR ? scene::Fog::Mode::kLinear
                 : fog_mode == GL_EXP  ? scene::Fog::Mode::kExp
                                       : scene::Fog::Mode::kExp2;
        f.color = fog_color.xyz();
        f.density = fog_density;
        f.start = fog_start;
        f.end = fog_end;
        r.fog.per_vertex = false;
    }
    r.texture = active_texture();
    return r;
}

void Context::State::flush() {
    batch_open = false;
    const size_t n = batch_recorded.size();
    if (batch_primitives.empty() || fb.width <= 0 || fb.height <= 0) {
        batch_recorded.clear();
        batch_primitives.clear();
        batch_setups.clear();
        batch_materials.clear();
        return;
    }
    // Vertex stage, in parallel over every vertex of the batch.
    batch_vertices.resize(n);
    auto process = [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const RecordedVertex& r = batch_recorded[i];
            batch_vertices[i] = process_vertex(batch_setups[r.setup], batch_materials.data(), r);
        }
    };
    if (n <= kVertexChunk) {
        process(0, n);
    } else {
        parallel_for(int64_t((n + kVertexChunk - 1) / kVertexChunk), [&](int64_t c) {
            process(size_t(c) * kVertexChunk, std::min<size_t>(n, size_t(c + 1) * kVertexChunk));
        });
    }

    // Assembly, primitive by primitive.
    const int W = fb.width, H = fb.height;
    batch_indices.clear();
    for (const BatchedPrimitive& p : batch_primitives) {
        const VertexSetup& vs = batch_setups[p.setup];
        const raster::Vertex* verts = batch_vertices.data() + p.first;
        assemble(p.mode, p.count, assembled);
        if (p.mode == GL_QUADS && !vs.flat) split_quads_as_llvmpipe(verts, p.count, assembled);
        const uint32_t base = p.first;
        const GLint* vp = vs.viewport;
        if (vp[0] == 0 && vp[1] == 0 && vp[2] == W && vp[3] == H) {
            for (size_t t = 0; t + 2 < assembled.size(); t += 3) {
                const uint32_t* id = &assembled[t];
                if (!finite(verts[id[0]].clip) || !finite(verts[id[1]].clip) ||
                    !finite(verts[id[2]].clip))
                    continue;
                batch_indices.insert(batch_indices.end(),
                                     {base + id[0], base + id[1], base + id[2]});
            }
            continue;
        }
        // The rasterizer maps NDC onto the whole framebuffer; GL maps it onto the viewport and
        // clips to the view volume, i.e. to the viewport. So: clip x and y here, in the clip
        // space of the projection, then fold the viewport into clip space — x' = s_x·x + t_x·w
        // puts x'/w onto the framebuffer exactly where the viewport transform puts x/w.
        const double sx = double(vp[2]) / W, sy = double(vp[3]) / H;
        const double tx = double(vp[2] + 2.0 * vp[0]) / W - 1.0;
        const double ty = double(vp[3] + 2.0 * vp[1]) / H - 1.0;
        auto adjust = [&](raster::Vertex v) {
            v.clip.x = float(sx * v.clip.x + tx * v.clip.w);
            v.clip.y = float(sy * v.clip.y + ty * v.clip.w);
            return v;
        };
        constexpr uint32_t kSides =
            raster::kClipLeft | raster::kClipRight | raster::kClipBottom | raster::kClipTop;
        const raster::GuardBand volume{1, 1};
        for (size_t t = 0; t + 2 < assembled.size(); t += 3) {
            const uint32_t* id = &assembled[t];
            const raster::Vertex* v[3] = {&verts[id[0]], &verts[id[1]], &verts[id[2]]};
            if (!finite(v[0]->clip) || !finite(v[1]->clip) || !finite(v[2]->clip)) continue;
            uint32_t oc[3];
            for (int k = 0; k < 3; ++k) oc[k] = raster::outcode(v[k]->clip, volume) & kSides;
            if (oc[0] & oc[1] & oc[2]) continue;
            if ((oc[0] | oc[1] | oc[2]) == 0) {
                batch_indices.insert(batch_indices.end(),
                                     {base + id[0], base + id[1], base + id[2]});
                continue;
            }
            raster::Vertex in[3] = {*v[0], *v[1], *v[2]};
            if (vs.flat) {  // every piece takes the provoking vertex's colour
                for (int k = 0; k < 2; ++k) {
                    in[k].color[0] = in[2].color[0];
                    in[k].color[1] = in[2].color[1];
                }
            }
            raster::Vertex out[raster::kMaxClipVertices];
            int m = raster::clip_polygon(in, 3, oc[0] | oc[1] | oc[2], volume, out);
            if (m < 3) continue;
            uint32_t first = static_cast<uint32_t>(batch_vertices.size());
            for (int k = 0; k < m; ++k) batch_vertices.push_back(adjust(out[k]));
            verts = batch_vertices.data() + p.first;  // push_back may have moved them
            for (int k = 1; k + 1 < m; ++k)
                batch_indices.insert(batch_indices.end(),
                                     {first + uint32_t(k), first + uint32_t(k) + 1, first});
        }
        for (uint32_t i = 0; i < p.count; ++i)
            batch_vertices[p.first + i] = adjust(batch_vertices[p.first + i]);
    }

    if (!batch_indices.empty()) {
        raster::DrawCall draw;
        draw.vertices = batch_vertices;
        draw.indices = batch_indices;
        raster::draw_triangles(raster::render_target(fb), draw, batch_state, draw_scratch);
    }
    batch_recorded.clear();
    batch_primitives.clear();
    batch_setups.clear();
    batch_materials.clear();
}

void Context::State::end_primitive() {
    const uint32_t n = static_cast<uint32_t>(recorded.size());
    if (color_material) update_color_material(*this);  // the last colour stays in the material
    uint32_t tris = 0;
    switch (begin_mode) {
        case GL_TRIANGLES:
            tris = n / 3;
            break;
        case GL_TRIANGLE_STRIP:
        case GL_TRIANGLE_FAN:
        case GL_POLYGON:
            tris = n >= 3 ? n - 2 : 0;
            break;
        case GL_QUADS:
            tris = n / 4;
            break;
        case GL_QUAD_STRIP:
            tris = n >= 4 ? (n - 2) / 2 : 0;
            break;
        default:
            break;  // points and lines are not rasterized
    }
    if (tris == 0) {
        recorded.clear();
        return;
    }

    raster::RasterState rs = raster_state();
    if (batch_open && !same_state(rs, batch_state)) flush();
    batch_state = rs;
    batch_open = true;

    VertexSetup vs;
    vs.modelview = stacks[0].back();
    vs.projection = stacks[1].back();
    vs.texture = stacks[2].back();
    vs.texture_identity = vs.texture == Mat4::identity();
    if (!invert(vs.modelview, &vs.normal_from_object)) vs.normal_from_object = Mat4::identity();
    vs.lighting = lighting;
    vs.two_side = two_side;
    vs.normalize = normalize;
    vs.rescale = rescale_normal;
    if (rescale_normal) {
        // GL 2.1 eq. 2.1: f = 1/√(m31² + m32² + m33²) from the inverse model-view's third row.
        const Mat4& inv = vs.normal_from_object;
        float f2 = inv(2, 0) * inv(2, 0) + inv(2, 1) * inv(2, 1) + inv(2, 2) * inv(2, 2);
        vs.rescale_factor = f2 > 1e-12f ? 1.0f / std::sqrt(f2) : 1.0f;
    }
    if (lighting)
        for (int i = 0; i < kMaxLights; ++i)
            if (light_enabled[i]) vs.lights.push_back(lights[i]);
    vs.model.global_ambient = global_ambient;
    vs.model.local_viewer = local_viewer;
    vs.model.eye = Vec3f{0, 0, 0};
    vs.model.view_axis = Vec3f{0, 0, 1};
    vs.color_material = color_material;
    vs.color_material_faces = color_material_face == GL_FRONT  ? 1
                              : color_material_face == GL_BACK ? 2
                                                               : 3;
    vs.color_material_mode = gl::color_material_mode(*this);
    if (rs.texture && tex_env_mode == GL_REPLACE) {
        GLint f = textures[bound_texture].levels[0].internal_format;
        vs.replace_rgb = f != GL_ALPHA;
        vs.replace_alpha = f == GL_RGBA || f == GL_LUMINANCE_ALPHA || f == GL_ALPHA;
    }
    vs.flat = shade_model == GL_FLAT;
    for (int i = 0; i < 4; ++i) vs.viewport[i] = viewport[i];

    const uint32_t setup = static_cast<uint32_t>(batch_setups.size());
    const uint32_t material_base = static_cast<uint32_t>(batch_materials.size());
    const uint32_t first = static_cast<uint32_t>(batch_recorded.size());
    batch_setups.push_back(std::move(vs));
    batch_materials.insert(batch_materials.end(), material_snapshots.begin(),
                           material_snapshots.end());
    batch_recorded.reserve(first + n);
    for (const RecordedVertex& r : recorded) {
        batch_recorded.push_back(r);
        batch_recorded.back().material += material_base;
        batch_recorded.back().setup = setup;
    }
    batch_primitives.push_back({begin_mode, first, n, setup});
    recorded.clear();
    if (batch_recorded.size() >= kFlushVertices) flush();
}

void glBegin(GLenum mode) {
    Context::State* s = current_state();
    if (!s) return;
    if (s->in_begin) return s->set_error(GL_INVALID_OPERATION);
    if (mode > GL_POLYGON) return s->set_error(GL_INVALID_ENUM);
    s->in_begin = true;
    s->begin_mode = mode;
    s->recorded.clear();
    s->material_snapshots.clear();
    s->material_changed = true;
}

void glEnd() {
    Context::State* s = current_state();
    if (!s) return;
    if (!s->in_begin) return s->set_error(GL_INVALID_OPERATION);
    s->in_begin = false;
    s->end_primitive();
}

void glVertex4f(GLfloat x, GLfloat y, GLfloat z, GLfloat w) {
    Context::State* s = current_state();
    if (!s || !s->in_begin) return;  // outside glBegin/glEnd a vertex has no effect
    if (s->material_changed) {
        s->material_snapshots.push_back({s->material[0], s->material[1]});
        s->material_changed = false;
    }
    s->recorded.push_back({Vec4f{x, y, z, w}, s->normal, s->color, s->texcoord,
                           static_cast<uint32_t>(s->material_snapshots.size() - 1), 0});
}
void glVertex2f(GLfloat x, GLfloat y) { glVertex4f(x, y, 0, 1); }
void glVertex3f(GLfloat x, GLfloat y, GLfloat z) { glVertex4f(x, y, z, 1); }
void glVertex3fv(const GLfloat* v) {
    if (v) glVertex4f(v[0], v[1], v[2], 1);
}

}  // namespace candela::gl
