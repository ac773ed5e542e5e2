// Uniform grid with 3D-DDA traversal (Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray
// Tracing", Eurographics 1987). Resolution from the primitive count: about λ·N cells shaped like
// the scene's bounds (Cleary & Wyvill 1988; pbrt-v1 GridAccel), λ = 2. Each cell lists the
// primitives whose (slightly grown) bounding boxes overlap it — triangles only where their surface
// does (Akenine-Möller 2001, box.h) — in one flat array indexed by a prefix sum. A hit found in a cell may lie beyond it (primitives span cells): the walk ends only
// once the best hit is no farther than the current cell's exit.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <vector>

#include "candela/accel/box.h"
#include "candela/accel/primitives.h"
#include "candela/accel/structures.h"

namespace candela::accel {

namespace {

constexpr float kCellsPerPrimitive = 2.0f;
constexpr int kMaxResolution = 1024;
constexpr size_t kMaxCells = size_t(1) << 26;

class GridIntersector final : public PrimitiveSetIntersector<GridIntersector, Kind::kGrid> {
    friend PrimitiveSetIntersector;

public:
    explicit GridIntersector(Geometry&& g) : PrimitiveSetIntersector(std::move(g)) {
        auto start = std::chrono::steady_clock::now();
        build();
        stats_.build_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        stats_.primitives = prims_.live().size();
        stats_.memory_bytes = cell_start_.size() * 4 + cell_prims_.size() * 4;
        stats_.leaves = cells_;
    }

private:
    void cell_range(const Bounds3f& b, int lo[3], int hi[3]) const {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::clamp(int(std::floor((b.lo[a] - bounds_.lo[a]) * inv_cell_[a])), 0,
                               res_[a] - 1);
            hi[a] = std::clamp(int(std::floor((b.hi[a] - bounds_.lo[a]) * inv_cell_[a])), 0,
                               res_[a] - 1);
        }
    }

    void build() {
        const std::vector<uint32_t>& live = prims_.live();
        const uint32_t n = uint32_t(live.size());
        if (n == 0) return;
        std::vector<Bounds3f> pb(n);  // by position in `live`
        Bounds3f all;
        for (uint32_t i = 0; i < n; ++i) {
            pb[i] = prims_.bounds(live[i]);
            all.extend(pb[i]);
        }
        bounds_ = grown(all, 1e-5f);
        Vec3f ext = bounds_.diagonal();
        float max_ext = max_component(ext);
        // Cells per unit length so that the cell count is about λ·N (flat scenes: one layer).
        float volume = 1;
        int dims = 0;
        for (int a = 0; a < 3; ++a)
            if (ext[a] > max_ext * 1e-3f) {
                volume *= ext[a];
                ++dims;
            }
        float per_unit = std::pow(kCellsPerPrimitive * float(n) / volume, 1.0f / float(std::max(dims, 1)));
        size_t cells = 1;
        for (int a = 0; a < 3; ++a) {
            res_[a] = std::clamp(int(std::lround(ext[a] * per_unit)), 1, kMaxResolution);
            cells *= size_t(res_[a]);
        }
        while (cells > kMaxCells) {
            cells = 1;
            for (int a = 0; a < 3; ++a) {
                res_[a] = std::max(1, res_[a] / 2);
                cells *= size_t(res_[a]);
            }
        }
        cells_ = cells;
        for (int a = 0; a < 3; ++a) {
            cell_size_[a] = ext[a] / float(res_[a]);
            inv_cell_[a] = cell_size_[a] > 0 ? 1.0f / cell_size_[a] : 0;
        }
        for (uint32_t i = 0; i < n; ++i) {
            Bounds3f b = pb[i];
            for (int a = 0; a < 3; ++a) {
                b.lo[a] -= cell_size_[a] * 1e-4f;
                b.hi[a] += cell_size_[a] * 1e-4f;
            }
            pb[i] = b;
        }
        // Count, prefix-sum, fill (counts with atomics, in parallel).
        std::vector<std::atomic<uint32_t>> count(cells);
        for (auto& c : count) c.store(0, std::memory_order_relaxed);
        tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 1024),
                          [&](const tbb::blocked_range<uint32_t>& r) {
                              for (uint32_t i = r.begin(); i != r.end(); ++i)
                                  for_each_cell(live[i], pb[i], [&](size_t c) {
                                      count[c].fetch_add(1, std::memory_order_relaxed);
                                  });
                          });
        cell_start_.resize(cells + 1);
        uint32_t sum = 0;
        for (size_t c = 0; c < cells; ++c) {
            cell_start_[c] = sum;
            sum += count[c].load(std::memory_order_relaxed);
        }
        cell_start_[cells] = sum;
        cell_prims_.resize(sum);
        // Serial fill keeps each cell's list in id order (deterministic).
        std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
        for (uint32_t i = 0; i < n; ++i)
            for_each_cell(live[i], pb[i], [&](size_t c) { cell_prims_[fill[c]++] = live[i]; });
        for (size_t c = 0; c < cells; ++c)
            if (cell_start_[c + 1] > cell_start_[c]) ++stats_.nodes;
    }

    // Calls f(cell index) for every cell primitive p (grown bounds b) is inserted into: every cell
    // its bounds overlap, and for a triangle spanning several cells only those its surface
    // overlaps (triangle_box_overlap, each cell grown by the same margin as the bounds). Count and
    // fill call it alike, so they agree.
    template <typename F>
    void for_each_cell(uint32_t p, const Bounds3f& b, F f) const {
        int lo[3], hi[3];
        cell_range(b, lo, hi);
        // Spanning several cells along one axis only, a triangle (connected, and covering its
        // bounds' extent on that axis) overlaps every one of them: clip only across two axes.
        const int spans = (lo[0] != hi[0]) + (lo[1] != hi[1]) + (lo[2] != hi[2]);
        const bool clip = spans >= 2 && prims_.is_triangle(p);
        const Vec3f* v = clip ? prims_.triangle(p) : nullptr;
        Vec3f half;
        for (int a = 0; a < 3; ++a) half[a] = cell_size_[a] * (0.5f + 1e-4f);
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x) {
                    if (clip) {
                        const int cell[3] = {x, y, z};
                        Vec3f c, h = half;
                        for (int a = 0; a < 3; ++a) {
                            c[a] = bounds_.lo[a] + (float(cell[a]) + 0.5f) * cell_size_[a];
                            h[a] += std::fabs(c[a]) * 1e-6f + 1e-30f;
                        }
                        if (!triangle_box_overlap(c, h, v[0], v[1], v[2])) continue;
                    }
                    f(index(x, y, z));
                }
    }

    size_t index(int x, int y, int z) const {
        return (size_t(z) * size_t(res_[1]) + size_t(y)) * size_t(res_[0]) + size_t(x);
    }

    template <bool kAny>
    bool traverse(const Ray& ray, PrimHit* best, uint32_t* visited_out, uint32_t* tested_out) const {
        if (cells_ == 0) return false;
        const Vec3f inv = safe_inverse(ray.d);
        float t0, t1;
        if (!ray_box(ray.o, inv, bounds_, ray.t_min, best->t, &t0, &t1)) return false;
        const WatertightRay wr(ray);
        const Vec3f p = ray.at(t0);
        int cell[3], step[3], out[3];
        float t_next[3], t_delta[3];
        for (int a = 0; a < 3; ++a) {
            cell[a] = std::clamp(int(std::floor((p[a] - bounds_.lo[a]) * inv_cell_[a])), 0,
                                 res_[a] - 1);
            if (ray.d[a] > 0) {
                step[a] = 1;
                out[a] = res_[a];
                t_next[a] = (bounds_.lo[a] + float(cell[a] + 1) * cell_size_[a] - ray.o[a]) * inv[a];
                t_delta[a] = cell_size_[a] * inv[a];
            } else if (ray.d[a] < 0) {
                step[a] = -1;
                out[a] = -1;
                t_next[a] = (bounds_.lo[a] + float(cell[a]) * cell_size_[a] - ray.o[a]) * inv[a];
                t_delta[a] = -cell_size_[a] * inv[a];
            } else {
                step[a] = 0;
                out[a] = -2;
                t_next[a] = INFINITY;
                t_delta[a] = INFINITY;
            }
        }
        bool any = false;
        uint32_t visited = 0, tested = 0;
        for (;;) {
            ++visited;
            const size_t c = index(cell[0], cell[1], cell[2]);
            for (uint32_t i = cell_start_[c], e = cell_start_[c + 1]; i < e; ++i) {
                ++tested;
                if (prims_.intersect(cell_prims_[i], ray, wr, ray.t_min, best)) {
                    any = true;
                    if (kAny) {
                        *visited_out = visited;
                        *tested_out = tested;
                        return true;
                    }
                }
            }
            const int a = t_next[0] < t_next[1] ? (t_next[0] < t_next[2] ? 0 : 2)
                                                 : (t_next[1] < t_next[2] ? 1 : 2);
            const float t_exit = t_next[a];
            if (best->t <= t_exit * kRobustFarScale || t_exit > t1) break;
            cell[a] += step[a];
            if (cell[a] == out[a]) break;
            t_next[a] += t_delta[a];
        }
        *visited_out = visited;
        *tested_out = tested;
        return any;
    }

    Bounds3f bounds_;
    int res_[3] = {0, 0, 0};
    Vec3f cell_size_, inv_cell_;
    size_t cells_ = 0;
    std::vector<uint32_t> cell_start_;
    std::vector<uint32_t> cell_prims_;
};

}  // namespace

std::unique_ptr<Intersector> make_grid_intersector(Geometry&& geometry) {
    return std::make_unique<GridIntersector>(std::move(geometry));
}

}  // namespace candela::accel
