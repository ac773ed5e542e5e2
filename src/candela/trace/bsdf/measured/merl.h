// A MERL measured isotropic BRDF (Matusik, Pfister, Brand & McMillan, "A Data-Driven Reflectance
// Model", SIGGRAPH 2003; the format and lookup of MERL's BRDFRead.cpp). The .binary file is three
// little-endian int32 dimensions (90, 90, 180: θh, θd, φd), then 3·90·90·180 doubles, all red,
// then all green, then all blue, scaled by 1/1500, 1.15/1500 and 1.66/1500. The table is indexed
// by the Rusinkiewicz half/difference angles ("A New Change of Variables for Efficient BRDF
// Representation", EGWR 1998): θh with the square-root mapping √(θh/(π/2))·90 that puts more
// samples near the specular peak, θd linearly over [0, π/2), φd over [0, π) (reciprocity folds
// φd + π onto φd). Values are f (no cosine), per steradian; negative entries (unmeasured) read 0.
// Lookups are nearest-neighbour, as BRDFRead.cpp does. Local frame, z = the normal.
#pragma once

#include <string>
#include <vector>

#include "candela/core/math.h"

namespace candela::trace {

class Merl {
public:
    static constexpr int kThetaH = 90, kThetaD = 90, kPhiD = 180;
    static constexpr int kSize = kThetaH * kThetaD * kPhiD;

    // From the three channels' raw (unscaled) values, kSize each, in file order.
    explicit Merl(std::vector<double> raw);

    // f(wo, wi) for wo, wi in the upper hemisphere (0 elsewhere).
    Vec3f eval(Vec3f wo, Vec3f wi) const;

    // The table index of a direction pair (exposed for tests).
    static int index(Vec3f wo, Vec3f wi);

private:
    std::vector<float> rgb_;  // kSize × 3, scaled, interleaved per entry
};

}  // namespace candela::trace
