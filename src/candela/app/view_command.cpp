// `candela view`: one prepared session per method (app/view_scene.h), shown in an SDL2 window as
// a streaming texture (SDL's software renderer: no OpenGL context, so it runs under Xvfb and over
// X forwarding), with the Dear ImGui panel drawn by the same renderer (app/view_panel.h,
// app/imgui_sdl_renderer.h). Controls, the trackball and progressive display: docs/viewer.md.
#include <algorithm>
#include <chrono>
#include <ctime>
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
#include "candela/app/view_scene.h"
#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/film/film.h"
#include "candela/io/image.h"
#include "candela/io/load.h"

#ifdef CANDELA_HAVE_SDL2
#include <SDL.h>
#endif
#ifdef CANDELA_HAVE_IMGUI
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

#include "candela/app/imgui_sdl_renderer.h"
#include "candela/app/view_panel.h"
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
    "  f                   fog on / off\n"
    "  l                   the left drag turns the light instead of the camera (again: camera)\n"
    "  s                   save the view as PNG (<scene>-<method>-NNNN.png), and EXR for the\n"
    "                      HDR methods (raycast, whitted, radiosity, path, photon)\n"
    "  c                   print the camera as scene JSON\n"
    "  Tab, F1             the panel: method, light, material, spp, exposure; figures\n"
    "  h                   this help (in the window and here)\n"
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

// Radiosity's first display doubles the shots from 1 until two solutions agree bit for bit (the
// solver stopped converged before the cap) or this many; then the solution to convergence.
constexpr int kMaxShownShots = 1 << 16;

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

#ifdef CANDELA_HAVE_IMGUI
// Dear ImGui's context, its SDL2 platform backend and our SDL_Renderer backend, shut down in
// reverse order (before Sdl: declare after it).
struct Gui {
    std::unique_ptr<ImGuiSdlRenderer> renderer;
    Gui(SDL_Window* window, SDL_Renderer* r) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini written into the user's folder
        ImGui::StyleColorsDark();
        ImGui_ImplSDL2_InitForSDLRenderer(window);
        renderer = std::make_unique<ImGuiSdlRenderer>(r);
    }
    ~Gui() {
        renderer.reset();
        ImGui_ImplSDL2_Shutdown();
        ImGui::DestroyContext();
    }
};
#endif

// The w × h picture `small` enlarged `scale` times (nearest neighbour) into the W × H `out`.
void enlarge(const std::vector<uint8_t>& small, int w, int h, int scale, int W, int H,
             std::vector<uint8_t>& out) {
    out.resize(size_t(W) * H * 3);
    for (int y = 0; y < H; ++y) {
        const int sy = std::min(h - 1, y / scale);
        for (int x = 0; x < W; ++x) {
            const int sx = std::min(w - 1, x / scale);
            std::copy_n(&small[(size_t(sy) * w + sx) * 3], 3, &out[(size_t(y) * W + x) * 3]);
        }
    }
}

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// --benchmark-frames: the frame times, sorted, as one line.
// cpu_ms: the process's CPU time per frame, all threads (on a loaded machine the wall times
// include waiting for a core; the CPU time does not).
void print_benchmark(std::vector<double> frame_ms, std::vector<double> render_ms,
                     std::vector<double> cpu_ms, const std::string& method, int width,
                     int height, int threads) {
    if (frame_ms.empty() || render_ms.empty() || cpu_ms.empty()) return;
    std::sort(frame_ms.begin(), frame_ms.end());
    std::sort(render_ms.begin(), render_ms.end());
    std::sort(cpu_ms.begin(), cpu_ms.end());
    double sum = 0;
    for (double t : frame_ms) sum += t;
    const size_t n = frame_ms.size();
    std::printf(
        "benchmark: %s %dx%d, %zu frames, %d threads: frame median %.1f ms (p10 %.1f, p90 %.1f, "
        "max %.1f), render median %.1f ms, CPU median %.1f ms a frame (all threads); %.1f "
        "frames/s\n",
        method.c_str(), width, height, n, threads, frame_ms[n / 2], frame_ms[n / 10],
        frame_ms[(n * 9) / 10], frame_ms[n - 1], render_ms[render_ms.size() / 2],
        cpu_ms[cpu_ms.size() / 2], 1000.0 * n / sum);
}

}  // namespace

int view_command(const ViewArgs& args) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland))
        throw Error(
            "view: no display (neither DISPLAY nor WAYLAND_DISPLAY is set); `candela render "
            "SCENE -o image.png` renders without a window (--orbit N for a turntable), or run "
            "the viewer under xvfb-run");

    render::Settings settings;
    if (!args.resolution.empty())
        parse_resolution(args.resolution, &settings.width, &settings.height);
    settings.spp = args.spp;
    ViewScene vs(io::load_scene(args.scene, method_names()), settings);
    const scene::Scene& scene = vs.scene();
    ViewControls ctl;
    ctl.method = args.method.empty() ? scene.settings.method : args.method;
    make_method(ctl.method);  // unknown names fail before the window opens
    const render::View scene_view = render::scene_view(scene, settings);
    const int width = scene_view.width, height = scene_view.height;
    ctl.target_spp = std::max(1, scene_view.spp);
    ctl.exposure = scene.settings.exposure;
    ctl.tonemap = film::parse_tonemap(scene.settings.tonemap);
    ctl.panel = args.panel;
    const TrackballKind kind =
        args.trackball == "arcball" ? TrackballKind::kArcball : TrackballKind::kBell;
    set_thread_count(args.threads);

    SDL_SetHint(SDL_HINT_RENDER_DRIVER, "software");  // a framebuffer blit, no GL context
    // ... and the window's own surface as X11 shared memory: left to itself, SDL 2.26 backs the
    // window surface with an OpenGL texture (Mesa's llvmpipe under Xvfb, its threads and JIT).
    SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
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
#ifdef CANDELA_HAVE_IMGUI
    Gui gui(sdl.window, sdl.renderer);
#endif

    auto session_for = [&](const std::string& name) -> render::Session& {
        if (!vs.prepared(name))
            SDL_SetWindowTitle(sdl.window, ("candela view: preparing " + name + "…").c_str());
        return vs.session(name);
    };

    OrbitCamera orbit(scene_view.camera, kind);
    film::Frame frame, preview;
    std::vector<uint8_t> shown;  // the 8-bit picture in the window
    std::vector<uint8_t> small;  // the reduced-resolution preview before enlarging
    bool dirty = true;           // the view changed: start the picture over
    bool done = false;           // the picture has all its samples
    bool full = false;           // the picture shown is `frame`, at full resolution
    int64_t version = vs.version();
    int radiosity_shots = 0;     // > 0: radiosity's solution is building up, this many shots next
    enum class Drag { kNone, kTurn, kPan } drag = Drag::kNone;
    int last_x = 0, last_y = 0, saves = 0;
    int still = 0;               // samples of the still picture so far
    double ns_per_pixel = 0;     // a moving ray-traced frame's cost, for the preview's scale
    ViewFigures figures;
    long frames = 0;
    const auto start = std::chrono::steady_clock::now();
    auto accum_start = start;
    auto fps_start = start;
    long fps_frames = 0;
    bool first_second = true;
    std::vector<double> bench_frame_ms, bench_render_ms, bench_cpu_ms;
    const std::string stem = std::filesystem::path(args.scene).stem().string();
    const auto toggle_fog = [&] {
        const scene::Camera c = orbit.camera();
        const float d = length(c.look_at - c.position);
        vs.set_fog(!vs.fog(), 0.5f * d, 2 * d);
        std::printf("fog: %s\n", vs.fog() ? "on" : "off");
    };

    std::fputs(kViewHelp, stdout);
    std::fflush(stdout);
    bool quit = false;
    while (!quit) {
        const auto frame_start = std::chrono::steady_clock::now();
        const std::clock_t frame_cpu = std::clock();
        const bool benchmark = args.benchmark_frames > 0;
        // Events: wait a little when there is nothing left to render. Not SDL_WaitEventTimeout:
        // on X11, SDL 2.26 then sends its own window a wake-up event over a second connection
        // for every event it queues, and one still in flight when the window is destroyed at
        // quit is a BadWindow error that Xlib's handler ends the process with (exit 1 after
        // the last frame; seen in CI under load, 4 runs in 15).
        SDL_Event e;
        const bool idle = done && !dirty && radiosity_shots == 0 && !benchmark;
        bool have = SDL_PollEvent(&e);
        if (!have && idle) {
            SDL_Delay(15);
            have = SDL_PollEvent(&e);
        }
        while (have) {
#ifdef CANDELA_HAVE_IMGUI
            ImGui_ImplSDL2_ProcessEvent(&e);
            const bool overlay = ctl.panel || ctl.help;
            const bool gui_mouse = overlay && ImGui::GetIO().WantCaptureMouse;
            const bool gui_keys = overlay && ImGui::GetIO().WantCaptureKeyboard;
#else
            const bool gui_mouse = false, gui_keys = false;
#endif
            switch (e.type) {
            case SDL_QUIT: quit = true; break;
            case SDL_MOUSEBUTTONDOWN:
                if (gui_mouse) break;
                drag = e.button.button == SDL_BUTTON_LEFT ? Drag::kTurn : Drag::kPan;
                last_x = e.button.x;
                last_y = e.button.y;
                break;
            case SDL_MOUSEBUTTONUP: drag = Drag::kNone; break;
            case SDL_MOUSEMOTION:
                if (drag == Drag::kTurn && ctl.light_drag && !scene.lights.empty()) {
                    // The light turns with the drag as the scene would, about look_at.
                    const Quat q = trackball_rotation(
                        trackball_point(last_x, last_y, width, height, kind),
                        trackball_point(e.motion.x, e.motion.y, width, height, kind));
                    vs.turn_light(ctl.light, world_rotation(orbit.orientation(), q),
                                  orbit.camera().look_at);
                } else if (drag == Drag::kTurn) {
                    orbit.drag(last_x, last_y, e.motion.x, e.motion.y, width, height);
                    dirty = true;
                } else if (drag == Drag::kPan) {
                    orbit.pan(e.motion.x - last_x, e.motion.y - last_y, height);
                    dirty = true;
                }
                last_x = e.motion.x;
                last_y = e.motion.y;
                break;
            case SDL_MOUSEWHEEL:
                if (gui_mouse) break;
                orbit.dolly(e.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -e.wheel.y : e.wheel.y);
                dirty = true;
                break;
            case SDL_KEYDOWN: {
                if (gui_keys) break;
                const SDL_Keycode k = e.key.keysym.sym;
                if (k == SDLK_ESCAPE || k == SDLK_q) quit = true;
                if (k >= SDLK_1 && k <= SDLK_8 && ctl.method != kViewKeyMethods[k - SDLK_1]) {
                    ctl.method = kViewKeyMethods[k - SDLK_1];
                    std::printf("method: %s\n", ctl.method.c_str());
                    dirty = true;
                }
                if (k == SDLK_r) {
                    orbit.reset();
                    dirty = true;
                }
                if (k == SDLK_f) toggle_fog();
                if (k == SDLK_l) {
                    ctl.light_drag = !ctl.light_drag && !scene.lights.empty();
                    std::printf("left drag: %s\n", ctl.light_drag ? "the light" : "the camera");
                }
                if (k == SDLK_c) std::printf("%s\n", camera_json(orbit.camera()).c_str());
                if (k == SDLK_h) {
                    std::fputs(kViewHelp, stdout);
                    ctl.help = !ctl.help;
                }
                if (k == SDLK_TAB || k == SDLK_F1) {
#ifdef CANDELA_HAVE_IMGUI
                    ctl.panel = !ctl.panel;
#else
                    std::printf("the panel: this candela was built without Dear ImGui "
                                "(the Debian package libimgui-dev)\n");
#endif
                }
                if (k == SDLK_s && !shown.empty()) {
                    char name[32];
                    std::snprintf(name, sizeof name, "-%04d", saves++);
                    const std::string file = stem + "-" + ctl.method + name;
                    io::write_png(file + ".png", width, height, shown);
                    std::printf("saved %s.png\n", file.c_str());
                    if (hdr_method(ctl.method) && full) {
                        io::write_exr(file + ".exr", frame.image());
                        std::printf("saved %s.exr\n", file.c_str());
                    }
                }
                std::fflush(stdout);
                break;
            }
            default: break;
            }
            have = SDL_PollEvent(&e);
        }
        if (quit) break;
        if (benchmark) {  // every frame a camera move: 1° about the view's y axis
            orbit.turn(axis_angle({0, 1, 0}, 3.14159265358979 / 180));
            dirty = true;
        }

        // The panel, whose edits this frame shows.
#ifdef CANDELA_HAVE_IMGUI
        const bool overlay = ctl.panel || ctl.help;
        if (overlay) {
            ImGui_ImplSDL2_NewFrame();
            ImGui::NewFrame();
            if (ctl.panel) {
                const PanelResult pr = draw_panel(vs, ctl, figures);
                dirty |= pr.restart;
                if (pr.retone && !shown.empty() && !dirty) {
                    if (full) {
                        shown = film::to_srgb8(frame.image(), ctl.exposure, ctl.tonemap);
                        SDL_UpdateTexture(sdl.texture, nullptr, shown.data(), width * 3);
                    } else {
                        dirty = true;
                    }
                }
            }
            if (ctl.help) draw_help_overlay(kViewHelp);
        }
#endif
        if (vs.version() != version) {
            version = vs.version();
            dirty = true;
        }
        if (ctl.method == "radiosity" && !vs.prepared("radiosity")) radiosity_shots = 1;
        if (ctl.method != "radiosity" && radiosity_shots > 0) {
            vs.drop("radiosity");  // left half built up: build it up again when shown again
            radiosity_shots = 0;
        }

        // The frame: rasterized methods redraw; ray-traced ones draw 1 spp while the view
        // moves (at reduced resolution when a full one would take longer than the budget) and
        // add one sample per frame while it is still (the non-progressive raycast and whitted
        // render their whole spp once).
        const auto render_start = std::chrono::steady_clock::now();
        render::Session& session = radiosity_shots > 0 ? vs.radiosity_after(radiosity_shots)
                                                        : session_for(ctl.method);
        render::View view{orbit.camera(), width, height, ctl.target_spp};
        bool drew = false;
        int scale = 1;
        double rays = 0;
        if (!ray_traced(ctl.method)) {
            if (dirty) accum_start = render_start;
            session.render(view, 0, view.spp, frame, nullptr);
            drew = true;
            done = radiosity_shots == 0;
        } else if (dirty) {
            // The smallest reduction whose predicted time fits the budget.
            if (args.preview_budget_ms > 0 && ns_per_pixel > 0)
                while (scale < 8 && ns_per_pixel * 1e-6 * width * height / (scale * scale) >
                                        args.preview_budget_ms)
                    ++scale;
            render::View moving = view;
            moving.spp = 1;
            if (scale > 1) {
                moving.width = std::max(1, width / scale);
                moving.height = std::max(1, height / scale);
                moving.camera.aspect = float(width) / float(height);
            }
            session.render(moving, 0, 1, scale > 1 ? preview : frame, nullptr);
            ns_per_pixel = ms_since(render_start) * 1e6 / (double(moving.width) * moving.height);
            rays = double(moving.width) * moving.height;
            drew = true;
            done = false;
            still = 0;  // the preview's strata are not the still picture's: start it over
            accum_start = std::chrono::steady_clock::now();
        } else if (!done) {
            const int end = session.progressive() ? still + 1 : ctl.target_spp;
            session.render(view, still, end, frame, nullptr);
            rays = double(width) * height * (end - still);
            still = end;
            drew = true;
            done = still >= ctl.target_spp;
        }
        dirty = false;
        if (drew) {
            const double render_ms = ms_since(render_start);
            figures.frame_ms = render_ms;
            figures.rays_per_s = rays > 0 ? rays / (render_ms * 1e-3) : 0;
            figures.preview_scale = scale;
            full = scale == 1;
            if (full) {
                std::vector<uint8_t> next = film::to_srgb8(frame.image(), ctl.exposure, ctl.tonemap);
                if (radiosity_shots > 0) {  // the next step of the build-up, or its end
                    const bool same = next == shown;
                    std::printf("radiosity: %d shots%s\n", radiosity_shots,
                                same ? ", converged" : "");
                    radiosity_shots = same ? 0 : radiosity_shots * 2;
                    if (radiosity_shots > kMaxShownShots) {
                        vs.radiosity_after(0);
                        radiosity_shots = 0;
                        dirty = true;
                    }
                    std::fflush(stdout);
                }
                shown = std::move(next);
            } else {
                small = film::to_srgb8(preview.image(), ctl.exposure, ctl.tonemap);
                enlarge(small, preview.width, preview.height, scale, width, height, shown);
            }
            SDL_UpdateTexture(sdl.texture, nullptr, shown.data(), width * 3);
            figures.spp = full ? std::max(1, frame.samples) : 1;
            figures.seconds = ms_since(accum_start) * 1e-3;
            char title[256];
            std::snprintf(title, sizeof title, "candela view - %s - %s - %d spp - %.1f s%s",
                          stem.c_str(), ctl.method.c_str(), figures.spp, figures.seconds,
                          scale > 1 ? " - moving, reduced" : "");
            SDL_SetWindowTitle(sdl.window, title);
            if (benchmark && frames > 0) bench_render_ms.push_back(render_ms);  // not the first: it prepares
        }
        SDL_RenderClear(sdl.renderer);
        SDL_RenderCopy(sdl.renderer, sdl.texture, nullptr, nullptr);
#ifdef CANDELA_HAVE_IMGUI
        if (overlay) {
            ImGui::Render();
            gui.renderer->render(ImGui::GetDrawData());
        }
#endif
        ++frames;
        const bool screenshot = args.screenshot_frames > 0 && frames == args.screenshot_frames;
        if (screenshot) {
            // What the window shows, the panel included (without it: the picture).
            std::vector<uint8_t> window(size_t(width) * height * 3);
            int ow = 0, oh = 0;
            SDL_GetRendererOutputSize(sdl.renderer, &ow, &oh);
            if (ow != width || oh != height ||
                SDL_RenderReadPixels(sdl.renderer, nullptr, SDL_PIXELFORMAT_RGB24, window.data(),
                                     width * 3) != 0)
                window = shown;
            io::write_png(args.screenshot_file, width, height, window);
            std::printf("%s\n", args.screenshot_file.c_str());
        }
        SDL_RenderPresent(sdl.renderer);
        ++fps_frames;
        const double fps_ms = ms_since(fps_start);
        if (fps_ms >= 1000 || first_second) figures.fps = fps_frames * 1000.0 / fps_ms;
        if (fps_ms >= 1000) {  // over the last second; in the first, so far
            fps_start = std::chrono::steady_clock::now();
            fps_frames = 0;
            first_second = false;
        }
        if (benchmark && frames > 1) {
            bench_frame_ms.push_back(ms_since(frame_start));
            bench_cpu_ms.push_back(1000.0 * double(std::clock() - frame_cpu) / CLOCKS_PER_SEC);
            if (long(bench_frame_ms.size()) >= args.benchmark_frames) break;
        }
        if (screenshot) break;
        if (args.frames > 0 && frames >= args.frames) break;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "candela view: %ld frames in %.2f s (%.1f frames/s)\n", frames, seconds,
                 frames / std::max(seconds, 1e-9));
    print_benchmark(bench_frame_ms, bench_render_ms, bench_cpu_ms, ctl.method, width, height,
                    thread_count());
    return 0;
}

#endif

}  // namespace candela::app
