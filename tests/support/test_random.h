// Random directions and the chi-square tail that several tests draw and test with the same way.
#pragma once

#include <cmath>
#include <random>

#include "candela/core/math.h"

namespace candela::testing {

// A uniformly distributed unit vector (a normalized Gaussian triple).
inline Vec3f random_unit(std::mt19937& rng) {
    std::normal_distribution<float> n;
    Vec3f v;
    do v = {n(rng), n(rng), n(rng)};
    while (dot(v, v) < 1e-6f);
    return normalize(v);
}

// The upper tail of the chi-square distribution with k degrees of freedom, by the Wilson–Hilferty
// cube-root normal approximation (accurate to ~1e-3 for k in the hundreds); 1 for k ≤ 0.
inline double chi2_upper_tail(double x, int k) {
    if (k <= 0) return 1;
    const double s = 2.0 / (9.0 * k);
    const double z = (std::cbrt(x / k) - (1 - s)) / std::sqrt(s);
    return 0.5 * std::erfc(z / std::sqrt(2.0));
}

}  // namespace candela::testing
