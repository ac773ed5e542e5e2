// The alias table against its definition: over a fine, evenly spaced sweep of u (sample() is
// piecewise constant in u, so the sweep's frequencies are its probabilities up to the spacing)
// every index comes up in proportion to its weight, zero weights never, and the remapped uniform
// of each index is itself uniform — what the light sampler relies on to reuse it.
#include "candela/trace/distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "candela/trace/sampler.h"

namespace candela::trace {
namespace {

TEST(AliasTable, FrequenciesAreTheWeights) {
    uint64_t z = 3;
    for (const size_t n : {size_t(1), size_t(2), size_t(3), size_t(7), size_t(64), size_t(1000)}) {
        std::vector<float> w(n);
        double sum = 0;
        for (size_t i = 0; i < n; ++i) {
            z = mix64(z);
            // A spread of magnitudes, and some zeros.
            w[i] = (z & 7) == 0 ? 0.0f : float(z >> 40) * 0x1p-24f * float(1 << (z & 15));
            sum += w[i];
        }
        if (!(sum > 0)) w[0] = 1, sum = 1;
        const AliasTable t(w);
        ASSERT_EQ(t.size(), n);
        const size_t m = n * 4096;
        std::vector<double> count(n, 0.0);
        std::vector<std::vector<int>> remap(n, std::vector<int>(8, 0));
        std::vector<std::vector<bool>> piece(n, std::vector<bool>(n, false));  // [index][bin]
        for (size_t j = 0; j < m; ++j) {
            float r = -1;
            const float u = (float(j) + 0.5f) / float(m);
            const size_t i = t.sample(u, &r);
            ASSERT_LT(i, n);
            ASSERT_GE(r, 0.0f);
            ASSERT_LT(r, 1.0f);
            count[i] += 1;
            ++remap[i][size_t(r * 8)];
            piece[i][std::min(size_t(u * float(n)), n - 1)] = true;
        }
        for (size_t i = 0; i < n; ++i) {
            const double p = w[i] / sum;
            EXPECT_NEAR(t.probability(i), p, 1e-6 + 1e-5 * p) << "n " << n << " i " << i;
            // Index i comes from its own bin and `pieces` intervals of u (the sweep may miss a
            // thin one), each off by at most a sweep step at either end.
            double pieces = 0;
            for (bool b : piece[i]) pieces += b;
            EXPECT_NEAR(count[i] / double(m), p, 2 * (pieces + 1) / double(m)) << n << " " << i;
            if (w[i] == 0) {
                EXPECT_EQ(count[i], 0) << n << " " << i;
            }
            // The remapped uniform, in eighths: each piece is even up to a step per eighth.
            if (count[i] > 0) {
                for (int c : remap[i])
                    EXPECT_NEAR(c / count[i], 0.125, 1e-3 + 2 * pieces / count[i]) << n << " " << i;
            }
        }
    }
}

TEST(AliasTable, AllZeroIsUniform) {
    const AliasTable t(std::vector<float>(4, 0.0f));
    for (size_t i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(t.probability(i), 0.25f);
    EXPECT_EQ(t.sample(0.1f), 0u);
    EXPECT_EQ(t.sample(0.9f), 3u);
    EXPECT_EQ(t.sample(0.99999994f), 3u);
}

}  // namespace
}  // namespace candela::trace
