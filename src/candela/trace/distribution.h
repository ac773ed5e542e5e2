// Piecewise-constant distributions for importance sampling (Pharr, Jakob & Humphreys, "Physically
// Based Rendering", 4th ed., §A.4.2 "PiecewiseConstant1D" and §A.5 "PiecewiseConstant2D"): a
// function tabulated on n equal bins of [0, 1) is sampled by inverting its CDF, giving pdf
// f(x)/∫f; the 2D version samples a row from the marginal (the rows' integrals) and then a column
// from that row's conditional. Built once per scene; sampling allocates nothing.
#pragma once

#include <cstddef>
#include <vector>

#include "candela/core/math.h"

namespace candela::trace {

class Distribution1D {
public:
    Distribution1D() = default;
    // f: non-negative bin values. An all-zero f samples uniformly.
    explicit Distribution1D(std::vector<float> f);

    size_t size() const { return func_.size(); }
    float integral() const { return integral_; }
    // A point x in [0, 1) with density pdf = f(bin)/∫f; *bin receives the bin.
    float sample(float u, float* pdf, size_t* bin) const;
    // The density at x in [0, 1).
    float pdf(float x) const;
    // For discrete use: the probability of bin i and sampling a bin with it.
    float probability(size_t i) const;
    size_t sample_discrete(float u, float* probability) const;

private:
    std::vector<float> func_, cdf_;  // cdf_: size + 1 entries, cdf_[0] = 0, cdf_[n] = 1
    float integral_ = 0;
};

class Distribution2D {
public:
    Distribution2D() = default;
    // f: nu × nv values, row-major (v the row, u the column), on [0, 1)².
    Distribution2D(const std::vector<float>& f, int nu, int nv);

    // (u, v) in [0, 1)² with density pdf over [0, 1)².
    Vec2f sample(Vec2f u, float* pdf) const;
    float pdf(Vec2f p) const;
    float integral() const { return marginal_.integral(); }

private:
    std::vector<Distribution1D> conditional_;  // one per row
    Distribution1D marginal_;
};

}  // namespace candela::trace
