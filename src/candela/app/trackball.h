// The virtual trackball of `candela view` (docs/viewer.md): mouse drags in a viewport turned
// into rotations of the scene about the camera's look_at, accumulated in a unit quaternion.
// No window here, only the math, so that the tests can drive it.
//
// Pointer coordinates are pixels, (0, 0) at the top-left corner, y down (as SDL reports them).
// They are mapped to view coordinates centred in the viewport — x right, y up, z towards the
// viewer, the shorter half side = 1 — and lifted onto a virtual surface of radius r:
//   - Bell (the default; Gavin Bell's trackball.c, SGI 1988, as in the GLUT examples): the sphere
//     z = √(r² − d²) for d ≤ r/√2 and the hyperbolic sheet z = r²/(2d) beyond, d = √(x² + y²).
//     The two meet at d = r/√2 with the same height r/√2 and the same slope, so a drag that
//     leaves the sphere keeps turning smoothly instead of jumping to the rim.
//   - Arcball (Shoemake 1992's projection): the sphere inside, the rim (z = 0) outside.
// A drag from p₀ to p₁ rotates about the axis p₀ × p₁ by the angle between p₀ and p₁, the
// rotation that carries p₀/|p₀| to p₁/|p₁|: on the sphere, the point under the pointer stays
// under it. (Shoemake's arcball proper turns by twice that angle, which makes a closed drag
// return exactly but lets the scene run ahead of the pointer; we keep the pointer's point.)
// Quaternions are double precision and renormalized after every product, so 10⁶ small drags
// leave the norm at 1 to rounding.
#pragma once

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::app {

struct Vec3d {
    double x = 0, y = 0, z = 0;
};
inline Vec3d operator-(Vec3d a, Vec3d b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline double dot(Vec3d a, Vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3d cross(Vec3d a, Vec3d b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// A rotation as a unit quaternion w + xi + yj + zk.
struct Quat {
    double w = 1, x = 0, y = 0, z = 0;
};
Quat operator*(Quat a, Quat b);  // a after b
Quat conjugate(Quat q);
double norm(Quat q);
Quat normalized(Quat q);
Quat axis_angle(Vec3d axis, double angle_rad);  // counter-clockwise about axis (any length > 0)
Vec3d rotate(Quat q, Vec3d v);
// The angle of the rotation q, in [0, π].
double rotation_angle(Quat q);

enum class TrackballKind { kBell, kArcball };

// The pointer at pixel (px, py) of a width × height viewport, in view coordinates (the shorter
// half side = 1), lifted onto the trackball of radius `radius`.
Vec3d trackball_point(double px, double py, int width, int height, TrackballKind kind,
                      double radius = 1.0);
// The rotation, in view coordinates, of a drag from p0 to p1: axis p0 × p1, the angle between
// them (the identity when they are parallel).
Quat trackball_rotation(Vec3d p0, Vec3d p1);

// The camera the viewer moves: an orbit about look_at. Its orientation is the quaternion
// world_from_view (view: x right, y up, z back towards the eye); the eye sits at
// look_at + orientation·(0, 0, distance). Drags turn the scene (the camera the other way).
class OrbitCamera {
public:
    OrbitCamera() = default;
    explicit OrbitCamera(const scene::Camera& camera, TrackballKind kind = TrackballKind::kBell);

    // A drag of the left button from (x0, y0) to (x1, y1), pixels of a width × height viewport.
    void drag(double x0, double y0, double x1, double y1, int width, int height);
    // Turns the scene by `view_rotation` (view coordinates) about look_at.
    void turn(Quat view_rotation);
    // Moves look_at (and the eye) by a drag of (dx, dy) pixels, so that the point at look_at
    // follows the pointer.
    void pan(double dx, double dy, int height);
    // The wheel: `steps` > 0 moves towards look_at (each step 10 % of the distance).
    void dolly(double steps);
    void reset() { *this = OrbitCamera(base_, kind_); }

    scene::Camera camera() const;
    const Quat& orientation() const { return orientation_; }
    double distance() const { return distance_; }

private:
    scene::Camera base_;
    TrackballKind kind_ = TrackballKind::kBell;
    Quat orientation_;
    Vec3d look_at_;
    double distance_ = 1;
    double ortho_height_ = 2;
};

// Frame i of an n-frame turntable (`candela render --orbit n`): the camera's eye turned about
// the axis through look_at along its up vector by 360°·i/n, counter-clockwise seen from above.
scene::Camera orbit_camera(const scene::Camera& camera, int i, int n);

}  // namespace candela::app
