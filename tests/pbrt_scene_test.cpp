// A pbrt-v4 scene of McGuire's Cornell box (scenes/cornell-mcguire.pbrt, written from the OBJ by
// scripts/cornell_obj_to_pbrt.py) renders like the JSON scene of the same box.
#include <gtest/gtest.h>

#include <string>

#include "candela/app/methods.h"
#include "candela/io/load.h"
#include "support/film_mean.h"

namespace candela {
namespace {

Vec3f half_mean(const film::Film& f, bool left) {
    Vec3f s;
    int n = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = left ? 0 : f.width / 2; x < (left ? f.width / 2 : f.width); ++x, ++n)
            s += f.at(x, y);
    return s / float(n);
}

TEST(PbrtScene, McGuireCornellBoxMatchesTheJsonScene) {
    const std::string dir = std::string(CANDELA_SOURCE_DIR) + "/scenes/";
    const scene::Scene pbrt = io::load_scene(dir + "cornell-mcguire.pbrt");
    const scene::Scene json = io::load_scene(dir + "cornell-mcguire.json");
    render::Settings ro;
    ro.width = ro.height = 48;
    ro.spp = 64;
    ro.seed = 7;
    const film::Film a = app::make_method("path")->render(pbrt, ro);
    ro.seed = 8;  // independent noise: the agreement is not one of shared random numbers
    const film::Film b = app::make_method("path")->render(json, ro);
    const Vec3f ma = testing::film_mean(a), mb = testing::film_mean(b);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(ma[c] / mb[c], 1, 0.02) << "channel " << c;
        RecordProperty("pbrt_over_json_" + std::to_string(c), std::to_string(ma[c] / mb[c]));
    }
    // Not mirrored: the red wall on the left in both.
    const Vec3f la = half_mean(a, true), ra = half_mean(a, false), lb = half_mean(b, true);
    EXPECT_GT(la.x / la.y, 1.5f * ra.x / ra.y);
    EXPECT_NEAR(la.x / lb.x, 1, 0.03);
}

}  // namespace
}  // namespace candela
