#include "candela/app/trackball.h"

#include <gtest/gtest.h>

#include <cmath>

namespace candela::app {
namespace {

constexpr int kW = 640, kH = 480;

// Where a world point lands on the screen of `camera`: x right, y up, in eye units per unit
// depth (enough to tell directions).
Vec3f eye_point(const scene::Camera& camera, Vec3f p) {
    return transform_point(camera.eye_from_world(), p);
}

TEST(Trackball, HorizontalDragRotatesAboutTheViewsYAxis) {
    for (TrackballKind kind : {TrackballKind::kBell, TrackballKind::kArcball}) {
        const Vec3d p0 = trackball_point(kW / 2 - 100, kH / 2, kW, kH, kind);
        const Vec3d p1 = trackball_point(kW / 2 + 100, kH / 2, kW, kH, kind);
        const Quat q = trackball_rotation(p0, p1);
        const double s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
        ASSERT_GT(s, 0.1);
        EXPECT_NEAR(q.x / s, 0, 1e-12);
        EXPECT_NEAR(q.y / s, 1, 1e-12);  // +y: the front of the scene moves right
        EXPECT_NEAR(q.z / s, 0, 1e-12);
    }
    // Through the camera: a rightward drag brings the point in front of look_at to the right,
    // whatever the scene's camera is.
    scene::Camera cam;
    cam.position = {2, 1, 4};
    cam.look_at = {0.5f, 0, 0};
    OrbitCamera orbit(cam);
    const Vec3f front = cam.look_at + normalize(cam.position - cam.look_at) * 0.5f;
    EXPECT_NEAR(eye_point(orbit.camera(), front).x, 0, 1e-5);
    orbit.drag(kW / 2 - 50, kH / 2, kW / 2 + 50, kH / 2, kW, kH);
    const Vec3f after = eye_point(orbit.camera(), front);
    EXPECT_GT(after.x, 0.1);
    EXPECT_NEAR(after.y, 0, 1e-5);
    // A leftward drag the other way.
    OrbitCamera left(cam);
    left.drag(kW / 2 + 50, kH / 2, kW / 2 - 50, kH / 2, kW, kH);
    EXPECT_LT(eye_point(left.camera(), front).x, -0.1);
}

TEST(Trackball, ArcballKeepsTheSpherePointUnderThePointer) {
    const double pts[][4] = {{320, 240, 400, 200}, {100, 300, 500, 250}, {300, 50, 310, 430},
                             {200, 200, 201, 200}, {320, 240, 320, 240}};
    for (const auto& d : pts) {
        const Vec3d p0 = trackball_point(d[0], d[1], kW, kH, TrackballKind::kArcball);
        const Vec3d p1 = trackball_point(d[2], d[3], kW, kH, TrackballKind::kArcball);
        const Vec3d moved = rotate(trackball_rotation(p0, p1), p0);
        EXPECT_NEAR(moved.x, p1.x, 1e-12);
        EXPECT_NEAR(moved.y, p1.y, 1e-12);
        EXPECT_NEAR(moved.z, p1.z, 1e-12);
    }
}

TEST(Trackball, BellsSheetMeetsTheSphereContinuously) {
    // d = r/√2 along x, approached from both sides.
    const double half = kH / 2.0, edge = half / std::sqrt(2.0);
    const Vec3d in = trackball_point(kW / 2 + edge - 1e-6, kH / 2, kW, kH, TrackballKind::kBell);
    const Vec3d out = trackball_point(kW / 2 + edge + 1e-6, kH / 2, kW, kH, TrackballKind::kBell);
    EXPECT_NEAR(in.z, 1 / std::sqrt(2.0), 1e-8);
    EXPECT_NEAR(out.z, in.z, 1e-8);
    // Far out, the sheet stays positive and falls off as 1/(2d).
    const Vec3d far = trackball_point(kW, 0, kW, kH, TrackballKind::kBell);
    EXPECT_GT(far.z, 0);
    EXPECT_NEAR(far.z, 1 / (2 * std::sqrt(far.x * far.x + far.y * far.y)), 1e-12);
}

TEST(Trackball, DragOutAndBackReturnsToTheIdentity) {
    for (TrackballKind kind : {TrackballKind::kBell, TrackballKind::kArcball}) {
        scene::Camera cam;
        OrbitCamera orbit(cam, kind);
        const Quat start = orbit.orientation();
        // A curved drag of 400 motion events, leaving the sphere, then the same path back.
        std::vector<std::pair<double, double>> path;
        for (int i = 0; i <= 400; ++i) {
            const double t = i / 400.0;
            path.push_back({100 + 500 * t, 240 + 200 * std::sin(6 * t)});
        }
        for (size_t i = 1; i < path.size(); ++i)
            orbit.drag(path[i - 1].first, path[i - 1].second, path[i].first, path[i].second, kW,
                       kH);
        EXPECT_GT(rotation_angle(orbit.orientation() * conjugate(start)), 0.5);
        for (size_t i = path.size() - 1; i > 0; --i)
            orbit.drag(path[i].first, path[i].second, path[i - 1].first, path[i - 1].second, kW,
                       kH);
        EXPECT_LT(rotation_angle(orbit.orientation() * conjugate(start)), 1e-6);
        const scene::Camera back = orbit.camera();
        EXPECT_NEAR(back.position.x, cam.position.x, 1e-5);
        EXPECT_NEAR(back.position.y, cam.position.y, 1e-5);
        EXPECT_NEAR(back.position.z, cam.position.z, 1e-5);
    }
}

TEST(Trackball, NoDriftInTheNormOverAMillionSmallDrags) {
    OrbitCamera orbit{scene::Camera{}};
    double x = 320, y = 240;
    for (int i = 0; i < 1000000; ++i) {
        const double nx = 320 + 200 * std::cos(i * 1e-3), ny = 240 + 150 * std::sin(i * 1.7e-3);
        orbit.drag(x, y, nx, ny, kW, kH);
        x = nx;
        y = ny;
    }
    EXPECT_NEAR(norm(orbit.orientation()), 1.0, 1e-12);
    // The camera is still a rigid orbit: the eye at its distance, the up vector unit and
    // perpendicular to the view direction.
    const scene::Camera c = orbit.camera();
    EXPECT_NEAR(length(c.position - c.look_at), 5, 1e-4);
    EXPECT_NEAR(length(c.up), 1, 1e-5);
    EXPECT_NEAR(dot(c.up, normalize(c.position - c.look_at)), 0, 1e-5);
}

TEST(Trackball, ResetPanAndDolly) {
    scene::Camera cam;
    cam.position = {0, 0, 10};
    OrbitCamera orbit(cam);
    orbit.dolly(1);
    EXPECT_NEAR(length(orbit.camera().position - orbit.camera().look_at), 9, 1e-5);
    // Panning right by a quarter of the height moves look_at left by a quarter of the view's
    // height at that distance.
    orbit.pan(kH / 4.0, 0, kH);
    const double extent = 2 * 9 * std::tan(0.5 * 45 * 3.14159265358979 / 180);
    EXPECT_NEAR(orbit.camera().look_at.x, -extent / 4, 1e-4);
    orbit.drag(100, 100, 300, 200, kW, kH);
    orbit.reset();
    EXPECT_EQ(orbit.camera().position, cam.position);
    EXPECT_EQ(orbit.camera().look_at, cam.look_at);
}

}  // namespace
}  // namespace candela::app
