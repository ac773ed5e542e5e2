#include "candela/film/film.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <cstdlib>

#include "candela/core/error.h"
#include "candela/core/parallel.h"

namespace candela::film {

ToneMap parse_tonemap(const std::string& name) {
    if (name == "clamp") return ToneMap::kClamp;
    if (name == "reinhard") return ToneMap::kReinhard;
    if (name == "aces") return ToneMap::kAces;
    if (name == "filmic") return ToneMap::kFilmic;
    throw Error("unknown tone map \"" + name + "\" (expected clamp, reinhard, aces or filmic)");
}

float srgb_encode(float c) {
    if (!(c > 0)) return 0;
    if (c >= 1) return 1;
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

float srgb_decode(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

namespace {
float tonemap(float x, ToneMap tm) {
    switch (tm) {
        case ToneMap::kClamp: return x;
        case ToneMap::kReinhard: return x / (1 + x);
        case ToneMap::kAces: {
            // Narkowicz 2015 fit of the ACES RRT+ODT.
            float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
            return (x * (a * x + b)) / (x * (c * x + d) + e);
        }
        case ToneMap::kFilmic: {
            // Hable 2010 (Uncharted 2) curve, white point 11.2.
            auto f = [](float v) {
                float A = 0.15f, B = 0.50f, C = 0.10f, D = 0.20f, E = 0.02f, F = 0.30f;
                return ((v * (A * v + C * B) + D * E) / (v * (A * v + B) + D * F)) - E / F;
            };
            return f(2 * x) / f(11.2f);
        }
    }
    return x;
}

uint8_t quantize(float v) {
    float s = std::clamp(v, 0.0f, 1.0f) * 255.0f;
    return static_cast<uint8_t>(std::nearbyint(s));  // round half to even, as Mesa
}

// quantize(srgb_encode(x)) without a pow() per channel: the smallest float of every code, found
// once by bisection over the bit patterns of [0, 1] (the encoding is monotonic); then a value's
// top bits pick one of 2^16 buckets, which holds its first code and the one threshold inside it
// (the codes are far apart in float bits: no bucket holds two), so a value costs one lookup and
// one comparison. The same bytes as the formula (film_test.cpp checks every float within 4096
// ULPs of each threshold and a million others).
class Srgb8 {
public:
    Srgb8() {
        float lo[256];
        lo[0] = 0;
        for (int k = 1; k < 256; ++k) {
            uint32_t below = 0, at = std::bit_cast<uint32_t>(1.0f);  // code(below) < k <= code(at)
            while (at - below > 1) {
                const uint32_t mid = below + (at - below) / 2;
                (quantize(srgb_encode(std::bit_cast<float>(mid))) >= k ? at : below) = mid;
            }
            lo[k] = std::bit_cast<float>(at);
        }
        for (uint32_t b = 0; b < kBuckets; ++b) {
            const float first = std::bit_cast<float>(b << kShift);
            const int code = int(std::upper_bound(lo + 1, lo + 256, first) - (lo + 1));
            base_[b] = uint8_t(code);
            threshold_[b] = code < 255 ? lo[code + 1] : 2.0f;  // beyond the bucket if not in it
            const float last = std::bit_cast<float>(((b + 1) << kShift) - 1);
            if (code + 2 < 256 && lo[code + 2] <= last)
                throw Error("srgb8: two codes in one bucket");  // cannot happen: see above
        }
    }
    uint8_t operator()(float x) const {
        if (!(x > 0)) return 0;  // NaN too, as srgb_encode
        if (x >= 1) return 255;
        const uint32_t b = std::bit_cast<uint32_t>(x) >> kShift;
        return uint8_t(base_[b] + (x >= threshold_[b]));
    }

private:
    static constexpr int kShift = 14;  // floats in [0, 1) have bits below 0x3F800000
    static constexpr uint32_t kBuckets = (0x3F800000u >> kShift);
    uint8_t base_[kBuckets];
    float threshold_[kBuckets];
};

const Srgb8& srgb8_table() {
    static const Srgb8 table;
    return table;
}
}  // namespace

uint8_t srgb8(float linear) { return srgb8_table()(linear); }

std::vector<uint8_t> to_srgb8(const Film& film, float exposure, ToneMap tm) {
    std::vector<uint8_t> out(film.rgb.size() * 3);
    const Srgb8& encode = srgb8_table();  // built before the threads start
    // In parallel over blocks of pixels (a 1920 × 1080 image is 6 million pow()s); each value
    // depends on its own pixel only.
    constexpr size_t kBlock = 16384;
    const size_t n = film.rgb.size();
    parallel_for(int64_t((n + kBlock - 1) / kBlock), [&](int64_t b) {
        const size_t end = std::min(n, (size_t(b) + 1) * kBlock);
        for (size_t i = size_t(b) * kBlock; i < end; ++i)
            for (int c = 0; c < 3; ++c) {
                float v = film.rgb[i][c] * exposure;
                out[i * 3 + c] = encode(tonemap(std::max(v, 0.0f), tm));
            }
    });
    return out;
}

std::vector<uint8_t> to_linear8(const Film& film) {
    std::vector<uint8_t> out(film.rgb.size() * 3);
    for (size_t i = 0; i < film.rgb.size(); ++i)
        for (int c = 0; c < 3; ++c) out[i * 3 + c] = quantize(film.rgb[i][c]);
    return out;
}

double rmse(const Film& a, const Film& b) {
    if (a.width != b.width || a.height != b.height) throw Error("rmse: films differ in size");
    double s = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        Vec3f d = a.rgb[i] - b.rgb[i];
        s += double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z;
    }
    return a.rgb.empty() ? 0.0 : std::sqrt(s / (3.0 * a.rgb.size()));
}

double fraction_within(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int levels,
                       int channels) {
    if (a.size() != b.size() || channels <= 0 || a.size() % size_t(channels) != 0)
        throw Error("fraction_within: images differ in size");
    if (a.empty()) return 1.0;
    size_t close = 0;
    for (size_t i = 0; i < a.size(); i += size_t(channels)) {
        bool ok = true;
        for (int c = 0; c < channels; ++c) ok &= std::abs(int(a[i + c]) - int(b[i + c])) <= levels;
        close += ok;
    }
    return double(close) / double(a.size() / size_t(channels));
}

}  // namespace candela::film
