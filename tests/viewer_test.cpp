// `candela view` in a real window under Xvfb (xvfb-run and xdotool, Debian packages `xvfb` and
// `xdotool`; skipped with a message when they are missing), its no-display error, and the
// turntable of `candela render --orbit`.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "candela/app/methods.h"
#include "candela/app/trackball.h"
#include "candela/film/film.h"
#include "candela/io/image.h"
#include "candela/io/load.h"
#include "candela/render/session.h"

namespace fs = std::filesystem;

namespace {

const std::string kCli = CANDELA_CLI_PATH;
const std::string kScene = std::string(CANDELA_SOURCE_DIR) + "/tests/viewer/marked.json";

struct Outcome {
    int status = -1;
    std::string output;
};

Outcome run(const std::string& cmd) {
    Outcome r;
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

bool have(const std::string& tool) {
    return std::system(("command -v " + tool + " >/dev/null 2>&1").c_str()) == 0;
}

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("candela-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// The centroid of the marker's pixels (strongly red) and how many there are.
struct Marker {
    double x = 0, y = 0;
    int count = 0;
};
Marker red_marker(const std::vector<uint8_t>& rgb, int w, int h) {
    Marker m;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const uint8_t* p = &rgb[(size_t(y) * w + x) * 3];
            if (p[0] > 100 && p[1] < 0.5 * p[0] && p[2] < 0.5 * p[0]) {
                m.x += x;
                m.y += y;
                ++m.count;
            }
        }
    if (m.count) {
        m.x /= m.count;
        m.y /= m.count;
    }
    return m;
}

std::vector<uint8_t> png(const fs::path& f, int* w, int* h) {
    return candela::io::read_png8(f.string(), w, h);
}

#ifdef CANDELA_HAVE_SDL2
constexpr bool kHaveSdl = true;
#else
constexpr bool kHaveSdl = false;
#endif

}  // namespace

TEST(Viewer, NoDisplayIsAClearErrorPointingToRender) {
    if (kCli.empty()) GTEST_SKIP() << "the CLI is not built";
    const Outcome r = run("env -u DISPLAY -u WAYLAND_DISPLAY " + kCli + " view " + kScene);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("candela render"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(kHaveSdl ? "no display" : "without SDL2"), std::string::npos)
        << r.output;
}

class ViewerXvfb : public ::testing::Test {
protected:
    void SetUp() override {
        if (kCli.empty()) GTEST_SKIP() << "the CLI is not built";
        if (!kHaveSdl) GTEST_SKIP() << "candela was built without SDL2 (Debian libsdl2-dev)";
        for (const char* tool : {"xvfb-run", "Xvfb", "xdotool", "xauth"})
            if (!have(tool))
                GTEST_SKIP() << tool << " is missing: install the Debian packages xvfb and "
                             << "xdotool (scripts/setup.sh) to run the viewer in a window";
    }
    static std::string xvfb() { return "xvfb-run -a -s '-screen 0 640x480x24' "; }
};

TEST_F(ViewerXvfb, TheFirstFrameIsTheOneShotRender) {
    const fs::path dir = fresh_dir("viewer-shot");
    const Outcome v = run(xvfb() + kCli + " view " + kScene + " -m phong --screenshot-after 3 " +
                      (dir / "shot.png").string());
    ASSERT_EQ(v.status, 0) << v.output;
    const Outcome r = run(kCli + " render " + kScene + " -m phong -o " + (dir / "ref.png").string());
    ASSERT_EQ(r.status, 0) << r.output;
    int w, h, w2, h2;
    const auto shot = png(dir / "shot.png", &w, &h), ref = png(dir / "ref.png", &w2, &h2);
    EXPECT_EQ(w, 160);
    EXPECT_EQ(h, 120);
    EXPECT_TRUE(shot == ref) << "the viewer's first picture differs from candela render's";
    fs::remove_all(dir);
}

TEST_F(ViewerXvfb, ADragTurnsTheSceneAsTheTrackballPredictsAndAKeySwitchesTheMethod) {
    const fs::path dir = fresh_dir("viewer-drag");
    const std::string session = xvfb() + "bash " + CANDELA_SOURCE_DIR +
                                "/tests/viewer/xvfb_session.sh " + kCli + " " + kScene + " " +
                                dir.string();
    Outcome s = run(session);
    // Once, on a loaded machine, no window appeared within the script's 60 s (the X server or
    // the window manager-less map was late, not the viewer wrong): the session is tried again
    // then, and only then. Any other failure fails at once.
    if (s.status != 0 && s.output.find("no viewer window") != std::string::npos) {
        std::printf("[ viewer ] no window on the first try; again:\n%s\n", s.output.c_str());
        s = run(session);
    }
    ASSERT_EQ(s.status, 0) << s.output;
    int w, h;
    const auto before = png(dir / "marked-phong-0000.png", &w, &h);
    const auto after = png(dir / "marked-phong-0001.png", &w, &h);
    const auto flat = png(dir / "marked-flat-0002.png", &w, &h);
    const Marker m0 = red_marker(before, w, h), m1 = red_marker(after, w, h);
    ASSERT_GT(m0.count, 100);
    ASSERT_GT(m1.count, 50);
    // The marker sits in front of look_at, in the middle; a rightward drag turns the scene about
    // the view's y axis (trackball_test.cpp), which carries it right and leaves its height.
    EXPECT_NEAR(m0.x, w / 2.0, 2);
    EXPECT_GT(m1.x, m0.x + 15) << "before " << m0.x << ", after " << m1.x;
    EXPECT_NEAR(m1.y, m0.y, 3);
    // The same drag applied to the trackball directly predicts the same side.
    candela::app::OrbitCamera orbit(candela::io::load_scene(kScene).camera);
    orbit.drag(55, 60, 105, 60, w, h);
    EXPECT_GT(candela::transform_point(orbit.camera().eye_from_world(), {0, 0, 1.3f}).x, 0.3f);
    // Key 1: flat shading of the same view, not the same picture.
    ASSERT_EQ(flat.size(), after.size());
    int differ = 0;
    for (size_t i = 0; i < flat.size(); ++i) differ += std::abs(int(flat[i]) - int(after[i])) > 8;
    EXPECT_GT(differ, 500) << "the key 1 did not change the picture";
    fs::remove_all(dir);
}

TEST_F(ViewerXvfb, AThousandFramesRunWithoutACrash) {
    const Outcome v = run(xvfb() + kCli + " view " + kScene + " -m phong --res 64x48 --frames 1000");
    ASSERT_EQ(v.status, 0) << v.output;
    EXPECT_NE(v.output.find("1000 frames"), std::string::npos) << v.output;
}

// The turntable's frames are one-shot renders of its cameras, byte for byte: a rasterized and a
// progressive method.
TEST(Turntable, OrbitFramesEqualOneShotRendersOfTheSameCameras) {
    if (kCli.empty()) GTEST_SKIP() << "the CLI is not built";
    const fs::path dir = fresh_dir("orbit");
    const candela::scene::Scene scene = candela::io::load_scene(kScene);
    for (const std::string method : {"phong", "path"}) {
        const Outcome r = run(kCli + " render " + kScene + " -m " + method +
                          " --res 64x48 --spp 2 --threads 2 --orbit 3 -o " +
                          (dir / (method + ".png")).string());
        ASSERT_EQ(r.status, 0) << r.output;
        candela::render::Settings settings;
        settings.width = 64;
        settings.height = 48;
        settings.spp = 2;
        for (int i = 0; i < 3; ++i) {
            candela::scene::Scene each = scene;
            each.camera = candela::app::orbit_camera(scene.camera, i, 3);
            const candela::film::Film film = candela::app::make_method(method)->render(each, settings);
            char name[64];
            std::snprintf(name, sizeof name, "%s-%04d.png", method.c_str(), i);
            int w, h;
            const auto got = png(dir / name, &w, &h);
            EXPECT_TRUE(got == candela::film::to_srgb8(film, scene.settings.exposure,
                                                       candela::film::parse_tonemap(
                                                           scene.settings.tonemap)))
                << method << " frame " << i;
        }
        // The frames differ: the camera went round.
        int w, h;
        EXPECT_FALSE(png(dir / (method + "-0000.png"), &w, &h) ==
                     png(dir / (method + "-0001.png"), &w, &h));
    }
    fs::remove_all(dir);
}
