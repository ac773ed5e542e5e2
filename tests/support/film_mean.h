// The mean colour of a film's pixels, summed in double: what tests compare between methods.
#pragma once

#include "candela/core/math.h"
#include "candela/film/film.h"

namespace candela::testing {

inline Vec3f film_mean(const film::Film& f) {
    double sum[3] = {0, 0, 0};
    for (const Vec3f& v : f.rgb)
        for (int c = 0; c < 3; ++c) sum[c] += v[c];
    const double n = f.rgb.empty() ? 1.0 : double(f.rgb.size());
    return {float(sum[0] / n), float(sum[1] / n), float(sum[2] / n)};
}

}  // namespace candela::testing
