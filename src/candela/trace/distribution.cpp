#include "candela/trace/distribution.h"

#include <algorithm>
#include <cmath>

namespace candela::trace {

Distribution1D::Distribution1D(std::vector<float> f) : func_(std::move(f)), cdf_(func_.size() + 1) {
    const size_t n = func_.size();
    if (n == 0) return;
    // Accumulate in double so that a 2k-wide row of tiny values keeps its shape.
    double sum = 0;
    std::vector<double> c(n + 1, 0.0);
    for (size_t i = 0; i < n; ++i) {
        if (!(func_[i] > 0)) func_[i] = 0;  // negative or NaN bins cannot be sampled
        sum += double(func_[i]) / double(n);
        c[i + 1] = sum;
    }
    integral_ = float(sum);
    if (!(sum > 0)) {
        for (size_t i = 0; i <= n; ++i) cdf_[i] = float(double(i) / double(n));
        std::fill(func_.begin(), func_.end(), 1.0f);  // uniform: pdf 1
        return;
    }
    for (size_t i = 0; i <= n; ++i) cdf_[i] = float(c[i] / sum);
    cdf_[n] = 1;
}

float Distribution1D::probability(size_t i) const {
    return i < func_.size() ? cdf_[i + 1] - cdf_[i] : 0.0f;
}

size_t Distribution1D::sample_discrete(float u, float* probability) const {
    // The last i with cdf_[i] <= u, skipping zero-probability bins.
    const size_t n = func_.size();
    size_t i = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
    i = std::clamp<size_t>(i, 1, n) - 1;
    while (i + 1 < n && !(cdf_[i + 1] > cdf_[i])) ++i;
    while (i > 0 && !(cdf_[i + 1] > cdf_[i])) --i;
    if (probability) *probability = cdf_[i + 1] - cdf_[i];
    return i;
}

float Distribution1D::sample(float u, float* pdf, size_t* bin) const {
    const size_t n = func_.size();
    float p = 0;
    const size_t i = sample_discrete(u, &p);
    if (bin) *bin = i;
    const float total = integral_ > 0 ? integral_ : 1.0f;
    if (pdf) *pdf = func_[i] / total;
    float du = u - cdf_[i];
    if (p > 0) du /= p;
    const float x = (float(i) + std::clamp(du, 0.0f, 1.0f)) / float(n);
    return std::min(x, std::nextafter(1.0f, 0.0f));
}

float Distribution1D::pdf(float x) const {
    const size_t n = func_.size();
    if (n == 0 || !(x >= 0) || !(x < 1)) return 0;
    const size_t i = std::min(n - 1, size_t(x * float(n)));
    return func_[i] / (integral_ > 0 ? integral_ : 1.0f);
}

AliasTable::AliasTable(const std::vector<float>& w) : bins_(w.size()) {
    const size_t n = w.size();
    if (n == 0) return;
    double sum = 0;
    for (float x : w) sum += x > 0 ? double(x) : 0.0;
    // Each bin's share of the mean, n·p_i; bins under 1 ("small") are topped up by an alias
    // ("large") that gives away what they lack (Vose 1991).
    std::vector<double> share(n);
    for (size_t i = 0; i < n; ++i) {
        const double p = sum > 0 ? (w[i] > 0 ? double(w[i]) / sum : 0.0) : 1.0 / double(n);
        bins_[i].p = float(p);
        share[i] = p * double(n);
    }
    std::vector<uint32_t> small, large;
    for (size_t i = 0; i < n; ++i) (share[i] < 1 ? small : large).push_back(uint32_t(i));
    while (!small.empty() && !large.empty()) {
        const uint32_t s = small.back(), l = large.back();
        small.pop_back();
        bins_[s].q = float(share[s]);
        bins_[s].alias = l;
        share[l] -= 1 - share[s];
        if (share[l] < 1) {
            large.pop_back();
            small.push_back(l);
        }
    }
    // What is left is 1 up to rounding: those bins keep their own index.
    for (uint32_t i : small) bins_[i].q = 1, bins_[i].alias = i;
    for (uint32_t i : large) bins_[i].q = 1, bins_[i].alias = i;
}

Distribution2D::Distribution2D(const std::vector<float>& f, int nu, int nv) {
    conditional_.reserve(size_t(nv));
    std::vector<float> rows(static_cast<size_t>(nv));
    for (int v = 0; v < nv; ++v) {
        conditional_.emplace_back(
            std::vector<float>(f.begin() + ptrdiff_t(v) * nu, f.begin() + ptrdiff_t(v + 1) * nu));
        rows[size_t(v)] = conditional_.back().integral();
    }
    marginal_ = Distribution1D(std::move(rows));
}

Vec2f Distribution2D::sample(Vec2f u, float* pdf) const {
    float pv = 0, pu = 0;
    size_t row = 0;
    const float v = marginal_.sample(u.y, &pv, &row);
    const float x = conditional_[row].sample(u.x, &pu, nullptr);
    if (pdf) *pdf = pu * pv;
    return {x, v};
}

float Distribution2D::pdf(Vec2f p) const {
    if (conditional_.empty() || !(p.y >= 0) || !(p.y < 1)) return 0;
    const size_t row = std::min(conditional_.size() - 1, size_t(p.y * float(conditional_.size())));
    return marginal_.pdf(p.y) * conditional_[row].pdf(p.x);
}

}  // namespace candela::trace
