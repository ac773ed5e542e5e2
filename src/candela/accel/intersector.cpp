#include "candela/accel/intersector.h"

#include <chrono>

#include "candela/accel/primitives.h"
#include "candela/accel/structures.h"
#include "candela/core/error.h"

namespace candela::accel {

Kind parse_kind(const std::string& name) {
    if (name == "bvh") return Kind::kBvh;
    if (name == "grid") return Kind::kGrid;
    if (name == "octree") return Kind::kOctree;
    if (name == "embree") return Kind::kEmbree;
    if (name == "brute") return Kind::kBrute;
    throw Error("unknown acceleration structure \"" + name +
                "\" (available: bvh, grid, octree, embree, brute)");
}

const char* kind_name(Kind kind) {
    switch (kind) {
        case Kind::kBvh: return "bvh";
        case Kind::kGrid: return "grid";
        case Kind::kOctree: return "octree";
        case Kind::kEmbree: return "embree";
        case Kind::kBrute: return "brute";
    }
    return "?";
}

bool embree_available() {
#ifdef CANDELA_HAVE_EMBREE
    return true;
#else
    return false;
#endif
}

std::unique_ptr<Intersector> make_intersector(Kind kind, const Geometry& geometry) {
    return make_intersector(kind, Geometry(geometry));
}

// Below this many primitives a tree only adds traversal to the tests it cannot avoid (Whitted's
// three-primitive scene: 13 % fewer instructions tested directly, the same image).
constexpr size_t kDirectPrimitives = 8;

std::unique_ptr<Intersector> make_intersector(Kind kind, Geometry&& geometry) {
    switch (kind) {
        case Kind::kBvh: {
            const size_t n = geometry.triangle_count() + geometry.spheres.size() +
                             geometry.quadrics.size() + geometry.disks.size() +
                             geometry.planes.size() + geometry.polygons.size() +
                             geometry.patches.size();
            if (n <= kDirectPrimitives) return make_brute_intersector(std::move(geometry));
            return make_bvh_intersector(std::move(geometry));
        }
        case Kind::kGrid: return make_grid_intersector(std::move(geometry));
        case Kind::kOctree: return make_octree_intersector(std::move(geometry));
        case Kind::kEmbree: return make_embree_intersector(std::move(geometry));
        case Kind::kBrute: return make_brute_intersector(std::move(geometry));
    }
    throw Error("unknown acceleration structure");
}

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

#ifndef CANDELA_HAVE_EMBREE
std::unique_ptr<Intersector> make_embree_intersector(Geometry&&) {
    throw Error("built without Embree (install libembree-dev, e.g. with bench/setup-peers.sh, "
                "and reconfigure)");
}
#endif

}  // namespace candela::accel
