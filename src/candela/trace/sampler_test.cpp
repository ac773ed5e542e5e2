// The Owen-scrambled Sobol sampler (Burley 2020) against the properties it is built for: the
// first 2^k samples of a pixel's 2D pairs form a (0, k, 2)-net (every elementary interval of
// area 2^−k holds exactly one point), for the camera pair and padded pairs alike; pixels and
// dimensions are decorrelated by their scrambles; and on a smooth integrand its error at 256
// samples is far below independent sampling's.
#include "candela/trace/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace candela::trace {
namespace {

TEST(Sampler, SobolDirectionNumbers) {
    // Dimension 1's first points (Joe–Kuo's second dimension): 0, 1/2, 3/4, 1/4, 5/8, 1/8, ...
    const double want[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
    for (uint32_t i = 0; i < 8; ++i) EXPECT_EQ(sobol_dim1(i) * 0x1p-32, want[i]) << i;
    EXPECT_EQ(sobol_dim0(1) * 0x1p-32, 0.5);
    EXPECT_EQ(sobol_dim0(3) * 0x1p-32, 0.75);
    EXPECT_EQ(reverse_bits(1u), 0x80000000u);
    EXPECT_EQ(reverse_bits(0x12345678u), 0x1E6A2C48u);
}

// The byte tables are the loop's sobol_dim1, bit-reversed, and reverse_bits is the bit-by-bit
// reversal, for every bit pattern tried.
TEST(Sampler, SobolDim1TablesAgreeWithTheLoop) {
    uint64_t z = 1;
    for (int i = 0; i < 100000; ++i) {
        z = mix64(z);
        const uint32_t index = i < 256 ? uint32_t(i) : uint32_t(z);
        ASSERT_EQ(kSobolDim1Tables.reversed(index), reverse_bits(sobol_dim1(index))) << index;
        uint32_t r = 0;  // reverse_bits, one bit at a time
        for (int k = 0; k < 32; ++k) r |= ((index >> k) & 1u) << (31 - k);
        ASSERT_EQ(reverse_bits(index), r) << index;
    }
}

// The sampler's numbers are the textbook composition (Burley 2020: shuffle the index by a nested
// uniform scramble, then Owen-scramble each Sobol coordinate; the independent hash of the key and
// the dimension) — the shortcuts it takes (cancelled reversals, the dimension-1 tables, hashes
// per dimension computed once in a SampleDimension) change no bit.
// The 12-bit table's 24-bit reversal is the full reversal's top 24 bits.
TEST(Sampler, Reverse12TableGivesTheTop24BitsOfTheReversal) {
    for (uint32_t b = 0; b < 32; ++b) EXPECT_EQ(kReverse12Table.top24(1u << b), reverse_bits(1u << b) >> 8);
    uint64_t z = 1;
    for (int i = 0; i < 200000; ++i) {
        z = mix64(z + 0x9E3779B97F4A7C15ull);
        const uint32_t x = uint32_t(z);
        ASSERT_EQ(kReverse12Table.top24(x), reverse_bits(x) >> 8) << x;
    }
    EXPECT_EQ(kReverse12Table.top24(~0u), reverse_bits(~0u) >> 8);
}

TEST(Sampler, ShortcutsGiveTheReferenceNumbers) {
    auto to_float = [](uint32_t x) { return float(x >> 8) * 0x1p-24f; };
    uint64_t z = 7;
    for (int n = 0; n < 20000; ++n) {
        const uint64_t seed = (z = mix64(z)) & 0xFFFF, pixel = (z = mix64(z)) & 0xFFFFF;
        const uint64_t sample = n < 1000 ? uint64_t(n) : (z = mix64(z)) & 0xFFFFFF;
        const uint64_t dim = n % 3 == 0 ? uint64_t(n % 7) : (z = mix64(z));
        const uint64_t pixel_key = mix64(mix64(seed + 0x9E3779B97F4A7C15ull) ^ pixel);
        const uint64_t key = mix64(pixel_key ^ sample);
        const SampleDimension d(dim);
        // Sobol, 1D.
        {
            const uint64_t h = mix64(pixel_key ^ mix64(dim + 0x3C6EF372FE94F82Bull));
            const uint32_t i = nested_uniform_scramble(uint32_t(sample), uint32_t(h));
            const float want = to_float(nested_uniform_scramble(sobol_dim0(i), uint32_t(h >> 32)));
            const PixelSampler s(seed, pixel, sample, scene::SamplerKind::kSobol);
            ASSERT_EQ(s.uniform(dim), want);
            ASSERT_EQ(s.uniform(d), want);
        }
        // Sobol, 2D.
        {
            const uint64_t h = mix64(pixel_key ^ mix64(dim + 0xA54FF53A5F1D36F1ull));
            const uint32_t i = nested_uniform_scramble(uint32_t(sample), uint32_t(h));
            const uint64_t t = mix64(h);
            const Vec2f want{to_float(nested_uniform_scramble(sobol_dim0(i), uint32_t(t))),
                             to_float(nested_uniform_scramble(sobol_dim1(i), uint32_t(t >> 32)))};
            const PixelSampler s(seed, pixel, sample, scene::SamplerKind::kSobol);
            ASSERT_EQ(s.uniform2(dim).x, want.x);
            ASSERT_EQ(s.uniform2(dim).y, want.y);
            ASSERT_EQ(s.uniform2(d).x, want.x);
            ASSERT_EQ(s.uniform2(d).y, want.y);
            // The pixel's hash computed once for its samples gives the same numbers.
            const PixelSampler k(PixelSampler::PixelKey(seed, pixel), sample,
                                 scene::SamplerKind::kSobol);
            ASSERT_EQ(k.uniform2(d).x, want.x);
            ASSERT_EQ(k.uniform2(d).y, want.y);
        }
        // Independent.
        {
            auto u = [&](uint64_t x) {
                return float(mix64(key ^ mix64(x + 0x632BE59BD9B4E019ull)) >> 40) * 0x1p-24f;
            };
            const PixelSampler s(seed, pixel, sample);
            const PixelSampler k(PixelSampler::PixelKey(seed, pixel), sample);
            ASSERT_EQ(k.uniform(d), u(dim));
            ASSERT_EQ(k.uniform2(d).y, u(2 * dim + 1));
            ASSERT_EQ(s.uniform(dim), u(dim));
            ASSERT_EQ(s.uniform(d), u(dim));
            ASSERT_EQ(s.uniform2(d).x, u(2 * dim));
            ASSERT_EQ(s.uniform2(d).y, u(2 * dim + 1));
        }
    }
}

TEST(Sampler, SobolPairsAreZeroTwoNets) {
    for (const uint64_t pixel : {0ull, 7ull, 123456ull}) {
        for (const uint64_t dim : {uint64_t(kDimPixel), uint64_t(5), uint64_t(987654321)}) {
            for (int k = 0; k <= 8; ++k) {
                const int n = 1 << k;
                std::vector<Vec2f> p;
                for (int i = 0; i < n; ++i)
                    p.push_back(PixelSampler(42, pixel, uint64_t(i), scene::SamplerKind::kSobol)
                                    .uniform2(dim));
                // Every elementary interval 2^−a × 2^−(k−a) holds exactly one point.
                for (int a = 0; a <= k; ++a) {
                    const int nx = 1 << a, ny = 1 << (k - a);
                    std::vector<int> count(size_t(n), 0);
                    for (const Vec2f& q : p) {
                        ASSERT_GE(q.x, 0.0f);
                        ASSERT_LT(q.x, 1.0f);
                        ASSERT_GE(q.y, 0.0f);
                        ASSERT_LT(q.y, 1.0f);
                        const int cx = int(q.x * float(nx)), cy = int(q.y * float(ny));
                        ++count[size_t(cy) * nx + cx];
                    }
                    for (int c : count) ASSERT_EQ(c, 1) << "pixel " << pixel << " dim " << dim
                                                        << " k " << k << " a " << a;
                }
            }
            // The 1D values are stratified too: one per 1/n of [0, 1).
            std::set<int> strata;
            for (int i = 0; i < 64; ++i)
                strata.insert(int(
                    PixelSampler(42, pixel, uint64_t(i), scene::SamplerKind::kSobol).uniform(dim) *
                    64));
            EXPECT_EQ(strata.size(), 64u);
        }
    }
}

TEST(Sampler, SobolScramblesDifferPerPixelAndDimension) {
    const PixelSampler a(1, 10, 0, scene::SamplerKind::kSobol),
        b(1, 11, 0, scene::SamplerKind::kSobol), c(2, 10, 0, scene::SamplerKind::kSobol);
    EXPECT_NE(a.uniform2(3).x, b.uniform2(3).x);
    EXPECT_NE(a.uniform2(3).x, c.uniform2(3).x);
    EXPECT_NE(a.uniform2(3).x, a.uniform2(4).x);
    // Deterministic: the same keys give the same numbers.
    EXPECT_EQ(a.uniform2(3).y, PixelSampler(1, 10, 0, scene::SamplerKind::kSobol).uniform2(3).y);
    // Pairs of two dimensions are uncorrelated over a pixel's samples (|r| small).
    double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    const int n = 4096;
    for (int i = 0; i < n; ++i) {
        const PixelSampler s(1, 10, uint64_t(i), scene::SamplerKind::kSobol);
        const double x = s.uniform2(3).x, y = s.uniform2(4).x;
        sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
    }
    const double r = (sxy / n - sx / n * sy / n) /
                     std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    EXPECT_LT(std::fabs(r), 0.1);
}

// ∫∫ sin(πx)·exp(y) dx dy over [0, 1]² = (2/π)(e − 1). RMS error over 64 pixels at 256 samples:
// Sobol converges as ~N^−1.5 on smooth integrands, independent sampling as N^−0.5.
TEST(Sampler, SobolConvergesFasterThanIndependent) {
    const double exact = 2 / M_PI * (std::exp(1.0) - 1);
    auto rms = [&](scene::SamplerKind kind, uint64_t dim) {
        double se = 0;
        for (uint64_t pixel = 0; pixel < 64; ++pixel) {
            double sum = 0;
            for (int i = 0; i < 256; ++i) {
                const Vec2f u = PixelSampler(3, pixel, uint64_t(i), kind).uniform2(dim);
                sum += std::sin(M_PI * u.x) * std::exp(double(u.y));
            }
            se += (sum / 256 - exact) * (sum / 256 - exact);
        }
        return std::sqrt(se / 64);
    };
    for (const uint64_t dim : {uint64_t(0), uint64_t(17)}) {
        const double sobol = rms(scene::SamplerKind::kSobol, dim);
        const double indep = rms(scene::SamplerKind::kIndependent, dim);
        EXPECT_LT(sobol, 0.1 * indep) << "sobol " << sobol << " independent " << indep;
        // Independent sampling's error is what its variance predicts: σ/√256 with
        // σ² = E[f²] − (E f)², E[f²] = ½·(e² − 1)/2.
        const double sigma = std::sqrt(0.5 * (std::exp(2.0) - 1) / 2 - exact * exact);
        EXPECT_NEAR(indep, sigma / 16, 0.3 * sigma / 16);
    }
}

}  // namespace
}  // namespace candela::trace
