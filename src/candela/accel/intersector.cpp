#include "candela/accel/intersector.h"

#include <algorithm>
#include <atomic>
#include <chrono>

#include "candela/accel/small.h"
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
        case Kind::kBvh:
            return "bvh";
        case Kind::kGrid:
            return "grid";
        case Kind::kOctree:
            return "octree";
        case Kind::kEmbree:
            return "embree";
        case Kind::kBrute:
            return "brute";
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

namespace {
std::atomic<int64_t> g_builds{0};
}  // namespace

int64_t build_count() { return g_builds.load(std::memory_order_relaxed); }

namespace {

std::unique_ptr<Intersector> make_structure(Kind kind, Geometry&& geometry) {
    switch (kind) {
        case Kind::kBvh: {
            const size_t n = geometry.triangle_count() + geometry.spheres.size() +
                             geometry.quadrics.size() + geometry.disks.size() +
                             geometry.planes.size() + geometry.polygons.size() +
                             geometry.patches.size();
            if (n <= kDirectPrimitives) return make_direct_intersector(std::move(geometry));
            if (n <= kSmallScenePrimitives && n - geometry.triangle_count() <= kDirectPrimitives &&
                geometry.patches.empty() && small_intersector_available())
                return make_small_intersector(std::move(geometry));
            return make_bvh_intersector(std::move(geometry));
        }
        case Kind::kGrid:
            return make_grid_intersector(std::move(geometry));
        case Kind::kOctree:
            return make_octree_intersector(std::move(geometry));
        case Kind::kEmbree:
            return make_embree_intersector(std::move(geometry));
        case Kind::kBrute:
            return make_brute_intersector(std::move(geometry));
    }
    throw Error("unknown acceleration structure");
}

}  // namespace

std::unique_ptr<Intersector> make_intersector(Kind kind, Geometry&& geometry) {
    g_builds.fetch_add(1, std::memory_order_relaxed);
    std::vector<uint8_t> cull = std::move(geometry.cull_back_faces);
    geometry.cull_back_faces.clear();
    const bool culls = std::find(cull.begin(), cull.end(), uint8_t(1)) != cull.end();
    std::unique_ptr<Intersector> inner = make_structure(kind, std::move(geometry));
    if (!culls) return inner;
    return make_culling_intersector(std::move(inner), std::move(cull));
}

#ifndef CANDELA_HAVE_EMBREE
std::unique_ptr<Intersector> make_embree_intersector(Geometry&&) {
    throw Error(
        "built without Embree (install libembree-dev, e.g. with bench/setup-peers.sh, "
        "and reconfigure)");
}
#endif

}  // namespace candela::accel
