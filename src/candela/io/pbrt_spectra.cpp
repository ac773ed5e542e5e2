#include "candela/io/pbrt_spectra.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace candela::io {

namespace {

// One lobe of Wyman et al.'s fit: a Gaussian with different widths left and right of its mean.
double lobe(double x, double mu, double s1, double s2) {
    const double t = (x - mu) / (x < mu ? s1 : s2);
    return std::exp(-0.5 * t * t);
}

Vec3f xyz_of_xy(double x, double y) {
    return Vec3f(float(x / y), 1.0f, float((1 - x - y) / y));
}

struct Entry {
    const char* name;
    NamedSpectrum spectrum;
};

NamedSpectrum illuminant(Vec3f rgb) {
    NamedSpectrum s;
    s.kind = NamedSpectrum::Kind::kIlluminant;
    s.rgb = rgb;
    return s;
}
NamedSpectrum ior(float n) {
    NamedSpectrum s;
    s.kind = NamedSpectrum::Kind::kIor;
    s.ior = n;
    return s;
}
NamedSpectrum metal(const char* preset, bool eta) {
    NamedSpectrum s;
    s.kind = NamedSpectrum::Kind::kMetal;
    s.metal = preset;
    s.metal_eta = eta;
    return s;
}

const std::vector<Entry>& table() {
    // Illuminants by their CIE chromaticities (CIE 15:2004, table T.3; ACES D60 from SMPTE ST
    // 2065-1); illuminant A is by definition a 2856 K blackbody. Glasses by n_d from Schott's
    // catalogue (pbrt's "glass-F5/F10/F11" hold Schott's SF5, SF10, SF11). Metals: Candela's
    // conductor presets (scene/conductors.h).
    static const std::vector<Entry> t = {
        {"stdillum-D65", illuminant(rgb_from_xyz(xyz_of_xy(0.31271, 0.32902)))},
        {"stdillum-D50", illuminant(rgb_from_xyz(xyz_of_xy(0.34567, 0.35850)))},
        {"illum-acesD60", illuminant(rgb_from_xyz(xyz_of_xy(0.32168, 0.33767)))},
        {"stdillum-A", illuminant(blackbody_rgb(2856))},
        {"glass-BK7", ior(1.5168f)},
        {"glass-BAF10", ior(1.6700f)},
        {"glass-FK51A", ior(1.4866f)},
        {"glass-LASF9", ior(1.8503f)},
        {"glass-F5", ior(1.6727f)},
        {"glass-F10", ior(1.7283f)},
        {"glass-F11", ior(1.7847f)},
        {"metal-Au-eta", metal("gold", true)},
        {"metal-Au-k", metal("gold", false)},
        {"metal-Cu-eta", metal("copper", true)},
        {"metal-Cu-k", metal("copper", false)},
        {"metal-Ag-eta", metal("silver", true)},
        {"metal-Ag-k", metal("silver", false)},
        {"metal-Al-eta", metal("aluminium", true)},
        {"metal-Al-k", metal("aluminium", false)},
    };
    return t;
}

}  // namespace

Vec3f cie_xyz_bar(float lambda_nm) {
    const double l = lambda_nm;
    const double x = 1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) -
                     0.065 * lobe(l, 501.1, 20.4, 26.2);
    const double y = 0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1);
    const double z = 1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8);
    return Vec3f(float(x), float(y), float(z));
}

Vec3f rgb_from_xyz(Vec3f c) {
    return Vec3f(3.2404542f * c.x - 1.5371385f * c.y - 0.4985314f * c.z,
                 -0.9692660f * c.x + 1.8760108f * c.y + 0.0415560f * c.z,
                 0.0556434f * c.x - 0.2040259f * c.y + 1.0572252f * c.z);
}

Vec3f blackbody_rgb(float kelvin) {
    // Planck's law; the constant 2hc² cancels in the normalisation to Y = 1.
    constexpr double kC2 = 1.4387769e-2;  // hc/k, m·K
    double X = 0, Y = 0, Z = 0;
    for (int l = 360; l <= 830; ++l) {
        const double lm = l * 1e-9;
        const double b = 1 / (std::pow(lm, 5) * std::expm1(kC2 / (lm * double(kelvin))));
        const Vec3f w = cie_xyz_bar(float(l));
        X += b * w.x;
        Y += b * w.y;
        Z += b * w.z;
    }
    const Vec3f rgb = rgb_from_xyz(Vec3f(float(X / Y), 1.0f, float(Z / Y)));
    return Vec3f(std::max(rgb.x, 0.0f), std::max(rgb.y, 0.0f), std::max(rgb.z, 0.0f));
}

std::optional<NamedSpectrum> named_spectrum(const std::string& name) {
    for (const Entry& e : table())
        if (name == e.name) return e.spectrum;
    return std::nullopt;
}

std::string named_spectrum_list() {
    std::string s;
    for (const Entry& e : table()) s += std::string(s.empty() ? "" : ", ") + e.name;
    return s;
}

}  // namespace candela::io
