#include "candela/core/math.h"

#include <cstring>

namespace candela {

Mat4 Mat4::from_column_major(const float* v) {
    Mat4 r;
    std::memcpy(r.m, v, sizeof(r.m));
    return r;
}

Mat4 operator*(const Mat4& a, const Mat4& b) {
    Mat4 r;
    for (int c = 0; c < 4; ++c) {
        for (int row = 0; row < 4; ++row) {
            float s = 0;
            for (int k = 0; k < 4; ++k) s += a.m[k][row] * b.m[c][k];
            r.m[c][row] = s;
        }
    }
    return r;
}

bool operator==(const Mat4& a, const Mat4& b) { return std::memcmp(a.m, b.m, sizeof(a.m)) == 0; }

Mat4 transpose(const Mat4& a) {
    Mat4 r;
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) r.m[c][row] = a.m[row][c];
    return r;
}

bool invert(const Mat4& a, Mat4* out) {
    // Gauss-Jordan elimination with partial pivoting, in double for accuracy.
    double m[4][8];
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            m[r][c] = a(r, c);
            m[r][c + 4] = (r == c) ? 1.0 : 0.0;
        }
    }
    for (int c = 0; c < 4; ++c) {
        int pivot = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::fabs(m[r][c]) > std::fabs(m[pivot][c])) pivot = r;
        if (std::fabs(m[pivot][c]) < 1e-30) return false;
        if (pivot != c)
            for (int k = 0; k < 8; ++k) std::swap(m[c][k], m[pivot][k]);
        double inv = 1.0 / m[c][c];
        for (int k = 0; k < 8; ++k) m[c][k] *= inv;
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            double f = m[r][c];
            if (f == 0.0) continue;
            for (int k = 0; k < 8; ++k) m[r][k] -= f * m[c][k];
        }
    }
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) (*out)(r, c) = static_cast<float>(m[r][c + 4]);
    return true;
}

Mat4 translate(Vec3f t) {
    Mat4 r;
    r.m[3][0] = t.x;
    r.m[3][1] = t.y;
    r.m[3][2] = t.z;
    return r;
}

Mat4 scale(Vec3f s) {
    Mat4 r;
    r.m[0][0] = s.x;
    r.m[1][1] = s.y;
    r.m[2][2] = s.z;
    return r;
}

Mat4 rotate(float angle, Vec3f axis) {
    // GL 2.1 §2.11.2, glRotate.
    Vec3f u = normalize(axis);
    float c = std::cos(angle), s = std::sin(angle), t = 1 - c;
    Mat4 r;
    r(0, 0) = u.x * u.x * t + c;
    r(0, 1) = u.x * u.y * t - u.z * s;
    r(0, 2) = u.x * u.z * t + u.y * s;
    r(1, 0) = u.y * u.x * t + u.z * s;
    r(1, 1) = u.y * u.y * t + c;
    r(1, 2) = u.y * u.z * t - u.x * s;
    r(2, 0) = u.z * u.x * t - u.y * s;
    r(2, 1) = u.z * u.y * t + u.x * s;
    r(2, 2) = u.z * u.z * t + c;
    return r;
}

Mat4 look_at(Vec3f eye, Vec3f center, Vec3f up) {
    Vec3f f = normalize(center - eye);
    Vec3f s = normalize(cross(f, up));
    Vec3f u = cross(s, f);
    Mat4 r;
    r(0, 0) = s.x; r(0, 1) = s.y; r(0, 2) = s.z;
    r(1, 0) = u.x; r(1, 1) = u.y; r(1, 2) = u.z;
    r(2, 0) = -f.x; r(2, 1) = -f.y; r(2, 2) = -f.z;
    return r * translate(-eye);
}

Mat4 frustum(float l, float r, float b, float t, float n, float f) {
    Mat4 m;
    m(0, 0) = 2 * n / (r - l);
    m(0, 2) = (r + l) / (r - l);
    m(1, 1) = 2 * n / (t - b);
    m(1, 2) = (t + b) / (t - b);
    m(2, 2) = -(f + n) / (f - n);
    m(2, 3) = -2 * f * n / (f - n);
    m(3, 2) = -1;
    m(3, 3) = 0;
    return m;
}

Mat4 perspective(float fovy, float aspect, float n, float f) {
    float t = n * std::tan(fovy * 0.5f);
    float r = t * aspect;
    return frustum(-r, r, -t, t, n, f);
}

Mat4 ortho(float l, float r, float b, float t, float n, float f) {
    Mat4 m;
    m(0, 0) = 2 / (r - l);
    m(0, 3) = -(r + l) / (r - l);
    m(1, 1) = 2 / (t - b);
    m(1, 3) = -(t + b) / (t - b);
    m(2, 2) = -2 / (f - n);
    m(2, 3) = -(f + n) / (f - n);
    return m;
}

}  // namespace candela
