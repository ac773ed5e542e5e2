// Small fixed-size vector and matrix types for rendering: float32, plain structs.
// Matrices are 4x4, column-major as in OpenGL (m[col][row]); points are column vectors, p' = M p.
// Angles are radians here; scene files speak degrees and convert at load time.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace candela {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;

inline constexpr float radians(float deg) { return deg * (kPi / 180.0f); }
inline constexpr float degrees(float rad) { return rad * (180.0f / kPi); }

struct Vec2f {
    float x = 0, y = 0;
    constexpr Vec2f() = default;
    constexpr Vec2f(float x_, float y_) : x(x_), y(y_) {}
    constexpr float operator[](int i) const { return i == 0 ? x : y; }
    constexpr float& operator[](int i) { return i == 0 ? x : y; }
};
inline constexpr Vec2f operator+(Vec2f a, Vec2f b) { return {a.x + b.x, a.y + b.y}; }
inline constexpr Vec2f operator-(Vec2f a, Vec2f b) { return {a.x - b.x, a.y - b.y}; }
inline constexpr Vec2f operator*(Vec2f a, float s) { return {a.x * s, a.y * s}; }
inline constexpr Vec2f operator*(float s, Vec2f a) { return {a.x * s, a.y * s}; }

struct Vec3f {
    float x = 0, y = 0, z = 0;
    constexpr Vec3f() = default;
    constexpr Vec3f(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit Vec3f(float s) : x(s), y(s), z(s) {}
    constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr Vec3f& operator+=(Vec3f b) { x += b.x; y += b.y; z += b.z; return *this; }
    constexpr Vec3f& operator-=(Vec3f b) { x -= b.x; y -= b.y; z -= b.z; return *this; }
    constexpr Vec3f& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
    constexpr Vec3f& operator*=(Vec3f b) { x *= b.x; y *= b.y; z *= b.z; return *this; }
};
inline constexpr Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline constexpr Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline constexpr Vec3f operator-(Vec3f a) { return {-a.x, -a.y, -a.z}; }
inline constexpr Vec3f operator*(Vec3f a, Vec3f b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline constexpr Vec3f operator*(Vec3f a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline constexpr Vec3f operator*(float s, Vec3f a) { return {a.x * s, a.y * s, a.z * s}; }
inline constexpr Vec3f operator/(Vec3f a, float s) { return a * (1.0f / s); }
inline constexpr bool operator==(Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
inline constexpr float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline constexpr Vec3f cross(Vec3f a, Vec3f b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3f a) { return std::sqrt(dot(a, a)); }
// Returns the zero vector for a zero-length input instead of NaNs.
inline Vec3f normalize(Vec3f a) {
    float l = length(a);
    return l > 0 ? a / l : Vec3f{};
}
inline Vec3f min(Vec3f a, Vec3f b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3f max(Vec3f a, Vec3f b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
inline Vec3f clamp01(Vec3f a) {
    return {std::clamp(a.x, 0.0f, 1.0f), std::clamp(a.y, 0.0f, 1.0f), std::clamp(a.z, 0.0f, 1.0f)};
}
inline constexpr Vec3f lerp(Vec3f a, Vec3f b, float t) { return a + (b - a) * t; }
inline bool is_finite(Vec3f a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }
inline float max_component(Vec3f a) { return std::max(a.x, std::max(a.y, a.z)); }
// The luminance Y of a linear RGB colour (Rec.709 / sRGB primaries).
inline constexpr float luminance(Vec3f c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

struct Vec4f {
    float x = 0, y = 0, z = 0, w = 0;
    constexpr Vec4f() = default;
    constexpr Vec4f(float x_, float y_, float z_, float w_) : x(x_), y(y_), z(z_), w(w_) {}
    constexpr Vec4f(Vec3f v, float w_) : x(v.x), y(v.y), z(v.z), w(w_) {}
    constexpr Vec3f xyz() const { return {x, y, z}; }
    constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
    constexpr float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
};
inline constexpr Vec4f operator+(Vec4f a, Vec4f b) { return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w}; }
inline constexpr Vec4f operator-(Vec4f a, Vec4f b) { return {a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w}; }
inline constexpr Vec4f operator*(Vec4f a, float s) { return {a.x * s, a.y * s, a.z * s, a.w * s}; }
inline constexpr Vec4f lerp(Vec4f a, Vec4f b, float t) { return a + (b - a) * t; }

// Column-major 4x4 matrix: m[c][r] is row r of column c, exactly OpenGL's memory layout.
struct Mat4 {
    float m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

    static Mat4 identity() { return {}; }
    static Mat4 from_column_major(const float* v);
    float operator()(int row, int col) const { return m[col][row]; }
    float& operator()(int row, int col) { return m[col][row]; }
};

Mat4 operator*(const Mat4& a, const Mat4& b);
bool operator==(const Mat4& a, const Mat4& b);
// The per-ray and per-vertex transforms are inline: they run for every camera ray and every
// transformed shape test.
inline Vec4f operator*(const Mat4& a, Vec4f v) {
    Vec4f r;
    for (int row = 0; row < 4; ++row)
        r[row] = a.m[0][row] * v.x + a.m[1][row] * v.y + a.m[2][row] * v.z + a.m[3][row] * v.w;
    return r;
}
// w = 1, divides by the resulting w.
inline Vec3f transform_point(const Mat4& a, Vec3f p) {
    const Vec4f r = a * Vec4f(p, 1.0f);
    if (r.w != 1.0f && r.w != 0.0f) return r.xyz() / r.w;
    return r.xyz();
}
// The upper 3x3 only.
inline Vec3f transform_vector(const Mat4& a, Vec3f v) { return (a * Vec4f(v, 0.0f)).xyz(); }
// Normals map with the inverse transpose of the matrix that maps points (GL 2.1 §2.11.3).
inline Vec3f transform_normal(const Mat4& inv, Vec3f n) {
    // (inv^T) n: row r of the transpose is column r of inv.
    return {inv.m[0][0] * n.x + inv.m[0][1] * n.y + inv.m[0][2] * n.z,
            inv.m[1][0] * n.x + inv.m[1][1] * n.y + inv.m[1][2] * n.z,
            inv.m[2][0] * n.x + inv.m[2][1] * n.y + inv.m[2][2] * n.z};
}
Mat4 transpose(const Mat4& a);
// Returns false (and leaves out untouched) when a is singular.
bool invert(const Mat4& a, Mat4* out);

Mat4 translate(Vec3f t);
Mat4 scale(Vec3f s);
Mat4 rotate(float angle_rad, Vec3f axis);  // glRotate semantics: counter-clockwise about axis
Mat4 look_at(Vec3f eye, Vec3f center, Vec3f up);  // gluLookAt: eye_from_world
Mat4 perspective(float fovy_rad, float aspect, float z_near, float z_far);  // gluPerspective
Mat4 frustum(float l, float r, float b, float t, float n, float f);          // glFrustum
Mat4 ortho(float l, float r, float b, float t, float n, float f);            // glOrtho

struct Bounds3f {
    Vec3f lo{INFINITY, INFINITY, INFINITY};
    Vec3f hi{-INFINITY, -INFINITY, -INFINITY};
    void extend(Vec3f p) { lo = min(lo, p); hi = max(hi, p); }
    void extend(const Bounds3f& b) { lo = min(lo, b.lo); hi = max(hi, b.hi); }
    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    Vec3f center() const { return (lo + hi) * 0.5f; }
    Vec3f diagonal() const { return hi - lo; }
};

}  // namespace candela
