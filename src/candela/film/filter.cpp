#include "candela/film/filter.h"

#include <cmath>

namespace candela::film {

float mitchell_1d(float x, float b, float c) {
    x = std::fabs(x);
    if (x < 1)
        return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) /
               6;
    if (x < 2)
        return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x +
                (8 * b + 24 * c)) /
               6;
    return 0;
}

float Filter::eval_1d_shaped(float x) const {
    const float r = radius;
    if (!(std::fabs(x) <= r)) return 0;
    switch (kind) {
        case scene::FilterKind::kBox: return 1;
        case scene::FilterKind::kGaussian: {
            const float sigma = r / 3;
            auto g = [sigma](float v) {
                return std::exp(-v * v / (2 * sigma * sigma)) / (std::sqrt(2 * kPi) * sigma);
            };
            return std::max(0.0f, g(x) - g(r));
        }
        case scene::FilterKind::kMitchell: return mitchell_1d(2 * x / r);
    }
    return 0;
}

}  // namespace candela::film
