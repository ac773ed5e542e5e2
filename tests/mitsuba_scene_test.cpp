// Mitsuba 3's Cornell box (assets/cornell-box/mitsuba-cbox/cbox.xml, copied unchanged from
// mitsuba-data) renders like Mitsuba 3's own picture of it
// (assets/cornell-box/reference/mitsuba3_cbox_complete.png, a tone-mapped sRGB image whose render
// settings were not recorded): the mean of each sRGB channel within 10 %.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "candela/app/methods.h"
#include "candela/film/film.h"
#include "candela/io/image.h"
#include "candela/io/load.h"

namespace candela {
namespace {

// Mean of each channel of 8-bit RGB, in [0, 1].
Vec3f mean8(const std::vector<uint8_t>& rgb) {
    double s[3] = {0, 0, 0};
    for (size_t i = 0; i < rgb.size(); ++i) s[i % 3] += rgb[i];
    const double n = double(rgb.size() / 3) * 255;
    return {float(s[0] / n), float(s[1] / n), float(s[2] / n)};
}

TEST(MitsubaScene, CornellBoxMatchesMitsubasPicture) {
    const std::string assets = std::string(CANDELA_SOURCE_DIR) + "/assets/cornell-box/";
    const scene::Scene s = io::load_scene(assets + "mitsuba-cbox/cbox.xml");
    render::Settings ro;
    ro.width = ro.height = 64;
    ro.spp = 64;
    ro.seed = 3;
    const film::Film f = app::make_method("path")->render(s, ro);
    const Vec3f ours = mean8(film::to_srgb8(f));
    int w = 0, h = 0;
    const Vec3f ref = mean8(io::read_png8(assets + "reference/mitsuba3_cbox_complete.png", &w, &h));
    ASSERT_EQ(w, 512);
    std::printf("mean sRGB: Candela %.4f %.4f %.4f, Mitsuba %.4f %.4f %.4f\n", ours.x, ours.y,
                ours.z, ref.x, ref.y, ref.z);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(ours[c] / ref[c], 1, 0.10) << "channel " << c << ": " << ours[c] << " vs "
                                                << ref[c];
        RecordProperty("candela_over_mitsuba_" + std::to_string(c),
                       std::to_string(ours[c] / ref[c]));
    }
    // The red wall (x ≈ 550 mm) on the left, the green one on the right, as in Mitsuba's image:
    // the image's left edge is far redder than its right.
    Vec3f left, right;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width / 8; ++x) {
            left += f.at(x + f.width / 16, y);
            right += f.at(f.width - 1 - f.width / 16 - x, y);
        }
    EXPECT_GT(left.x / left.y, 4 * right.x / right.y);
}

}  // namespace
}  // namespace candela
