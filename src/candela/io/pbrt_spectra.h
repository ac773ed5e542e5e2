// pbrt-v4's spectra as Candela's RGB (linear Rec.709): blackbody emitters and the named spectra
// that pbrt-v4 scenes use most (docs/import.md, "Spectra"). Candela renders RGB, so every one of
// these is lossy; the pbrt loader says so once per spectrum (Scene::approximations).
//
// Emitters: pbrt-v4 divides a light's scale by the photometric value of its spectrum
// (lights.cpp, `scale /= SpectrumToPhotometric(L)`), so a light renders with luminance Y = scale
// whatever its spectrum's own magnitude (blackbody: normalised to peak 1 first). The RGB of an
// emitter is therefore its chromaticity at Y = 1.
#pragma once

#include <optional>
#include <string>

#include "candela/core/math.h"

namespace candela::io {

// CIE 1931 colour-matching functions by the multi-lobe Gaussian fit of Wyman, Sloan & Shirley,
// "Simple Analytic Approximations to the CIE XYZ Color Matching Functions", JCGT 2(2), 2013
// (within about 1 % of the tables over 380–780 nm). λ in nm.
Vec3f cie_xyz_bar(float lambda_nm);

// Linear Rec.709 RGB of XYZ (sRGB's matrix, D65 white).
Vec3f rgb_from_xyz(Vec3f xyz);

// The RGB of a blackbody at `kelvin` with luminance Y = 1: Planck's law integrated against the
// colour-matching functions over 360–830 nm at 1 nm. Negative channels (outside Rec.709) are
// clamped to 0.
Vec3f blackbody_rgb(float kelvin);

// A named spectrum of pbrt-v4, as Candela can use it.
struct NamedSpectrum {
    enum class Kind { kIlluminant, kIor, kMetal };
    Kind kind = Kind::kIlluminant;
    Vec3f rgb{1, 1, 1};        // kIlluminant: RGB at Y = 1
    float ior = 1.5f;          // kIor: the index at the helium d line (587.6 nm)
    std::string metal;         // kMetal: a scene::conductor_preset name ("gold", …)
    bool metal_eta = true;     // kMetal: the -eta (true) or -k (false) half
};

// pbrt-v4's name ("stdillum-D65", "glass-BK7", "metal-Au-eta", …) → what Candela uses, or
// nothing for a name outside the table.
std::optional<NamedSpectrum> named_spectrum(const std::string& name);

// The names named_spectrum knows, comma-separated, for messages.
std::string named_spectrum_list();

}  // namespace candela::io
