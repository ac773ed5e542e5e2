// Deterministic random numbers for the ray tracers (DESIGN.md, "Determinism"): every number is a
// hash of (scene seed, pixel, sample index, dimension) — never of thread or time — so an image is
// bit-identical for any thread count and any tile order (pbrt-v4's IndependentSampler does the
// same with a seeded PCG per pixel sample). The hash is SplitMix64's finaliser (Steele, Lea &
// Flood, "Fast Splittable Pseudorandom Number Generators", OOPSLA 2014) applied to a mix of the
// four keys; uniform() returns the top 24 bits as a float in [0, 1).
#pragma once

#include <cstdint>

#include "candela/core/math.h"

namespace candela::trace {

inline uint64_t mix64(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

class PixelSampler {
public:
    PixelSampler(uint64_t seed, uint64_t pixel, uint64_t sample)
        : key_(mix64(mix64(mix64(seed + 0x9E3779B97F4A7C15ull) ^ pixel) ^ sample)) {}

    float uniform(uint64_t dimension) const {
        return float(mix64(key_ ^ mix64(dimension + 0x632BE59BD9B4E019ull)) >> 40) * 0x1p-24f;
    }
    Vec2f uniform2(uint64_t dimension) const {
        return {uniform(2 * dimension), uniform(2 * dimension + 1)};
    }

private:
    uint64_t key_;
};

// The dimensions a Whitted ray tree uses. The first few are the camera's; every other is named
// by the ray-tree node it is drawn at (1 = the primary ray, 2n and 2n + 1 the reflected and
// refracted children of node n) and what for, hashed so that no two collide in practice.
enum Dimension : uint64_t { kDimPixel = 0, kDimLens = 1, kDimFirstFree = 2 };

inline uint64_t node_dimension(uint64_t node, uint64_t purpose) {
    return kDimFirstFree + (mix64(node * 0x2545F4914F6CDD1Dull + purpose) >> 4);
}

}  // namespace candela::trace
