// Primary rays of the ray-traced renderers, from the scene camera exactly as the rasterizer
// projects (gluLookAt + gluPerspective/glOrtho): a film position (x, y) in pixels, (0, 0) the
// top-left corner of the image and (w, h) the bottom-right, gives the ray from the near plane to
// the far plane, t in (0, 1) spanning that segment, so ray-traced and rasterized images clip alike.
// With a thin lens (Cook, Porter & Carpenter 1984, §4: depth of field) the ray instead starts on
// a disk of diameter `aperture` about the eye, in the eye's x–y plane, and passes through the
// point of the pinhole ray at eye-space depth `focus`; perspective cameras only.
#pragma once

#include <cstddef>

#include "candela/accel/ray.h"
#include "candela/scene/scene.h"

namespace candela::trace {

class CameraRays {
public:
    // Throws candela::Error for a singular view or projection.
    CameraRays(const scene::Camera& camera, int width, int height);

    accel::Ray ray(float x, float y) const;
    // ray(x[i], y[i]) into out[i] for i < n ≤ 16: the same rays, computed side by side in
    // AVX-512 lanes where the CPU has them (the same operations, correctly rounded alike).
    void rays(const float* x, const float* y, size_t n, accel::Ray* out) const;
    // lens in [0,1)² (stratified or random); maps concentrically onto the lens disk.
    accel::Ray lens_ray(float x, float y, Vec2f lens, float aperture, float focus) const;

    const Mat4& eye_from_world() const { return eye_from_world_; }
    const Mat4& world_from_eye() const { return world_from_eye_; }
    bool perspective() const { return perspective_; }

private:
    Mat4 eye_from_world_, world_from_eye_, world_from_clip_;
    // world_from_clip_'s first two columns and the products of its last two with the near
    // (z = −1) and far (z = 1) plane and w = 1, per row: ray() sums them as transform_point does.
    float column_[2][4], near_[4], far_[4], w_[4];
    int width_, height_;
    float z_near_, z_far_;
    bool perspective_;
    bool simd_;  // rays() may use AVX-512
};

// Shirley & Chiu's concentric map of the unit square onto the unit disk ("A Low Distortion Map
// Between Disk and Square", JGT 1997), which keeps strata compact.
Vec2f concentric_disk(Vec2f u);

}  // namespace candela::trace
