// Error of a rendered image against a reference, both linear RGB films of one size (film.h):
// the mean difference per channel and the relative mean squared error. Linear values, before
// exposure and tone mapping; no file is touched. The perceptual metric is film/flip.h.
#pragma once

#include <array>

#include "candela/film/film.h"

namespace candela::film {

// ε of rel_mse: keeps the ratio finite where the reference is black, and makes errors in very
// dark pixels (r ≪ 0.1) count as absolute rather than relative errors.
inline constexpr double kRelMseEpsilon = 0.01;

// mean over pixels of (image − reference), per channel (R, G, B): the bias of a method.
std::array<double, 3> mean_difference(const Film& image, const Film& reference);

// Relative MSE: the mean over pixels and channels of (x − r)² / (r² + ε), per channel c of each
// pixel: x = image, r = reference (Rousselle et al. 2011 use the same ratio).
double rel_mse(const Film& image, const Film& reference, double epsilon = kRelMseEpsilon);

}  // namespace candela::film
