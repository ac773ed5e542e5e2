// `candela` on pbrt-v4 scenes and PLY meshes: bad input exits 2 with file:line:col (byte offset
// in binary PLY data), and `candela info` lists what the loader mapped approximately.
#include <gtest/gtest.h>

#include <string>

#include "support/file_fixture.h"
#include "support/run_cli.h"

namespace {

using candela::testing::CommandResult;
using candela::testing::run_cli;

using CliPbrt = candela::testing::FileFixture;

const char* kTriangle =
    "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2]\n";

// Each bad scene: exit 2, "candela: error: FILE:LINE:COL: …" with the expected words.
TEST_F(CliPbrt, BadInputExitsTwoWithItsPosition) {
    // A binary PLY cut short inside its face list: the 3 vertices, the list's count (3), then 3 of
    // its 12 index bytes.
    const std::string header =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n";
    write("cut.ply", header + std::string(36, '\0') + "\x03" + std::string(3, '\0'));
    write("bad.ply", "ply\nformat ascii 1.0\nelement vertex many\nend_header\n");
    struct Case {
        std::string file, text, where, words;
    };
    const Case cases[] = {
        {"unknown.pbrt", "WorldBegin\n  Frobnicate 1\n", "unknown.pbrt:2:3:", "Frobnicate"},
        {"type.pbrt", "Camera \"perspective\" \"integer fov\" 45\n", "type.pbrt:1:22:",
         "must be of type float"},
        {"missing.pbrt", "WorldBegin\nInclude \"gone.pbrt\"\n", "missing.pbrt:2:1:",
         "gone.pbrt\" not found"},
        {"noply.pbrt", "WorldBegin\nShape \"plymesh\" \"string filename\" \"gone.ply\"\n",
         "noply.pbrt:2:17:", "not found"},
        {"unbalanced.pbrt", "WorldBegin\n" + std::string(kTriangle) + "AttributeEnd\n",
         "unbalanced.pbrt:3:1:", "AttributeEnd without a matching AttributeBegin"},
        {"badply.pbrt", "WorldBegin\nShape \"plymesh\" \"string filename\" \"bad.ply\"\n",
         "bad.ply:3:", "many"},
        {"cutply.pbrt", "WorldBegin\nShape \"plymesh\" \"string filename\" \"cut.ply\"\n",
         "cut.ply: byte offset ", "face"},
    };
    for (const Case& c : cases) {
        const std::string scene = write(c.file, c.text);
        const CommandResult r = run_cli("render " + scene + " -o " + (dir_ / "x.png").string());
        EXPECT_EQ(r.status, 2) << c.file << ": " << r.output;
        EXPECT_NE(r.output.find("candela: error: "), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(c.where), std::string::npos) << c.where << " in " << r.output;
        EXPECT_NE(r.output.find(c.words), std::string::npos) << c.words << " in " << r.output;
        EXPECT_FALSE(std::filesystem::exists(dir_ / "x.png")) << c.file;
    }
    // The PLY files on their own, too.
    for (const char* ply : {"bad.ply", "cut.ply"}) {
        const CommandResult r = run_cli("info " + (dir_ / ply).string());
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find(ply), std::string::npos) << r.output;
    }
}

TEST_F(CliPbrt, InfoListsTheApproximations) {
    const std::string scene = write(
        "approx.pbrt", "WorldBegin\nMaterial \"coateddiffuse\"\n" + std::string(kTriangle) +
                           "LightSource \"point\" \"blackbody I\" 4000\n");
    CommandResult r = run_cli("info " + scene);
    ASSERT_EQ(r.status, 0) << r.output;
    const size_t at = r.output.find("approximations:\n");
    ASSERT_NE(at, std::string::npos) << r.output;
    EXPECT_NE(r.output.find("  Material \"coateddiffuse\" → metallic-roughness", at),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("  blackbody 4000 K", at), std::string::npos) << r.output;
    // A scene that maps exactly has no such heading.
    r = run_cli("info " + write("exact.pbrt", "WorldBegin\n" + std::string(kTriangle)));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("approximations:"), std::string::npos) << r.output;
}

}  // namespace
