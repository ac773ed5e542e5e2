#include "candela/accel/primitives.h"

#include <algorithm>

namespace candela::accel {

PrimitiveSet::PrimitiveSet(Geometry geometry) : geo_(std::move(geometry)) {
    size_t ntri = geo_.triangle_count();
    tri_verts_.reserve(3 * ntri);
    mesh_first_.reserve(geo_.meshes.size() + 1);
    for (const TriangleMesh& m : geo_.meshes) {
        mesh_first_.push_back(uint32_t(tri_verts_.size() / 3));
        for (uint32_t i : m.indices) tri_verts_.push_back(m.positions[i]);
    }
    mesh_first_.push_back(uint32_t(ntri));
    tri_end_ = uint32_t(ntri);
    sphere_end_ = tri_end_ + uint32_t(geo_.spheres.size());
    quadric_end_ = sphere_end_ + uint32_t(geo_.quadrics.size());
    disk_end_ = quadric_end_ + uint32_t(geo_.disks.size());
    polygon_end_ = disk_end_ + uint32_t(geo_.polygons.size());
    for (uint32_t i = 0; i < geo_.patches.size(); ++i)
        split_bezier_patch(geo_.patches[i], i, &pieces_);
    bezier_end_ = polygon_end_ + uint32_t(pieces_.size());
    live_.reserve(bezier_end_);
    for (uint32_t p = 0; p < tri_end_; ++p) {
        const Vec3f* v = triangle(p);
        Vec3f n = cross(v[1] - v[0], v[2] - v[0]);
        if (is_finite(v[0]) && is_finite(v[1]) && is_finite(v[2]) && is_finite(n) &&
            dot(n, n) > 0)
            live_.push_back(p);
    }
    for (uint32_t p = tri_end_; p < bezier_end_; ++p) live_.push_back(p);
    polygon_2d_.resize(geo_.polygon_vertices.size());
    for (const Polygon& pg : geo_.polygons) {
        int drop = polygon_drop_axis(pg.normal);
        polygon_drop_.push_back(uint8_t(drop));
        const int ax = drop == 0 ? 1 : 0, ay = drop == 2 ? 1 : 2;
        for (uint32_t i = 0; i < pg.count; ++i) {
            const Vec3f& v = geo_.polygon_vertices[pg.first + i];
            polygon_2d_[pg.first + i] = {v[ax], v[ay]};
        }
    }
}

size_t PrimitiveSet::memory_bytes() const {
    return tri_verts_.size() * sizeof(Vec3f) + mesh_first_.size() * 4 +
           pieces_.size() * sizeof(BezierPiece) + polygon_2d_.size() * sizeof(Vec2f);
}

Bounds3f PrimitiveSet::bounds(uint32_t p) const {
    Bounds3f b;
    if (p < tri_end_) {
        const Vec3f* v = triangle(p);
        b.extend(v[0]);
        b.extend(v[1]);
        b.extend(v[2]);
    } else if (p < sphere_end_) {
        b = bounds_of(geo_.spheres[p - tri_end_]);
    } else if (p < quadric_end_) {
        b = bounds_of(geo_.quadrics[p - sphere_end_]);
    } else if (p < disk_end_) {
        b = bounds_of(geo_.disks[p - quadric_end_]);
    } else if (p < polygon_end_) {
        const Polygon& pg = geo_.polygons[p - disk_end_];
        for (uint32_t i = 0; i < pg.count; ++i) b.extend(geo_.polygon_vertices[pg.first + i]);
    } else {
        b = bounds_of(pieces_[p - polygon_end_]);
    }
    return b;
}

bool PrimitiveSet::intersect_other(uint32_t p, const Ray& ray, const WatertightRay& wr,
                                   float t_min, PrimHit* best) const {
    float t = 0, u = 0, v = 0;
    bool hit = false;
    if (p < sphere_end_) {
        hit = intersect_sphere(geo_.spheres[p - tri_end_], ray, t_min, best->t, &t);
    } else if (p < quadric_end_) {
        hit = intersect_quadric(geo_.quadrics[p - sphere_end_], ray, t_min, best->t, &t);
    } else if (p < disk_end_) {
        hit = intersect_disk(geo_.disks[p - quadric_end_], ray, t_min, best->t, &t);
    } else if (p < polygon_end_) {
        const uint32_t i = p - disk_end_;
        const Polygon& pg = geo_.polygons[i];
        hit = intersect_polygon(pg, &polygon_2d_[pg.first], polygon_drop_[i], ray, t_min, best->t,
                                &t);
    } else if (p < bezier_end_) {
        hit = intersect_bezier(pieces_[p - polygon_end_], ray, wr, t_min, best->t, &t, &u, &v);
    }
    if (!hit) return false;
    *best = {t, p, u, v};
    return true;
}

bool PrimitiveSet::intersect_planes(const Ray& ray, float t_min, PrimHit* best) const {
    bool any = false;
    for (uint32_t i = 0; i < geo_.planes.size(); ++i) {
        float t;
        if (intersect_plane(geo_.planes[i], ray, t_min, best->t, &t)) {
            *best = {t, bezier_end_ + i, 0, 0};
            any = true;
        }
    }
    return any;
}

void PrimitiveSet::finalize(const Ray& ray, const PrimHit& best, Hit* hit) const {
    const uint32_t p = best.prim;
    hit->t = best.t;
    hit->mesh = -1;
    if (p < tri_end_) {
        size_t m = size_t(std::upper_bound(mesh_first_.begin(), mesh_first_.end(), p) -
                          mesh_first_.begin()) - 1;
        const TriangleMesh& mesh = geo_.meshes[m];
        hit->kind = ShapeKind::kTriangle;
        hit->primitive = p - mesh_first_[m];
        hit->shape = mesh.shape;
        hit->mesh = int(m);
        Vec3f v[3];
        if (best.soa) {
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) v[k][a] = best.soa[4 * (3 * k + a) + best.lane];
        } else {
            for (int k = 0; k < 3; ++k) v[k] = triangle(p)[k];
        }
        surface_triangle(mesh, hit->primitive, v, best.u, best.v, hit);
    } else if (p < sphere_end_) {
        const Sphere& s = geo_.spheres[p - tri_end_];
        hit->kind = ShapeKind::kSphere;
        hit->primitive = p - tri_end_;
        hit->shape = s.shape;
        surface_sphere(s, ray, best.t, hit);
    } else if (p < quadric_end_) {
        const Quadric& q = geo_.quadrics[p - sphere_end_];
        hit->kind = ShapeKind::kQuadric;
        hit->primitive = p - sphere_end_;
        hit->shape = q.shape;
        surface_quadric(q, ray, best.t, hit);
    } else if (p < disk_end_) {
        const Disk& d = geo_.disks[p - quadric_end_];
        hit->kind = ShapeKind::kDisk;
        hit->primitive = p - quadric_end_;
        hit->shape = d.shape;
        surface_disk(d, ray, best.t, hit);
    } else if (p < polygon_end_) {
        const Polygon& pg = geo_.polygons[p - disk_end_];
        hit->kind = ShapeKind::kPolygon;
        hit->primitive = p - disk_end_;
        hit->shape = pg.shape;
        surface_polygon(pg, ray, best.t, hit);
    } else if (p < bezier_end_) {
        const BezierPiece& piece = pieces_[p - polygon_end_];
        const BezierPatch& patch = geo_.patches[piece.patch];
        hit->kind = ShapeKind::kBezier;
        hit->primitive = piece.patch;
        hit->shape = patch.shape;
        surface_bezier(patch, best.u, best.v, hit);
    } else {
        const Plane& pl = geo_.planes[p - bezier_end_];
        hit->kind = ShapeKind::kPlane;
        hit->primitive = p - bezier_end_;
        hit->shape = pl.shape;
        surface_plane(pl, ray, best.t, hit);
    }
}

}  // namespace candela::accel
