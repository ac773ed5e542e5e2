#include "candela/raster/rasterizer.h"

#include <emmintrin.h>  // SSE2 (baseline x86-64): cvtss2si rounds to nearest even, as lrint

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/core/parallel.h"
#include "candela/raster/clip.h"

namespace candela::raster {

namespace {

// A vertex after the divide and viewport transform. x, y: 24.8 fixed-point window coordinates.
struct ScreenVertex {
    int32_t x = 0, y = 0;
    float z = 0;      // window depth
    float inv_w = 0;  // 1 / w_clip, for perspective correction
    uint32_t outcode = 0;
};

// A piece of a clipped triangle: indices into its chunk's clipped vertices.
struct ClippedTri {
    uint32_t v[3];
    uint32_t tri;  // the submitted triangle it came from (its provoking vertex, its face colour)
    bool back;     // facing of the whole clipped polygon
};

// A triangle that survived binning: its entry and the range of tiles its pixels touch.
struct Binned {
    uint32_t entry;  // triangle index, or kClippedBit | index into ctris
    int32_t tx0, ty0, tx1, ty1;
};

constexpr uint32_t kClippedBit = 1u << 31;
constexpr int64_t kTriangleChunk = 16384;  // fixed, so binning never depends on the thread count
constexpr int64_t kVertexChunk = 16384;

// One chunk of submitted triangles after binning: per-tile lists (CSR) in submission order. The
// vectors keep their capacity from draw to draw (DrawScratch).
struct Chunk {
    std::vector<Binned> binned;
    std::vector<uint32_t> offsets;  // tile_count + 1
    std::vector<uint32_t> cursor;   // tile_count, for the fill
    std::vector<uint32_t> entries;  // triangle index, or kClippedBit | index into ctris
    std::vector<Vertex> cverts;
    std::vector<ScreenVertex> csv;
    std::vector<ClippedTri> ctris;
    int64_t culled = 0, clipped = 0;
};

struct PixelRect {
    int x0, y0, x1, y1;  // inclusive
};

struct Context {
    RenderTarget target;
    const RasterState* state;
    int spp;
    int32_t off_min_x, off_max_x, off_min_y, off_max_y;
    int tile_size, tiles_x, tiles_y;
    float width, height;
    GuardBand guard;
};

inline int32_t round_to_int(float x) { return _mm_cvtss_si32(_mm_set_ss(x)); }

inline ScreenVertex to_screen(Vec4f c, float width, float height) {
    ScreenVertex s;
    float iw = 1.0f / c.w;
    // GL 2.1 §2.11.1: x_w = (x_d + 1)·w/2 + o_x, z_w = z_d·(f−n)/2 + (n+f)/2 with [n,f] = [0,1].
    float xw = (c.x * iw + 1.0f) * (0.5f * width);
    float yw = (c.y * iw + 1.0f) * (0.5f * height);
    // Inside the guard band |x_w|·256 < 2^23, so the rounding is exact lrint.
    s.x = round_to_int(xw * kSubpixelOne);
    s.y = round_to_int(yw * kSubpixelOne);
    s.z = (c.z * iw) * 0.5f + 0.5f;
    s.inv_w = iw;
    return s;
}

inline int64_t signed_area2(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
    return int64_t(b.x - a.x) * (c.y - a.y) - int64_t(c.x - a.x) * (b.y - a.y);
}

inline bool is_back(int64_t area2, bool front_ccw) { return (area2 > 0) != front_ccw; }

inline bool is_culled(bool back, CullFace c) {
    return c == CullFace::kFrontAndBack || (c == CullFace::kBack && back) ||
           (c == CullFace::kFront && !back);
}

// The pixels whose samples a triangle may cover, clipped to `clip`; false when there are none.
inline bool pixel_bounds(const Context& ctx, const ScreenVertex& a, const ScreenVertex& b,
                         const ScreenVertex& c, const PixelRect& clip, PixelRect* r) {
    int32_t minx = std::min({a.x, b.x, c.x}), maxx = std::max({a.x, b.x, c.x});
    int32_t miny = std::min({a.y, b.y, c.y}), maxy = std::max({a.y, b.y, c.y});
    // Sample px·256 + off is ≥ minx for px ≥ ⌈(minx − off_max)/256⌉ (>> floors, also below 0).
    r->x0 = std::max(clip.x0, (minx - ctx.off_max_x + kSubpixelOne - 1) >> kSubpixelBits);
    r->x1 = std::min(clip.x1, (maxx - ctx.off_min_x) >> kSubpixelBits);
    r->y0 = std::max(clip.y0, (miny - ctx.off_max_y + kSubpixelOne - 1) >> kSubpixelBits);
    r->y1 = std::min(clip.y1, (maxy - ctx.off_min_y) >> kSubpixelBits);
    return r->x0 <= r->x1 && r->y0 <= r->y1;
}

inline Vec4f mul(Vec4f a, Vec4f b) { return {a.x * b.x, a.y * b.y, a.z * b.z, a.w * b.w}; }

inline Vec4f clamp01(Vec4f c) { return shading::clamp_color(c); }

// Where a flat-shaded triangle takes its colours from ([0] front, [1] back); read only once the
// triangle has a visible sample.
struct FlatSource {
    const Vec4f* front;
    const Vec4f* back;
};

// The interpolants of one triangle, set up when its first sample passes the depth test (most
// triangles of a dense mesh cover no sample at all, and the setup is the dearer half).
template <ShadeModel M>
struct Interpolants {
    Vec4f c0, dc1, dc2;
    Vec3f p0, dp1, dp2, n0, dn1, dn2;
    Vec2f uv0, duv1, duv2;
    // Screen-space derivatives of the perspective-correct texcoord: with D = Σ q_k b_k and
    // N = Σ q_k b_k u_k, u = N/D and ∂u/∂x = (∂N/∂x − u·∂D/∂x)/D (per pixel: b_k steps by ex·256).
    float dDx = 0, dDy = 0, dUx = 0, dUy = 0, dVx = 0, dVy = 0;
    float f0 = 0, df1 = 0, df2 = 0;

    void init(const RasterState& st, const Vertex* v0, const Vertex* v1, const Vertex* v2,
              int face, const FlatSource& flat, const float q[3], const int64_t step_x[3],
              const int64_t step_y[3]) {
        if constexpr (M == ShadeModel::kFlat) {
            c0 = face == 1 ? *flat.back : *flat.front;
        } else if constexpr (M == ShadeModel::kSmooth) {
            c0 = v0->color[face];
            dc1 = v1->color[face] - c0;
            dc2 = v2->color[face] - c0;
        } else {
            p0 = v0->eye_pos;
            dp1 = v1->eye_pos - p0;
            dp2 = v2->eye_pos - p0;
            n0 = v0->eye_normal;
            dn1 = v1->eye_normal - n0;
            dn2 = v2->eye_normal - n0;
        }
        if (st.texture != nullptr) {
            uv0 = v0->uv;
            duv1 = v1->uv - uv0;
            duv2 = v2->uv - uv0;
            const Vertex* vv[3] = {v0, v1, v2};
            for (int k = 0; k < 3; ++k) {
                float gx = static_cast<float>(step_x[k]), gy = static_cast<float>(step_y[k]);
                dDx += gx * q[k];
                dDy += gy * q[k];
                dUx += gx * q[k] * vv[k]->uv.x;
                dUy += gy * q[k] * vv[k]->uv.x;
                dVx += gx * q[k] * vv[k]->uv.y;
                dVy += gy * q[k] * vv[k]->uv.y;
            }
        }
        f0 = v0->fog;
        df1 = v1->fog - f0;
        df2 = v2->fog - f0;
    }
};

// Rasterizes one triangle inside `tile`. back_hint: −1 = decide from the winding here, else the
// facing of the clipped polygon the triangle belongs to. kOne: one sample per pixel (its offset
// folded into the edge functions).
template <ShadeModel M, bool kOne>
void raster_triangle(const Context& ctx, const PixelRect& tile, const Vertex* v0, const Vertex* v1,
                     const Vertex* v2, const ScreenVertex* s0, const ScreenVertex* s1,
                     const ScreenVertex* s2, int back_hint, const FlatSource& flat) {
    const RasterState& st = *ctx.state;
    int64_t area = signed_area2(*s0, *s1, *s2);
    if (area == 0) return;
    bool back = back_hint >= 0 ? back_hint != 0 : is_back(area, st.front_ccw);
    if (back_hint < 0 && is_culled(back, st.cull)) return;
    if (area < 0) {  // rasterize counter-clockwise: the interior is where all edge functions ≥ 0
        std::swap(v1, v2);
        std::swap(s1, s2);
        area = -area;
    }
    PixelRect r;
    if (!pixel_bounds(ctx, *s0, *s1, *s2, tile, &r)) return;

    // Edge k lies opposite vertex k: E_k(p) = (b − a) × (p − a), positive inside, and equal to
    // twice the area of the sub-triangle (p, a, b), i.e. the unnormalized barycentric of vertex k
    // (Pineda 1988). Values are exact integers in 1/65536 pixel² units.
    const ScreenVertex* sv[3] = {s0, s1, s2};
    int64_t ex[3], ey[3], e_row[3], bias[3];
    int64_t ref_x = int64_t(r.x0) << kSubpixelBits, ref_y = int64_t(r.y0) << kSubpixelBits;
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& a = *sv[(k + 1) % 3];
        const ScreenVertex& b = *sv[(k + 2) % 3];
        int64_t dx = int64_t(b.x) - a.x, dy = int64_t(b.y) - a.y;
        ex[k] = -dy;  // ∂E/∂x per subpixel unit
        ey[k] = dx;
        // Top-left rule (y up): a left edge runs downwards (dy < 0) on a counter-clockwise
        // triangle, a top edge is horizontal running towards −x. Only those own their samples.
        bool top_left = dy < 0 || (dy == 0 && dx < 0);
        bias[k] = top_left ? 0 : -1;
        e_row[k] = dx * (ref_y - a.y) - dy * (ref_x - a.x) + bias[k];
    }
    const int spp = kOne ? 1 : ctx.spp;
    const SampleOffset* offs = ctx.target.offsets;
    int64_t so[3][kOne ? 1 : kMaxSamples];
    if constexpr (kOne) {
        for (int k = 0; k < 3; ++k) e_row[k] += ex[k] * offs[0].x + ey[k] * offs[0].y;
    } else {
        for (int k = 0; k < 3; ++k)
            for (int s = 0; s < spp; ++s) so[k][s] = ex[k] * offs[s].x + ey[k] * offs[s].y;
    }
    const int64_t step_x[3] = {ex[0] << kSubpixelBits, ex[1] << kSubpixelBits,
                               ex[2] << kSubpixelBits};
    const int64_t step_y[3] = {ey[0] << kSubpixelBits, ey[1] << kSubpixelBits,
                               ey[2] << kSubpixelBits};

    // Setup of interpolants: depth is affine in window space (GL 2.1 eq. 3.7); attributes are
    // blended with perspective-correct weights l_k = (b_k/w_k) / Σ (b_j/w_j) (eq. 3.6). Both are
    // set up lazily, depth at the first covered sample, the rest at the first visible one.
    bool z_ready = false, attr_ready = false;
    float z0 = 0, dz1 = 0, dz2 = 0;
    const float q[3] = {s0->inv_w, s1->inv_w, s2->inv_w};
    const int face = (back && st.two_sided) ? 1 : 0;
    Interpolants<M> in;

    const bool textured = st.texture != nullptr;
    const bool fogged = st.fog.fog.mode != scene::Fog::Mode::kNone;
    const Vec3f fog_color = st.fog.fog.color;
    const PixelLighting* lit = st.lighting;

    const RenderTarget& tg = ctx.target;
    float* depth = tg.depth;
    Vec4f* rgba = tg.rgba;
    Vec3f* rgb = tg.rgb_top_down;
    const bool depth_test = st.depth_test;
    const bool depth_write = st.depth_test && st.depth_write;
    const Blend blend = st.blend;

    for (int py = r.y0; py <= r.y1; ++py) {
        int64_t e0 = e_row[0], e1 = e_row[1], e2 = e_row[2];
        size_t pixel = (size_t(py) * tg.width + r.x0) * spp;
        Vec3f* rgb_row = rgb ? rgb + size_t(tg.height - 1 - py) * tg.width : nullptr;
        for (int px = r.x0; px <= r.x1;
             ++px, e0 += step_x[0], e1 += step_x[1], e2 += step_x[2], pixel += spp) {
            for (int s = 0; s < spp; ++s) {
                int64_t E0 = e0, E1 = e1, E2 = e2;
                if constexpr (!kOne) {
                    E0 += so[0][s];
                    E1 += so[1][s];
                    E2 += so[2][s];
                }
                if ((E0 | E1 | E2) < 0) continue;
                size_t idx = pixel + s;
                if (!z_ready) {
                    const float inv_area = 1.0f / static_cast<float>(area);
                    z0 = s0->z;
                    dz1 = (s1->z - z0) * inv_area;
                    dz2 = (s2->z - z0) * inv_area;
                    z_ready = true;
                }
                float b0 = static_cast<float>(E0 - bias[0]);
                float b1 = static_cast<float>(E1 - bias[1]);
                float b2 = static_cast<float>(E2 - bias[2]);
                float z = z0 + b1 * dz1 + b2 * dz2;
                if (depth_test && !(z < depth[idx])) continue;  // early z: before any shading
                if (!attr_ready) {
                    in.init(st, v0, v1, v2, face, flat, q, step_x, step_y);
                    attr_ready = true;
                }
                float w0 = b0 * q[0], w1 = b1 * q[1], w2 = b2 * q[2];
                float D = w0 + w1 + w2;
                float invD = 1.0f / D;
                float l1 = w1 * invD, l2 = w2 * invD;
                Vec4f c;
                if constexpr (M == ShadeModel::kFlat) {
                    c = in.c0;
                } else if constexpr (M == ShadeModel::kSmooth) {
                    c = in.c0 + in.dc1 * l1 + in.dc2 * l2;
                } else {
                    Vec3f p = in.p0 + in.dp1 * l1 + in.dp2 * l2;
                    Vec3f n = normalize(in.n0 + in.dn1 * l1 + in.dn2 * l2);
                    if (face == 1) n = -n;
                    c = clamp01(
                        shading::light_point(lit->model, lit->lights, lit->material[face], p, n));
                }
                if (textured) {
                    Vec2f uv = in.uv0 + in.duv1 * l1 + in.duv2 * l2;
                    float dudx = (in.dUx - uv.x * in.dDx) * invD;
                    float dudy = (in.dUy - uv.x * in.dDy) * invD;
                    float dvdx = (in.dVx - uv.y * in.dDx) * invD;
                    float dvdy = (in.dVy - uv.y * in.dDy) * invD;
                    float lod = texture_lod(*st.texture, dudx, dvdx, dudy, dvdy);
                    c = mul(c, sample_texture(*st.texture, uv, lod));
                }
                if (fogged) {
                    float fv = in.f0 + in.df1 * l1 + in.df2 * l2;
                    float f = st.fog.per_vertex ? std::clamp(fv, 0.0f, 1.0f)
                                                : shading::fog_factor(st.fog.fog, fv);
                    // GL 2.1 eq. 3.30: C = f·C_r + (1 − f)·C_f.
                    c.x = f * c.x + (1 - f) * fog_color.x;
                    c.y = f * c.y + (1 - f) * fog_color.y;
                    c.z = f * c.z + (1 - f) * fog_color.z;
                }
                c = clamp01(c);
                if (rgb_row) {
                    Vec3f& d = rgb_row[px];
                    switch (blend) {
                        case Blend::kNone:
                            d = c.xyz();
                            break;
                        case Blend::kAdd:
                            d = d + c.xyz();
                            break;
                        case Blend::kAlpha:
                            d = c.xyz() * c.w + d * (1 - c.w);
                            break;
                    }
                } else {
                    switch (blend) {
                        case Blend::kNone:
                            rgba[idx] = c;
                            break;
                        case Blend::kAdd:
                            rgba[idx] = rgba[idx] + c;
                            break;
                        case Blend::kAlpha:
                            rgba[idx] = c * c.w + rgba[idx] * (1 - c.w);
                            break;
                    }
                }
                if (depth_write) depth[idx] = z;
            }
        }
        for (int k = 0; k < 3; ++k) e_row[k] += step_y[k];
    }
}

template <ShadeModel M, bool kOne>
void raster_tile(const Context& ctx, const DrawCall& draw, const ScreenVertex* sv,
                 const std::vector<Chunk>& chunks, size_t nchunks, int64_t tile) {
    int tx = static_cast<int>(tile % ctx.tiles_x), ty = static_cast<int>(tile / ctx.tiles_x);
    PixelRect rect{tx * ctx.tile_size, ty * ctx.tile_size,
                   std::min(ctx.target.width, (tx + 1) * ctx.tile_size) - 1,
                   std::min(ctx.target.height, (ty + 1) * ctx.tile_size) - 1};
    const Vertex* verts = draw.vertices.data();
    const uint32_t* idx = draw.indices.data();
    const bool face_colors = !draw.face_color[0].empty();
    const bool face_back = !draw.face_color[1].empty();
    for (size_t c = 0; c < nchunks; ++c) {
        const Chunk& ch = chunks[c];
        const uint32_t* entries = ch.entries.data();
        for (uint32_t e = ch.offsets[tile], e_end = ch.offsets[tile + 1]; e < e_end; ++e) {
            uint32_t entry = entries[e];
            const Vertex *a, *b, *cc;
            const ScreenVertex *sa, *sb, *sc;
            int back_hint = -1;
            uint32_t tri;
            if (entry & kClippedBit) {
                const ClippedTri& ct = ch.ctris[entry & ~kClippedBit];
                a = &ch.cverts[ct.v[0]];
                b = &ch.cverts[ct.v[1]];
                cc = &ch.cverts[ct.v[2]];
                sa = &ch.csv[ct.v[0]];
                sb = &ch.csv[ct.v[1]];
                sc = &ch.csv[ct.v[2]];
                back_hint = ct.back ? 1 : 0;
                tri = ct.tri;
            } else {
                tri = entry;
                const uint32_t* t = idx + size_t(tri) * 3;
                a = verts + t[0];
                b = verts + t[1];
                cc = verts + t[2];
                sa = sv + t[0];
                sb = sv + t[1];
                sc = sv + t[2];
            }
            FlatSource flat{nullptr, nullptr};
            if constexpr (M == ShadeModel::kFlat) {
                if (face_colors) {
                    flat.front = &draw.face_color[0][tri];
                    flat.back = face_back ? &draw.face_color[1][tri] : flat.front;
                } else {
                    // GL_LAST_VERTEX_CONVENTION: the last vertex of the submitted triangle.
                    const Vertex& pv = verts[idx[size_t(tri) * 3 + 2]];
                    flat.front = &pv.color[0];
                    flat.back = &pv.color[1];
                }
            }
            raster_triangle<M, kOne>(ctx, rect, a, b, cc, sa, sb, sc, back_hint, flat);
        }
    }
}

void bin_chunk(const Context& ctx, const DrawCall& draw, const ScreenVertex* sv,
               int64_t chunk_index, Chunk& ch) {
    const RasterState& st = *ctx.state;
    const int64_t tri_count = static_cast<int64_t>(draw.indices.size() / 3);
    const int64_t begin = chunk_index * kTriangleChunk;
    const int64_t end = std::min(tri_count, begin + kTriangleChunk);
    const size_t nverts = draw.vertices.size();
    const PixelRect viewport{0, 0, ctx.target.width - 1, ctx.target.height - 1};
    const int ts = ctx.tile_size;
    ch.binned.clear();
    ch.cverts.clear();
    ch.csv.clear();
    ch.ctris.clear();
    ch.culled = ch.clipped = 0;
    auto add = [&](const PixelRect& r, uint32_t entry) {
        ch.binned.push_back({entry, r.x0 / ts, r.y0 / ts, r.x1 / ts, r.y1 / ts});
    };
    for (int64_t t = begin; t < end; ++t) {
        const uint32_t* tri = draw.indices.data() + t * 3;
        if (tri[0] >= nverts || tri[1] >= nverts || tri[2] >= nverts) continue;
        const ScreenVertex &a = sv[tri[0]], &b = sv[tri[1]], &c = sv[tri[2]];
        if (a.outcode & b.outcode & c.outcode) continue;  // wholly outside one plane
        uint32_t planes = a.outcode | b.outcode | c.outcode;
        if (planes == 0) {
            int64_t area = signed_area2(a, b, c);
            if (area == 0) continue;
            if (is_culled(is_back(area, st.front_ccw), st.cull)) {
                ++ch.culled;
                continue;
            }
            PixelRect r;
            if (pixel_bounds(ctx, a, b, c, viewport, &r)) add(r, static_cast<uint32_t>(t));
            continue;
        }
        ++ch.clipped;
        Vertex in[3] = {draw.vertices[tri[0]], draw.vertices[tri[1]], draw.vertices[tri[2]]};
        Vertex poly[kMaxClipVertices];
        int n = clip_polygon(in, 3, planes, ctx.guard, poly);
        if (n < 3) continue;
        ScreenVertex ps[kMaxClipVertices];
        bool ok = true;
        for (int k = 0; k < n; ++k) {
            if (!(poly[k].clip.w > 0)) ok = false;
            ps[k] = to_screen(poly[k].clip, ctx.width, ctx.height);
        }
        if (!ok) continue;
        // The facing of the whole polygon (the sum of its fan's signed areas), so that slivers
        // snapped to the other winding cannot flip a piece of it.
        int64_t area = 0;
        for (int k = 1; k + 1 < n; ++k) area += signed_area2(ps[0], ps[k], ps[k + 1]);
        if (area == 0) continue;
        bool back = is_back(area, st.front_ccw);
        if (is_culled(back, st.cull)) {
            ++ch.culled;
            continue;
        }
        uint32_t base = static_cast<uint32_t>(ch.cverts.size());
        ch.cverts.insert(ch.cverts.end(), poly, poly + n);
        ch.csv.insert(ch.csv.end(), ps, ps + n);
        for (int k = 1; k + 1 < n; ++k) {
            PixelRect r;
            if (!pixel_bounds(ctx, ps[0], ps[k], ps[k + 1], viewport, &r)) continue;
            uint32_t id = static_cast<uint32_t>(ch.ctris.size());
            ch.ctris.push_back({{base, base + uint32_t(k), base + uint32_t(k) + 1},
                                static_cast<uint32_t>(t),
                                back});
            add(r, kClippedBit | id);
        }
    }
    // Count, then fill: a counting sort by tile, stable, so each tile keeps the submission order.
    const size_t tiles = size_t(ctx.tiles_x) * ctx.tiles_y;
    const int tiles_x = ctx.tiles_x;
    ch.offsets.assign(tiles + 1, 0);
    uint32_t* count = ch.offsets.data() + 1;
    for (const Binned& b : ch.binned)
        for (int ty = b.ty0; ty <= b.ty1; ++ty)
            for (int tx = b.tx0; tx <= b.tx1; ++tx) ++count[ty * tiles_x + tx];
    for (size_t i = 0; i < tiles; ++i) ch.offsets[i + 1] += ch.offsets[i];
    ch.entries.resize(ch.offsets[tiles]);
    ch.cursor.assign(ch.offsets.begin(), ch.offsets.end() - 1);
    uint32_t* cursor = ch.cursor.data();
    uint32_t* out = ch.entries.data();
    for (const Binned& b : ch.binned)
        for (int ty = b.ty0; ty <= b.ty1; ++ty)
            for (int tx = b.tx0; tx <= b.tx1; ++tx) out[cursor[ty * tiles_x + tx]++] = b.entry;
}

}  // namespace

struct DrawScratch::Impl {
    LargeVector<ScreenVertex> sv;
    std::vector<Chunk> chunks;  // grows to the largest draw's chunk count, never shrinks
};

DrawScratch::DrawScratch() : impl_(std::make_unique<Impl>()) {}
DrawScratch::~DrawScratch() = default;

RenderTarget render_target(Framebuffer& fb) {
    RenderTarget t;
    t.width = fb.width;
    t.height = fb.height;
    t.spp = fb.spp;
    t.offsets = fb.offsets.data();
    t.depth = fb.depth.data();
    t.rgba = fb.color.data();
    return t;
}

int64_t tile_count(int width, int height, const RasterState& state) {
    int ts = std::max(8, state.tile_size);
    return int64_t((width + ts - 1) / ts) * ((height + ts - 1) / ts);
}

int64_t tile_count(const Framebuffer& fb, const RasterState& state) {
    return tile_count(fb.width, fb.height, state);
}

DrawStats draw_triangles(Framebuffer& fb, const DrawCall& draw, const RasterState& state,
                         Progress* progress) {
    DrawScratch scratch;
    return draw_triangles(render_target(fb), draw, state, scratch, progress);
}

DrawStats draw_triangles(const RenderTarget& target, const DrawCall& draw,
                         const RasterState& state, DrawScratch& scratch, Progress* progress) {
    DrawStats stats;
    stats.triangles = static_cast<int64_t>(draw.indices.size() / 3);
    if (target.width <= 0 || target.height <= 0 || stats.triangles == 0) return stats;
    if (state.shade_model == ShadeModel::kPerPixel && state.lighting == nullptr) return stats;
    if (target.depth == nullptr || target.offsets == nullptr || target.spp < 1 ||
        target.spp > kMaxSamples)
        return stats;
    if ((target.rgba == nullptr) == (target.rgb_top_down == nullptr)) return stats;
    if (target.rgb_top_down != nullptr && target.spp != 1) return stats;

    Context ctx;
    ctx.target = target;
    ctx.state = &state;
    ctx.spp = target.spp;
    ctx.off_min_x = ctx.off_min_y = kSubpixelOne;
    ctx.off_max_x = ctx.off_max_y = 0;
    for (int s = 0; s < target.spp; ++s) {
        const SampleOffset& o = target.offsets[s];
        ctx.off_min_x = std::min(ctx.off_min_x, o.x);
        ctx.off_max_x = std::max(ctx.off_max_x, o.x);
        ctx.off_min_y = std::min(ctx.off_min_y, o.y);
        ctx.off_max_y = std::max(ctx.off_max_y, o.y);
    }
    ctx.tile_size = std::max(8, state.tile_size);
    ctx.tiles_x = (target.width + ctx.tile_size - 1) / ctx.tile_size;
    ctx.tiles_y = (target.height + ctx.tile_size - 1) / ctx.tile_size;
    ctx.width = static_cast<float>(target.width);
    ctx.height = static_cast<float>(target.height);
    ctx.guard = guard_band_for(target.width, target.height);

    // Vertex stage: outcodes and window coordinates, once per vertex (shared by indexed triangles).
    DrawScratch::Impl& mem = scratch.impl();
    const int64_t nverts = static_cast<int64_t>(draw.vertices.size());
    if (mem.sv.size() < draw.vertices.size()) mem.sv.resize(draw.vertices.size());
    ScreenVertex* sv = mem.sv.data();
    parallel_for((nverts + kVertexChunk - 1) / kVertexChunk, [&](int64_t c) {
        int64_t end = std::min(nverts, (c + 1) * kVertexChunk);
        for (int64_t i = c * kVertexChunk; i < end; ++i) {
            Vec4f p = draw.vertices[i].clip;
            uint32_t oc = outcode(p, ctx.guard);
            ScreenVertex s;
            if (oc == 0) s = to_screen(p, ctx.width, ctx.height);
            s.outcode = oc;
            sv[i] = s;
        }
    });

    // Binning: fixed chunks of triangles, each producing per-tile lists in submission order.
    const int64_t nchunks = (stats.triangles + kTriangleChunk - 1) / kTriangleChunk;
    if (mem.chunks.size() < size_t(nchunks)) mem.chunks.resize(nchunks);
    std::vector<Chunk>& chunks = mem.chunks;
    parallel_for(nchunks, [&](int64_t c) { bin_chunk(ctx, draw, sv, c, chunks[c]); });
    for (int64_t c = 0; c < nchunks; ++c) {
        stats.culled += chunks[c].culled;
        stats.clipped += chunks[c].clipped;
    }

    // Tiles: one task each; a tile's triangles in submission order, so no locks and the same
    // image for any thread count.
    const int64_t tiles = int64_t(ctx.tiles_x) * ctx.tiles_y;
    const bool one = target.spp == 1;
    parallel_for(tiles, [&](int64_t tile) {
        if (cancelled()) return;
        switch (state.shade_model) {
            case ShadeModel::kFlat:
                if (one)
                    raster_tile<ShadeModel::kFlat, true>(ctx, draw, sv, chunks, nchunks, tile);
                else
                    raster_tile<ShadeModel::kFlat, false>(ctx, draw, sv, chunks, nchunks, tile);
                break;
            case ShadeModel::kSmooth:
                if (one)
                    raster_tile<ShadeModel::kSmooth, true>(ctx, draw, sv, chunks, nchunks, tile);
                else
                    raster_tile<ShadeModel::kSmooth, false>(ctx, draw, sv, chunks, nchunks, tile);
                break;
            case ShadeModel::kPerPixel:
                if (one)
                    raster_tile<ShadeModel::kPerPixel, true>(ctx, draw, sv, chunks, nchunks, tile);
                else
                    raster_tile<ShadeModel::kPerPixel, false>(ctx, draw, sv, chunks, nchunks,
                                                              tile);
                break;
        }
        if (progress) progress->advance();
    });
    return stats;
}

}  // namespace candela::raster
