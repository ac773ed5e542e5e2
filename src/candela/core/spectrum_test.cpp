#include "candela/core/spectrum.h"

#include <gtest/gtest.h>

namespace candela {
namespace {

// A constant reflectance is grey: sRGB's white is D65, and reflectances are taken under D65.
TEST(Spectrum, ConstantReflectanceIsGrey) {
    const Vec3f c = spectrum_to_rgb({360, 830}, {0.5, 0.5}, SpectrumUse::kReflectance);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], 0.5f, 0.005f) << k;
}

// A constant emission spectrum of 1 has luminance 1 (CIE Y normalisation); equal energy is
// slightly red in sRGB (its white point is D65, bluer than E).
TEST(Spectrum, UnitEmissionHasLuminanceOne) {
    const Vec3f c = spectrum_to_rgb({360, 830}, {1, 1}, SpectrumUse::kEmission);
    EXPECT_NEAR(luminance(c), 1.0f, 2e-3f);
    EXPECT_GT(c.x, c.z);
}

// Mitsuba ships RGB versions of the Cornell box's measured reflectances
// (mitsuba-data scenes/cbox/fragments/bsdfs-rgb.xml), made by the same integration without the
// D65 weighting (the colour under equal energy, what kEmission computes). The spectra from
// cbox.xml, converted here, must give those numbers.
std::vector<double> every_4nm() {
    std::vector<double> w;
    for (int i = 0; i < 76; ++i) w.push_back(400 + 4 * i);
    return w;
}
void expect_rgb(const Vec3f& c, const Vec3f& want) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], want[k], 0.003 + 0.005 * want[k]) << k;
}
TEST(Spectrum, CornellReflectancesMatchMitsubasRgb) {
    const std::vector<double> white = {
        0.343, 0.445, 0.551, 0.624, 0.665, 0.687, 0.708, 0.723, 0.715, 0.71,  0.745, 0.758, 0.739,
        0.767, 0.777, 0.765, 0.751, 0.745, 0.748, 0.729, 0.745, 0.757, 0.753, 0.75,  0.746, 0.747,
        0.735, 0.732, 0.739, 0.734, 0.725, 0.721, 0.733, 0.725, 0.732, 0.743, 0.744, 0.748, 0.728,
        0.716, 0.733, 0.726, 0.713, 0.74,  0.754, 0.764, 0.752, 0.736, 0.734, 0.741, 0.74,  0.732,
        0.745, 0.755, 0.751, 0.744, 0.731, 0.733, 0.744, 0.731, 0.712, 0.708, 0.729, 0.73,  0.727,
        0.707, 0.703, 0.729, 0.75,  0.76,  0.751, 0.739, 0.724, 0.73,  0.74,  0.737};
    const std::vector<double> red = {
        0.04,  0.046, 0.048, 0.053, 0.049, 0.05,  0.053, 0.055, 0.057, 0.056, 0.059, 0.057, 0.061,
        0.061, 0.06,  0.062, 0.062, 0.062, 0.061, 0.062, 0.06,  0.059, 0.057, 0.058, 0.058, 0.058,
        0.056, 0.055, 0.056, 0.059, 0.057, 0.055, 0.059, 0.059, 0.058, 0.059, 0.061, 0.061, 0.063,
        0.063, 0.067, 0.068, 0.072, 0.08,  0.09,  0.099, 0.124, 0.154, 0.192, 0.255, 0.287, 0.349,
        0.402, 0.443, 0.487, 0.513, 0.558, 0.584, 0.62,  0.606, 0.609, 0.651, 0.612, 0.61,  0.65,
        0.638, 0.627, 0.62,  0.63,  0.628, 0.642, 0.639, 0.657, 0.639, 0.635, 0.642};
    const std::vector<double> green = {
        0.092, 0.096, 0.098, 0.097, 0.098, 0.095, 0.095, 0.097, 0.095, 0.094, 0.097, 0.098, 0.096,
        0.101, 0.103, 0.104, 0.107, 0.109, 0.112, 0.115, 0.125, 0.14,  0.16,  0.187, 0.229, 0.285,
        0.343, 0.39,  0.435, 0.464, 0.472, 0.476, 0.481, 0.462, 0.447, 0.441, 0.426, 0.406, 0.373,
        0.347, 0.337, 0.314, 0.285, 0.277, 0.266, 0.25,  0.23,  0.207, 0.186, 0.171, 0.16,  0.148,
        0.141, 0.136, 0.13,  0.126, 0.123, 0.121, 0.122, 0.119, 0.114, 0.115, 0.117, 0.117, 0.118,
        0.12,  0.122, 0.128, 0.132, 0.139, 0.144, 0.146, 0.15,  0.152, 0.157, 0.159};
    const std::vector<double> w = every_4nm();
    expect_rgb(spectrum_to_rgb(w, white, SpectrumUse::kEmission), {0.885809f, 0.698859f, 0.666422f});
    expect_rgb(spectrum_to_rgb(w, red, SpectrumUse::kEmission), {0.570068f, 0.0430135f, 0.0443706f});
    expect_rgb(spectrum_to_rgb(w, green, SpectrumUse::kEmission), {0.105421f, 0.37798f, 0.076425f});
    expect_rgb(spectrum_to_rgb({400, 500, 600, 700}, {0.78, 0.78, 0.78, 0.78}, SpectrumUse::kEmission),
               {0.936461f, 0.740433f, 0.705267f});
    // Under D65 the nearly flat white is nearly grey.
    const Vec3f d = spectrum_to_rgb(w, white, SpectrumUse::kReflectance);
    EXPECT_NEAR(d.x / d.z, 1, 0.01);
}

// Zero outside the samples, linear between: a spectrum that is 1 only over 500–600 nm is green.
TEST(Spectrum, NarrowBandIsGreenAndClamped) {
    const Vec3f c = spectrum_to_rgb({500, 510, 590, 600}, {0, 1, 1, 0}, SpectrumUse::kReflectance);
    EXPECT_GT(c.y, c.x);
    EXPECT_GT(c.y, c.z);
    for (int k = 0; k < 3; ++k) {
        EXPECT_GE(c[k], 0.0f);
        EXPECT_LE(c[k], 1.0f);
    }
    EXPECT_EQ(spectrum_to_rgb({700, 800}, {1, 1}, SpectrumUse::kEmission).z, 0.0f);
}

}  // namespace
}  // namespace candela
