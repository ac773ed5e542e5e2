#include "candela/trace/bsdf/measured/merl.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "candela/core/error.h"

namespace candela::trace {

namespace {

constexpr double kRedScale = 1.0 / 1500.0, kGreenScale = 1.15 / 1500.0, kBlueScale = 1.66 / 1500.0;

int clamp_index(int i, int n) { return std::clamp(i, 0, n - 1); }

}  // namespace

Merl::Merl(std::vector<double> raw) : rgb_(size_t(kSize) * 3, 0.0f) {
    if (raw.size() != size_t(kSize) * 3) throw Error("MERL BRDF: the table has the wrong size");
    const double scale[3] = {kRedScale, kGreenScale, kBlueScale};
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < kSize; ++i)
            rgb_[size_t(i) * 3 + c] = float(std::max(0.0, raw[size_t(c) * kSize + i] * scale[c]));
}

int Merl::index(Vec3f wo, Vec3f wi) {
    // Rusinkiewicz's change of variables (BRDFRead.cpp, std_coords_to_half_diff_coords): the half
    // vector's angles, then wi rotated by −φh about the normal and −θh about the binormal.
    const Vec3f h = normalize(wo + wi);
    const double theta_h = std::acos(std::clamp(double(h.z), -1.0, 1.0));
    const double phi_h = std::atan2(double(h.y), double(h.x));
    const double cp = std::cos(-phi_h), sp = std::sin(-phi_h);
    const double x1 = wi.x * cp - wi.y * sp, y1 = wi.x * sp + wi.y * cp, z1 = wi.z;
    const double ct = std::cos(-theta_h), st = std::sin(-theta_h);
    const double dx = x1 * ct + z1 * st, dy = y1, dz = z1 * ct - x1 * st;
    const double theta_d = std::acos(std::clamp(dz, -1.0, 1.0));
    double phi_d = std::atan2(dy, dx);
    if (phi_d < 0) phi_d += M_PI;

    int ih = 0;
    if (theta_h > 0) ih = int(std::sqrt(theta_h / (M_PI / 2) * kThetaH * kThetaH));
    ih = clamp_index(ih, kThetaH);
    const int id = clamp_index(int(theta_d / (M_PI / 2) * kThetaD), kThetaD);
    const int ip = clamp_index(int(phi_d / M_PI * kPhiD), kPhiD);
    return ip + id * kPhiD + ih * kPhiD * kThetaD;
}

Vec3f Merl::eval(Vec3f wo, Vec3f wi) const {
    if (!(wo.z > 0) || !(wi.z > 0)) return Vec3f(0);
    const float* p = &rgb_[size_t(index(wo, wi)) * 3];
    return {p[0], p[1], p[2]};
}

}  // namespace candela::trace
