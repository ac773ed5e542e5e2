// `candela view` in a real window under Xvfb (xvfb-run and xdotool, Debian packages `xvfb` and
// `xdotool`; skipped with a message when they are missing), its no-display error, its panel and
// keys, and the turntable and camera path of `candela render --orbit / --camera-path`.
#include <gtest/gtest.h>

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
#include "candela/io/scene_json.h"
#include "candela/render/session.h"
#include "support/run_cli.h"

namespace fs = std::filesystem;

namespace {

const std::string kCli = CANDELA_CLI_PATH;
const std::string kScene = std::string(CANDELA_SOURCE_DIR) + "/tests/viewer/marked.json";

using candela::testing::CommandResult;
using candela::testing::run_command;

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
#ifdef CANDELA_HAVE_IMGUI
constexpr bool kHaveImgui = true;
#else
constexpr bool kHaveImgui = false;
#endif

// Pixels whose channels differ by more than 8 somewhere.
int differing(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    int n = 0;
    for (size_t i = 0; i + 2 < std::min(a.size(), b.size()); i += 3)
        n += std::abs(int(a[i]) - int(b[i])) > 8 || std::abs(int(a[i + 1]) - int(b[i + 1])) > 8 ||
             std::abs(int(a[i + 2]) - int(b[i + 2])) > 8;
    return n;
}

// The green of the right half of the picture less that of the left half: positive when the white
// light falls from the right (the red marker has little green).
long right_minus_left(const std::vector<uint8_t>& rgb, int w, int h) {
    long d = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) d += (x < w / 2 ? -1 : 1) * rgb[(size_t(y) * w + x) * 3 + 1];
    return d;
}

// Pixels that show the background (the colour of the top-left corner) in one picture and not in
// the other: 0 when the camera did not move.
int background_moved(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    int n = 0;
    for (size_t i = 0; i + 2 < a.size(); i += 3) {
        const bool ba = a[i] == a[0] && a[i + 1] == a[1] && a[i + 2] == a[2];
        const bool bb = b[i] == b[0] && b[i + 1] == b[1] && b[i + 2] == b[2];
        n += ba != bb;
    }
    return n;
}

// A session under xvfb-run, tried once more only when no window appeared (a loaded machine's
// late X server, not the viewer wrong); any other failure fails at once.
CommandResult xvfb_script(const std::string& xvfb, const std::string& script,
                          const std::string& scene, const fs::path& dir) {
    const std::string session = xvfb + "bash " + CANDELA_SOURCE_DIR + "/tests/viewer/" + script +
                                " " + kCli + " " + scene + " " + dir.string();
    CommandResult s = run_command(session);
    if (s.status != 0 && s.output.find("no viewer window") != std::string::npos) {
        std::printf("[ viewer ] no window on the first try; again:\n%s\n", s.output.c_str());
        s = run_command(session);
    }
    return s;
}

}  // namespace

TEST(Viewer, NoDisplayIsAClearErrorPointingToRender) {
    if (kCli.empty()) GTEST_SKIP() << "the CLI is not built";
    const CommandResult r =
        run_command("env -u DISPLAY -u WAYLAND_DISPLAY " + kCli + " view " + kScene);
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
    const CommandResult v =
        run_command(xvfb() + kCli + " view " + kScene + " -m phong --screenshot-after 3 " +
                    (dir / "shot.png").string());
    ASSERT_EQ(v.status, 0) << v.output;
    const CommandResult r =
        run_command(kCli + " render " + kScene + " -m phong -o " + (dir / "ref.png").string());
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
    // Once, on a loaded machine, no window appeared within the script's 60 s (the X server or
    // the window manager-less map was late, not the viewer wrong): xvfb_script tries again then.
    const CommandResult s = xvfb_script(xvfb(), "xvfb_session.sh", kScene, dir);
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

// The keys f (fog), l (drag the light) and s (PNG, and EXR for an HDR method).
TEST_F(ViewerXvfb, FogLightDragAndSavingWithTheKeys) {
    const fs::path dir = fresh_dir("viewer-keys");
    const CommandResult s = xvfb_script(xvfb(), "xvfb_keys.sh", kScene, dir);
    ASSERT_EQ(s.status, 0) << s.output;
    int w, h;
    const auto plain = png(dir / "marked-phong-0000.png", &w, &h);
    const auto fogged = png(dir / "marked-phong-0001.png", &w, &h);
    const auto lit = png(dir / "marked-phong-0002.png", &w, &h);
    ASSERT_EQ(w, 160);
    // f: fog (the scene has none: linear, in the background colour) changes the picture.
    EXPECT_GT(differing(plain, fogged), 500) << "f did not fog the picture";
    // l, then a rightward drag: the light turned about look_at (to the right, as the trackball
    // turns the scene), the camera did not — the silhouettes stay where they were.
    EXPECT_EQ(background_moved(plain, lit), 0) << "the camera moved";
    EXPECT_GT(differing(plain, lit), 300) << "the light drag did not change the shading";
    EXPECT_GT(right_minus_left(lit, w, h), right_minus_left(plain, w, h) + 20000)
        << "the light should have moved right";
    EXPECT_NE(s.output.find("left drag: the light"), std::string::npos) << s.output;
    // s with the path tracer: the PNG and the linear EXR of the same picture.
    const auto path_png = png(dir / "marked-path-0003.png", &w, &h);
    int ew = 0, eh = 0;
    auto ch = candela::io::read_exr_channels((dir / "marked-path-0003.exr").string(), &ew, &eh);
    ASSERT_EQ(ew, 160);
    ASSERT_EQ(eh, 120);
    candela::film::Film film(ew, eh);
    for (size_t i = 0; i < film.rgb.size(); ++i)
        film.rgb[i] = {ch["R"][i], ch["G"][i], ch["B"][i]};
    const candela::scene::Scene scene = candela::io::load_scene(kScene);
    EXPECT_TRUE(candela::film::to_srgb8(film, scene.settings.exposure,
                                        candela::film::parse_tonemap(scene.settings.tonemap)) ==
                path_png)
        << "the EXR is not the linear picture of the PNG";
    EXPECT_FALSE(fs::exists(dir / "marked-phong-0000.exr")) << "phong is not an HDR method";
    fs::remove_all(dir);
}

// The panel (Tab / F1, or --panel at start) draws over the picture's top-left corner, and the
// window's screenshot is the one-shot render everywhere else.
TEST_F(ViewerXvfb, ThePanelDrawsOverThePictureAndNowhereElse) {
    if (!kHaveImgui) GTEST_SKIP() << "candela was built without Dear ImGui (Debian libimgui-dev)";
    const fs::path dir = fresh_dir("viewer-panel");
    const CommandResult v = run_command(xvfb() + kCli + " view " + kScene +
                                        " -m phong --res 640x480 --panel --screenshot-after 3 " +
                                        (dir / "panel.png").string());
    ASSERT_EQ(v.status, 0) << v.output;
    const CommandResult r = run_command(kCli + " render " + kScene + " -m phong --res 640x480 -o " +
                                        (dir / "ref.png").string());
    ASSERT_EQ(r.status, 0) << r.output;
    int w, h;
    const auto shot = png(dir / "panel.png", &w, &h), ref = png(dir / "ref.png", &w, &h);
    ASSERT_EQ(shot.size(), ref.size());
    int panel = 0, elsewhere = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = (size_t(y) * w + x) * 3;
            const bool same = shot[i] == ref[i] && shot[i + 1] == ref[i + 1] && shot[i + 2] == ref[i + 2];
            if (x < 300 && y < 200) panel += !same;
            if (x >= 320) elsewhere += !same;
        }
    EXPECT_GT(panel, 300 * 200 / 2) << "no panel over the top-left corner";
    EXPECT_EQ(elsewhere, 0) << "the panel (or something) drew over the right half";
    fs::remove_all(dir);
}

// examples/gl_trackball: the lecture's GLUT trackball program on the GL façade, with SDL2. It
// draws its colour cube, and a rightward drag (made by --turn through the program's own mouse
// callbacks) turns it so that the cube's left (cyan) face comes round to the front.
TEST_F(ViewerXvfb, TheGlFacadeTrackballExampleDrawsAndTurns) {
#ifndef CANDELA_GL_TRACKBALL_PATH
    GTEST_SKIP() << "examples/gl_trackball is not built (it needs SDL2)";
#else
    const fs::path dir = fresh_dir("gl-trackball");
    const std::string exe = CANDELA_GL_TRACKBALL_PATH;
    const CommandResult a = run_command(xvfb() + exe + " --size 200x200 --frames 3 --screenshot " +
                                        (dir / "still.png").string());
    ASSERT_EQ(a.status, 0) << a.output;
    const CommandResult b =
        run_command(xvfb() + exe + " --size 200x200 --frames 3 --turn 80 --screenshot " +
                    (dir / "turned.png").string());
    ASSERT_EQ(b.status, 0) << b.output;
    int w, h;
    const auto still = png(dir / "still.png", &w, &h), turned = png(dir / "turned.png", &w, &h);
    ASSERT_EQ(w, 200);
    const auto count = [&](const std::vector<uint8_t>& rgb, auto&& pred) {
        int n = 0;
        for (size_t i = 0; i + 2 < rgb.size(); i += 3) n += pred(rgb[i], rgb[i + 1], rgb[i + 2]);
        return n;
    };
    const auto drawn = [&](int r, int g, int b) {  // not the clear colour (0.1, 0.1, 0.15)
        return std::abs(r - still[0]) + std::abs(g - still[1]) + std::abs(b - still[2]) > 30;
    };
    const auto cyan = [](int r, int g, int b) {
        return g > 40 && b > 40 && r < 0.6 * g && r < 0.6 * b && g > 0.7 * b;
    };
    EXPECT_GT(count(still, drawn), 200 * 200 / 10) << "the cube is not drawn";
    EXPECT_LT(count(still, cyan), 20) << "facing the cube's front, its left face is edge-on";
    EXPECT_GT(count(turned, cyan), 1000) << "the drag should turn the left face to the front";
    fs::remove_all(dir);
#endif
}

TEST_F(ViewerXvfb, AThousandFramesRunWithoutACrash) {
    const CommandResult v =
        run_command(xvfb() + kCli + " view " + kScene + " -m phong --res 64x48 --frames 1000");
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
        const CommandResult r = run_command(kCli + " render " + kScene + " -m " + method +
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

// A camera path's frames are one-shot renders of its cameras, byte for byte; keys a camera
// leaves out keep the scene camera's.
TEST(CameraPath, FramesEqualOneShotRendersOfTheSameCameras) {
    if (kCli.empty()) GTEST_SKIP() << "the CLI is not built";
    const fs::path dir = fresh_dir("camera-path");
    const fs::path cams = dir / "cams.json";
    {
        FILE* f = std::fopen(cams.string().c_str(), "w");
        ASSERT_TRUE(f);
        std::fputs("[{\"position\": [0, 0, 5]},\n"
                   " {\"position\": [2, 1, 4], \"fov\": 50},\n"
                   " {\"position\": [-3, 2, 3], \"look_at\": [0, 0.5, 0]}]\n", f);
        std::fclose(f);
    }
    const candela::scene::Scene scene = candela::io::load_scene(kScene);
    const auto cameras = candela::io::read_camera_path_json(cams.string(), scene.camera);
    ASSERT_EQ(cameras.size(), 3u);
    EXPECT_FLOAT_EQ(cameras[1].fov_y_deg, 50);
    EXPECT_FLOAT_EQ(cameras[2].fov_y_deg, scene.camera.fov_y_deg);
    for (const std::string method : {"phong", "path"}) {
        const CommandResult r =
            run_command(kCli + " render " + kScene + " -m " + method +
                        " --res 64x48 --spp 2 --threads 2 --camera-path " + cams.string() + " -o " +
                        (dir / (method + ".png")).string());
        ASSERT_EQ(r.status, 0) << r.output;
        candela::render::Settings settings;
        settings.width = 64;
        settings.height = 48;
        settings.spp = 2;
        std::vector<std::vector<uint8_t>> frames;
        for (int i = 0; i < 3; ++i) {
            candela::scene::Scene each = scene;
            each.camera = cameras[size_t(i)];
            const candela::film::Film film =
                candela::app::make_method(method)->render(each, settings);
            char name[64];
            std::snprintf(name, sizeof name, "%s-%04d.png", method.c_str(), i);
            int w, h;
            frames.push_back(png(dir / name, &w, &h));
            EXPECT_TRUE(frames.back() ==
                        candela::film::to_srgb8(film, scene.settings.exposure,
                                                candela::film::parse_tonemap(scene.settings.tonemap)))
                << method << " frame " << i;
        }
        EXPECT_FALSE(frames[0] == frames[1]);
        EXPECT_FALSE(frames[1] == frames[2]);
    }
    // A bad camera is an error at its line and column, exit 2.
    const fs::path bad = dir / "bad.json";
    {
        FILE* f = std::fopen(bad.string().c_str(), "w");
        ASSERT_TRUE(f);
        std::fputs("[{\"position\": [0, 0, 5]},\n {\"fov\": 500}]\n", f);
        std::fclose(f);
    }
    const CommandResult e = run_command(kCli + " render " + kScene + " --camera-path " +
                                        bad.string() + " -o " + (dir / "bad.png").string());
    EXPECT_EQ(e.status, 2) << e.output;
    EXPECT_NE(e.output.find("bad.json:2:10: [1].fov must be a number in (0, 180)"),
              std::string::npos)
        << e.output;
    fs::remove_all(dir);
}
