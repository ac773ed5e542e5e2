// Back-face culling over any structure (Geometry::cull_back_faces): glTF's doubleSided false.
// A culled surface met from behind is not there: every query walks the ray on past it.
// The structure's own traversal is untouched, so scenes without culled shapes (make_intersector
// builds no wrapper for them) and the path tracer's hot loop over them stay as fast as they were.
#include <utility>

#include "candela/accel/structures.h"

namespace candela::accel {

namespace {

class CullingIntersector final : public Intersector {
public:
    CullingIntersector(std::unique_ptr<Intersector> inner, std::vector<uint8_t> cull)
        : inner_(std::move(inner)), cull_(std::move(cull)) {}

    bool intersect(const Ray& ray, Hit* hit) const override {
        return walk(ray, hit, [&](const Ray& r, Hit* h) { return inner_->intersect(r, h); });
    }
    bool intersect_surface(const Ray& ray, Hit* hit) const override {
        return walk(ray, hit,
                    [&](const Ray& r, Hit* h) { return inner_->intersect_surface(r, h); });
    }
    void complete_hit(const Ray& ray, Hit* hit) const override { inner_->complete_hit(ray, hit); }
    bool occluded(const Ray& ray, float t_max) const override {
        // Most feelers are unoccluded: the structure's any-hit query settles them. A blocked one
        // is walked to its first surface that is not a culled back face.
        if (!inner_->occluded(ray, t_max)) return false;
        Ray r = ray;
        r.t_max = t_max;
        Hit hit;
        return intersect_surface(r, &hit);
    }
    // transmittance / transmittance_packet: not offered (the base class's false), so callers walk
    // their feelers from hit to hit with intersect_surface, which culls.
    Kind kind() const override { return inner_->kind(); }
    BuildStats stats() const override { return inner_->stats(); }
    const Geometry& geometry() const override { return inner_->geometry(); }

private:
    bool culled(const Ray& ray, const Hit& hit) const {
        return hit.shape >= 0 && size_t(hit.shape) < cull_.size() && cull_[size_t(hit.shape)] &&
               dot(ray.d, hit.ng) > 0;
    }

    // The nearest hit of `find` on the ray that is not a culled back face; the cost counters sum
    // over every step. A step past a culled hit starts afresh just beyond it, from the hit point
    // moved a few ulps to the far side (accel::offset_ray_origin, as every secondary ray leaves a
    // surface): restarting at t_min = the hit's t does not do, as a triangle test may accept the
    // same t again. The found hit's t is then given in the caller's ray's units, from where the
    // step's origin lies on it. Each step leaves one surface behind, so the walk ends; kMaxSteps
    // bounds it regardless (a ray past that many culled surfaces counts as a miss).
    template <class Find>
    bool walk(const Ray& ray, Hit* hit, Find&& find) const {
        static constexpr int kMaxSteps = 1 << 10;
        Ray r = ray;
        float t0 = 0;  // the step's origin on the caller's ray: r.o ≈ ray.o + t0·ray.d
        const float dd = dot(ray.d, ray.d);
        uint32_t nodes = 0, tested = 0;
        bool found = false;
        for (int step = 0; step < kMaxSteps; ++step) {
            found = find(r, hit);
            nodes += hit->nodes_visited;
            tested += hit->prims_tested;
            if (!found || !culled(ray, *hit)) break;
            found = false;
            const Vec3f o = offset_ray_origin(hit->p, hit->ng);  // d · ng > 0: ng is the far side
            t0 = dot(o - ray.o, ray.d) / dd;
            r = Ray(o, ray.d, 0, ray.t_max - t0);
            if (!(r.t_max > 0)) break;
        }
        if (found) hit->t += t0;
        hit->nodes_visited = nodes;
        hit->prims_tested = tested;
        return found;
    }

    std::unique_ptr<Intersector> inner_;
    std::vector<uint8_t> cull_;
};

}  // namespace

std::unique_ptr<Intersector> make_culling_intersector(std::unique_ptr<Intersector> inner,
                                                      std::vector<uint8_t> cull) {
    return std::make_unique<CullingIntersector>(std::move(inner), std::move(cull));
}

}  // namespace candela::accel
