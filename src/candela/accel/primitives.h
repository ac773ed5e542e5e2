// The flat list of bounded primitives every acceleration structure indexes (internal to accel/).
// One id space, in this order: triangles of every mesh, spheres, quadrics, disks, polygons,
// Bézier pieces (each patch split into flat pieces with tight control points, accel/bezier.cpp).
// Planes are unbounded and tested apart, after the hierarchy. Dispatch on an id is a few range
// comparisons and a switch — the hot case, triangles, is the first test.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "candela/accel/geometry.h"
#include "candela/accel/intersector.h"
#include "candela/accel/ray.h"
#include "candela/accel/shapes.h"

namespace candela::accel {

// What a traversal carries for the best hit so far.
struct PrimHit {
    float t = INFINITY;
    uint32_t prim = ~0u;
    float u = 0, v = 0;  // triangle barycentrics b1, b2; Bézier patch parameters
    // Optional, triangles: where the traversal found the vertices, as a structure of arrays of
    // four lanes (vertex k, axis a at soa[4·(3k + a) + lane]) — the BVH's leaf, still in cache,
    // which finalize then reads instead of the packed triangle list. Same values either way.
    const float* soa = nullptr;
    uint32_t lane = 0;
};

class PrimitiveSet {
public:
    explicit PrimitiveSet(Geometry geometry);

    const Geometry& geometry() const { return geo_; }
    uint32_t size() const { return bezier_end_; }
    // The ids a structure indexes: every primitive but zero-area (or non-finite) triangles, which
    // no ray can hit meaningfully (their normal is undefined). Ascending.
    const std::vector<uint32_t>& live() const { return live_; }
    uint32_t triangle_count() const { return tri_end_; }
    bool is_triangle(uint32_t p) const { return p < tri_end_; }
    // The three world-space vertices of triangle p (p < triangle_count()).
    const Vec3f* triangle(uint32_t p) const { return &tri_verts_[3 * size_t(p)]; }
    Bounds3f bounds(uint32_t p) const;
    bool has_planes() const { return !geo_.planes.empty(); }
    // The id of the first triangle of mesh m.
    uint32_t mesh_first(size_t m) const { return mesh_first_[m]; }
    size_t memory_bytes() const;

    // Tests primitive p over (t_min, best->t); on a hit updates *best and returns true.
    bool intersect(uint32_t p, const Ray& ray, const WatertightRay& wr, float t_min,
                   PrimHit* best) const {
        if (p < tri_end_) {
            const Vec3f* v = triangle(p);
            float t, b1, b2;
            if (!intersect_triangle(wr, v[0], v[1], v[2], t_min, best->t, &t, &b1, &b2))
                return false;
            *best = {t, p, b1, b2};
            return true;
        }
        return intersect_other(p, ray, wr, t_min, best);
    }
    // The planes, over (t_min, best->t).
    bool intersect_planes(const Ray& ray, float t_min, PrimHit* best) const;

    // The full record of a hit found by intersect (best.prim < size() or a plane id).
    void finalize(const Ray& ray, const PrimHit& best, Hit* hit) const;

private:
    bool intersect_other(uint32_t p, const Ray& ray, const WatertightRay& wr, float t_min,
                         PrimHit* best) const;

    Geometry geo_;
    std::vector<Vec3f> tri_verts_;      // 3 per triangle, world space, in id order
    std::vector<uint32_t> mesh_first_;  // first triangle id of each mesh (+ total at the end)
    std::vector<BezierPiece> pieces_;
    std::vector<Vec2f> polygon_2d_;     // polygon_vertices with the drop axis removed
    std::vector<uint8_t> polygon_drop_;
    std::vector<uint32_t> live_;
    uint32_t tri_end_ = 0, sphere_end_ = 0, quadric_end_ = 0, disk_end_ = 0, polygon_end_ = 0,
             bezier_end_ = 0;
};

// What every structure over a PrimitiveSet shares: the Intersector entry points written once in
// terms of the structure's own traversal, `bool Derived::traverse<kAny>(ray, &best, &nodes,
// &tested) const` (kAny: stop at the first hit), with the unbounded planes, which no structure
// stores, tested after it. CRTP, so the traversal is a direct call, not a virtual one.
template <class Derived, Kind kKind>
class PrimitiveSetIntersector : public Intersector {
public:
    bool intersect(const Ray& ray, Hit* hit) const final {
        PrimHit best;
        best.t = ray.t_max;
        uint32_t nodes = 0, tested = 0;
        self().template traverse<false>(ray, &best, &nodes, &tested);
        if (prims_.has_planes()) prims_.intersect_planes(ray, ray.t_min, &best);
        hit->nodes_visited = nodes;
        hit->prims_tested = tested;
        if (best.prim == ~0u) return false;
        prims_.finalize(ray, best, hit);
        return true;
    }

    bool occluded(const Ray& ray, float t_max) const final {
        PrimHit best;
        best.t = t_max;
        uint32_t nodes = 0, tested = 0;
        if (self().template traverse<true>(ray, &best, &nodes, &tested)) return true;
        return prims_.has_planes() && prims_.intersect_planes(ray, ray.t_min, &best);
    }

    Kind kind() const final { return kKind; }
    BuildStats stats() const final { return stats_; }
    const Geometry& geometry() const final { return prims_.geometry(); }

protected:
    explicit PrimitiveSetIntersector(Geometry&& g) : prims_(std::move(g)) {}
    const Derived& self() const { return static_cast<const Derived&>(*this); }

    PrimitiveSet prims_;
    BuildStats stats_;
};

}  // namespace candela::accel
