#include "candela/radiosity/display.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "candela/core/parallel.h"
#include "candela/raster/framebuffer.h"
#include "candela/raster/rasterizer.h"

namespace candela::radiosity {

namespace {

constexpr float kWeldNormalCos = 0.9f;

// A hash grid of points: cell → ids.
class PointGrid {
public:
    explicit PointGrid(float cell) : inv_(1.0f / cell) {}
    static uint64_t key(int64_t x, int64_t y, int64_t z) {
        constexpr uint64_t m = (1u << 21) - 1;
        return (uint64_t(x) & m) | ((uint64_t(y) & m) << 21) | ((uint64_t(z) & m) << 42);
    }
    int64_t coord(float v) const { return static_cast<int64_t>(std::floor(v * inv_)); }
    void insert(Vec3f p, uint32_t id) { cells_[key(coord(p.x), coord(p.y), coord(p.z))].push_back(id); }
    // Calls f(id) for every id in the cells overlapping [lo, hi].
    template <class F>
    void query(Vec3f lo, Vec3f hi, F&& f) const {
        for (int64_t z = coord(lo.z); z <= coord(hi.z); ++z)
            for (int64_t y = coord(lo.y); y <= coord(hi.y); ++y)
                for (int64_t x = coord(lo.x); x <= coord(hi.x); ++x) {
                    auto it = cells_.find(key(x, y, z));
                    if (it == cells_.end()) continue;
                    for (uint32_t id : it->second) f(id);
                }
    }

private:
    float inv_;
    std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

}  // namespace

DisplayMesh make_display_mesh(std::span<const Element> elements, std::span<const Vec3f> radiance,
                              float scale) {
    DisplayMesh out;
    const float eps = 1e-5f * scale;
    std::vector<Vec3f> normals;
    std::vector<Vec3f> sum;
    std::vector<float> weight;
    std::vector<uint32_t> corner(elements.size() * 4);
    PointGrid weld(eps * 4);
    for (size_t e = 0; e < elements.size(); ++e) {
        const Element& el = elements[e];
        for (int k = 0; k < el.poly.n; ++k) {
            Vec3f p = el.poly.p[k];
            uint32_t found = UINT32_MAX;
            weld.query(p - Vec3f(eps), p + Vec3f(eps), [&](uint32_t id) {
                if (found == UINT32_MAX && length(out.positions[id] - p) <= eps &&
                    dot(normals[id], el.normal) > kWeldNormalCos)
                    found = id;
            });
            if (found == UINT32_MAX) {
                found = static_cast<uint32_t>(out.positions.size());
                out.positions.push_back(p);
                normals.push_back(el.normal);
                sum.push_back({});
                weight.push_back(0);
                weld.insert(p, found);
            }
            corner[e * 4 + k] = found;
            // Nodal averaging, area-weighted; a buried element (buried.h) counts only at
            // vertices no visible element shares, so that its darkness does not leak out.
            const float w = el.buried ? el.area * 1e-6f : el.area;
            sum[found] += (e < radiance.size() ? radiance[e] : Vec3f{}) * w;
            weight[found] += w;
        }
    }
    out.radiance.resize(out.positions.size());
    for (size_t v = 0; v < out.positions.size(); ++v)
        out.radiance[v] = weight[v] > 0 ? sum[v] / weight[v] : Vec3f{};

    // T-vertices: welded vertices lying inside an element's edge.
    std::vector<float> sizes;
    sizes.reserve(elements.size());
    for (const Element& el : elements) sizes.push_back(std::sqrt(el.area));
    float cell = scale / 64;
    if (!sizes.empty()) {
        std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
        cell = std::max(sizes[sizes.size() / 2], eps * 16);
    }
    PointGrid grid(cell);
    for (size_t v = 0; v < out.positions.size(); ++v) grid.insert(out.positions[v], uint32_t(v));
    std::vector<std::pair<float, uint32_t>> on_edge;
    for (size_t e = 0; e < elements.size(); ++e) {
        const Element& el = elements[e];
        const uint32_t* c = &corner[e * 4];
        std::vector<uint32_t> poly;
        int at[4] = {0, 0, 0, 0};                      // where corner k sits in poly
        bool split[4] = {false, false, false, false};  // edge k (corner k → k+1) has T-vertices
        for (int k = 0; k < el.poly.n; ++k) {
            at[k] = static_cast<int>(poly.size());
            poly.push_back(c[k]);
            Vec3f a = out.positions[c[k]], d = out.positions[c[(k + 1) % el.poly.n]] - a;
            float len2 = dot(d, d);
            if (!(len2 > 0)) continue;
            on_edge.clear();
            Vec3f lo = min(a, a + d) - Vec3f(eps), hi = max(a, a + d) + Vec3f(eps);
            grid.query(lo, hi, [&](uint32_t id) {
                if (id == c[k] || id == c[(k + 1) % el.poly.n]) return;
                if (dot(normals[id], el.normal) <= kWeldNormalCos) return;
                Vec3f q = out.positions[id] - a;
                float t = dot(q, d) / len2;
                if (t <= 1e-4f || t >= 1 - 1e-4f) return;
                if (length(q - d * t) > eps * 2) return;
                on_edge.emplace_back(t, id);
            });
            std::sort(on_edge.begin(), on_edge.end());
            for (const auto& [t, id] : on_edge) poly.push_back(id);
            split[k] = !on_edge.empty();
            out.t_vertices += static_cast<int>(on_edge.size());
        }
        // Fan from a corner neither of whose edges carries a T-vertex (convex polygon; the
        // triangles along the apex's own edges are degenerate, so T-vertices there would be
        // skipped and leave a crack). Where every corner touches such an edge — a quad with
        // smaller neighbours on opposite sides — fan from an added centre vertex instead, whose
        // radiance is the mean of the corners' (the bilinear value at the centre of a quad).
        const int n = el.poly.n;
        int apex = -1;
        for (int k = 0; k < n && apex < 0; ++k)
            if (!split[k] && !split[(k + n - 1) % n]) apex = k;
        const size_t m = poly.size();
        if (apex >= 0) {
            const size_t a = static_cast<size_t>(at[apex]);
            for (size_t k = 1; k + 1 < m; ++k) {
                const uint32_t v0 = poly[a], v1 = poly[(a + k) % m], v2 = poly[(a + k + 1) % m];
                Vec3f p0 = out.positions[v0], p1 = out.positions[v1], p2 = out.positions[v2];
                if (length(cross(p1 - p0, p2 - p0)) <= eps * eps) continue;
                out.indices.insert(out.indices.end(), {v0, v1, v2});
            }
        } else {
            const uint32_t centre = static_cast<uint32_t>(out.positions.size());
            Vec3f mean;
            for (int k = 0; k < n; ++k) mean += out.radiance[c[k]];
            out.positions.push_back(centroid(el.poly));
            out.radiance.push_back(mean / static_cast<float>(n));
            normals.push_back(el.normal);
            for (size_t k = 0; k < m; ++k) {
                const uint32_t v1 = poly[k], v2 = poly[(k + 1) % m];
                Vec3f p0 = out.positions[centre], p1 = out.positions[v1], p2 = out.positions[v2];
                if (length(cross(p1 - p0, p2 - p0)) <= eps * eps) continue;
                out.indices.insert(out.indices.end(), {centre, v1, v2});
            }
        }
    }
    return out;
}

namespace {

struct Drawn {
    raster::Framebuffer fb;
    float scale = 1;
    Mat4 clip_from_world;
};

Drawn draw_display(const DisplayMesh& mesh, const scene::Camera& camera, Vec3f background,
                   int width, int height, int spp) {
    width = std::max(width, 1);
    height = std::max(height, 1);
    // The rasterizer clamps colours to [0,1]: scale the HDR radiance into range and back.
    float top = max_component(background);
    for (const Vec3f& r : mesh.radiance) top = std::max(top, max_component(r));
    const float scale = top > 0 && std::isfinite(top) ? top : 1.0f;
    Drawn d{raster::Framebuffer(width, height, spp, Vec4f(background / scale, 1.0f)), scale, {}};
    const Mat4 eye_from_world = camera.eye_from_world();
    const Mat4 clip_from_eye = camera.clip_from_eye(float(width) / float(height));
    const Mat4 clip_from_world = clip_from_eye * eye_from_world;
    d.clip_from_world = clip_from_world;
    std::vector<raster::Vertex> verts(mesh.positions.size());
    parallel_for(static_cast<int64_t>(verts.size() + 4095) / 4096, [&](int64_t c) {
        for (size_t i = c * 4096; i < std::min(verts.size(), size_t(c + 1) * 4096); ++i) {
            raster::Vertex& v = verts[i];
            v.clip = clip_from_world * Vec4f(mesh.positions[i], 1.0f);
            v.eye_pos = (eye_from_world * Vec4f(mesh.positions[i], 1.0f)).xyz();
            Vec3f c = i < mesh.radiance.size() ? mesh.radiance[i] / scale : Vec3f{};
            v.color[0] = v.color[1] = Vec4f(c, 1.0f);
        }
    });
    raster::DrawCall draw;
    draw.vertices = verts;
    draw.indices = mesh.indices;
    raster::RasterState state;
    state.shade_model = raster::ShadeModel::kSmooth;
    state.cull = raster::CullFace::kNone;
    raster::draw_triangles(d.fb, draw, state);
    return d;
}

}  // namespace

film::Film render_display(const DisplayMesh& mesh, const scene::Scene& scene, int width, int height,
                          int spp) {
    return render_display(mesh, scene.camera, scene.background, width, height, spp);
}

film::Film render_display(const DisplayMesh& mesh, const scene::Camera& camera, Vec3f background,
                          int width, int height, int spp) {
    Drawn d = draw_display(mesh, camera, background, width, height, spp);
    film::Film film = raster::resolve(d.fb);
    for (Vec3f& c : film.rgb) c *= d.scale;
    return film;
}

film::Film render_display_wireframe(const DisplayMesh& mesh, std::span<const Element> elements,
                                    const scene::Camera& camera, Vec3f background, int width,
                                    int height, int spp, Vec3f line) {
    Drawn d = draw_display(mesh, camera, background, width, height, spp);
    film::Film shaded = raster::resolve(d.fb);
    for (Vec3f& c : shaded.rgb) c *= d.scale;
    const int W = d.fb.width, H = d.fb.height;
    // Nearest window depth per pixel over its samples (GL window coordinates, y up).
    std::vector<float> depth(size_t(W) * H, 1.0f);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int s = 0; s < d.fb.spp; ++s)
                depth[size_t(y) * W + x] = std::min(depth[size_t(y) * W + x], d.fb.depth[d.fb.index(x, y, s)]);
    film::Film wire = shaded;
    auto project = [&](Vec3f p, Vec3f* win) {
        Vec4f c = d.clip_from_world * Vec4f(p, 1.0f);
        if (!(c.w > 1e-6f)) return false;
        *win = {(c.x / c.w * 0.5f + 0.5f) * W, (c.y / c.w * 0.5f + 0.5f) * H, c.z / c.w * 0.5f + 0.5f};
        return true;
    };
    for (const Element& el : elements)
        for (int k = 0; k < el.poly.n; ++k) {
            Vec3f a, b;
            if (!project(el.poly.p[k], &a) || !project(el.poly.p[(k + 1) % el.poly.n], &b)) continue;
            const float len = std::max(std::fabs(b.x - a.x), std::fabs(b.y - a.y));
            if (!(len < 4.0f * (W + H))) continue;  // off-screen far away, or NaN
            const int n = static_cast<int>(std::ceil(len)) + 1;
            for (int i = 0; i <= n; ++i) {
                // Interpolating window depth linearly is exact along a projected line.
                const float t = float(i) / n;
                const float x = a.x + (b.x - a.x) * t, y = a.y + (b.y - a.y) * t;
                const float z = a.z + (b.z - a.z) * t;
                const int px = static_cast<int>(std::floor(x)), py = static_cast<int>(std::floor(y));
                if (px < 0 || py < 0 || px >= W || py >= H) continue;
                // Bias by the surface's own depth slope (the farthest of the pixel and its four
                // neighbours), so that edges lying on a surface seen at a grazing angle are not
                // hidden by it; an occluder in front still hides them.
                float zb = depth[size_t(py) * W + px];
                if (px > 0) zb = std::max(zb, depth[size_t(py) * W + px - 1]);
                if (px + 1 < W) zb = std::max(zb, depth[size_t(py) * W + px + 1]);
                if (py > 0) zb = std::max(zb, depth[size_t(py - 1) * W + px]);
                if (py + 1 < H) zb = std::max(zb, depth[size_t(py + 1) * W + px]);
                if (z > zb + 1e-5f) continue;
                wire.at(px, H - 1 - py) = line;
            }
        }
    film::Film out(2 * W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            out.at(x, y) = shaded.at(x, y);
            out.at(W + x, y) = wire.at(x, y);
        }
    return out;
}

}  // namespace candela::radiosity
