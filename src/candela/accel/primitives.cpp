#include "candela/accel/primitives.h"

#include <algorithm>

namespace candela::accel {

namespace {

// De Casteljau: the control points of the cubic p restricted to [a, b].
void restrict_cubic(const Vec3f p[4], float a, float b, Vec3f out[4]) {
    auto split = [](const Vec3f q[4], float t, Vec3f lo[4], Vec3f hi[4]) {
        Vec3f q01 = lerp(q[0], q[1], t), q12 = lerp(q[1], q[2], t), q23 = lerp(q[2], q[3], t);
        Vec3f q012 = lerp(q01, q12, t), q123 = lerp(q12, q23, t);
        Vec3f m = lerp(q012, q123, t);
        lo[0] = q[0]; lo[1] = q01; lo[2] = q012; lo[3] = m;
        hi[0] = m; hi[1] = q123; hi[2] = q23; hi[3] = q[3];
    };
    Vec3f lo[4], hi[4], tmp[4];
    split(p, b, lo, hi);                          // [0, b]
    split(lo, b > 0 ? a / b : 0, tmp, out);       // [a, b]
}

BezierPiece make_piece(const BezierPatch& patch, uint32_t index, float u0, float u1, float v0,
                       float v1) {
    BezierPiece piece;
    piece.patch = index;
    piece.u0 = u0; piece.u1 = u1; piece.v0 = v0; piece.v1 = v1;
    Vec3f rows[16];
    for (int r = 0; r < 4; ++r) restrict_cubic(&patch.cp[4 * r], u0, u1, &rows[4 * r]);
    for (int c = 0; c < 4; ++c) {
        Vec3f col[4] = {rows[c], rows[4 + c], rows[8 + c], rows[12 + c]}, out[4];
        restrict_cubic(col, v0, v1, out);
        for (int r = 0; r < 4; ++r) piece.cp[4 * r + c] = out[r];
    }
    return piece;
}

}  // namespace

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
    for (uint32_t i = 0; i < geo_.patches.size(); ++i) {
        const float step = 1.0f / kBezierSplit;
        for (int a = 0; a < kBezierSplit; ++a)
            for (int b = 0; b < kBezierSplit; ++b)
                pieces_.push_back(make_piece(geo_.patches[i], i, a * step, (a + 1) * step,
                                             b * step, (b + 1) * step));
    }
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

bool PrimitiveSet::intersect_other(uint32_t p, const Ray& ray, float t_min, PrimHit* best) const {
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
        hit = intersect_bezier(pieces_[p - polygon_end_], ray, t_min, best->t, &t, &u, &v);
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
