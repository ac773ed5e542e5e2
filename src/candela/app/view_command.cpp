// `candela view`: one prepared session per method, shown in an SDL2 window as a streaming
// texture (SDL's software renderer: no OpenGL context, so it runs under Xvfb and over X
// forwarding). Controls and the trackball: docs/viewer.md.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "candela/app/commands.h"
#include "candela/app/methods.h"
#include "candela/app/trackball.h"
#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/film/film.h"
#include "candela/io/image.h"
#include "candela/io/load.h"

#ifdef CANDELA_HAVE_SDL2
#include <SDL.h>
#endif

namespace candela::app {

const char* const kViewKeyMethods[8] = {"flat",     "gouraud",   "phong", "raycast",
                                        "whitted",  "radiosity", "path",  "photon"};

const char* const kViewHelp =
    "candela view controls:\n"
    "  left drag           turn the scene (virtual trackball about look_at)\n"
    "  right/middle drag   pan\n"
    "  wheel               dolly towards / away from look_at\n"
    "  1-8                 flat, gouraud, phong, raycast, whitted, radiosity, path, photon\n"
    "  r                   reset to the scene's camera\n"
    "  s                   save the view as PNG (<scene>-<method>-NNNN.png)\n"
    "  c                   print the camera as scene JSON\n"
    "  h                   this help\n"
    "  Esc, q              quit\n";

std::string camera_json(const scene::Camera& c) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "\"camera\": {\"position\": [%.9g, %.9g, %.9g], \"look_at\": [%.9g, %.9g, %.9g], "
                  "\"up\": [%.9g, %.9g, %.9g], \"fov\": %.9g}",
                  c.position.x, c.position.y, c.position.z, c.look_at.x, c.look_at.y, c.look_at.z,
                  c.up.x, c.up.y, c.up.z, c.fov_y_deg);
    return buf;
}

#ifndef CANDELA_HAVE_SDL2

int view_command(const ViewArgs&) {
    throw Error(
        "view: this candela was built without SDL2 (install the Debian package libsdl2-dev, "
        "e.g. with scripts/setup.sh, and configure again); `candela render` writes images "
        "without a window");
}

#else

namespace {

bool ray_traced(const std::string& method) {
    return method != "flat" && method != "gouraud" && method != "phong" && method != "radiosity";
}

// SDL's resources, released in reverse order however the loop ends.
struct Sdl {
    SDL_Window* window = nullptr;
    SDL_Renderer* renderer = nullptr;
    SDL_Texture* texture = nullptr;
    ~Sdl() {
        if (texture) SDL_DestroyTexture(texture);
        if (renderer) SDL_DestroyRenderer(renderer);
        if (window) SDL_DestroyWindow(window);
        SDL_Quit();
    }
};

}  // namespace

int view_command(const ViewArgs& args) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland))
        throw Error(
            "view: no display (neither DISPLAY nor WAYLAND_DISPLAY is set); `candela render "
            "SCENE -o image.png` renders without a window (--orbit N for a turntable), or run "
            "the viewer under xvfb-run");

    const scene::Scene scene = io::load_scene(args.scene, method_names());
    std::string method_name = args.method.empty() ? scene.settings.method : args.method;
    make_method(method_name);  // unknown names fail before the window opens
    render::Settings settings;
    if (!args.resolution.empty())
        parse_resolution(args.resolution, &settings.width, &settings.height);
    settings.spp = args.spp;
    const render::View scene_view = render::scene_view(scene, settings);
    const int width = scene_view.width, height = scene_view.height;
    const int target_spp = std::max(1, scene_view.spp);
    const float exposure = scene.settings.exposure;
    const film::ToneMap tm = film::parse_tonemap(scene.settings.tonemap);
    const TrackballKind kind =
        args.trackball == "arcball" ? TrackballKind::kArcball : TrackballKind::kBell;
    set_thread_count(args.threads);

    SDL_SetHint(SDL_HINT_RENDER_DRIVER, "software");  // a framebuffer blit, no GL context
    SDL_SetHint(SDL_HINT_VIDEO_X11_NET_WM_BYPASS_COMPOSITOR, "0");
    if (SDL_Init(SDL_INIT_VIDEO) != 0)
        throw Error(std::string("view: SDL cannot open the display: ") + SDL_GetError() +
                    "; `candela render` renders without a window");
    Sdl sdl;
    sdl.window = SDL_CreateWindow("candela view", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED,
                                  width, height, SDL_WINDOW_SHOWN);
    if (!sdl.window) throw Error(std::string("view: SDL_CreateWindow: ") + SDL_GetError());
    sdl.renderer = SDL_CreateRenderer(sdl.window, -1, SDL_RENDERER_SOFTWARE);
    if (!sdl.renderer) throw Error(std::string("view: SDL_CreateRenderer: ") + SDL_GetError());
    sdl.texture = SDL_CreateTexture(sdl.renderer, SDL_PIXELFORMAT_RGB24,
                                    SDL_TEXTUREACCESS_STREAMING, width, height);
    if (!sdl.texture) throw Error(std::string("view: SDL_CreateTexture: ") + SDL_GetError());

    // One session per method, prepared the first time it is shown and kept.
    std::map<std::string, std::unique_ptr<render::Session>> sessions;
    auto session_for = [&](const std::string& name) -> render::Session& {
        auto it = sessions.find(name);
        if (it == sessions.end()) {
            SDL_SetWindowTitle(sdl.window, ("candela view: preparing " + name + "…").c_str());
            it = sessions.emplace(name, make_method(name)->prepare(scene, settings)).first;
        }
        return *it->second;
    };

    OrbitCamera orbit(scene_view.camera, kind);
    film::Frame frame;
    std::vector<uint8_t> shown;  // the 8-bit picture in the window
    bool dirty = true;           // the view changed: start the picture over
    bool done = false;           // a ray-traced picture has all its samples
    enum class Drag { kNone, kTurn, kPan } drag = Drag::kNone;
    int last_x = 0, last_y = 0, saves = 0;
    int still = 0;               // samples of the still picture so far
    long frames = 0;
    const auto start = std::chrono::steady_clock::now();
    auto accum_start = start;
    const std::string stem = std::filesystem::path(args.scene).stem().string();

    std::fputs(kViewHelp, stdout);
    std::fflush(stdout);
    bool quit = false;
    while (!quit) {
        // Events: wait a little when there is nothing left to render.
        SDL_Event e;
        bool have = done && !dirty ? SDL_WaitEventTimeout(&e, 15) : SDL_PollEvent(&e);
        while (have) {
            switch (e.type) {
            case SDL_QUIT: quit = true; break;
            case SDL_MOUSEBUTTONDOWN:
                drag = e.button.button == SDL_BUTTON_LEFT ? Drag::kTurn : Drag::kPan;
                last_x = e.button.x;
                last_y = e.button.y;
                break;
            case SDL_MOUSEBUTTONUP: drag = Drag::kNone; break;
            case SDL_MOUSEMOTION:
                if (drag == Drag::kTurn)
                    orbit.drag(last_x, last_y, e.motion.x, e.motion.y, width, height);
                else if (drag == Drag::kPan)
                    orbit.pan(e.motion.x - last_x, e.motion.y - last_y, height);
                if (drag != Drag::kNone) dirty = true;
                last_x = e.motion.x;
                last_y = e.motion.y;
                break;
            case SDL_MOUSEWHEEL:
                orbit.dolly(e.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -e.wheel.y : e.wheel.y);
                dirty = true;
                break;
            case SDL_KEYDOWN: {
                const SDL_Keycode k = e.key.keysym.sym;
                if (k == SDLK_ESCAPE || k == SDLK_q) quit = true;
                if (k >= SDLK_1 && k <= SDLK_8 && method_name != kViewKeyMethods[k - SDLK_1]) {
                    method_name = kViewKeyMethods[k - SDLK_1];
                    std::printf("method: %s\n", method_name.c_str());
                    dirty = true;
                }
                if (k == SDLK_r) {
                    orbit.reset();
                    dirty = true;
                }
                if (k == SDLK_c) std::printf("%s\n", camera_json(orbit.camera()).c_str());
                if (k == SDLK_h) std::fputs(kViewHelp, stdout);
                if (k == SDLK_s && !shown.empty()) {
                    char name[32];
                    std::snprintf(name, sizeof name, "-%04d.png", saves++);
                    const std::string file = stem + "-" + method_name + name;
                    io::write_png(file, width, height, shown);
                    std::printf("saved %s\n", file.c_str());
                }
                std::fflush(stdout);
                break;
            }
            default: break;
            }
            have = SDL_PollEvent(&e);
        }
        if (quit) break;

        // The frame: rasterized methods redraw; ray-traced ones draw 1 spp while the view
        // moves and add one sample per frame while it is still (the non-progressive raycast and
        // whitted render their whole spp once).
        render::Session& session = session_for(method_name);
        render::View view{orbit.camera(), width, height, target_spp};
        bool drew = false;
        if (!ray_traced(method_name)) {
            session.render(view, 0, view.spp, frame, nullptr);
            drew = true;
            done = true;
        } else if (dirty) {
            view.spp = 1;
            session.render(view, 0, 1, frame, nullptr);
            drew = true;
            done = false;
            still = 0;  // the preview's strata are not the still picture's: start it over
            accum_start = std::chrono::steady_clock::now();
        } else if (!done) {
            const int end = session.progressive() ? still + 1 : target_spp;
            session.render(view, still, end, frame, nullptr);
            still = end;
            drew = true;
            done = still >= target_spp;
        }
        dirty = false;
        if (drew) {
            shown = film::to_srgb8(frame.image(), exposure, tm);
            SDL_UpdateTexture(sdl.texture, nullptr, shown.data(), width * 3);
            const double t =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - accum_start)
                    .count();
            char title[256];
            std::snprintf(title, sizeof title, "candela view - %s - %s - %d spp - %.1f s",
                          stem.c_str(), method_name.c_str(), std::max(1, frame.samples), t);
            SDL_SetWindowTitle(sdl.window, title);
        }
        SDL_RenderClear(sdl.renderer);
        SDL_RenderCopy(sdl.renderer, sdl.texture, nullptr, nullptr);
        SDL_RenderPresent(sdl.renderer);
        ++frames;
        if (args.screenshot_frames > 0 && frames == args.screenshot_frames) {
            io::write_png(args.screenshot_file, width, height, shown);
            std::printf("%s\n", args.screenshot_file.c_str());
            break;
        }
        if (args.frames > 0 && frames >= args.frames) break;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "candela view: %ld frames in %.2f s (%.1f frames/s)\n", frames, seconds,
                 frames / std::max(seconds, 1e-9));
    return 0;
}

#endif

}  // namespace candela::app
