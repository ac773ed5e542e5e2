#include "candela/trace/camera.h"

#include <immintrin.h>

#include <cmath>

#include "candela/core/error.h"
#include "candela/core/target.h"

namespace candela::trace {

CameraRays::CameraRays(const scene::Camera& cam, int width, int height)
    : width_(width),
      height_(height),
      z_near_(cam.z_near),
      z_far_(cam.z_far),
      perspective_(cam.projection == scene::Camera::Projection::kPerspective),
      simd_(__builtin_cpu_supports("avx512f")) {
    const float aspect = cam.aspect > 0 ? cam.aspect : float(width) / float(height);
    eye_from_world_ = cam.eye_from_world();
    if (!invert(eye_from_world_, &world_from_eye_)) throw Error("camera: singular view matrix");
    if (!invert(cam.clip_from_eye(aspect) * eye_from_world_, &world_from_clip_))
        throw Error("camera: singular projection");
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 2; ++c) column_[c][r] = world_from_clip_.m[c][r];
        near_[r] = world_from_clip_.m[2][r] * -1.0f;
        far_[r] = world_from_clip_.m[2][r] * 1.0f;
        w_[r] = world_from_clip_.m[3][r] * 1.0f;
    }
}

accel::Ray CameraRays::ray(float x, float y) const {
    const float nx = 2 * x / float(width_) - 1;
    const float ny = 1 - 2 * y / float(height_);
    // transform_point(world_from_clip_, (nx, ny, ∓1)) for both ends, term for term as it sums a
    // row, ((m0·nx + m1·ny) + m2·z) + m3·1, with the products of the constant z and w precomputed
    // and the first two terms shared: the same bits in fewer operations.
    float a[4], b[4];
    for (int r = 0; r < 4; ++r) {
        const float xy = column_[0][r] * nx + column_[1][r] * ny;
        a[r] = xy + near_[r] + w_[r];
        b[r] = xy + far_[r] + w_[r];
    }
    auto point = [](const float* h) {
        const Vec3f p{h[0], h[1], h[2]};
        return h[3] != 1.0f && h[3] != 0.0f ? p / h[3] : p;
    };
    const Vec3f pa = point(a), pb = point(b);
    return accel::Ray(pa, pb - pa, 0, 1);
}

namespace {

CANDELA_TARGET_BEGIN("avx512f")
// p / h[3], as operator/ takes it (p · (1/h[3])), where h[3] is neither 1 nor 0.
inline void homogeneous_divide(__m512* h) {
    const __m512 one = _mm512_set1_ps(1);
    const __mmask16 m = _mm512_cmp_ps_mask(h[3], one, _CMP_NEQ_UQ) &
                        _mm512_cmp_ps_mask(h[3], _mm512_setzero_ps(), _CMP_NEQ_UQ);
    const __m512 inv = _mm512_div_ps(one, h[3]);
    for (int k = 0; k < 3; ++k) h[k] = _mm512_mask_mul_ps(h[k], m, h[k], inv);
}

// CameraRays::ray on 16 lanes: x, y in, origins and directions out as arrays of 16; the
// constants as ray() has them (column, near, far, w per row).
void rays16(const float* xs, const float* ys, float width, float height, const float (*column)[4],
            const float* near, const float* far, const float* w, float (*o)[16], float (*d)[16]) {
    const __m512 one = _mm512_set1_ps(1), two = _mm512_set1_ps(2);
    const __m512 nx = _mm512_sub_ps(
        _mm512_div_ps(_mm512_mul_ps(two, _mm512_loadu_ps(xs)), _mm512_set1_ps(width)), one);
    const __m512 ny = _mm512_sub_ps(
        one, _mm512_div_ps(_mm512_mul_ps(two, _mm512_loadu_ps(ys)), _mm512_set1_ps(height)));
    __m512 a[4], b[4];
    for (int r = 0; r < 4; ++r) {
        const __m512 xy = _mm512_add_ps(_mm512_mul_ps(_mm512_set1_ps(column[0][r]), nx),
                                        _mm512_mul_ps(_mm512_set1_ps(column[1][r]), ny));
        a[r] = _mm512_add_ps(_mm512_add_ps(xy, _mm512_set1_ps(near[r])), _mm512_set1_ps(w[r]));
        b[r] = _mm512_add_ps(_mm512_add_ps(xy, _mm512_set1_ps(far[r])), _mm512_set1_ps(w[r]));
    }
    homogeneous_divide(a);
    homogeneous_divide(b);
    for (int k = 0; k < 3; ++k) {
        _mm512_store_ps(o[k], a[k]);
        _mm512_store_ps(d[k], _mm512_sub_ps(b[k], a[k]));
    }
}
CANDELA_TARGET_END

}  // namespace

void CameraRays::rays(const float* x, const float* y, size_t n, accel::Ray* out) const {
    if (!simd_ || n > 16) {
        for (size_t i = 0; i < n; ++i) out[i] = ray(x[i], y[i]);
        return;
    }
    float xs[16] = {}, ys[16] = {};
    for (size_t i = 0; i < n; ++i) xs[i] = x[i], ys[i] = y[i];
    alignas(64) float o[3][16], d[3][16];
    rays16(xs, ys, float(width_), float(height_), column_, near_, far_, w_, o, d);
    for (size_t i = 0; i < n; ++i)
        out[i] = accel::Ray({o[0][i], o[1][i], o[2][i]}, {d[0][i], d[1][i], d[2][i]}, 0, 1);
}

accel::Ray CameraRays::lens_ray(float x, float y, Vec2f lens, float aperture, float focus) const {
    accel::Ray r = ray(x, y);
    if (!(aperture > 0) || !perspective_) return r;
    // The pinhole ray runs from eye depth near (t = 0) to far (t = 1), linearly in depth.
    const float t_focus = (focus - z_near_) / (z_far_ - z_near_);
    const Vec3f focal = r.at(t_focus);
    const Vec2f d = concentric_disk(lens) * (0.5f * aperture);
    const Vec3f o = transform_point(world_from_eye_, {d.x, d.y, 0});
    // Keep the near/far clipping of the pinhole ray: t in units of (focal − o), depth = t·focus.
    return accel::Ray(o, focal - o, z_near_ / focus, z_far_ / focus);
}

Vec2f concentric_disk(Vec2f u) {
    const float a = 2 * u.x - 1, b = 2 * u.y - 1;
    if (a == 0 && b == 0) return {0, 0};
    float r, phi;
    if (std::fabs(a) > std::fabs(b)) {
        r = a;
        phi = (kPi / 4) * (b / a);
    } else {
        r = b;
        phi = (kPi / 2) - (kPi / 4) * (a / b);
    }
    return {r * std::cos(phi), r * std::sin(phi)};
}

}  // namespace candela::trace
