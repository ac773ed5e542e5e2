// Embree 3 as an Intersector (compiled only when CMake found Embree): every triangle mesh becomes
// an Embree triangle geometry (geometry id = mesh index), and all other bounded shapes one user
// geometry whose callbacks call Candela's own exact tests; planes are tested afterwards as in
// every structure. Hits are completed by the same PrimitiveSet::finalize as Candela's structures,
// so shading sees identical records whichever backend traced the ray.
#include <embree3/rtcore.h>

#include <chrono>
#include <cmath>
#include <string>

#include "candela/accel/primitives.h"
#include "candela/accel/structures.h"
#include "candela/core/error.h"

namespace candela::accel {

namespace {

class EmbreeIntersector final : public Intersector {
public:
    explicit EmbreeIntersector(Geometry&& g) : prims_(std::move(g)) {
        auto start = std::chrono::steady_clock::now();
        device_ = rtcNewDevice(nullptr);
        if (!device_) throw Error("Embree: rtcNewDevice failed");
        scene_ = rtcNewScene(device_);
        // Robust mode: watertight triangles and conservative traversal, as Candela's own tests.
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        const Geometry& geo = prims_.geometry();
        for (size_t m = 0; m < geo.meshes.size(); ++m) {
            const TriangleMesh& mesh = geo.meshes[m];
            RTCGeometry eg = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
                eg, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                std::max<size_t>(mesh.positions.size(), 1)));
            for (size_t i = 0; i < mesh.positions.size(); ++i) {
                v[3 * i] = mesh.positions[i].x;
                v[3 * i + 1] = mesh.positions[i].y;
                v[3 * i + 2] = mesh.positions[i].z;
            }
            auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
                eg, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
                mesh.triangle_count()));
            std::copy(mesh.indices.begin(), mesh.indices.begin() + 3 * mesh.triangle_count(), idx);
            rtcCommitGeometry(eg);
            rtcAttachGeometryByID(scene_, eg, unsigned(m));
            rtcReleaseGeometry(eg);
        }
        user_count_ = prims_.size() - prims_.triangle_count();
        user_geom_id_ = unsigned(geo.meshes.size());
        if (user_count_ > 0) {
            RTCGeometry eg = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
            rtcSetGeometryUserPrimitiveCount(eg, user_count_);
            rtcSetGeometryUserData(eg, this);
            rtcSetGeometryBoundsFunction(eg, &EmbreeIntersector::bounds_callback, this);
            rtcSetGeometryIntersectFunction(eg, &EmbreeIntersector::intersect_callback);
            rtcSetGeometryOccludedFunction(eg, &EmbreeIntersector::occluded_callback);
            rtcCommitGeometry(eg);
            rtcAttachGeometryByID(scene_, eg, user_geom_id_);
            rtcReleaseGeometry(eg);
        }
        rtcCommitScene(scene_);
        if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw Error("Embree: scene build failed");
        stats_.build_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        stats_.primitives = prims_.size();
    }

    ~EmbreeIntersector() override {
        if (scene_) rtcReleaseScene(scene_);
        if (device_) rtcReleaseDevice(device_);
    }

    bool intersect(const Ray& ray, Hit* hit) const override {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        set_ray(ray, ray.t_max, &rh.ray);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_, &ctx, &rh);
        PrimHit best;
        best.t = ray.t_max;
        if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
            best.t = rh.ray.tfar;
            best.u = rh.hit.u;
            best.v = rh.hit.v;
            best.prim = rh.hit.geomID == user_geom_id_
                            ? prims_.triangle_count() + rh.hit.primID
                            : prims_.mesh_first(rh.hit.geomID) + rh.hit.primID;
        }
        if (prims_.has_planes()) prims_.intersect_planes(ray, ray.t_min, &best);
        hit->nodes_visited = 0;
        hit->prims_tested = 0;
        if (best.prim == ~0u) return false;
        prims_.finalize(ray, best, hit);
        return true;
    }

    bool occluded(const Ray& ray, float t_max) const override {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay r;
        set_ray(ray, t_max, &r);
        rtcOccluded1(scene_, &ctx, &r);
        if (r.tfar == -INFINITY) return true;
        PrimHit best;
        best.t = t_max;
        return prims_.has_planes() && prims_.intersect_planes(ray, ray.t_min, &best);
    }

    Kind kind() const override { return Kind::kEmbree; }
    BuildStats stats() const override { return stats_; }
    const Geometry& geometry() const override { return prims_.geometry(); }

    RTCScene scene() const { return scene_; }

private:
    static void set_ray(const Ray& ray, float t_max, RTCRay* r) {
        r->org_x = ray.o.x;
        r->org_y = ray.o.y;
        r->org_z = ray.o.z;
        r->dir_x = ray.d.x;
        r->dir_y = ray.d.y;
        r->dir_z = ray.d.z;
        // Embree's interval is closed at tnear; Candela's is open: start one ulp later.
        r->tnear = std::nextafter(std::max(ray.t_min, 0.0f), INFINITY);
        r->tfar = t_max;
        r->time = 0;
        r->mask = 0xFFFFFFFFu;
        r->id = 0;
        r->flags = 0;
    }

    static void bounds_callback(const RTCBoundsFunctionArguments* args) {
        auto* self = static_cast<const EmbreeIntersector*>(args->geometryUserPtr);
        Bounds3f b = self->prims_.bounds(self->prims_.triangle_count() + args->primID);
        args->bounds_o->lower_x = b.lo.x;
        args->bounds_o->lower_y = b.lo.y;
        args->bounds_o->lower_z = b.lo.z;
        args->bounds_o->upper_x = b.hi.x;
        args->bounds_o->upper_y = b.hi.y;
        args->bounds_o->upper_z = b.hi.z;
    }

    static Ray to_ray(const RTCRay& r) {
        return Ray({r.org_x, r.org_y, r.org_z}, {r.dir_x, r.dir_y, r.dir_z}, r.tnear, r.tfar);
    }

    // rtcIntersect1/rtcOccluded1 call these with N = 1.
    static void intersect_callback(const RTCIntersectFunctionNArguments* args) {
        if (args->N != 1 || !args->valid[0]) return;
        auto* self = static_cast<const EmbreeIntersector*>(args->geometryUserPtr);
        auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
        Ray ray = to_ray(rh->ray);
        WatertightRay wr(ray);
        PrimHit best;
        best.t = rh->ray.tfar;
        const uint32_t p = self->prims_.triangle_count() + args->primID;
        if (!self->prims_.intersect(p, ray, wr, std::nextafter(ray.t_min, -INFINITY), &best)) return;
        rh->ray.tfar = best.t;
        rh->hit.u = best.u;
        rh->hit.v = best.v;
        rh->hit.primID = args->primID;
        rh->hit.geomID = args->geomID;
        rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }

    static void occluded_callback(const RTCOccludedFunctionNArguments* args) {
        if (args->N != 1 || !args->valid[0]) return;
        auto* self = static_cast<const EmbreeIntersector*>(args->geometryUserPtr);
        auto* r = reinterpret_cast<RTCRay*>(args->ray);
        Ray ray = to_ray(*r);
        WatertightRay wr(ray);
        PrimHit best;
        best.t = r->tfar;
        const uint32_t p = self->prims_.triangle_count() + args->primID;
        if (self->prims_.intersect(p, ray, wr, std::nextafter(ray.t_min, -INFINITY), &best))
            r->tfar = -INFINITY;
    }

    PrimitiveSet prims_;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    uint32_t user_count_ = 0;
    unsigned user_geom_id_ = 0;
    BuildStats stats_;
};

}  // namespace

std::unique_ptr<Intersector> make_embree_intersector(Geometry&& geometry) {
    return std::make_unique<EmbreeIntersector>(std::move(geometry));
}

}  // namespace candela::accel
