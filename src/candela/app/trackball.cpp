#include "candela/app/trackball.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace candela::app {

namespace {

Vec3d to_d(Vec3f v) { return {v.x, v.y, v.z}; }
Vec3f to_f(Vec3d v) { return {float(v.x), float(v.y), float(v.z)}; }
Vec3d scaled(Vec3d v, double s) { return {v.x * s, v.y * s, v.z * s}; }
Vec3d plus(Vec3d a, Vec3d b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
double len(Vec3d v) { return std::sqrt(dot(v, v)); }

// The quaternion of an orthonormal, right-handed frame (columns r, u, b): Shepperd's method.
Quat from_frame(Vec3d r, Vec3d u, Vec3d b) {
    const double m00 = r.x, m01 = u.x, m02 = b.x;
    const double m10 = r.y, m11 = u.y, m12 = b.y;
    const double m20 = r.z, m21 = u.z, m22 = b.z;
    const double trace = m00 + m11 + m22;
    Quat q;
    if (trace > 0) {
        const double s = 2 * std::sqrt(trace + 1);
        q = {s / 4, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s};
    } else if (m00 > m11 && m00 > m22) {
        const double s = 2 * std::sqrt(1 + m00 - m11 - m22);
        q = {(m21 - m12) / s, s / 4, (m01 + m10) / s, (m02 + m20) / s};
    } else if (m11 > m22) {
        const double s = 2 * std::sqrt(1 + m11 - m00 - m22);
        q = {(m02 - m20) / s, (m01 + m10) / s, s / 4, (m12 + m21) / s};
    } else {
        const double s = 2 * std::sqrt(1 + m22 - m00 - m11);
        q = {(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, s / 4};
    }
    return normalized(q);
}

}  // namespace

Quat operator*(Quat a, Quat b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Quat conjugate(Quat q) { return {q.w, -q.x, -q.y, -q.z}; }

double norm(Quat q) { return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }

Quat normalized(Quat q) {
    const double n = norm(q);
    if (!(n > 0)) return Quat{};
    return {q.w / n, q.x / n, q.y / n, q.z / n};
}

Quat axis_angle(Vec3d axis, double angle_rad) {
    const double l = len(axis);
    if (!(l > 0)) return Quat{};
    const double s = std::sin(angle_rad / 2) / l;
    return {std::cos(angle_rad / 2), axis.x * s, axis.y * s, axis.z * s};
}

Vec3d rotate(Quat q, Vec3d v) {
    const Quat p = q * Quat{0, v.x, v.y, v.z} * conjugate(q);
    return {p.x, p.y, p.z};
}

double rotation_angle(Quat q) {
    const double s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
    return 2 * std::atan2(s, std::abs(q.w));
}

Vec3d trackball_point(double px, double py, int width, int height, TrackballKind kind,
                      double radius) {
    const double half = 0.5 * std::max(1, std::min(width, height));
    const double x = (px - 0.5 * width) / half;
    const double y = (0.5 * height - py) / half;
    const double d2 = x * x + y * y, r2 = radius * radius;
    if (kind == TrackballKind::kBell) {
        // Bell's trackball.c, tb_project_to_sphere: sphere inside r/√2, hyperbola beyond.
        if (d2 <= 0.5 * r2) return {x, y, std::sqrt(r2 - d2)};
        return {x, y, r2 / (2 * std::sqrt(d2))};
    }
    if (d2 <= r2) return {x, y, std::sqrt(r2 - d2)};
    const double s = radius / std::sqrt(d2);  // Shoemake: outside, the nearest point of the rim
    return {x * s, y * s, 0};
}

Quat trackball_rotation(Vec3d p0, Vec3d p1) {
    const Vec3d axis = cross(p0, p1);
    const double s = len(axis), c = dot(p0, p1);
    if (!(s > 0)) return Quat{};
    // atan2 of |p0 × p1| and p0 · p1 is the angle between them, accurate for tiny drags too
    // (acos of a normalized dot product is not).
    return normalized(axis_angle(axis, std::atan2(s, c)));
}

OrbitCamera::OrbitCamera(const scene::Camera& camera, TrackballKind kind)
    : base_(camera), kind_(kind), ortho_height_(camera.ortho_height) {
    look_at_ = to_d(camera.look_at);
    Vec3d back = to_d(camera.position) - look_at_;
    distance_ = len(back);
    if (!(distance_ > 0)) {
        back = {0, 0, 1};
        distance_ = 1;
    }
    back = scaled(back, 1 / len(back));
    Vec3d right = cross(to_d(camera.up), back);
    if (!(len(right) > 1e-12)) right = cross(Vec3d{0, 0, 1}, back);
    if (!(len(right) > 1e-12)) right = cross(Vec3d{1, 0, 0}, back);
    right = scaled(right, 1 / len(right));
    const Vec3d up = cross(back, right);
    orientation_ = from_frame(right, up, back);
}

void OrbitCamera::drag(double x0, double y0, double x1, double y1, int width, int height) {
    turn(trackball_rotation(trackball_point(x0, y0, width, height, kind_),
                            trackball_point(x1, y1, width, height, kind_)));
}

void OrbitCamera::turn(Quat view_rotation) {
    // The scene turns by R in view coordinates: the camera turns by R⁻¹ in its own frame.
    orientation_ = normalized(orientation_ * conjugate(view_rotation));
}

void OrbitCamera::pan(double dx, double dy, int height) {
    // World units per pixel at the distance of look_at.
    double extent = base_.projection == scene::Camera::Projection::kOrthographic
                        ? ortho_height_
                        : 2 * distance_ * std::tan(0.5 * double(base_.fov_y_deg) * std::numbers::pi / 180);
    const double per_pixel = extent / std::max(1, height);
    const Vec3d shift = rotate(orientation_, Vec3d{-dx * per_pixel, dy * per_pixel, 0});
    look_at_ = plus(look_at_, shift);
}

void OrbitCamera::dolly(double steps) {
    const double f = std::pow(0.9, steps);
    distance_ = std::clamp(distance_ * f, 1e-4, 1e7);
    ortho_height_ = std::clamp(ortho_height_ * f, 1e-6, 1e7);
}

scene::Camera OrbitCamera::camera() const {
    scene::Camera c = base_;
    c.look_at = to_f(look_at_);
    c.position = to_f(plus(look_at_, rotate(orientation_, Vec3d{0, 0, distance_})));
    c.up = to_f(rotate(orientation_, Vec3d{0, 1, 0}));
    c.ortho_height = float(ortho_height_);
    return c;
}

scene::Camera orbit_camera(const scene::Camera& camera, int i, int n) {
    scene::Camera c = camera;
    const Quat q = axis_angle(to_d(camera.up), 2 * std::numbers::pi * i / std::max(1, n));
    c.position = to_f(plus(to_d(camera.look_at),
                           rotate(q, to_d(camera.position) - to_d(camera.look_at))));
    return c;
}

}  // namespace candela::app
