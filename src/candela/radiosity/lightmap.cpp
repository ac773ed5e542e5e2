#include "candela/radiosity/lightmap.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/scene/tessellate.h"
#include "candela/scene/texture_filter.h"

namespace candela::radiosity {

namespace {

constexpr float kChartNormalCos = 0.9f;  // as display.cpp's welding: charts follow creases
constexpr float kNudge = 1e-3f;          // how far a sample moves towards its triangle's centroid

float cross2(Vec2f a, Vec2f b) { return a.x * b.y - a.y * b.x; }
float dot2(Vec2f a, Vec2f b) { return a.x * b.x + a.y * b.y; }

// Barycentric coordinates of the point of triangle (a, b, c) closest to q (2D), and the squared
// distance from q to it (Ericson, Real-Time Collision Detection, §5.1.5).
float closest_on_triangle(Vec2f q, Vec2f a, Vec2f b, Vec2f c, float l[3]) {
    Vec2f ab = b - a, ac = c - a, ap = q - a;
    float d1 = dot2(ab, ap), d2 = dot2(ac, ap);
    auto set = [&](float u, float v, float w) {
        l[0] = u, l[1] = v, l[2] = w;
        Vec2f p = a * u + b * v + c * w - q;
        return dot2(p, p);
    };
    if (d1 <= 0 && d2 <= 0) return set(1, 0, 0);
    Vec2f bp = q - b;
    float d3 = dot2(ab, bp), d4 = dot2(ac, bp);
    if (d3 >= 0 && d4 <= d3) return set(0, 1, 0);
    float vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        float v = d1 / (d1 - d3);
        return set(1 - v, v, 0);
    }
    Vec2f cp = q - c;
    float d5 = dot2(ab, cp), d6 = dot2(ac, cp);
    if (d6 >= 0 && d5 <= d6) return set(0, 0, 1);
    float vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        float w = d2 / (d2 - d6);
        return set(1 - w, 0, w);
    }
    float va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return set(0, 1 - w, w);
    }
    float denom = 1 / (va + vb + vc);
    float v = vb * denom, w = vc * denom;
    return set(1 - v - w, v, w);
}

// Chart bounds in chart coordinates.
void param_bounds(const Chart& c, Vec2f* lo, Vec2f* hi) {
    *lo = {INFINITY, INFINITY};
    *hi = {-INFINITY, -INFINITY};
    for (Vec2f p : c.param) {
        lo->x = std::min(lo->x, p.x), lo->y = std::min(lo->y, p.y);
        hi->x = std::max(hi->x, p.x), hi->y = std::max(hi->y, p.y);
    }
}

struct Rect {
    int w, h;
};

// Shelf packing of rects into width W (tallest first); returns the height used, or -1 when a
// rect is wider than W allows. Positions in xs, ys.
int shelf_pack(const std::vector<Rect>& rects, int W, int g, std::vector<int>* xs,
               std::vector<int>* ys) {
    std::vector<int> order(rects.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return rects[a].h > rects[b].h; });
    xs->assign(rects.size(), 0);
    ys->assign(rects.size(), 0);
    int x = g, y = g, shelf = 0;
    for (int i : order) {
        const Rect& r = rects[i];
        if (r.w + 2 * g > W) return -1;
        if (x + r.w + g > W) {
            y += shelf + g;
            x = g;
            shelf = 0;
        }
        (*xs)[i] = x;
        (*ys)[i] = y;
        x += r.w + g;
        shelf = std::max(shelf, r.h);
    }
    return y + shelf + g;
}

std::vector<Rect> chart_rects(const std::vector<Chart>& charts, float d) {
    std::vector<Rect> rects;
    rects.reserve(charts.size());
    for (const Chart& c : charts) {
        Vec2f lo, hi;
        param_bounds(c, &lo, &hi);
        // +1: texel centres from x + ½ to x + w − ½ span the chart.
        rects.push_back({static_cast<int>(std::ceil((hi.x - lo.x) * d)) + 1,
                         static_cast<int>(std::ceil((hi.y - lo.y) * d)) + 1});
    }
    return rects;
}

uint64_t weld_key(Vec3f p, float q) {
    auto c = [&](float v) { return uint64_t(int64_t(std::llround(v / q))) & ((1u << 21) - 1); };
    return c(p.x) | (c(p.y) << 21) | (c(p.z) << 42);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Charts

std::vector<Chart> make_charts(const scene::Scene& scene) {
    std::vector<Chart> charts;
    Bounds3f bounds = scene.world_bounds();
    float diag = bounds.empty() ? 1.0f : length(bounds.diagonal());
    if (!(diag > 0)) diag = 1;
    const float min_area = 1e-12f * diag * diag;
    for (size_t s = 0; s < scene.shapes.size(); ++s) {
        scene::Mesh m = scene::tessellate(scene, scene.shapes[s]);
        const size_t nv = m.positions.size();
        std::vector<uint32_t> tris;  // valid triangles (first index)
        std::vector<Vec3f> fn;
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
            const uint32_t* id = &m.indices[t];
            if (id[0] >= nv || id[1] >= nv || id[2] >= nv) continue;
            Vec3f c = cross(m.positions[id[1]] - m.positions[id[0]],
                            m.positions[id[2]] - m.positions[id[0]]);
            if (!(0.5f * length(c) > min_area)) continue;
            tris.push_back(uint32_t(t));
            fn.push_back(normalize(c));
        }
        if (tris.empty()) continue;
        auto add_corner = [&](Chart& c, uint32_t v) { c.positions.push_back(m.positions[v]); };

        // The author's light-map UVs: one chart, scaled to world units by √(area / uv area).
        if (m.uvs1.size() == nv) {
            Chart c;
            c.shape = static_cast<int>(s);
            c.from_uvs1 = true;
            double area = 0, uv_area = 0;
            for (size_t k = 0; k < tris.size(); ++k) {
                const uint32_t* id = &m.indices[tris[k]];
                for (int j = 0; j < 3; ++j) add_corner(c, id[j]);
                c.normals.push_back(fn[k]);
                area += 0.5 * length(cross(m.positions[id[1]] - m.positions[id[0]],
                                           m.positions[id[2]] - m.positions[id[0]]));
                uv_area += 0.5 * std::fabs(cross2(m.uvs1[id[1]] - m.uvs1[id[0]],
                                                  m.uvs1[id[2]] - m.uvs1[id[0]]));
            }
            if (uv_area > 0) {
                const float k = static_cast<float>(std::sqrt(area / uv_area));
                for (size_t t = 0; t < tris.size(); ++t)
                    for (int j = 0; j < 3; ++j) c.param.push_back(m.uvs1[m.indices[tris[t] + j]] * k);
                charts.push_back(std::move(c));
                continue;
            }
            // Degenerate UVs: fall through to generated charts.
        }

        // Generated charts: flood fill over shared edges (welded corners) within the angle.
        std::unordered_map<uint64_t, uint32_t> weld;
        std::vector<uint32_t> vid(nv);
        const float q = 1e-6f * diag;
        for (size_t v = 0; v < nv; ++v)
            vid[v] = weld.try_emplace(weld_key(m.positions[v], q), uint32_t(weld.size())).first->second;
        std::unordered_map<uint64_t, std::vector<uint32_t>> edges;
        auto edge_key = [&](uint32_t a, uint32_t b) {
            return (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
        };
        for (size_t k = 0; k < tris.size(); ++k)
            for (int j = 0; j < 3; ++j)
                edges[edge_key(vid[m.indices[tris[k] + j]], vid[m.indices[tris[k] + (j + 1) % 3]])]
                    .push_back(uint32_t(k));
        std::vector<char> done(tris.size(), 0);
        std::vector<uint32_t> stack, members;
        for (size_t seed = 0; seed < tris.size(); ++seed) {
            if (done[seed]) continue;
            const Vec3f n0 = fn[seed];
            members.clear();
            stack.assign(1, uint32_t(seed));
            done[seed] = 1;
            while (!stack.empty()) {
                uint32_t k = stack.back();
                stack.pop_back();
                members.push_back(k);
                for (int j = 0; j < 3; ++j) {
                    auto it = edges.find(edge_key(vid[m.indices[tris[k] + j]],
                                                  vid[m.indices[tris[k] + (j + 1) % 3]]));
                    for (uint32_t o : it->second)
                        if (!done[o] && dot(fn[o], n0) > kChartNormalCos) {
                            done[o] = 1;
                            stack.push_back(o);
                        }
                }
            }
            std::sort(members.begin(), members.end());  // deterministic corner order
            // Axes: of the edge directions of (up to 64 of) its triangles, projected onto the
            // plane ⟂ n0, the one whose bounding rectangle is smallest (the minimal rectangle of
            // a convex polygon has a side along one of its edges; Freeman & Shapira 1975).
            auto corner = [&](uint32_t k, int j) { return m.positions[m.indices[tris[k] + j]]; };
            Vec3f t;
            float best_rect = INFINITY;
            const size_t step = std::max<size_t>(1, members.size() / 64);
            for (size_t mi = 0; mi < members.size(); mi += step)
                for (int j = 0; j < 3; ++j) {
                    Vec3f e = corner(members[mi], (j + 1) % 3) - corner(members[mi], j);
                    Vec3f u = normalize(e - n0 * dot(e, n0));
                    if (!(dot(u, u) > 0.5f)) continue;
                    Vec3f v = cross(n0, u);
                    float lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
                    for (uint32_t k : members)
                        for (int i = 0; i < 3; ++i) {
                            Vec3f p = corner(k, i);
                            float c[2] = {dot(p, u), dot(p, v)};
                            for (int q2 = 0; q2 < 2; ++q2)
                                lo[q2] = std::min(lo[q2], c[q2]), hi[q2] = std::max(hi[q2], c[q2]);
                        }
                    float rect = (hi[0] - lo[0]) * (hi[1] - lo[1]);
                    if (rect < best_rect * (1 - 1e-4f)) best_rect = rect, t = u;
                }
            if (!(dot(t, t) > 0.5f))
                t = normalize(cross(std::fabs(n0.x) < 0.9f ? Vec3f(1, 0, 0) : Vec3f(0, 1, 0), n0));
            Vec3f b = cross(n0, t);
            Chart c;
            c.shape = static_cast<int>(s);
            for (uint32_t k : members) {
                const uint32_t* id = &m.indices[tris[k]];
                for (int j = 0; j < 3; ++j) {
                    Vec3f p = m.positions[id[j]];
                    add_corner(c, id[j]);
                    c.param.push_back({dot(p, t), dot(p, b)});
                }
                c.normals.push_back(fn[k]);
            }
            charts.push_back(std::move(c));
        }
    }
    return charts;
}

// ---------------------------------------------------------------------------------------------
// Packing

void pack_charts(std::vector<Chart>& charts, const LightmapOptions& o, int* width, int* height,
                 float* texels_per_unit) {
    const int g = std::max(o.gutter, 2);
    std::vector<int> xs, ys;
    int W = 0, H = 0;
    float d = o.texels_per_unit;
    if (charts.empty()) {
        *width = *height = std::max(o.size, 1);
        *texels_per_unit = d;
        return;
    }
    if (d > 0) {
        std::vector<Rect> rects = chart_rects(charts, d);
        double area = 0;
        int widest = 0;
        for (const Rect& r : rects) {
            area += double(r.w + g) * (r.h + g);
            widest = std::max(widest, r.w);
        }
        W = std::max(widest + 2 * g, static_cast<int>(std::ceil(std::sqrt(area) * 1.15)) + g);
        W = (W + 3) / 4 * 4;
        if (W > o.max_size)
            throw Error("light map: " + std::to_string(W) + " texels wide at " + std::to_string(d) +
                        " texels per unit exceeds " + std::to_string(o.max_size) +
                        " (lower --texels-per-unit)");
        H = shelf_pack(rects, W, g, &xs, &ys);
        H = (H + 3) / 4 * 4;
        if (H > o.max_size)
            throw Error("light map: " + std::to_string(H) + " texels high exceeds " +
                        std::to_string(o.max_size) + " (lower --texels-per-unit)");
    } else {
        W = H = o.size;
        if (W < 2 * g + 2 || W > o.max_size)
            throw Error("light map size " + std::to_string(W) + " must be in [" +
                        std::to_string(2 * g + 2) + ", " + std::to_string(o.max_size) + "]");
        float widest = 0;
        for (const Chart& c : charts) {
            Vec2f lo, hi;
            param_bounds(c, &lo, &hi);
            widest = std::max({widest, hi.x - lo.x, hi.y - lo.y});
        }
        auto fits = [&](float dd) {
            int h = shelf_pack(chart_rects(charts, dd), W, g, &xs, &ys);
            return h >= 0 && h <= H;
        };
        float lo = 0, hi = widest > 0 ? float(W) / widest : 1.0f;
        if (!fits(lo))
            throw Error("light map: " + std::to_string(charts.size()) + " charts do not fit " +
                        std::to_string(W) + "×" + std::to_string(H) + " texels (raise --lightmap-size)");
        for (int it = 0; it < 40; ++it) {
            float mid = 0.5f * (lo + hi);
            (fits(mid) ? lo : hi) = mid;
        }
        d = lo;
        fits(d);  // leaves xs, ys for d
    }
    std::vector<Rect> rects = chart_rects(charts, d);
    for (size_t i = 0; i < charts.size(); ++i) {
        Chart& c = charts[i];
        c.x = xs[i], c.y = ys[i], c.w = rects[i].w, c.h = rects[i].h;
        Vec2f lo, hi;
        param_bounds(c, &lo, &hi);
        c.uvs.clear();
        for (Vec2f p : c.param)
            c.uvs.push_back({(c.x + 0.5f + (p.x - lo.x) * d) / W, (c.y + 0.5f + (p.y - lo.y) * d) / H});
    }
    *width = W;
    *height = H;
    *texels_per_unit = d;
}

// ---------------------------------------------------------------------------------------------
// Rasterization

Lightmap rasterize_charts(std::vector<Chart> charts, int W, int H, float texels_per_unit,
                          int gutter) {
    Lightmap map;
    map.image = film::Film(W, H);
    const size_t n = size_t(W) * H;
    map.chart.assign(n, -1);
    map.triangle.assign(n, -1);
    map.position.assign(n, Vec3f{});
    map.normal.assign(n, Vec3f{});
    map.texels_per_unit = texels_per_unit;
    map.gutter = gutter;
    std::vector<float> best(n, INFINITY);
    constexpr float kReach2 = 0.5f;  // (√2/2)²: the texel square may touch the triangle
    for (size_t ci = 0; ci < charts.size(); ++ci) {
        const Chart& c = charts[ci];
        for (size_t t = 0; t < c.triangle_count(); ++t) {
            Vec2f a = {c.uvs[3 * t].x * W, c.uvs[3 * t].y * H};
            Vec2f b = {c.uvs[3 * t + 1].x * W, c.uvs[3 * t + 1].y * H};
            Vec2f cc = {c.uvs[3 * t + 2].x * W, c.uvs[3 * t + 2].y * H};
            if (!(std::fabs(cross2(b - a, cc - a)) > 1e-12f)) continue;
            int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, cc.x}) - 1)));
            int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, cc.x}) + 1)));
            int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, cc.y}) - 1)));
            int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, cc.y}) + 1)));
            const Vec3f* P = &c.positions[3 * t];
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    float l[3];
                    float d2 = closest_on_triangle({x + 0.5f, y + 0.5f}, a, b, cc, l);
                    if (d2 > kReach2) continue;
                    const size_t i = size_t(y) * W + x;
                    if (map.chart[i] >= 0 && map.chart[i] != int32_t(ci)) continue;  // gutter
                    if (d2 >= best[i]) continue;
                    best[i] = d2;
                    for (float& v : l) v = v * (1 - kNudge) + kNudge / 3;
                    map.chart[i] = int32_t(ci);
                    map.triangle[i] = int32_t(t);
                    map.position[i] = P[0] * l[0] + P[1] * l[1] + P[2] * l[2];
                    map.normal[i] = c.normals[t];
                }
        }
    }
    map.covered = static_cast<int>(std::count_if(map.chart.begin(), map.chart.end(),
                                                 [](int32_t v) { return v >= 0; }));
    map.owner = map.chart;
    map.charts = std::move(charts);
    return map;
}

void dilate(Lightmap& map, int passes) {
    const int W = map.width(), H = map.height();
    static constexpr int kDx[8] = {-1, 1, 0, 0, -1, 1, -1, 1};
    static constexpr int kDy[8] = {0, 0, -1, 1, -1, -1, 1, 1};
    std::vector<int32_t> prev;
    for (int pass = 0; pass < passes; ++pass) {
        prev = map.owner;
        bool any = false;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const size_t i = size_t(y) * W + x;
                if (prev[i] >= 0) continue;
                for (int k = 0; k < 8; ++k) {
                    int nx = x + kDx[k], ny = y + kDy[k];
                    if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
                    const size_t j = size_t(ny) * W + nx;
                    if (prev[j] < 0) continue;
                    map.owner[i] = prev[j];
                    map.image.rgb[i] = map.image.rgb[j];
                    any = true;
                    break;
                }
            }
        if (!any) break;
    }
}

// ---------------------------------------------------------------------------------------------
// The display field

DisplayField::DisplayField(const DisplayMesh& mesh) : mesh_(mesh) {
    const size_t nt = mesh.indices.size() / 3;
    face_normal_.resize(nt);
    Bounds3f b;
    for (const Vec3f& p : mesh.positions) b.extend(p);
    if (b.empty() || nt == 0) return;
    const float diag = std::max(length(b.diagonal()), 1e-20f);
    // Search radius: surfaces a scene calls planar may bend by a little (the Cornell box's
    // walls are not quite flat), so samples on the input triangles can lie a few mm off the
    // display's element triangles. The closest compatible triangle wins.
    tol_ = 2e-3f * diag;
    std::vector<float> sizes;
    sizes.reserve(nt);
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t* id = &mesh.indices[3 * t];
        Vec3f p0 = mesh.positions[id[0]], p1 = mesh.positions[id[1]], p2 = mesh.positions[id[2]];
        face_normal_[t] = normalize(cross(p1 - p0, p2 - p0));
        sizes.push_back(max_component(max(max(p0, p1), p2) - min(min(p0, p1), p2)));
    }
    std::nth_element(sizes.begin(), sizes.begin() + nt / 2, sizes.end());
    const Vec3f ext = b.diagonal();
    const float cell = std::max({sizes[nt / 2] * 2, max_component(ext) / 256, 1e-20f});
    inv_cell_ = 1 / cell;
    lo_ = b.lo - Vec3f(tol_);
    nx_ = static_cast<int>((ext.x + 2 * tol_) * inv_cell_) + 1;
    ny_ = static_cast<int>((ext.y + 2 * tol_) * inv_cell_) + 1;
    nz_ = static_cast<int>((ext.z + 2 * tol_) * inv_cell_) + 1;
    auto clampi = [](int v, int n) { return std::clamp(v, 0, n - 1); };
    auto cells_of = [&](size_t t, auto&& f) {
        const uint32_t* id = &mesh.indices[3 * t];
        Vec3f p0 = mesh.positions[id[0]], p1 = mesh.positions[id[1]], p2 = mesh.positions[id[2]];
        Vec3f a = (min(min(p0, p1), p2) - Vec3f(tol_) - lo_) * inv_cell_;
        Vec3f c = (max(max(p0, p1), p2) + Vec3f(tol_) - lo_) * inv_cell_;
        for (int z = clampi(int(a.z), nz_); z <= clampi(int(c.z), nz_); ++z)
            for (int y = clampi(int(a.y), ny_); y <= clampi(int(c.y), ny_); ++y)
                for (int x = clampi(int(a.x), nx_); x <= clampi(int(c.x), nx_); ++x)
                    f((size_t(z) * ny_ + y) * nx_ + x);
    };
    cell_start_.assign(size_t(nx_) * ny_ * nz_ + 1, 0);
    for (size_t t = 0; t < nt; ++t) cells_of(t, [&](size_t c) { ++cell_start_[c + 1]; });
    for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    cell_items_.resize(cell_start_.back());
    std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (size_t t = 0; t < nt; ++t) cells_of(t, [&](size_t c) { cell_items_[fill[c]++] = uint32_t(t); });
}

Vec3f DisplayField::at(Vec3f p, Vec3f n, bool* found) const {
    if (found) *found = false;
    if (cell_items_.empty()) return {};
    Vec3f g = (p - lo_) * inv_cell_;
    int x = int(std::floor(g.x)), y = int(std::floor(g.y)), z = int(std::floor(g.z));
    if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) return {};
    const size_t c = (size_t(z) * ny_ + y) * nx_ + x;
    float best_d2 = INFINITY;
    Vec3f best{};
    for (uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const uint32_t t = cell_items_[k];
        const Vec3f fn = face_normal_[t];
        if (!(dot(fn, n) > kChartNormalCos)) continue;
        const uint32_t* id = &mesh_.indices[3 * t];
        Vec3f a = mesh_.positions[id[0]], b = mesh_.positions[id[1]], cc = mesh_.positions[id[2]];
        const float h = dot(p - a, fn);
        if (!(h * h < best_d2)) continue;
        // The closest point of the triangle, in the triangle's own 2D frame.
        Vec3f e1 = normalize(b - a), e2 = cross(fn, e1);
        auto in2 = [&](Vec3f q) { return Vec2f(dot(q - a, e1), dot(q - a, e2)); };
        float l[3];
        const float d2 = h * h + closest_on_triangle(in2(p), {0, 0}, in2(b), in2(cc), l);
        if (!(d2 < best_d2)) continue;
        best_d2 = d2;
        auto r = [&](uint32_t v) { return v < mesh_.radiance.size() ? mesh_.radiance[v] : Vec3f{}; };
        best = r(id[0]) * l[0] + r(id[1]) * l[1] + r(id[2]) * l[2];
    }
    if (found) *found = best_d2 <= tol_ * tol_;
    return best;
}

// ---------------------------------------------------------------------------------------------

Lightmap layout_lightmap(const scene::Scene& scene, const LightmapOptions& options) {
    std::vector<Chart> charts = make_charts(scene);
    int W = 0, H = 0;
    float d = 0;
    pack_charts(charts, options, &W, &H, &d);
    return rasterize_charts(std::move(charts), W, H, d, std::max(options.gutter, 2));
}

Lightmap bake_lightmap(const scene::Scene& scene, const DisplayMesh& display,
                       const LightmapOptions& options) {
    Lightmap map = layout_lightmap(scene, options);
    const int W = map.width(), H = map.height();
    DisplayField field(display);
    std::vector<int> misses(size_t(H), 0);
    parallel_for(H, [&](int64_t y) {
        for (int x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            if (map.chart[i] < 0) continue;
            bool ok = false;
            map.image.rgb[i] = field.at(map.position[i], map.normal[i], &ok);
            if (!ok) ++misses[y];
        }
    });
    map.unmatched = std::accumulate(misses.begin(), misses.end(), 0);
    dilate(map, options.dilate >= 0 ? options.dilate : map.gutter);
    return map;
}

Vec3f sample_bilinear(const film::Film& image, Vec2f uv) {
    if (image.width <= 0 || image.height <= 0) return {};
    // The texel-centre convention and blend of scene/texture_filter.h; clamped at the border
    // rather than repeated, as an atlas of charts wants.
    const scene::TexelSpan sx = scene::texel_span(uv.x * float(image.width));
    const scene::TexelSpan sy = scene::texel_span(uv.y * float(image.height));
    const int x0 = static_cast<int>(sx.lower), y0 = static_cast<int>(sy.lower);
    auto at = [&](int x, int y) {
        return image.at(std::clamp(x, 0, image.width - 1), std::clamp(y, 0, image.height - 1));
    };
    return scene::bilinear_blend(at(x0, y0), at(x0 + 1, y0), at(x0, y0 + 1), at(x0 + 1, y0 + 1),
                                 sx.t, sy.t);
}

}  // namespace candela::radiosity
