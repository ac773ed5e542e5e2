// Octree with adaptive subdivision (Glassner, "Space Subdivision for Fast Ray Tracing", IEEE CG&A
// 1984): a cell holding more than kLeafSize primitives splits at its centre into eight, down to
// kMaxDepth, unless splitting stops paying (some child keeps every primitive of its parent).
// Primitives are referenced by every leaf their (slightly grown) bounds overlap. Traversal visits
// the children a ray enters in front-to-back order — child index XOR the ray's octant mask is
// such an order (Revelles et al., "An Efficient Parametric Algorithm for Octree Traversal",
// WSCG 2000) — skipping those that start beyond the best hit so far.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "candela/accel/box.h"
#include "candela/accel/primitives.h"
#include "candela/accel/structures.h"

namespace candela::accel {

namespace {

constexpr uint32_t kLeafSize = 8;
constexpr int kMaxDepth = 16;
constexpr int kStackSize = 8 * kMaxDepth + 8;

struct OctNode {
    uint32_t first_child = ~0u;  // eight consecutive nodes, or ~0 for a leaf
    uint32_t prim_first = 0, prim_count = 0;
};

Bounds3f child_box(const Bounds3f& b, int i) {
    Vec3f c = b.center();
    Bounds3f out;
    for (int a = 0; a < 3; ++a) {
        bool hi = (i >> a) & 1;
        out.lo[a] = hi ? c[a] : b.lo[a];
        out.hi[a] = hi ? b.hi[a] : c[a];
    }
    return out;
}

bool overlaps(const Bounds3f& a, const Bounds3f& b) {
    return a.lo.x <= b.hi.x && a.hi.x >= b.lo.x && a.lo.y <= b.hi.y && a.hi.y >= b.lo.y &&
           a.lo.z <= b.hi.z && a.hi.z >= b.lo.z;
}

class OctreeIntersector final
    : public PrimitiveSetIntersector<OctreeIntersector, Kind::kOctree> {
    friend PrimitiveSetIntersector;

public:
    explicit OctreeIntersector(Geometry&& g) : PrimitiveSetIntersector(std::move(g)) {
        auto start = std::chrono::steady_clock::now();
        const std::vector<uint32_t>& live = prims_.live();
        const uint32_t n = uint32_t(live.size());
        if (n > 0) {
            pb_.resize(prims_.size());
            Bounds3f all;
            for (uint32_t id : live) {
                pb_[id] = prims_.bounds(id);
                all.extend(pb_[id]);
            }
            bounds_ = grown(all, 1e-5f);
            for (uint32_t id : live) pb_[id] = grown(pb_[id], 1e-5f);
            std::vector<uint32_t> ids = live;
            nodes_.emplace_back();
            build(0, bounds_, ids, 0);
            pb_.clear();
            pb_.shrink_to_fit();
        }
        stats_.build_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        stats_.primitives = n;
        stats_.memory_bytes = nodes_.size() * sizeof(OctNode) + prim_ids_.size() * 4;
        for (const OctNode& o : nodes_) (o.first_child == ~0u ? stats_.leaves : stats_.nodes)++;
    }

private:
    void build(uint32_t node, const Bounds3f& box, const std::vector<uint32_t>& ids, int depth) {
        if (ids.size() > kLeafSize && depth < kMaxDepth) {
            std::vector<uint32_t> kid_ids[8];
            bool progress = true;
            for (int c = 0; c < 8; ++c) {
                Bounds3f cb = child_box(box, c);
                for (uint32_t id : ids)
                    if (overlaps(pb_[id], cb)) kid_ids[c].push_back(id);
                if (kid_ids[c].size() == ids.size()) progress = false;
            }
            if (progress) {
                const uint32_t first = uint32_t(nodes_.size());
                nodes_[node].first_child = first;
                nodes_.resize(nodes_.size() + 8);
                for (int c = 0; c < 8; ++c) {
                    build(first + c, child_box(box, c), kid_ids[c], depth + 1);
                    std::vector<uint32_t>().swap(kid_ids[c]);
                }
                return;
            }
        }
        nodes_[node].prim_first = uint32_t(prim_ids_.size());
        nodes_[node].prim_count = uint32_t(ids.size());
        prim_ids_.insert(prim_ids_.end(), ids.begin(), ids.end());
    }

    template <bool kAny>
    bool traverse(const Ray& ray, PrimHit* best, uint32_t* visited_out,
                  uint32_t* tested_out) const {
        if (nodes_.empty()) return false;
        const Vec3f inv = safe_inverse(ray.d);
        float t0, t1;
        if (!ray_box(ray.o, inv, bounds_, ray.t_min, best->t, &t0, &t1)) return false;
        const WatertightRay wr(ray);
        const int octant = (std::signbit(ray.d.x) ? 1 : 0) | (std::signbit(ray.d.y) ? 2 : 0) |
                           (std::signbit(ray.d.z) ? 4 : 0);
        struct Entry {
            uint32_t node;
            float t;
            Bounds3f box;
        };
        Entry stack[kStackSize];
        int sp = 0;
        stack[sp++] = {0, t0, bounds_};
        bool any = false;
        uint32_t visited = 0, tested = 0;
        while (sp > 0) {
            const Entry e = stack[--sp];
            if (e.t > best->t) continue;
            const OctNode& n = nodes_[e.node];
            ++visited;
            if (n.first_child == ~0u) {
                for (uint32_t i = 0; i < n.prim_count; ++i) {
                    ++tested;
                    if (prims_.intersect(prim_ids_[n.prim_first + i], ray, wr, ray.t_min, best)) {
                        any = true;
                        if (kAny) {
                            *visited_out = visited;
                            *tested_out = tested;
                            return true;
                        }
                    }
                }
                continue;
            }
            // Push in reverse front-to-back order so the nearest child pops first.
            for (int k = 7; k >= 0; --k) {
                const int c = k ^ octant;
                const Bounds3f cb = child_box(e.box, c);
                float c0, c1;
                if (!ray_box(ray.o, inv, cb, ray.t_min, best->t, &c0, &c1)) continue;
                const OctNode& child = nodes_[n.first_child + c];
                if (child.first_child == ~0u && child.prim_count == 0) continue;
                stack[sp++] = {n.first_child + uint32_t(c), c0, cb};
            }
        }
        *visited_out = visited;
        *tested_out = tested;
        return any;
    }

    Bounds3f bounds_;
    std::vector<Bounds3f> pb_;  // during the build only
    std::vector<OctNode> nodes_;
    std::vector<uint32_t> prim_ids_;
};

}  // namespace

std::unique_ptr<Intersector> make_octree_intersector(Geometry&& geometry) {
    return std::make_unique<OctreeIntersector>(std::move(geometry));
}

}  // namespace candela::accel
