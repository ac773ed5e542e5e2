// LDR-FLIP: the perceptual difference of a test image against a reference, as a viewer flipping
// between the two would see it (Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström, Fairchild,
// "FLIP: A Difference Evaluator for Alternating Images", HPG 2020), with the published constants
// and the reference implementation's pipeline (NVlabs/flip):
//
//   colour:  sRGB → linear RGB → XYZ → YyCxCz (linear opponent space); each channel filtered by
//            its contrast sensitivity function (achromatic, red-green, blue-yellow, sums of
//            Gaussians in visual degrees); back to linear RGB, clamped to [0, 1]; → CIELAB (D65);
//            Hunt adjustment (a*, b* scaled by 0.01·L*); HyAB distance |ΔL| + ‖(Δa, Δb)‖;
//            raised to q_c = 0.7 and redistributed to [0, 1] against c_max = HyAB(green, blue)^q_c
//            (p_c = 0.4, p_t = 0.95);
//   feature: the unfiltered achromatic channel Y/Yn, first and second derivatives of a Gaussian
//            (σ = ½·0.082°) for edges and points; ΔF = max(|‖edge_r‖ − ‖edge_t‖|,
//            |‖point_r‖ − ‖point_t‖|), normalized (ΔF/√2)^q_f, q_f = 0.5;
//   FLIP = ΔE_c^(1 − ΔF), in [0, 1]: 0 identical, 1 the largest difference.
//
// Filters clamp at the image border (replicate, as the reference's BORDER_REPLICATE) and are
// applied separably (exactly: every FLIP kernel is a sum of products of 1-D kernels). Input
// images are sRGB-encoded display values in [0, 1] (after exposure and tone mapping), row 0 at
// the top. No file is touched.
#pragma once

#include <cstdint>
#include <vector>

#include "candela/core/math.h"

namespace candela::film {

// The paper's default observer: 0.7 m from a 0.7 m wide monitor of 3840 pixels,
// 3840 · (0.7 / 0.7) · π / 180 ≈ 67.02 pixels per degree of visual angle.
inline constexpr float kFlipPixelsPerDegree = 3840.0f * 3.14159265358979f / 180.0f;

struct FlipMaps {
    int width = 0, height = 0;
    std::vector<float> colour;   // ΔE_c, the redistributed colour difference, in [0, 1]
    std::vector<float> feature;  // ΔF, the normalized feature difference, in [0, 1]
    std::vector<float> flip;     // ΔE_c^(1 − ΔF), in [0, 1]
    double mean() const;         // the mean of flip: the one-number summary the paper reports
};

// Throws candela::Error when the sizes differ from width·height or are empty.
FlipMaps ldr_flip(const std::vector<Vec3f>& reference, const std::vector<Vec3f>& test, int width,
                  int height, float pixels_per_degree = kFlipPixelsPerDegree);

// 8-bit sRGB triples (film::to_srgb8, a PNG) as display values in [0, 1].
std::vector<Vec3f> unit_rgb(const std::vector<uint8_t>& rgb8);

// The magma colour map (matplotlib's, as the FLIP tool shows its error maps) at t ∈ [0, 1],
// sRGB-encoded: black-purple at 0 through red-orange to pale yellow at 1.
Vec3f magma(float t);

}  // namespace candela::film
