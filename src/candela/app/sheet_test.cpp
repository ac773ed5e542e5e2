#include "candela/app/sheet.h"

#include <gtest/gtest.h>

#include "candela/core/error.h"
#include "support/file_fixture.h"

namespace candela::app {
namespace {

using Sheet = candela::testing::FileFixture;

const std::string kFont = std::string(CANDELA_FONT_DIR) + "/DejaVuSans.ttf";

TEST_F(Sheet, AMissingOrBrokenFontIsAnErrorNamingTheFile) {
    try {
        Font::load((dir_ / "none.ttf").string());
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("none.ttf: cannot open the font"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("fonts-dejavu-core"), std::string::npos);
    }
    const std::string junk = write("junk.ttf", "this is not a font at all");
    EXPECT_THROW(Font::load(junk), Error);
}

TEST_F(Sheet, TextLeavesInkWhereItIsDrawnAndWidthsAdd) {
    const Font font = Font::load(kFont);
    Canvas c(200, 40, {255, 255, 255});
    const float advance = font.draw(c, 10, 30, 20, "Hello", {0, 0, 0});
    EXPECT_NEAR(advance, font.width("Hello", 20), 1e-3);
    EXPECT_GT(font.width("Hello world", 20), font.width("Hello", 20));
    EXPECT_NEAR(font.width("ab", 20) * 2, font.width("ab", 40), 1.0);  // scales with the size
    int dark = 0, dark_right = 0;
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 200; ++x) {
            const bool ink = c.rgb[(size_t(y) * 200 + x) * 3] < 128;
            dark += ink;
            dark_right += ink && x > 10 + advance + 2;
        }
    EXPECT_GT(dark, 50);       // the glyphs are there
    EXPECT_EQ(dark_right, 0);  // and nothing past the advance
}

TEST_F(Sheet, ImagesLandWholeInTheirCells) {
    const Font font = Font::load(kFont);
    SheetLayout L;
    L.title = "title";
    L.image_width = 20;
    L.image_height = 10;
    std::vector<uint8_t> red(20 * 10 * 3), blue(20 * 10 * 3);
    for (size_t i = 0; i < red.size(); i += 3) {
        red[i] = 255;
        blue[i + 2] = 255;
    }
    L.cells = {{"a", "1 s", red, {}, {}}, {"b", "2 s", blue, red, {"FLIP 0.1"}}};
    const Canvas c = compose_sheet(L, font, font);
    int reds = 0, blues = 0;
    for (size_t i = 0; i < c.rgb.size(); i += 3) {
        reds += c.rgb[i] == 255 && c.rgb[i + 1] == 0 && c.rgb[i + 2] == 0;
        blues += c.rgb[i] == 0 && c.rgb[i + 1] == 0 && c.rgb[i + 2] == 255;
    }
    EXPECT_EQ(reds, 2 * 200);  // the first render and the second's error map
    EXPECT_EQ(blues, 200);
    EXPECT_GE(c.width, 2 * 150);  // two cells side by side
}

}  // namespace
}  // namespace candela::app
