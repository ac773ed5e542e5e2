#include "candela/film/flip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "candela/core/error.h"
#include "candela/film/film.h"

namespace candela::film {

namespace {

constexpr double kPiD = 3.14159265358979323846;

// Linear Rec.709 RGB ↔ CIE XYZ (D65), the matrix of the reference implementation; the white
// (1, 1, 1) maps to its row sums.
constexpr double kRgbToXyz[3][3] = {
    {10135552.0 / 24577794, 8788810.0 / 24577794, 4435075.0 / 24577794},
    {2613072.0 / 12288897, 8788810.0 / 12288897, 887015.0 / 12288897},
    {1425312.0 / 73733382, 8788810.0 / 73733382, 70074185.0 / 73733382}};
constexpr double kXyzToRgb[3][3] = {{3.241003275, -1.537398934, -0.498615861},
                                    {-0.969224334, 1.875930071, 0.041554224},
                                    {0.055639423, -0.204011202, 1.057148933}};
constexpr double kWhite[3] = {0.950428545, 1.0, 1.088900371};

using V3 = std::array<double, 3>;

V3 mul(const double m[3][3], const V3& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

// sRGB display value → linear (IEC 61966-2-1).
double srgb_to_linear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// XYZ → YyCxCz, the linearized CIELAB-like opponent space (Zhang and Wandell 1997).
V3 xyz_to_ycxcz(const V3& xyz) {
    const double x = xyz[0] / kWhite[0], y = xyz[1] / kWhite[1], z = xyz[2] / kWhite[2];
    return {116 * y - 16, 500 * (x - y), 200 * (y - z)};
}
V3 ycxcz_to_xyz(const V3& c) {
    const double y = (c[0] + 16) / 116;
    return {(y + c[1] / 500) * kWhite[0], y * kWhite[1], (y - c[2] / 200) * kWhite[2]};
}

// Linear RGB → CIELAB (D65), then the Hunt adjustment: chroma scales with lightness.
V3 linear_rgb_to_hunt_lab(const V3& rgb) {
    const V3 xyz = mul(kRgbToXyz, rgb);
    constexpr double d = 6.0 / 29;
    double f[3];
    for (int i = 0; i < 3; ++i) {
        const double t = xyz[i] / kWhite[i];
        f[i] = t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29;
    }
    const double L = 116 * f[1] - 16, a = 500 * (f[0] - f[1]), b = 200 * (f[1] - f[2]);
    return {L, 0.01 * L * a, 0.01 * L * b};
}

double hyab(const V3& p, const V3& q) {
    return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]);
}

constexpr double kQc = 0.7, kQf = 0.5, kPc = 0.4, kPt = 0.95;

// One plane of floats, row 0 at the top.
using Plane = std::vector<float>;

// Correlation with a 1-D kernel of radius r along x (dx = 1) or y, the border replicated.
Plane filter_1d(const Plane& in, int w, int h, const std::vector<double>& k, bool along_x) {
    const int r = int(k.size() / 2);
    Plane out(in.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int i = -r; i <= r; ++i) {
                const int xi = along_x ? std::clamp(x + i, 0, w - 1) : x;
                const int yi = along_x ? y : std::clamp(y + i, 0, h - 1);
                s += k[i + r] * in[size_t(yi) * w + xi];
            }
            out[size_t(y) * w + x] = float(s);
        }
    return out;
}

Plane separable(const Plane& in, int w, int h, const std::vector<double>& kx,
                const std::vector<double>& ky) {
    return filter_1d(filter_1d(in, w, h, kx, true), w, h, ky, false);
}

// The contrast sensitivity filter of one opponent channel (the paper's eq. 2 in the spatial
// domain): s(x) = a1·√(π/b1)·exp(−π²x²/b1) + a2·√(π/b2)·exp(−π²x²/b2), x in degrees, normalized
// to sum 1 over the (2r + 1)² window. It is the sum of two separable terms, filtered one by one.
struct Csf {
    double a1, b1, a2, b2;
};
constexpr Csf kCsfA{1, 0.0047, 0, 1e-5}, kCsfRg{1, 0.0053, 0, 1e-5},
    kCsfBy{34.1, 0.04, 13.5, 0.025};

Plane csf_filter(const Plane& in, int w, int h, const Csf& c, float ppd) {
    // One window for all channels, from the widest of the Gaussians (b = 0.04).
    const double b_max = std::max({kCsfA.b1, kCsfA.b2, kCsfRg.b1, kCsfRg.b2, kCsfBy.b1, kCsfBy.b2});
    const int r = int(std::ceil(3 * std::sqrt(b_max / (2 * kPiD * kPiD)) * ppd));
    const double dx = 1.0 / ppd;
    std::vector<double> g1(2 * r + 1), g2(2 * r + 1);
    double s1 = 0, s2 = 0;
    for (int i = -r; i <= r; ++i) {
        const double x2 = (i * dx) * (i * dx);
        g1[i + r] = std::exp(-kPiD * kPiD * x2 / c.b1);
        g2[i + r] = std::exp(-kPiD * kPiD * x2 / c.b2);
        s1 += g1[i + r];
        s2 += g2[i + r];
    }
    const double w1 = c.a1 * std::sqrt(kPiD / c.b1), w2 = c.a2 * std::sqrt(kPiD / c.b2);
    const double total = w1 * s1 * s1 + w2 * s2 * s2;  // the 2-D kernel's sum
    Plane out = separable(in, w, h, g1, g1);
    for (float& v : out) v = float(v * (w1 / total));
    if (w2 > 0) {
        const Plane second = separable(in, w, h, g2, g2);
        for (size_t i = 0; i < out.size(); ++i) out[i] += float(second[i] * (w2 / total));
    }
    return out;
}

// Feature detection: the x-derivative kernel is f(x)·g(y), g a Gaussian of σ = ½·0.082°·ppd
// pixels and f = −x·g (edges) or (x²/σ² − 1)·g (points), its positive weights normalized to sum
// 1 and its negative ones to −1 (the 2-D sums factor into f's and g's). The y kernel is its
// transpose. Returns the magnitude ‖(Fx, Fy)‖ per pixel.
Plane feature_magnitude(const Plane& y, int w, int h, float ppd, bool points) {
    const double sd = 0.5 * 0.082 * ppd;
    const int r = int(std::ceil(3 * sd));
    std::vector<double> f(2 * r + 1), g(2 * r + 1);
    double pos = 0, neg = 0, gs = 0;
    for (int i = -r; i <= r; ++i) {
        const double gi = std::exp(-double(i) * i / (2 * sd * sd));
        g[i + r] = gi;
        gs += gi;
        f[i + r] = points ? (double(i) * i / (sd * sd) - 1) * gi : -double(i) * gi;
        (f[i + r] > 0 ? pos : neg) += f[i + r];
    }
    // K = f(x)·g(y): its positive sum is pos·Σg, its negative sum neg·Σg.
    for (double& v : f) v = v > 0 ? v / (pos * gs) : v < 0 ? v / (-neg * gs) : 0;
    const Plane fx = separable(y, w, h, f, g), fy = separable(y, w, h, g, f);
    Plane out(y.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = std::hypot(fx[i], fy[i]);
    return out;
}

}  // namespace

double FlipMaps::mean() const {
    double s = 0;
    for (float v : flip) s += v;
    return flip.empty() ? 0.0 : s / double(flip.size());
}

FlipMaps ldr_flip(const std::vector<Vec3f>& reference, const std::vector<Vec3f>& test, int width,
                  int height, float ppd) {
    if (width < 1 || height < 1 || reference.size() != size_t(width) * height ||
        test.size() != reference.size())
        throw Error("ldr_flip: the images must both be " + std::to_string(width) + "x" +
                    std::to_string(height) + " (" + std::to_string(reference.size()) + " and " +
                    std::to_string(test.size()) + " pixels given)");
    if (!(ppd > 0)) throw Error("ldr_flip: pixels per degree must be positive");
    const size_t n = reference.size();

    // Both images in YyCxCz, one plane per channel.
    auto opponent = [&](const std::vector<Vec3f>& img) {
        std::array<Plane, 3> p{Plane(n), Plane(n), Plane(n)};
        for (size_t i = 0; i < n; ++i) {
            V3 lin;
            for (int c = 0; c < 3; ++c) lin[c] = srgb_to_linear(std::clamp(img[i][c], 0.0f, 1.0f));
            const V3 o = xyz_to_ycxcz(mul(kRgbToXyz, lin));
            for (int c = 0; c < 3; ++c) p[c][i] = float(o[c]);
        }
        return p;
    };
    const std::array<Plane, 3> ref = opponent(reference), tst = opponent(test);

    // Colour pipeline.
    auto filtered_lab = [&](const std::array<Plane, 3>& p) {
        const Plane a = csf_filter(p[0], width, height, kCsfA, ppd);
        const Plane rg = csf_filter(p[1], width, height, kCsfRg, ppd);
        const Plane by = csf_filter(p[2], width, height, kCsfBy, ppd);
        std::vector<V3> lab(n);
        for (size_t i = 0; i < n; ++i) {
            V3 rgb = mul(kXyzToRgb, ycxcz_to_xyz({a[i], rg[i], by[i]}));
            for (double& v : rgb) v = std::clamp(v, 0.0, 1.0);
            lab[i] = linear_rgb_to_hunt_lab(rgb);
        }
        return lab;
    };
    const std::vector<V3> lab_r = filtered_lab(ref), lab_t = filtered_lab(tst);
    const double cmax =
        std::pow(hyab(linear_rgb_to_hunt_lab({0, 1, 0}), linear_rgb_to_hunt_lab({0, 0, 1})), kQc);
    const double pccmax = kPc * cmax;

    // Feature pipeline, on the unfiltered achromatic channel normalized to Y/Yn.
    auto normalized_y = [&](const std::array<Plane, 3>& p) {
        Plane y(n);
        for (size_t i = 0; i < n; ++i) y[i] = (p[0][i] + 16) / 116;
        return y;
    };
    const Plane y_r = normalized_y(ref), y_t = normalized_y(tst);
    const Plane edge_r = feature_magnitude(y_r, width, height, ppd, false);
    const Plane edge_t = feature_magnitude(y_t, width, height, ppd, false);
    const Plane point_r = feature_magnitude(y_r, width, height, ppd, true);
    const Plane point_t = feature_magnitude(y_t, width, height, ppd, true);

    FlipMaps out;
    out.width = width;
    out.height = height;
    out.colour.resize(n);
    out.feature.resize(n);
    out.flip.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const double e = std::pow(hyab(lab_r[i], lab_t[i]), kQc);
        const double ec =
            e < pccmax ? kPt / pccmax * e : kPt + (e - pccmax) / (cmax - pccmax) * (1 - kPt);
        const double df =
            std::max(std::abs(edge_r[i] - edge_t[i]), std::abs(point_r[i] - point_t[i]));
        const double f = std::pow(df / std::sqrt(2.0), kQf);
        out.colour[i] = float(ec);
        out.feature[i] = float(f);
        out.flip[i] = float(std::pow(ec, 1 - f));
    }
    return out;
}

std::vector<Vec3f> unit_rgb(const std::vector<uint8_t>& rgb8) {
    std::vector<Vec3f> out(rgb8.size() / 3);
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = Vec3f(rgb8[3 * i], rgb8[3 * i + 1], rgb8[3 * i + 2]) / 255.0f;
    return out;
}

Vec3f magma(float t) {
    // matplotlib's magma (van der Walt and Smith, CC0) at entries 0, 16, …, 240, 255 of its
    // 256; linear between them (within 1/255 of the full table).
    struct Node {
        float index;
        Vec3f c;
    };
    static constexpr Node kNodes[] = {
        {0, {0.001462f, 0.000466f, 0.013866f}},   {16, {0.039608f, 0.031090f, 0.133515f}},
        {32, {0.113094f, 0.065492f, 0.276784f}},  {48, {0.211718f, 0.061992f, 0.418647f}},
        {64, {0.316654f, 0.071690f, 0.485380f}},  {80, {0.414709f, 0.110431f, 0.504662f}},
        {96, {0.512831f, 0.148179f, 0.507648f}},  {112, {0.613617f, 0.181811f, 0.498536f}},
        {128, {0.716387f, 0.214982f, 0.475290f}}, {144, {0.816914f, 0.255895f, 0.436461f}},
        {160, {0.904281f, 0.319610f, 0.388137f}}, {176, {0.960949f, 0.418323f, 0.359630f}},
        {192, {0.986700f, 0.535582f, 0.382210f}}, {208, {0.996096f, 0.653659f, 0.446213f}},
        {224, {0.996898f, 0.769591f, 0.534892f}}, {240, {0.992440f, 0.884330f, 0.640099f}},
        {255, {0.987053f, 0.991438f, 0.749504f}},
    };
    const float x = std::clamp(std::isfinite(t) ? t : 1.0f, 0.0f, 1.0f) * 255.0f;
    size_t k = 0;
    while (k + 2 < std::size(kNodes) && x > kNodes[k + 1].index) ++k;
    const float u = (x - kNodes[k].index) / (kNodes[k + 1].index - kNodes[k].index);
    return kNodes[k].c * (1 - u) + kNodes[k + 1].c * u;
}

}  // namespace candela::film
