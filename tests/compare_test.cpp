// `candela compare` end to end: the sheet and the report, whose figures are checked against the
// test's own renders through the library (the same methods, settings and seeds the command
// documents in docs/compare.md) and a brute-force recomputation; and bad arguments.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "candela/app/methods.h"
#include "candela/film/flip.h"
#include "candela/io/image.h"
#include "candela/io/load.h"
#include "candela/render/session.h"
#include "support/file_fixture.h"
#include "support/run_cli.h"

namespace {

namespace fs = std::filesystem;
using candela::film::Film;

using candela::testing::CommandResult;
using candela::testing::run_cli;

using Compare = candela::testing::FileFixture;

const std::string kCornell = std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json";

// One frame by `method`, as `candela render` makes it.
Film render(const candela::scene::Scene& scene, const std::string& method, int spp, uint64_t seed) {
    candela::render::Settings s;
    s.width = 64;
    s.height = 48;
    s.spp = spp;
    s.seed = seed;
    auto session = candela::app::make_method(method)->prepare(scene, s);
    candela::film::Frame frame;
    candela::render::render_frame(*session, candela::render::scene_view(scene, s), frame, false,
                                  candela::render::resolve(scene, s).path.time_limit_s);
    return frame.take_image();
}

nlohmann::json read_json(const fs::path& p) {
    std::ifstream f(p);
    return nlohmann::json::parse(f);
}

// Whether `sub` (w × h RGB8) appears pixel for pixel somewhere in `sheet` (sw wide).
bool contains(const std::vector<uint8_t>& sheet, int sw, int sh, const std::vector<uint8_t>& sub,
              int w, int h) {
    for (int y0 = 0; y0 + h <= sh; ++y0)
        for (int x0 = 0; x0 + w <= sw; ++x0) {
            bool same = true;
            for (int y = 0; y < h && same; ++y)
                same =
                    std::equal(sub.begin() + size_t(y) * w * 3, sub.begin() + size_t(y + 1) * w * 3,
                               sheet.begin() + (size_t(y0 + y) * sw + x0) * 3);
            if (same) return true;
        }
    return false;
}

TEST_F(Compare, ReportMatchesTheTestsOwnRendersAndTheSheetShowsThem) {
    const fs::path sheet = dir_ / "sheet.png", report = dir_ / "report.json";
    const CommandResult r =
        run_cli("compare " + kCornell +
                " --methods flat,path --res 64x48 --spp 2 --reference-spp 8 --seed 3"
                " -o " +
                sheet.string() + " --report " + report.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(sheet.string()), std::string::npos);

    const nlohmann::json j = read_json(report);
    EXPECT_EQ(j["width"], 64);
    EXPECT_EQ(j["height"], 48);
    EXPECT_EQ(j["spp"], 2);
    EXPECT_EQ(j["reference"]["kind"], "path");
    EXPECT_EQ(j["reference"]["spp"], 8);
    EXPECT_EQ(j["reference"]["seed"], 4);  // the methods' seed + 1 (docs/compare.md)
    EXPECT_EQ(j["metrics"]["rel_mse_epsilon"], 0.01);
    ASSERT_EQ(j["order"], nlohmann::json({"flat", "path"}));

    // The same renders through the library, and the figures recomputed by brute force.
    const candela::scene::Scene scene = candela::io::load_scene(kCornell);
    const Film ref = render(scene, "path", 8, 4);
    const std::vector<uint8_t> ref8 = candela::film::to_srgb8(ref);
    int sw = 0, sh = 0;
    const std::vector<uint8_t> sheet8 = candela::io::read_png8(sheet.string(), &sw, &sh);
    EXPECT_TRUE(contains(sheet8, sw, sh, ref8, 64, 48)) << "the reference is not on the sheet";
    for (const std::string method : {"flat", "path"}) {
        SCOPED_TRACE(method);
        const Film img = render(scene, method, 2, 3);
        double mean[3] = {0, 0, 0}, rel = 0;
        const size_t n = img.rgb.size();
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) {
                const double x = img.rgb[i][c], y = ref.rgb[i][c];
                mean[c] += (x - y) / double(n);
                rel += (x - y) * (x - y) / (y * y + 0.01) / double(3 * n);
            }
        const nlohmann::json& m = j["methods"][method];
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(m["mean_diff"][c].get<double>(), mean[c], 1e-9);
        EXPECT_NEAR(m["rel_mse"].get<double>(), rel, 1e-9 * rel);
        EXPECT_GT(rel, 0);
        EXPECT_GT(m["time_s"].get<double>(), 0);
        const std::vector<uint8_t> img8 = candela::film::to_srgb8(img);
        const double flip = candela::film::ldr_flip(candela::film::unit_rgb(ref8),
                                                    candela::film::unit_rgb(img8), 64, 48)
                                .mean();
        EXPECT_NEAR(m["flip_mean"].get<double>(), flip, 1e-9);
        EXPECT_TRUE(contains(sheet8, sw, sh, img8, 64, 48)) << "the render is not on the sheet";
    }
    // The local model (no indirect light, an ambient term) is farther from the path-traced
    // reference than the path tracer itself.
    EXPECT_GT(j["methods"]["flat"]["flip_mean"].get<double>(),
              j["methods"]["path"]["flip_mean"].get<double>());

    // The same reference handed in as an EXR gives the same figures; its size is the comparison's.
    const fs::path exr = dir_ / "ref.exr", report2 = dir_ / "report2.json";
    candela::io::write_exr(exr.string(), ref);
    const CommandResult r2 =
        run_cli("compare " + kCornell + " --methods flat,path --spp 2 --seed 3 --reference " +
                exr.string() + " -o " + (dir_ / "sheet2.png").string() + " --report " +
                report2.string() + " --images " + (dir_ / "images").string());
    ASSERT_EQ(r2.status, 0) << r2.output;
    const nlohmann::json j2 = read_json(report2);
    EXPECT_EQ(j2["reference"]["kind"], "exr");
    for (const std::string method : {"flat", "path"}) {
        EXPECT_EQ(j2["methods"][method]["rel_mse"], j["methods"][method]["rel_mse"]) << method;
        EXPECT_EQ(j2["methods"][method]["flip_mean"], j["methods"][method]["flip_mean"]) << method;
        EXPECT_TRUE(fs::exists(dir_ / "images" / (method + ".exr")));
        EXPECT_TRUE(fs::exists(dir_ / "images" / (method + "-flip.png")));
    }
    // --images holds the renders the figures were computed from.
    int w = 0, h = 0;
    const auto flat =
        candela::io::read_exr_channels((dir_ / "images" / "flat.exr").string(), &w, &h);
    const Film flat_lib = render(scene, "flat", 2, 3);
    ASSERT_EQ(w, 64);
    EXPECT_EQ(flat.at("G")[1000], flat_lib.rgb[1000].y);

    // A reference of another size than --res is an error.
    const CommandResult r3 =
        run_cli("compare " + kCornell + " --methods flat --res 32x24 --reference " + exr.string() +
                " -o " + (dir_ / "s3.png").string());
    EXPECT_EQ(r3.status, 2);
    EXPECT_NE(r3.output.find("the reference is 64x48, --res asks for 32x24"), std::string::npos)
        << r3.output;
}

// The whole of a file, for the output tests.
std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// The sheet, --images and --report are output files like render's (app/output_file.h): folders
// made as needed, a read-only file refused before any render unless --force, which replaces it
// atomically and keeps its mode.
TEST_F(Compare, OutputsAreAtomicAndReadOnlyOnesNeedForce) {
    const fs::path images = dir_ / "new" / "images";
    const std::string sheet = write("sheet.png", "old sheet");
    const std::string flat = write("new/images/flat.png", "old flat");
    ASSERT_EQ(chmod(sheet.c_str(), 0444), 0);
    ASSERT_EQ(chmod(flat.c_str(), 0444), 0);
    const std::string base = "compare " + kCornell +
                             " --methods flat --res 16x12 --reference-spp 1 --images " +
                             images.string() + " --report " + (dir_ / "r" / "report.json").string();
    CommandResult r = run_cli(base + " -o " + sheet);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("sheet.png: the file is read-only"), std::string::npos) << r.output;
    r = run_cli(base + " -o " + (dir_ / "other.png").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--images " + flat + ": the file is read-only"), std::string::npos)
        << r.output;
    EXPECT_EQ(file_text(flat), "old flat");
    EXPECT_FALSE(fs::exists(images / "reference.exr"));  // refused before any render
    r = run_cli(base + " -o " + sheet + " --force");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const std::string& f : {sheet, flat}) {
        int w = 0, h = 0;
        EXPECT_NO_THROW(candela::io::read_png8(f, &w, &h)) << f;
        struct stat st {};
        ASSERT_EQ(stat(f.c_str(), &st), 0);
        EXPECT_EQ(st.st_mode & 07777, 0444u) << f;
    }
    EXPECT_TRUE(fs::exists(dir_ / "r" / "report.json"));
    for (const fs::path& d : {dir_, images})
        for (const auto& e : fs::directory_iterator(d))
            EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

TEST_F(Compare, BadArgumentsExitWithStatus2AndSayWhy) {
    const std::string out = " -o " + (dir_ / "s.png").string();
    struct Case {
        std::string args, message;
    };
    const Case cases[] = {
        {"--methods flat,phongg", "unknown method \"phongg\" (available: flat, gouraud"},
        {"--methods flat,,path", "expected names separated by commas"},
        {"--methods flat,flat", "\"flat\" is listed twice"},
        {"--methods flat --res 64by48", "--res \"64by48\": expected WIDTHxHEIGHT"},
        {"--methods flat --res 0x48", "width and height must be in [1, 32768]"},
        {"--methods flat --reference a.exr --reference-spp 4", "excludes"},
        {"--methods flat --font /nonexistent/font.ttf",
         "/nonexistent/font.ttf: cannot open the font"},
        {"--methods flat --reference /nonexistent/ref.exr",
         "/nonexistent/ref.exr: cannot read EXR"},
    };
    for (const Case& c : cases) {
        const CommandResult r = run_cli("compare " + kCornell + " " + c.args + out);
        EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_FALSE(fs::exists(dir_ / "s.png")) << c.args;
    }
    const CommandResult jpg = run_cli("compare " + kCornell + " -o " + (dir_ / "s.jpg").string());
    EXPECT_EQ(jpg.status, 2);
    EXPECT_NE(jpg.output.find("the sheet is a .png image"), std::string::npos) << jpg.output;
}

}  // namespace
