// Deterministic random numbers for the ray tracers (DESIGN.md, "Determinism"): every number is a
// hash of (scene seed, pixel, sample index, dimension) — never of thread or time — so an image is
// bit-identical for any thread count and any tile order (pbrt-v4's IndependentSampler does the
// same with a seeded PCG per pixel sample). The hash is SplitMix64's finaliser (Steele, Lea &
// Flood, "Fast Splittable Pseudorandom Number Generators", OOPSLA 2014) applied to a mix of the
// four keys; uniform() returns the top 24 bits as a float in [0, 1).
//
// SamplerKind::kSobol replaces the hash by Owen-scrambled Sobol points (Burley, "Practical
// Hash-based Owen Scrambling", JCGT 9(4), 2020): every 2D pair — and every 1D value — is the
// first two dimensions of the Sobol sequence (direction numbers of Joe & Kuo, "Constructing Sobol
// sequences with better two-dimensional projections", SIAM J. Sci. Comput. 30, 2008: dimension 0
// the van der Corput sequence, dimension 1 with s = 1, a = 0, m = {1}), at the sample index
// shuffled by a nested uniform scramble and each coordinate Owen-scrambled (Laine & Karras'
// hash), with seeds hashed from (seed, pixel, dimension) — Burley's padding, so that pairs of
// different dimensions are independent while each pair on its own is a (0, 2)-sequence: the first
// 2^k samples of a pixel put exactly one point in every elementary interval of area 2^−k.
// Cost (a draw per path vertex and purpose): reversals that cancel are left out, dimension 1 is
// four table lookups rather than a loop over the index's bits, and a renderer that draws the same
// dimensions at every sample hashes them once (SampleDimension) — the numbers stay those of the
// plain composition above, bit for bit (sampler_test.cpp).
#pragma once

#include <cstdint>

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::trace {

inline uint64_t mix64(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// A deterministic float in [0,1) from three 32-bit keys (PCG's LCG step and output permutation,
// O'Neill 2014) — the sample points of the ray-cast form factors (radiosity/form_factor.cpp),
// keyed by (seed, cell, coordinate). It is not mix64: those form factors were computed with this
// hash from the start, and keeping it keeps their numbers (and radiosity images made with
// them) bit for bit. New code draws from PixelSampler or mix64.
inline float hash01(uint32_t a, uint32_t b, uint32_t c) {
    uint32_t s = a * 747796405u + 2891336453u;
    s ^= b * 2654435761u;
    s = s * 747796405u + 2891336453u;
    s ^= c * 2246822519u;
    uint32_t w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    w = (w >> 22u) ^ w;
    return float(w >> 8) * (1.0f / 16777216.0f);
}

// Burley 2020, listing 1: a hash that, applied to bit-reversed values, is an Owen scramble
// (every output bit depends only on the input bits above it, in the unreversed order).
inline uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// The bytes swapped in one instruction, then the bits within each byte.
constexpr uint32_t reverse_bits(uint32_t x) {
    x = __builtin_bswap32(x);
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    return ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
}

// reverse_bits(x) >> 8 — the 24 bits of a reversal a float in [0, 1) keeps — as two lookups of a
// 12-bit reversal (8 KB), instead of the full reversal's shifts and masks: x's low 12 bits
// reversed go to the top 12 of the 24, its next 12 reversed to the bottom 12.
class Reverse12Table {
public:
    constexpr Reverse12Table() {
        for (uint32_t i = 0; i < 4096; ++i) table_[i] = uint16_t(reverse_bits(i) >> 20);
    }
    constexpr uint32_t top24(uint32_t x) const {
        return uint32_t(table_[x & 0xFFF]) << 12 | table_[(x >> 12) & 0xFFF];
    }

private:
    uint16_t table_[4096] = {};
};

inline constexpr Reverse12Table kReverse12Table{};  // built at compile time

inline uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

// The first two Sobol dimensions of `index` as 32-bit fractions: dimension 0 is the bit reversal;
// dimension 1 has direction numbers v_1 = 2^31, v_k = v_{k−1} ⊕ (v_{k−1} >> 1).
constexpr uint32_t sobol_dim0(uint32_t index) { return reverse_bits(index); }
constexpr uint32_t sobol_dim1(uint32_t index) {
    uint32_t x = 0, v = 0x80000000u;
    for (; index; index >>= 1, v ^= v >> 1)
        if (index & 1) x ^= v;
    return x;
}

// sobol_dim1 is linear over GF(2) in the index's bits, so it is the XOR of one table entry per
// byte of the index: four lookups instead of a loop over up to 32 bits (a scrambled index has
// all 32). The tables hold the results bit-reversed — the order the Owen scramble works in.
class SobolDim1Tables {
public:
    constexpr SobolDim1Tables() {
        for (uint32_t byte = 0; byte < 4; ++byte)
            for (uint32_t b = 0; b < 256; ++b)
                table_[byte][b] = reverse_bits(sobol_dim1(b << (8 * byte)));
    }
    // reverse_bits(sobol_dim1(index)).
    constexpr uint32_t reversed(uint32_t index) const {
        return table_[0][index & 0xFF] ^ table_[1][(index >> 8) & 0xFF] ^
               table_[2][(index >> 16) & 0xFF] ^ table_[3][index >> 24];
    }

private:
    uint32_t table_[4][256] = {};
};

inline constexpr SobolDim1Tables kSobolDim1Tables{};  // built at compile time

// A dimension's share of the sampler's hashes, which depends on the dimension alone: a renderer
// that draws from the same dimensions at every pixel sample (a path vertex's, say) computes these
// once instead of at every draw. PixelSampler gives the same numbers for a SampleDimension as for
// its plain index.
struct SampleDimension {
    uint64_t independent = 0;  // uniform(), independent sampler
    uint64_t sobol_1d = 0;     // uniform(), Sobol
    uint64_t sobol_2d = 0;     // uniform2(), Sobol
    uint64_t independent_x = 0, independent_y = 0;  // uniform2(), independent: 2d and 2d + 1

    SampleDimension() = default;
    explicit SampleDimension(uint64_t dimension)
        : independent(hash_independent(dimension)),
          sobol_1d(mix64(dimension + 0x3C6EF372FE94F82Bull)),
          sobol_2d(mix64(dimension + 0xA54FF53A5F1D36F1ull)),
          independent_x(hash_independent(2 * dimension)),
          independent_y(hash_independent(2 * dimension + 1)) {}

private:
    static uint64_t hash_independent(uint64_t d) { return mix64(d + 0x632BE59BD9B4E019ull); }
};

class PixelSampler {
public:
    PixelSampler(uint64_t seed, uint64_t pixel, uint64_t sample,
                 scene::SamplerKind kind = scene::SamplerKind::kIndependent)
        : PixelSampler(PixelKey(seed, pixel), sample, kind) {}

    // The hash of (seed, pixel) alone, for a renderer that takes many samples of one pixel:
    // PixelSampler(PixelKey(seed, pixel), sample, kind) is PixelSampler(seed, pixel, sample, kind).
    struct PixelKey {
        uint64_t key;
        PixelKey(uint64_t seed, uint64_t pixel)
            : key(mix64(mix64(seed + 0x9E3779B97F4A7C15ull) ^ pixel)) {}
    };
    // The per-sample hash key_ only where the independent sampler reads it.
    PixelSampler(PixelKey pixel, uint64_t sample,
                 scene::SamplerKind kind = scene::SamplerKind::kIndependent)
        : pixel_key_(pixel.key),
          key_(kind == scene::SamplerKind::kSobol ? 0 : mix64(pixel_key_ ^ sample)),
          index_reversed_(reverse_bits(uint32_t(sample))),
          sobol_(kind == scene::SamplerKind::kSobol) {}

    float uniform(uint64_t dimension) const { return uniform(SampleDimension(dimension)); }
    Vec2f uniform2(uint64_t dimension) const { return uniform2(SampleDimension(dimension)); }

    // Always inline: drawn inside the path loop, their hashes overlap the intersection test only
    // where the compiler sees them (path.cpp, VertexDraws); GCC stopped inlining uniform2 there
    // once the session's pixel loop called it too (+2 % path-tracing time).
    [[gnu::always_inline]] float uniform(const SampleDimension& d) const {
        if (sobol_) {
            const uint64_t h = mix64(pixel_key_ ^ d.sobol_1d);
            // nested_uniform_scramble(sobol_dim0(i), s) with the reversals that cancel taken out.
            return reversed_to_float(
                laine_karras_permutation(index(uint32_t(h)), uint32_t(h >> 32)));
        }
        return hashed(d.independent);
    }
    [[gnu::always_inline]] Vec2f uniform2(const SampleDimension& d) const {
        if (sobol_) {
            const uint64_t h = mix64(pixel_key_ ^ d.sobol_2d);
            const uint32_t i = index(uint32_t(h));
            const uint64_t s = mix64(h);
            return {reversed_to_float(laine_karras_permutation(i, uint32_t(s))),
                    reversed_to_float(laine_karras_permutation(kSobolDim1Tables.reversed(i),
                                                               uint32_t(s >> 32)))};
        }
        return {hashed(d.independent_x), hashed(d.independent_y)};
    }

private:
    // to_float(reverse_bits(x)), to_float being float(x >> 8) · 2⁻²⁴.
    static float reversed_to_float(uint32_t x) {
        return float(kReverse12Table.top24(x)) * 0x1p-24f;
    }
    // The shuffled sample index: nested_uniform_scramble(sample, seed).
    uint32_t index(uint32_t seed) const {
        return reverse_bits(laine_karras_permutation(index_reversed_, seed));
    }
    float hashed(uint64_t dimension_hash) const {
        return float(mix64(key_ ^ dimension_hash) >> 40) * 0x1p-24f;
    }

    uint64_t pixel_key_, key_;
    uint32_t index_reversed_;
    bool sobol_;
};

// The dimensions a Whitted ray tree uses. The first few are the camera's; every other is named
// by the ray-tree node it is drawn at (1 = the primary ray, 2n and 2n + 1 the reflected and
// refracted children of node n) and what for, hashed so that no two collide in practice.
enum Dimension : uint64_t { kDimPixel = 0, kDimLens = 1, kDimFirstFree = 2 };

// The point u ∈ [0,1)² of stratum k of an nx × ny grid over [0,1)², strata numbered row by row:
// k = 0 … nx·ny − 1 with a fresh u each gives a stratified set of points.
inline Vec2f stratum_point(int k, int nx, int ny, Vec2f u) {
    return {(float(k % nx) + u.x) / float(nx), (float(k / nx) + u.y) / float(ny)};
}

inline uint64_t node_dimension(uint64_t node, uint64_t purpose) {
    return kDimFirstFree + (mix64(node * 0x2545F4914F6CDD1Dull + purpose) >> 4);
}

}  // namespace candela::trace
