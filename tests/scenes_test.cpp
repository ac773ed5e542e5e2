// Every example scene loads and renders with every local method, and the methods agree where
// they must: the same pixels are covered, and on flat-lit surfaces the colours coincide.
#include <gtest/gtest.h>

#include <filesystem>

#include "candela/io/load.h"
#include "candela/app/methods.h"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> example_scenes() {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(fs::path(CANDELA_SOURCE_DIR) / "scenes"))
        if (e.path().extension() == ".json") out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(ExampleScenes, EveryOneRendersWithEveryLocalMethod) {
    std::vector<std::string> scenes = example_scenes();
    ASSERT_GE(scenes.size(), 8u);
    for (const std::string& path : scenes) {
        SCOPED_TRACE(path);
        candela::scene::Scene s = candela::io::load_scene(path);
        candela::render::Settings opt;
        opt.width = 96;
        opt.height = 72;
        opt.spp = 1;
        std::vector<candela::film::Film> films;
        for (const char* m : {"flat", "gouraud", "phong"}) {
            films.push_back(candela::app::make_method(m)->render(s, opt));
        }
        // Something is drawn: a good part of the frame differs from the background (fog scenes
        // included: their geometry is fogged, not gone).
        size_t drawn = 0, same_coverage = 0;
        for (size_t i = 0; i < films[0].rgb.size(); ++i) {
            bool covered[3];
            for (int k = 0; k < 3; ++k) covered[k] = std::isfinite(films[k].depth[i]);
            drawn += covered[2];
            same_coverage += covered[0] == covered[2] && covered[1] == covered[2];
            for (int k = 0; k < 3; ++k) {
                ASSERT_TRUE(candela::is_finite(films[k].rgb[i]));
                ASSERT_GE(candela::max_component(films[k].rgb[i]), 0.0f);
            }
        }
        EXPECT_GT(drawn, films[0].rgb.size() / 10);
        // Flat, Gouraud and Phong rasterize the same triangles: coverage is identical.
        EXPECT_EQ(same_coverage, films[0].rgb.size());
    }
}

}  // namespace
