// Piecewise-constant distributions for importance sampling (Pharr, Jakob & Humphreys, "Physically
// Based Rendering", 4th ed., §A.4.2 "PiecewiseConstant1D" and §A.5 "PiecewiseConstant2D"): a
// function tabulated on n equal bins of [0, 1) is sampled by inverting its CDF, giving pdf
// f(x)/∫f; the 2D version samples a row from the marginal (the rows' integrals) and then a column
// from that row's conditional. Built once per scene; sampling allocates nothing.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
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

// Walker's alias method (Walker, "An Efficient Method for Generating Discrete Random Variables
// with General Distributions", ACM TOMS 3(3), 1977; Vose's construction, IEEE TSE 17(9), 1991;
// pbrt-v4 §A.1 "AliasTable"): a discrete distribution sampled in constant time, one bin chosen by
// u·n and then either it or its alias by the fraction left over — for choosing among many
// lights or triangles per sample, where a CDF's binary search costs a branch per level.
class AliasTable {
public:
    AliasTable() = default;
    // w: non-negative weights. An all-zero (or empty of positive values) w samples uniformly.
    explicit AliasTable(const std::vector<float>& w);

    size_t size() const { return bins_.size(); }
    // The probability of index i: w_i / Σw.
    float probability(size_t i) const { return i < bins_.size() ? bins_[i].p : 0.0f; }
    // An index with probability probability(i) for u uniform in [0, 1); *remapped (if given)
    // receives a fresh uniform in [0, 1) from what of u the choice did not use.
    size_t sample(float u, float* remapped = nullptr) const {
        const size_t n = bins_.size();
        const float x = u * float(n);
        const size_t k = std::min(size_t(x), n - 1);
        const float f = std::min(x - float(k), 0.99999994f);  // uniform in [0, 1) within bin k
        const Bin& b = bins_[k];
        if (f < b.q) {
            if (remapped) *remapped = std::min(f / b.q, 0.99999994f);
            return k;
        }
        if (remapped) *remapped = std::min((f - b.q) / (1 - b.q), 0.99999994f);
        return b.alias;
    }

private:
    struct Bin {
        float q = 1;     // the chance that bin k keeps its own index
        float p = 0;     // probability(k)
        uint32_t alias = 0;
    };
    std::vector<Bin> bins_;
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
