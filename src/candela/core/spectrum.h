// Spectra to linear Rec.709 RGB, for scene files that give colours as spectra (Mitsuba 3's
// `<spectrum value="400:0.3, 500:0.5, ...">`). The spectrum is piecewise linear between its
// samples (nm, increasing) and zero outside them; it is integrated against the CIE 1931 2°
// colour matching functions (5 nm table, 360–830 nm, linearly interpolated) to XYZ, and XYZ goes
// to linear Rec.709 (sRGB primaries, D65 white) by the standard matrix (IEC 61966-2-1).
//   emission:    XYZ = ∫ S·x̄ dλ / ∫ ȳ dλ            (a spectrum of constant 1 has luminance 1)
//   reflectance under an illuminant I (by default D65): per channel c of linear Rec.709,
//                ρ_c = RGB_c(∫ S·I·x̄, ∫ S·I·ȳ, ∫ S·I·z̄) / RGB_c(∫ I·x̄, ∫ I·ȳ, ∫ I·z̄),
//                so that I's RGB times ρ is exactly the RGB of the light S·I a surface lit by I
//                reflects (a spectral renderer's first bounce); a constant c gives (c, c, c).
// Under D65 this is, to within 0.3 %, what Mitsuba 3's RGB variants do (xml.cpp:
// spectrum_list_to_srgb, D65-weighted for reflectances, unweighted inside emitters). Negative
// results are clamped to 0; reflectances also to at most 1 (bounded), as Mitsuba does.
#pragma once

#include <vector>

#include "candela/core/math.h"

namespace candela {

enum class SpectrumUse { kReflectance, kEmission, kUnbounded };

// A sampled spectrum: wavelengths (nm) strictly increasing, at least 2, one value each.
struct SampledSpectrum {
    std::vector<double> wavelengths, values;
};

// kReflectance and kUnbounded are taken under `illuminant` (null: D65); kEmission ignores it.
Vec3f spectrum_to_rgb(const std::vector<double>& wavelengths, const std::vector<double>& values,
                      SpectrumUse use, const SampledSpectrum* illuminant = nullptr);

}  // namespace candela
