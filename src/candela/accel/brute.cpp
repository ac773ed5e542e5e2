// The brute-force intersector: every primitive against every ray — the reference the tests
// compare every structure with (make_brute_intersector, accel/structures.h).
#include "candela/accel/primitives.h"
#include "candela/accel/structures.h"

namespace candela::accel {

namespace {

// Every primitive, every ray: the reference the tests compare the structures with.
class BruteIntersector final : public Intersector {
public:
    explicit BruteIntersector(Geometry&& g) : prims_(std::move(g)) {
        stats_.primitives = prims_.live().size();
        stats_.memory_bytes = prims_.memory_bytes();
    }

    bool intersect(const Ray& ray, Hit* hit) const override {
        WatertightRay wr(ray);
        PrimHit best;
        best.t = ray.t_max;
        for (uint32_t p : prims_.live()) prims_.intersect(p, ray, wr, ray.t_min, &best);
        prims_.intersect_planes(ray, ray.t_min, &best);
        hit->nodes_visited = 0;
        hit->prims_tested = uint32_t(prims_.live().size());
        if (best.prim == ~0u) return false;
        prims_.finalize(ray, best, hit);
        return true;
    }

    bool occluded(const Ray& ray, float t_max) const override {
        WatertightRay wr(ray);
        PrimHit best;
        best.t = t_max;
        for (uint32_t p : prims_.live())
            if (prims_.intersect(p, ray, wr, ray.t_min, &best)) return true;
        return prims_.intersect_planes(ray, ray.t_min, &best);
    }

    Kind kind() const override { return Kind::kBrute; }
    BuildStats stats() const override { return stats_; }
    const Geometry& geometry() const override { return prims_.geometry(); }

private:
    PrimitiveSet prims_;
    BuildStats stats_;
};

}  // namespace

std::unique_ptr<Intersector> make_brute_intersector(Geometry&& geometry) {
    return std::make_unique<BruteIntersector>(std::move(geometry));
}

}  // namespace candela::accel
