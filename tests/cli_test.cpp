// The `candela` command line end to end: exit codes, messages on bad input, outputs.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "candela/app/memory_budget.h"
#include "candela/io/image.h"
#include "candela/io/load.h"
#include "candela/radiosity/lightmap.h"
#include "support/file_fixture.h"
#include "support/run_cli.h"

namespace {

namespace fs = std::filesystem;

using candela::testing::CommandResult;
using candela::testing::run_cli;

using Cli = candela::testing::FileFixture;

const char* kTinyScene = R"({
  "version": 1,
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40},
  "background": [0, 0, 1],
  "lights": [{"type": "directional", "direction": [0, 0, -1]}],
  "materials": [{"name": "red", "ka": 0, "kd": [1, 0, 0]}],
  "shapes": [{"type": "sphere", "radius": 0.5, "material": "red"}],
  "render": {"width": 32, "height": 24}
})";

TEST_F(Cli, RendersAPngAndPrintsItsPath) {
    std::string scene = write("tiny.json", kTinyScene);
    std::string out = (dir_ / "tiny.png").string();
    CommandResult r = run_cli("render " + scene + " -m gouraud -o " + out);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(out), std::string::npos);
    int w = 0, h = 0;
    std::vector<uint8_t> px = candela::io::read_png8(out, &w, &h);
    ASSERT_EQ(w, 32);
    ASSERT_EQ(h, 24);
    // The corner sees the blue background, the centre the red sphere lit head-on (kd = 1).
    EXPECT_EQ(px[0], 0);
    EXPECT_EQ(px[2], 255);
    size_t c = (12 * 32 + 16) * 3;
    EXPECT_GE(px[c], 250);  // cos θ ≈ 1 at the pixel nearest the centre
    EXPECT_EQ(px[c + 2], 0);
}

TEST_F(Cli, ResolutionAndMethodFromTheCommandLineWin) {
    std::string scene = write("tiny.json", kTinyScene);
    std::string out = (dir_ / "big.png").string();
    ASSERT_EQ(run_cli("render " + scene + " -m flat --res 50x40 --threads 1 -o " + out).status, 0);
    int w = 0, h = 0;
    candela::io::read_png8(out, &w, &h);
    EXPECT_EQ(w, 50);
    EXPECT_EQ(h, 40);
}

TEST_F(Cli, ExrOutputIsLinear) {
    std::string scene = write("tiny.json", kTinyScene);
    std::string out = (dir_ / "tiny.exr").string();
    ASSERT_EQ(run_cli("render " + scene + " -o " + out).status, 0);
    candela::scene::Texture t = candela::io::read_texture(out);
    ASSERT_EQ(t.width, 32);
    EXPECT_FLOAT_EQ(t.rgba[2], 1.0f);  // background blue, exactly
}

// Path tracing from the command line: --sampler and --time-limit reach the renderer, and an EXR
// carries the AOV channels (spp: the samples every pixel actually got).
TEST_F(Cli, PathSamplerTimeLimitAndAovs) {
    std::string scene = write("tiny.json", kTinyScene);
    std::string out = (dir_ / "p.exr").string();
    CommandResult r =
        run_cli("render " + scene + " -m path --spp 4 --sampler independent -o " + out);
    ASSERT_EQ(r.status, 0) << r.output;
    auto ch = candela::io::read_exr_channels(out);
    for (const char* name : {"R", "G", "B", "Z", "albedo.R", "N.X", "spp"})
        ASSERT_EQ(ch.count(name), 1u) << name;
    for (float v : ch.at("spp")) ASSERT_EQ(v, 4.0f);
    EXPECT_FLOAT_EQ(ch.at("B")[0], 1.0f);  // the corner sees the blue background
    const size_t c = 12 * 32 + 16;
    EXPECT_FLOAT_EQ(ch.at("albedo.R")[c], 1.0f);  // the red sphere's kd
    EXPECT_NEAR(ch.at("Z")[c], 2.5f, 0.01f);     // its front at z = 0.5, the eye at z = 3
    // A limit the first pass crosses keeps just that pass.
    r = run_cli("render " + scene + " -m path --spp 64 --time-limit 0.000001 -o " + out);
    ASSERT_EQ(r.status, 0) << r.output;
    ch = candela::io::read_exr_channels(out);
    for (float v : ch.at("spp")) ASSERT_EQ(v, 1.0f);
    r = run_cli("render " + scene + " -m path --sampler halton -o " + out);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--sampler \"halton\": expected independent or sobol"),
              std::string::npos)
        << r.output;
}

// Ctrl-C (SIGINT) stops a progressive render between tiles: the command exits 130 and writes the
// whole passes it finished — every pixel with the same sample count, a count of 1, 2, 4, ... (or
// none, if the first pass was not done).
TEST_F(Cli, InterruptWritesTheFinishedPasses) {
    std::string scene = write("tiny.json", kTinyScene);
    std::string out = (dir_ / "i.exr").string();
    const std::string cmd = "sh -c '" + std::string(CANDELA_CLI_PATH) + " render " + scene +
                            " -m path --res 256x192 --spp 65536 -o " + out +
                            " >/dev/null 2>&1 & p=$!; sleep 1.5; kill -INT $p; wait $p; echo $?'";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    char buf[64] = {};
    const size_t n = fread(buf, 1, sizeof buf - 1, p);
    pclose(p);
    EXPECT_EQ(std::string(buf, n), "130\n");
    ASSERT_TRUE(fs::exists(out));
    const auto ch = candela::io::read_exr_channels(out);
    const std::vector<float>& spp = ch.at("spp");
    ASSERT_EQ(spp.size(), size_t(256 * 192));
    for (float v : spp) ASSERT_EQ(v, spp[0]);
    const int k = int(spp[0]);
    EXPECT_LT(k, 65536);
    EXPECT_TRUE(k == 0 || (k & (k - 1)) == 0) << k;  // passes of 1, 1, 2, 4, ...
}

// Options a method cannot honour are errors naming the option, never silently ignored: an AOV of
// the ray tracers on a rasterizer or on the path tracer, radiosity's wireframe on a ray tracer, a
// baked solution on any method but radiosity, an unknown AOV or structure.
TEST_F(Cli, OptionsAMethodCannotHonourAreErrors) {
    std::string scene = write("tiny.json", kTinyScene);
    std::string out = (dir_ / "x.png").string();
    const std::pair<const char*, const char*> cases[] = {
        {"-m phong --aov normal", "--aov: the rasterizing methods show no AOVs"},
        {"-m path --aov depth", "--aov: the path tracer writes its AOVs"},
        {"-m whitted --aov wireframe", "--aov wireframe: only the radiosity method"},
        {"-m raycast --aov depth-tree", "--aov depth-tree: only the whitted method"},
        {"-m whitted --aov photons", "--aov photons: only the photon method"},
        {"-m photon --aov normal", "--aov: the photon method shows only \"photons\""},
        {"-m raycast --aov albedo", "--aov \"albedo\": expected normal, depth"},
        {"-m raycast --accel kd", "--accel: "},
        {"-m path --solution nothing.rad", "--solution: only the radiosity method"},
    };
    for (const auto& [args, message] : cases) {
        CommandResult r = run_cli("render " + scene + " " + args + " -o " + out);
        EXPECT_EQ(r.status, 2) << args << ": " << r.output;
        EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
    }
    EXPECT_FALSE(fs::exists(out));
}

// --seed replaces the scene's render.seed: the same seed gives the same image bit for bit, another
// seed another one (the path tracer's noise moves), and the scene's own seed equals --seed 0.
TEST_F(Cli, SeedSelectsTheRandomSequence) {
    std::string scene = write("tiny.json", kTinyScene);
    auto render = [&](const std::string& flags, const std::string& name) {
        const std::string out = (dir_ / name).string();
        CommandResult r = run_cli("render " + scene + " -m path --spp 2 " + flags + " -o " + out);
        EXPECT_EQ(r.status, 0) << r.output;
        return candela::io::read_exr_channels(out).at("R");
    };
    const auto a = render("--seed 7", "a.exr"), b = render("--seed 7", "b.exr");
    const auto c = render("--seed 8", "c.exr"), d = render("", "d.exr");
    const auto e = render("--seed 0", "e.exr");
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    EXPECT_EQ(d, e);
}

TEST_F(Cli, SceneErrorNamesFileLineAndColumnAndExitsTwo) {
    std::string scene = write("bad.json", "{\n  \"version\": 1,\n  \"camera\": {\"fov\": 200}\n}\n");
    CommandResult r = run_cli("render " + scene + " -o " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("candela: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("bad.json:3:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("fov"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

// Mitsuba XML: malformed XML and an unknown ref id are errors at file:line:col, exit 2; an
// unknown plugin renders with --lenient (one warning) and is an error without it.
TEST_F(Cli, MitsubaErrorsExitTwo) {
    std::string bad = write("bad.xml", "<scene version=\"3.0.0\">\n  <shape type=\"sphere\" x=>\n");
    CommandResult r = run_cli("render " + bad + " -o " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("bad.xml:2:26: malformed XML"), std::string::npos) << r.output;
    std::string ref = write("ref.xml", "<scene version=\"3.0.0\">\n<shape type=\"sphere\">"
                                       "<ref id=\"nope\"/></shape>\n</scene>\n");
    r = run_cli("render " + ref + " -o " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("ref.xml:2:22: <ref id=\"nope\">"), std::string::npos) << r.output;
    std::string hair = write("hair.xml", "<scene version=\"3.0.0\">\n<shape type=\"sphere\">"
                                         "<bsdf type=\"hair\"/></shape>\n"
                                         "<emitter type=\"constant\"/></scene>\n");
    r = run_cli("render " + hair + " --res 8x8 --spp 1 -o " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("--lenient"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
    r = run_cli("render " + hair + " --lenient --res 8x8 --spp 1 -o " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("skipped (--lenient)"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir_ / "x.png"));
}

TEST_F(Cli, UnknownMethodListsTheKnownOnes) {
    std::string scene = write("tiny.json", kTinyScene);
    CommandResult r = run_cli("render " + scene + " -m raytrace -o " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("unknown method \"raytrace\""), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("gouraud"), std::string::npos) << r.output;
}

TEST_F(Cli, MissingSceneFileIsAnError) {
    CommandResult r = run_cli("render " + (dir_ / "nope.json").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("nope.json"), std::string::npos) << r.output;
}

TEST_F(Cli, BadResolutionIsAnError) {
    std::string scene = write("tiny.json", kTinyScene);
    for (const char* res : {"0x10", "10x", "40000x10", "axb"}) {
        CommandResult r =
            run_cli("render " + scene + " --res " + res + " -o " + (dir_ / "x.png").string());
        EXPECT_EQ(r.status, 2) << res;
        EXPECT_NE(r.output.find("--res"), std::string::npos) << r.output;
    }
}

TEST_F(Cli, RefusesToOverwriteTheSceneOrWriteAnUnknownFormat) {
    std::string scene = write("tiny.json", kTinyScene);
    std::string before = kTinyScene;
    CommandResult r = run_cli("render " + scene + " -o " + (dir_ / "tiny.txt").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("unknown image format"), std::string::npos) << r.output;
    // A scene file named like an image is not overwritten by its own render.
    std::string png_scene = write("scene.png", kTinyScene);
    r = run_cli("render " + png_scene + " -o " + png_scene);
    EXPECT_EQ(r.status, 2);
    std::ifstream in(png_scene);
    std::string after((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(after, before);
}

TEST_F(Cli, InfoDescribesTheScene) {
    std::string scene = write("tiny.json", kTinyScene);
    CommandResult r = run_cli("info " + scene);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("1 sphere"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("directional"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("red"), std::string::npos) << r.output;
}

TEST_F(Cli, NoSubcommandIsAUsageError) {
    EXPECT_EQ(run_cli("").status, 2);
    EXPECT_EQ(run_cli("--help").status, 0);
}

}  // namespace

namespace {

TEST_F(Cli, BakeLightmapWritesTheFourFiles) {
    const std::string scene = std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json";
    const fs::path lm = dir_ / "lm";
    fs::create_directories(lm);
    CommandResult r = run_cli("bake " + scene +
                              " --element-size 0.25 --hemicube 32 --threshold 0.01 --lightmap " +
                              lm.string() + " --lightmap-size 128");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* f : {"lightmap.exr", "lightmap.png", "scene.gltf", "scene.bin"})
        EXPECT_TRUE(fs::exists(lm / f)) << f;
    int w = 0, h = 0;
    candela::io::read_png8((lm / "lightmap.png").string(), &w, &h);
    EXPECT_EQ(w, 128);
    EXPECT_EQ(h, 128);
    for (const auto& e : fs::directory_iterator(lm))
        EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
    // The density and the size are alternatives.
    EXPECT_EQ(run_cli("bake " + scene + " --lightmap " + lm.string() +
                      " --lightmap-size 64 --texels-per-unit 10").status, 2);
    // A folder that does not exist yet is made (with its parents); a file is not a folder.
    const fs::path fresh = dir_ / "new" / "lm";
    r = run_cli("bake " + scene +
                " --element-size 0.25 --hemicube 32 --threshold 0.01 --lightmap " + fresh.string() +
                " --lightmap-size 32");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(fresh / "scene.gltf"));
    r = run_cli("bake " + scene + " --lightmap " + write("file", "x"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("not a folder"), std::string::npos) << r.output;
}

// The whole of a file, for the output tests.
std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// The light map's files are output files like render's (app/output_file.h): a read-only one is
// refused before the bake unless --force, which replaces it atomically and keeps its mode.
TEST_F(Cli, BakeLightmapRefusesReadOnlyFilesUnlessForced) {
    const std::string scene = std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json";
    const fs::path lm = dir_ / "lm";
    const std::string gltf = write("lm/scene.gltf", "old");
    ASSERT_EQ(chmod(gltf.c_str(), 0444), 0);
    const std::string base = "bake " + scene +
                             " --element-size 0.5 --hemicube 16 --threshold 0.05 --lightmap " +
                             lm.string() + " --lightmap-size 32";
    CommandResult r = run_cli(base);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("scene.gltf: the file is read-only"), std::string::npos) << r.output;
    EXPECT_EQ(file_text(gltf), "old");
    EXPECT_FALSE(fs::exists(lm / "lightmap.exr"));  // refused before the bake
    r = run_cli(base + " --force");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(file_text(gltf).find("\"asset\""), std::string::npos);
    struct stat st {};
    ASSERT_EQ(stat(gltf.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0444u);
    for (const auto& e : fs::directory_iterator(lm))
        EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

TEST_F(Cli, BakeAdaptiveAddsElements) {
    const std::string scene = std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json";
    const std::string rad = (dir_ / "a.rad").string();
    const std::string base = "bake " + scene + " --element-size 0.25 --hemicube 32 --threshold 0.01 -o " + rad;
    auto elements = [](const std::string& out) {
        int patches = 0, elements = 0;
        size_t at = out.rfind("candela: ", out.find(" patches, "));  // not a warning line
        if (at != std::string::npos)
            std::sscanf(out.c_str() + at, "candela: %d patches, %d elements", &patches, &elements);
        return elements;
    };
    CommandResult plain = run_cli(base);
    ASSERT_EQ(plain.status, 0) << plain.output;
    CommandResult adaptive = run_cli(base + " --adaptive 1 --adaptive-threshold 0.1");
    ASSERT_EQ(adaptive.status, 0) << adaptive.output;
    EXPECT_NE(adaptive.output.find("adaptive subdivision split"), std::string::npos) << adaptive.output;
    EXPECT_GT(elements(plain.output), 0) << plain.output;
    EXPECT_GT(elements(adaptive.output), elements(plain.output)) << adaptive.output;
    // The hierarchical solver refines on its own; a baked solution is shown as it was baked.
    EXPECT_EQ(run_cli(base + " --adaptive 1 --solver hierarchical").status, 2);
    EXPECT_EQ(run_cli("render " + scene + " -m radiosity --solution " + rad + " --adaptive 1 -o " +
                      (dir_ / "x.png").string()).status, 2);
}

TEST_F(Cli, RadiosityWireframeIsTwiceAsWide) {
    const std::string scene = std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json";
    const std::string rad = (dir_ / "c.rad").string(), png = (dir_ / "w.png").string();
    ASSERT_EQ(run_cli("bake " + scene + " --element-size 0.25 --hemicube 32 --threshold 0.01 -o " + rad).status, 0);
    CommandResult r = run_cli("render " + scene + " -m radiosity --solution " + rad +
                              " --aov wireframe --res 64x48 -o " + png);
    ASSERT_EQ(r.status, 0) << r.output;
    int w = 0, h = 0;
    std::vector<uint8_t> px = candela::io::read_png8(png, &w, &h);
    ASSERT_EQ(w, 128);
    ASSERT_EQ(h, 48);
    // The right half has the black edges the left half lacks.
    int left = 0, right = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < 64; ++x) {
            auto black = [&](int xx) {
                const uint8_t* p = &px[(size_t(y) * w + xx) * 3];
                return p[0] == 0 && p[1] == 0 && p[2] == 0;
            };
            left += black(x);
            right += black(64 + x);
        }
    EXPECT_GT(right, left + 200);
    EXPECT_EQ(run_cli("render " + scene + " -m radiosity --solution " + rad + " --aov depth -o " + png).status, 2);
}

// `--lightmap-source path`: the path tracer's light map, no radiosity solve and no .rad; the EXR
// is the library's bake_lightmap_path of the same scene, size and samples, texel for texel (the
// bake is deterministic for any thread count). Misused options are input errors.
TEST_F(Cli, BakeLightmapFromThePathTracer) {
    const std::string scene = std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json";
    const fs::path lm = dir_ / "lm";
    fs::create_directories(lm);
    CommandResult r = run_cli("bake " + scene + " --lightmap " + lm.string() +
                              " --lightmap-source path --lightmap-spp 8 --lightmap-size 64");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find(".rad"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("patches"), std::string::npos) << "no radiosity solve: " << r.output;
    for (const char* f : {"lightmap.exr", "lightmap.png", "scene.gltf", "scene.bin"})
        EXPECT_TRUE(fs::exists(lm / f)) << f;
    candela::radiosity::LightmapOptions o;
    o.size = 64;
    candela::radiosity::PathLightmapOptions po;
    po.spp = 8;
    const candela::radiosity::Lightmap map =
        candela::radiosity::bake_lightmap_path(candela::io::load_scene(scene), o, po);
    candela::scene::Texture exr = candela::io::read_texture((lm / "lightmap.exr").string(), true);
    ASSERT_EQ(exr.width, map.width());
    ASSERT_EQ(exr.height, map.height());
    float lit = 0;
    for (size_t i = 0; i < map.image.rgb.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(exr.rgba[4 * i + k], map.image.rgb[i][k]) << i;
            lit += map.image.rgb[i][k];
        }
    EXPECT_GT(lit, 0);
    const std::string base = "bake " + scene + " --lightmap " + lm.string();
    EXPECT_EQ(run_cli(base + " --lightmap-source photon").status, 2);
    EXPECT_EQ(run_cli(base + " --lightmap-spp 8").status, 2) << "--lightmap-spp needs path";
    EXPECT_EQ(run_cli(base + " --lightmap-source path -o " + (dir_ / "c.rad").string()).status, 2);
    EXPECT_EQ(run_cli("bake " + scene + " --lightmap-source path").status, 2);
    EXPECT_FALSE(fs::exists(dir_ / "c.rad"));
}

// ---- Stopping, resuming, output errors and memory budgets (issue 21) ----

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The CLI as a child process of its own (stdout and stderr into `log`), so that a test can
// signal it: its pid, or -1.
pid_t spawn_cli(const std::string& args, const fs::path& log) {
    const std::string cmd =
        "exec " + std::string(CANDELA_CLI_PATH) + " " + args + " >" + log.string() + " 2>&1";
    const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
    pid_t pid = -1;
    if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) !=
        0)
        return -1;
    return pid;
}

// The exit status of a child, -1 if it did not exit (a signal killed it).
int wait_status(pid_t pid) {
    int st = 0;
    if (waitpid(pid, &st, 0) != pid) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// "stopped by SIGTERM after N of M samples per pixel": N, or -1.
int reported_samples(const std::string& log) {
    const size_t at = log.find(" after ");
    if (at == std::string::npos) return -1;
    return std::atoi(log.c_str() + at + 7);
}

// SIGTERM (a scheduler's preemption) and SIGINT (Ctrl-C) stop a render after its whole passes:
// exit 143 and 130, the image written with the samples it reports — bit for bit the image of a
// render asked for that many samples per pixel — and a checkpoint from which a resumed render
// continues: one more pass gives, bit for bit, the render of twice the samples.
TEST_F(Cli, SigtermAndSigintWriteTheFinishedPassesAndACheckpoint) {
    const std::string scene = write("tiny.json", kTinyScene);
    const std::string base = "render " + scene + " -m path --res 64x48 ";
    for (const auto& [sig, status] : {std::pair{SIGTERM, 143}, std::pair{SIGINT, 130}}) {
        SCOPED_TRACE(sig == SIGTERM ? "SIGTERM" : "SIGINT");
        const fs::path out = dir_ / "stopped.exr", ck = dir_ / "ck.bin", log = dir_ / "log";
        fs::remove(ck);
        const pid_t pid = spawn_cli(base + "--spp 1048576 --checkpoint " + ck.string() +
                                        " --checkpoint-every 0 -o " + out.string(),
                                    log);
        ASSERT_GT(pid, 0);
        // The first checkpoint means the first pass is done: the render is under way.
        const auto start = std::chrono::steady_clock::now();
        while (!fs::exists(ck) &&
               std::chrono::steady_clock::now() - start < std::chrono::minutes(2))
            usleep(20000);
        ASSERT_TRUE(fs::exists(ck)) << read_text(log);
        kill(pid, sig);
        ASSERT_EQ(wait_status(pid), status) << read_text(log);
        const std::string text = read_text(log);
        const int n = reported_samples(text);
        ASSERT_GE(n, 1) << text;
        ASSERT_LT(n, 1048576) << text;
        EXPECT_NE(text.find("continue with --resume " + ck.string()), std::string::npos) << text;
        const auto channels = candela::io::read_exr_channels(out.string());  // kept alive
        for (float v : channels.at("spp")) ASSERT_EQ(v, float(n));
        const fs::path ref = dir_ / "ref.exr";
        CommandResult r = run_cli(base + "--spp " + std::to_string(n) + " -o " + ref.string());
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_EQ(read_text(out), read_text(ref))
            << "the stopped image is not the " << n << "-spp render";
        // Resumed for one pass (the time limit stops it after the pass that crosses it).
        const fs::path resumed = dir_ / "resumed.exr";
        r = run_cli(base + "--spp 1048576 --time-limit 0.000001 --resume " + ck.string() + " -o " +
                    resumed.string());
        ASSERT_EQ(r.status, 0) << r.output;
        r = run_cli(base + "--spp " + std::to_string(2 * n) + " -o " + ref.string());
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_EQ(read_text(resumed), read_text(ref)) << "resumed after " << n << " spp";
    }
}

// A render stopped after each of its passes in turn (--time-limit stops after one pass; each
// run resumes the last one's checkpoint and saves its own), at alternating thread counts, ends
// with the bytes of the uninterrupted render — with the box filter and with a Gaussian (whose
// samples reach the neighbouring tiles).
TEST_F(Cli, ARenderResumedAfterEveryPassIsTheUninterruptedOne) {
    for (const char* filter : {"box", "gaussian"}) {
        SCOPED_TRACE(filter);
        std::string text = kTinyScene;
        text.replace(text.find("\"render\": {"), 11,
                     std::string("\"render\": {\"path\": {\"filter\": \"") + filter +
                         "\", \"filter_radius\": " + (filter[0] == 'b' ? "0.5" : "1.5") + "}, ");
        const std::string scene = write(std::string(filter) + ".json", text);
        const std::string base = "render " + scene + " -m path --spp 16 ";
        const fs::path whole = dir_ / "whole.png", part = dir_ / "part.png", ck = dir_ / "ck";
        fs::remove(ck);
        CommandResult r = run_cli(base + "--threads 2 -o " + whole.string());
        ASSERT_EQ(r.status, 0) << r.output;
        // Passes of 1, 1, 2, 4, 8 samples: five runs.
        for (int run = 0; run < 5; ++run) {
            const std::string resume = run == 0 ? "" : "--resume " + ck.string() + " ";
            r = run_cli(base + resume + "--checkpoint " + ck.string() + " --time-limit 0.000001 " +
                        "--threads " + std::to_string(1 + run % 2) + " -o " + part.string());
            ASSERT_EQ(r.status, 0) << r.output;
            if (run < 4) {
                EXPECT_NE(read_text(part), read_text(whole)) << "run " << run;
            }
        }
        EXPECT_EQ(read_text(part), read_text(whole));
        // Resuming a finished render renders nothing more and writes the same image.
        r = run_cli(base + "--resume " + ck.string() + " -o " + part.string());
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_EQ(read_text(part), read_text(whole));
    }
}

// A checkpoint resumes only its own render; a damaged or foreign file is an error with its byte
// offset; a one-pass method has nothing to resume.
TEST_F(Cli, ACheckpointOfAnotherRenderOrABadFileIsRefused) {
    const std::string scene = write("tiny.json", kTinyScene);
    const std::string ck = (dir_ / "ck").string(), out = (dir_ / "x.png").string();
    const std::string base = "render " + scene + " -o " + out + " ";
    ASSERT_EQ(run_cli(base + "-m path --spp 4 --checkpoint " + ck).status, 0);
    const std::pair<std::string, std::string> cases[] = {
        {"-m path --spp 8 --resume " + ck,
         ck + ": the checkpoint is of spp=4, this render asks for spp=8"},
        {"-m path --spp 4 --seed 3 --resume " + ck, "seed=0, this render asks for seed=3"},
        {"-m path --spp 4 --res 30x20 --resume " + ck, "width=32, this render asks for width=30"},
        {"-m path --spp 4 --resume " + write("short", read_text(ck).substr(0, 40)),
         "short: byte 20: the file ends inside the identity"},
        {"-m path --spp 4 --resume " + scene, "tiny.json: byte 0: not a Candela checkpoint"},
        {"-m path --spp 4 --resume " + (dir_ / "none").string(), "none: not found"},
        {"--spp 4 -m whitted --resume " + ck, "--resume: only the progressive methods"},
        {"--spp 4 -m photon --aov photons --checkpoint " + ck,
         "--checkpoint: only the progressive"},
    };
    for (const auto& [args, message] : cases) {
        CommandResult r = run_cli(base + args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.output;
        EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
    }
    // A scene changed since the checkpoint (another colour) is another render.
    std::string text = kTinyScene;
    text.replace(text.find("[1, 0, 0]"), 9, "[0, 1, 0]");
    std::ofstream(scene) << text;
    CommandResult r = run_cli(base + "-m path --spp 4 --resume " + ck);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("a scene whose data differ"), std::string::npos) << r.output;
}

// Output errors name the real cause: a folder given as the image; folders made as needed; a
// read-only image refused unless --force, which keeps its mode; a replaced image keeps its mode.
TEST_F(Cli, OutputErrorsNameTheirCause) {
    const std::string scene = write("tiny.json", kTinyScene);
    const std::string base = "render " + scene + " -m flat -o ";
    fs::create_directories(dir_ / "folder.png");
    CommandResult r = run_cli(base + (dir_ / "folder.png").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("folder.png: is a folder"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("Success"), std::string::npos) << r.output;

    const fs::path deep = dir_ / "a" / "b" / "c.png";
    r = run_cli(base + deep.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(deep));

    const std::string ro = write("ro.png", "not an image");
    ASSERT_EQ(chmod(ro.c_str(), 0444), 0);
    r = run_cli(base + ro);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("ro.png: the file is read-only"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
    EXPECT_EQ(read_text(ro), "not an image");
    r = run_cli(base + ro + " --force");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(read_text(ro), "not an image");
    struct stat st {};
    ASSERT_EQ(stat(ro.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0444u);

    const std::string shared = write("shared.png", "old");
    ASSERT_EQ(chmod(shared.c_str(), 0664), 0);
    ASSERT_EQ(run_cli(base + shared).status, 0);
    ASSERT_EQ(stat(shared.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0664u);
    EXPECT_NE(read_text(shared), "old");
}

// Radiosity's mesh and form factors count (radiosity/memory.h): a render or a bake whose solve
// needs more than --max-memory fails before meshing, naming the patches and elements.
TEST_F(Cli, RadiosityOverTheMemoryBudgetFailsAtOnce) {
    const std::string scene = std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json";
    const auto start = std::chrono::steady_clock::now();
    CommandResult r = run_cli("render " + scene + " -m radiosity --res 16x12 --max-memory 64K -o " +
                              (dir_ / "r.png").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("the render needs about "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(" elements: form factors "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("more than the limit of 64.0 KiB (--max-memory)"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "r.png"));
    // 0.002-unit elements: millions of them, more than 4 GiB of form factors.
    r = run_cli("bake " + scene + " --element-size 0.002 --max-memory 4G -o " +
                (dir_ / "s.rad").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("the solve needs about "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("radiosity: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("this machine has "), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "s.rad"));
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
    // Within the budget the same bake runs.
    r = run_cli("bake " + scene + " --element-size 0.5 --hemicube 16 --max-memory 4G -o " +
                (dir_ / "ok.rad").string());
    EXPECT_EQ(r.status, 0) << r.output;
}

// A render estimated to need more memory than the limit fails at once, with the estimate and the
// machine's memory: --res 32768x32768 (about 86 GiB by the path tracer) under --max-memory 16G,
// and under the default limit (75 % of the machine) wherever that is smaller than the estimate.
TEST_F(Cli, ARenderOverTheMemoryBudgetFailsAtOnce) {
    const std::string scene = write("tiny.json", kTinyScene);
    const std::string out = (dir_ / "x.png").string();
    const auto start = std::chrono::steady_clock::now();
    CommandResult r =
        run_cli("render " + scene + " -m path --res 32768x32768 --max-memory 16G -o " + out);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("at 32768x32768, 1 spp: the render needs about "), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("more than the limit of 16.0 GiB (--max-memory)"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("this machine has "), std::string::npos) << r.output;
    // No frame was allocated: a generous bound for a loaded machine (a render takes minutes).
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
    EXPECT_FALSE(fs::exists(out));

    if (candela::app::default_memory_limit(candela::app::machine_memory()) < (80ull << 30)) {
        r = run_cli("render " + scene + " -m path --res 32768x32768 -o " + out);
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find("(75 % of this machine's memory)"), std::string::npos) << r.output;
    }
    r = run_cli("render " + scene + " -m phong --max-memory 1K -o " + out);
    EXPECT_EQ(r.status, 2) << r.output;
    r = run_cli("render " + scene + " -m phong --max-memory 1G -o " + out);
    EXPECT_EQ(r.status, 0) << r.output;
    r = run_cli("render " + scene + " --max-memory 4Q -o " + out);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--max-memory \"4Q\": expected a size"), std::string::npos) << r.output;
}

}  // namespace
