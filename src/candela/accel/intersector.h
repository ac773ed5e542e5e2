// The one interface every acceleration structure implements: nearest hit and any hit (shadow
// rays) against a Geometry. It is virtual per structure — a renderer picks the structure once
// (`--accel bvh|grid|octree|embree|brute`) and calls it per ray; inside, traversal and
// primitive tests are plain code with no virtual call and no allocation per ray or primitive.
// Thread-safe: any number of threads may trace rays at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "candela/accel/geometry.h"
#include "candela/accel/ray.h"

namespace candela::accel {

enum class Kind { kBvh, kGrid, kOctree, kEmbree, kBrute };

// How many acceleration structures make_intersector has built in this process (all threads):
// render sessions are checked against it, a prepared scene's later frames building none.
int64_t build_count();

// "bvh", "grid", "octree", "embree", "brute"; parse_kind throws candela::Error naming them.
Kind parse_kind(const std::string& name);
const char* kind_name(Kind kind);
// Whether this build has the Embree backend (Embree 3 found at configure time).
bool embree_available();

struct BuildStats {
    double build_ms = 0;        // wall time of the build, this structure only
    size_t memory_bytes = 0;    // nodes, cells and the structure's own primitive copies
    size_t nodes = 0;           // inner nodes / non-empty cells
    size_t leaves = 0;
    size_t primitives = 0;      // bounded primitives indexed (Bézier patches count per piece)
};

// The most surfaces a transmissive shadow feeler sees through: one that crosses more is blocked
// (0), whether it is taken in one pass (Intersector::transmittance) or walked from surface to
// surface. It bounds the walk; no feeler in a scene of a few closed shapes comes near it.
constexpr int kMaxFeelerCrossings = 15;

class Intersector {
public:
    virtual ~Intersector() = default;
    // The nearest hit with t in (ray.t_min, ray.t_max); fills *hit (including its cost counters,
    // also on a miss) and returns true, or returns false.
    virtual bool intersect(const Ray& ray, Hit* hit) const = 0;
    // Whether anything lies on the ray with t in (ray.t_min, t_max).
    virtual bool occluded(const Ray& ray, float t_max) const = 0;
    // Lazy hit records, for renderers that need uv and ∂p/∂u, ∂p/∂v only on some surfaces (a
    // texture): intersect_surface finds the hit intersect would, with the same t, p, ng, ns, ids
    // and cost counters, but may leave uv, dpdu and dpdv unset; complete_hit then fills them in
    // for that hit and the same ray (exactly the values intersect gives). By default the record
    // is complete at once and complete_hit does nothing.
    virtual bool intersect_surface(const Ray& ray, Hit* hit) const { return intersect(ray, hit); }
    virtual void complete_hit(const Ray& ray, Hit* hit) const {
        (void)ray;
        (void)hit;
    }
    // A packet of at most kMaxPacket rays traced side by side (a pixel's primary rays):
    // intersect_surface on each ray into hit[i], bit i of the result set where ray i hits —
    // the very hits and records of the one-ray calls. A structure may test the rays together in
    // SIMD lanes; by default they are taken one by one.
    static constexpr size_t kMaxPacket = 16;
    virtual uint32_t intersect_surface_packet(std::span<const Ray> rays, Hit* hit) const {
        uint32_t mask = 0;
        for (size_t i = 0; i < rays.size() && i < kMaxPacket; ++i)
            if (intersect_surface(rays[i], &hit[i])) mask |= 1u << i;
        return mask;
    }
    // Shadow feelers through transparent surfaces in one pass, where a structure offers it: into
    // *out the product, over every crossing of a surface by the ray with t in (ray.t_min,
    // ray.t_max), of transmission[shape] — a closed shape's entry and exit are two crossings, an
    // opaque shape has transmission 0, shapes outside the table count as opaque, and `ignore`
    // (say an area light's own quad, or −1) as fully transparent — and 0 where there are more
    // than kMaxFeelerCrossings crossings (not counting `ignore`'s). Returns false where the
    // structure does not offer it (the default); the caller then walks the feeler from hit to
    // hit, by the same rule.
    virtual bool transmittance(const Ray& ray, std::span<const Vec3f> transmission, int ignore,
                               Vec3f* out) const {
        (void)ray;
        (void)transmission;
        (void)ignore;
        (void)out;
        return false;
    }
    // transmittance() for a packet of at most kMaxPacket feelers, into out[i] for rays[i] (the
    // same products); false where the structure does not offer it. A structure may take the
    // feelers together in SIMD lanes; by default they are taken one by one.
    virtual bool transmittance_packet(std::span<const Ray> rays,
                                      std::span<const Vec3f> transmission, int ignore,
                                      Vec3f* out) const {
        for (size_t i = 0; i < rays.size(); ++i)
            if (!transmittance(rays[i], transmission, ignore, &out[i])) return false;
        return true;
    }
    virtual Kind kind() const = 0;
    virtual BuildStats stats() const = 0;
    // The geometry this structure was built over (its own copy).
    virtual const Geometry& geometry() const = 0;
};

// Builds the structure over a copy of `geometry` (built in parallel where the structure allows,
// on the current thread arena). Throws candela::Error "built without Embree" for kEmbree when
// Embree was not found at configure time.
std::unique_ptr<Intersector> make_intersector(Kind kind, const Geometry& geometry);
// kBvh on a scene of at most 8 primitives tests them all directly (no tree can do better), kind
// kBrute: spheres in a loop of their own, lazy records for spheres (intersect_surface).
std::unique_ptr<Intersector> make_intersector(Kind kind, Geometry&& geometry);

}  // namespace candela::accel
