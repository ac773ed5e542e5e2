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

inline uint32_t reverse_bits(uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
    x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
    return (x >> 16) | (x << 16);
}

inline uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

// The first two Sobol dimensions of `index` as 32-bit fractions: dimension 0 is the bit reversal;
// dimension 1 has direction numbers v_1 = 2^31, v_k = v_{k−1} ⊕ (v_{k−1} >> 1).
inline uint32_t sobol_dim0(uint32_t index) { return reverse_bits(index); }
inline uint32_t sobol_dim1(uint32_t index) {
    uint32_t x = 0, v = 0x80000000u;
    for (; index; index >>= 1, v ^= v >> 1)
        if (index & 1) x ^= v;
    return x;
}

class PixelSampler {
public:
    PixelSampler(uint64_t seed, uint64_t pixel, uint64_t sample,
                 scene::SamplerKind kind = scene::SamplerKind::kIndependent)
        : pixel_key_(mix64(mix64(seed + 0x9E3779B97F4A7C15ull) ^ pixel)),
          key_(mix64(pixel_key_ ^ sample)),
          index_(uint32_t(sample)),
          sobol_(kind == scene::SamplerKind::kSobol) {}

    float uniform(uint64_t dimension) const {
        if (sobol_) {
            const uint64_t h = mix64(pixel_key_ ^ mix64(dimension + 0x3C6EF372FE94F82Bull));
            const uint32_t i = nested_uniform_scramble(index_, uint32_t(h));
            return to_float(nested_uniform_scramble(sobol_dim0(i), uint32_t(h >> 32)));
        }
        return float(mix64(key_ ^ mix64(dimension + 0x632BE59BD9B4E019ull)) >> 40) * 0x1p-24f;
    }
    Vec2f uniform2(uint64_t dimension) const {
        if (sobol_) {
            const uint64_t h = mix64(pixel_key_ ^ mix64(dimension + 0xA54FF53A5F1D36F1ull));
            const uint32_t i = nested_uniform_scramble(index_, uint32_t(h));
            const uint64_t s = mix64(h);
            return {to_float(nested_uniform_scramble(sobol_dim0(i), uint32_t(s))),
                    to_float(nested_uniform_scramble(sobol_dim1(i), uint32_t(s >> 32)))};
        }
        return {uniform(2 * dimension), uniform(2 * dimension + 1)};
    }

private:
    static float to_float(uint32_t x) { return float(x >> 8) * 0x1p-24f; }

    uint64_t pixel_key_, key_;
    uint32_t index_;
    bool sobol_;
};

// The dimensions a Whitted ray tree uses. The first few are the camera's; every other is named
// by the ray-tree node it is drawn at (1 = the primary ray, 2n and 2n + 1 the reflected and
// refracted children of node n) and what for, hashed so that no two collide in practice.
enum Dimension : uint64_t { kDimPixel = 0, kDimLens = 1, kDimFirstFree = 2 };

inline uint64_t node_dimension(uint64_t node, uint64_t purpose) {
    return kDimFirstFree + (mix64(node * 0x2545F4914F6CDD1Dull + purpose) >> 4);
}

}  // namespace candela::trace
