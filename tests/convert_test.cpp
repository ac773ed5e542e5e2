// `candela convert`: a scene of any format written as Candela JSON renders the same bytes as the
// original; output files are written atomically and a read-only one is kept unless --force.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/file_fixture.h"
#include "support/run_cli.h"

namespace {

namespace fs = std::filesystem;

using candela::testing::CommandResult;
using candela::testing::run_cli;

std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

class Convert : public candela::testing::FileFixture {
protected:
    // Converts `scene`, renders both with `method` and expects the same PNG bytes.
    void expect_same_render(const std::string& scene, const std::string& method) {
        const fs::path out = dir_ / "converted" / "scene.json";
        CommandResult r = run_cli("convert " + scene + " -o " + out.string() + " --force");
        ASSERT_EQ(r.status, 0) << r.output;
        const std::string opts = " -m " + method + " --res 40x30 --spp 4 --seed 5 -o ";
        r = run_cli("render " + scene + opts + (dir_ / "a.png").string());
        ASSERT_EQ(r.status, 0) << r.output;
        r = run_cli("render " + out.string() + opts + (dir_ / "b.png").string());
        ASSERT_EQ(r.status, 0) << r.output;
        const std::string a = bytes(dir_ / "a.png"), b = bytes(dir_ / "b.png");
        EXPECT_GT(a.size(), 100u);
        EXPECT_TRUE(a == b) << scene << " -m " << method << ": the converted scene renders differently";
    }
};

const std::string kSource = CANDELA_SOURCE_DIR;

TEST_F(Convert, JsonSceneRendersTheSameBytes) {
    // Every material model, textures, meshes from OBJ files, quadrics, area and point lights.
    expect_same_render(kSource + "/scenes/materials.json", "path");
    expect_same_render(kSource + "/scenes/materials.json", "phong");
    expect_same_render(kSource + "/scenes/window-room.json", "path");
}

TEST_F(Convert, PbrtSceneRendersTheSameBytes) {
    expect_same_render(kSource + "/scenes/cornell-mcguire.pbrt", "path");
}

TEST_F(Convert, MitsubaSceneRendersTheSameBytes) {
    expect_same_render(kSource + "/assets/cornell-box/mitsuba-cbox/cbox.xml", "path");
    // Meshes are binary PLY files beside the scene, named from it.
    EXPECT_TRUE(fs::is_regular_file(dir_ / "converted" / "scene.meshes" / "0.ply"));
    const std::string json = bytes(dir_ / "converted" / "scene.json");
    EXPECT_NE(json.find("\"file\": \"scene.meshes/0.ply\""), std::string::npos) << json;
    EXPECT_NE(json.find("\"name\": \"white\""), std::string::npos);
}

TEST_F(Convert, KeepsReadOnlyFilesUnlessForced) {
    const std::string scene = write("s.json", R"({"version": 1,
        "materials": [{"name": "m", "kd": 0.5}],
        "shapes": [{"type": "sphere", "material": "m"}]})");
    const fs::path out = dir_ / "out.json";
    std::ofstream(out) << "old";
    fs::permissions(out, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    CommandResult r = run_cli("convert " + scene + " -o " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("read-only"), std::string::npos) << r.output;
    EXPECT_EQ(bytes(out), "old");
    r = run_cli("convert " + scene + " -o " + out.string() + " --force");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(bytes(out).find("\"version\": 1"), std::string::npos);
    // Atomic: no partial file is left beside it, and the mode is kept.
    for (const auto& e : fs::directory_iterator(dir_))
        EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
    EXPECT_EQ(fs::status(out).permissions() & fs::perms::owner_write, fs::perms::none);
}

TEST_F(Convert, BadInputExitsTwo) {
    CommandResult r = run_cli("convert " + write("bad.xml", "<scene version=\"3.0.0\"><shape") +
                              " -o " + (dir_ / "o.json").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("bad.xml:1:"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "o.json"));
    r = run_cli("convert " + kSource + "/scenes/materials.json -o " + (dir_ / "o.png").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find(".json"), std::string::npos) << r.output;
    // What the JSON format cannot hold is named, not dropped.
    r = run_cli("convert " + kSource + "/scenes/gltf-waterbottle.json -o " +
                (dir_ / "w.json").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "w.json"));
}

}  // namespace
