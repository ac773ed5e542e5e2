#include "candela/scene/scene.h"

#include <cmath>

namespace candela::scene {

Mat4 Camera::clip_from_eye(float image_aspect) const {
    float a = aspect > 0 ? aspect : image_aspect;
    if (projection == Projection::kOrthographic) {
        float h = ortho_height * 0.5f;
        return ortho(-h * a, h * a, -h, h, z_near, z_far);
    }
    return perspective(radians(fov_y_deg), a, z_near, z_far);
}

const char* light_type_name(LightType type) {
    switch (type) {
        case LightType::kPoint:
            return "point";
        case LightType::kDirectional:
            return "directional";
        case LightType::kSpot:
            return "spot";
        case LightType::kArea:
            return "area";
    }
    return "?";
}

Mat4 quadric_frame(const Shape& shape) {
    Mat4 r = rotate(radians(-90.0f), {1, 0, 0});  // +z → +y, +y → −z
    if (shape.quadric == QuadricType::kHyperboloid) return translate({0, shape.height * 0.5f, 0}) * r;
    return r;
}

namespace {
Bounds3f shape_bounds(const Scene& s, const Shape& sh) {
    Bounds3f ob;
    switch (sh.type) {
        case ShapeType::kMesh:
            if (sh.mesh >= 0 && sh.mesh < static_cast<int>(s.meshes.size()))
                for (Vec3f p : s.meshes[sh.mesh].positions) ob.extend(p);
            break;
        case ShapeType::kSphere:
            ob.extend(sh.center - Vec3f(sh.radius));
            ob.extend(sh.center + Vec3f(sh.radius));
            break;
        case ShapeType::kQuad:
            for (float a : {-0.5f, 0.5f})
                for (float b : {-0.5f, 0.5f}) ob.extend(sh.center + sh.u * a + sh.v * b);
            break;
        case ShapeType::kBox:
            ob.extend(sh.box_min);
            ob.extend(sh.box_max);
            break;
        case ShapeType::kQuadric: {
            if (sh.quadric == QuadricType::kEllipsoid) {
                ob.extend(-sh.radii);
                ob.extend(sh.radii);
            } else {
                ob.extend({-sh.radius, 0, -sh.radius});
                ob.extend({sh.radius, sh.height, sh.radius});
            }
            break;
        }
        case ShapeType::kDisk:
            ob.extend(sh.center - Vec3f(sh.radius));
            ob.extend(sh.center + Vec3f(sh.radius));
            break;
        case ShapeType::kPolygon:
        case ShapeType::kBezier:
            for (Vec3f p : sh.points) ob.extend(p);
            break;
    }
    Bounds3f wb;
    if (ob.empty()) return wb;
    for (int i = 0; i < 8; ++i) {
        Vec3f c{(i & 1) ? ob.hi.x : ob.lo.x, (i & 2) ? ob.hi.y : ob.lo.y, (i & 4) ? ob.hi.z : ob.lo.z};
        wb.extend(transform_point(sh.world_from_object, c));
    }
    return wb;
}
}  // namespace

Bounds3f Scene::world_bounds() const {
    Bounds3f b;
    for (const Shape& sh : shapes) b.extend(shape_bounds(*this, sh));
    return b;
}

Camera frame_bounds(const Bounds3f& bounds, float fov_y_deg) {
    Camera c;
    c.fov_y_deg = fov_y_deg;
    if (bounds.empty()) return c;
    Vec3f center = bounds.center();
    float radius = std::max(1e-6f, length(bounds.diagonal()) * 0.5f);
    float dist = radius / std::sin(radians(fov_y_deg) * 0.5f);
    Vec3f dir = normalize(Vec3f{0.0f, 0.25f, 1.0f});
    c.position = center + dir * dist;
    c.look_at = center;
    c.z_near = std::max(dist - radius * 1.5f, dist * 1e-3f);
    c.z_far = dist + radius * 1.5f;
    return c;
}

}  // namespace candela::scene
