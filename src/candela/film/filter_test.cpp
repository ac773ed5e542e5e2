// Reconstruction filters against their definitions: Mitchell–Netravali's known values (16/18 at
// 0, 1/18 at 1, 0 at 2 for B = C = 1/3) and unit integral over its support, the Gaussian's
// integral against the closed form with erf, each filter's support ending at its radius.
#include "candela/film/filter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace candela::film {
namespace {

double integrate_1d(const Filter& f, int n = 20000) {
    const double r = f.radius, h = 2 * r / n;
    double s = 0;
    for (int i = 0; i < n; ++i) s += f.eval_1d(float(-r + (i + 0.5) * h));
    return s * h;
}

TEST(Filter, MitchellKnownValues) {
    EXPECT_NEAR(mitchell_1d(0), 16.0f / 18, 1e-6f);
    EXPECT_NEAR(mitchell_1d(1), 1.0f / 18, 1e-6f);
    EXPECT_NEAR(mitchell_1d(-1), 1.0f / 18, 1e-6f);
    EXPECT_NEAR(mitchell_1d(2), 0.0f, 1e-6f);
    EXPECT_EQ(mitchell_1d(2.5f), 0.0f);
    // Continuous at 1 from both pieces, negative lobe between 1 and 2.
    EXPECT_NEAR(mitchell_1d(0.9999f), mitchell_1d(1.0001f), 1e-3f);
    EXPECT_LT(mitchell_1d(1.5f), 0.0f);
    // ∫ over [−2, 2] = 1 for every B, C (it is a partition of unity); scaled to radius r the
    // filter's 1D integral is r/2.
    Filter m{scene::FilterKind::kMitchell, 2};
    EXPECT_NEAR(integrate_1d(m), 1.0, 1e-5);
    m.radius = 3;
    EXPECT_NEAR(integrate_1d(m), 1.5, 1e-5);
    EXPECT_NEAR(m.eval(0, 0), (16.0f / 18) * (16.0f / 18), 1e-6f);
    EXPECT_NEAR(m.eval(1.5f, 0), (1.0f / 18) * (16.0f / 18), 1e-6f);
    // Partition of unity: the weights at integer offsets sum to 1 wherever the sample lies.
    for (const float x : {0.0f, 0.25f, 0.5f, 0.8f}) {
        float sum = 0;
        for (int k = -3; k <= 3; ++k) sum += mitchell_1d(x + float(k));
        EXPECT_NEAR(sum, 1.0f, 1e-5f) << x;
    }
}

TEST(Filter, BoxIntegralAndSupport) {
    const Filter b{scene::FilterKind::kBox, 0.5f};
    EXPECT_NEAR(integrate_1d(b), 1.0, 1e-9);
    EXPECT_EQ(b.eval(0.49f, -0.49f), 1.0f);
    EXPECT_EQ(b.eval(0.51f, 0), 0.0f);
    const Filter wide{scene::FilterKind::kBox, 1.5f};
    EXPECT_NEAR(integrate_1d(wide), 3.0, 1e-9);
}

TEST(Filter, GaussianIntegralMatchesErf) {
    for (const float r : {1.0f, 1.5f, 2.5f}) {
        const Filter g{scene::FilterKind::kGaussian, r};
        // ∫_{−r}^{r} (g(x) − g(r)) dx = erf(r/(σ√2)) − 2r·g(r), σ = r/3.
        const double sigma = r / 3.0;
        const double gr = std::exp(-r * r / (2 * sigma * sigma)) / (std::sqrt(2 * M_PI) * sigma);
        const double want = std::erf(r / (sigma * std::sqrt(2.0))) - 2 * r * gr;
        EXPECT_NEAR(integrate_1d(g), want, 1e-5) << r;
        EXPECT_NEAR(g.eval_1d(r), 0.0f, 1e-6f);
        EXPECT_EQ(g.eval_1d(r * 1.01f), 0.0f);
        EXPECT_GT(g.eval_1d(0), g.eval_1d(0.5f * r));
        EXPECT_NEAR(g.eval(0.3f, 0.7f), g.eval_1d(0.3f) * g.eval_1d(0.7f), 1e-7f);
    }
}

}  // namespace
}  // namespace candela::film
