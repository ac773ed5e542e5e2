// candela_raster_bench: Candela's software rasterizer against Mesa (OSMesa, llvmpipe by default)
// on one lit mesh of 1,048,576 triangles at 1920×1080, same scene, same GL state.
//
//   candela/flat, candela/gouraud, candela/phong — raster::Rasterizer::render of a scene prepared
//                                                   once (raster::PreparedScene), buffers kept
//                                                   between frames: vertex stage, binning,
//                                                   rasterization, the film
//   candela/session/gouraud                       — the next frame of a render session
//                                                   (render/session.h) prepared once
//   candela/render_scene/gouraud                  — raster::render_scene, everything from the
//                                                   scene: prepare (tessellation copy), new
//                                                   buffers, the film
//   mesa/flat, mesa/smooth                        — glClear + glDrawElements + glFinish; the
//                                                   geometry sits in buffer objects and the arrays
//                                                   and state are bound once, outside the loop
//
// Mesa has no per-pixel (Phong) shading, so candela/phong is compared with mesa/smooth.
// Times are wall-clock (both sides are multi-threaded: TBB over all cores, llvmpipe with
// LP_NUM_THREADS, default all cores; CANDELA_BENCH_THREADS=N sets both), plus the CPU time of all
// threads (counter cpu_ms), which moves less on a shared machine. After the runs the program
// prints Candela/Mesa ratios of both, of the medians (of the means without
// --benchmark_repetitions). bench/raster_vs_mesa.sh runs it with 5 repetitions of at least 2 s.
#include <benchmark/benchmark.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "candela/core/parallel.h"
#include "candela/raster/renderer.h"
#include "candela/scene/tessellate.h"
#include "mesa/osmesa_render.h"

namespace {

using namespace candela;

constexpr int kWidth = 1920;
constexpr int kHeight = 1080;
// 1024·(2·513 − 2) = 1,048,576 triangles, 525,825 vertices.
constexpr int kSlices = 1024;
constexpr int kStacks = 513;

// A unit sphere as an explicit mesh (so Candela and Mesa draw exactly the same triangles, not
// each its own tessellation), a warm key light and a cool directional fill, a specular material.
const scene::Scene& bench_scene() {
    static const scene::Scene s = [] {
        scene::Scene sc;
        scene::Shape sphere;
        sphere.type = scene::ShapeType::kSphere;
        sc.meshes.push_back(scene::tessellate(sc, sphere, {kSlices, kStacks}));
        sc.meshes[0].name = "sphere-1M";
        scene::Shape shape;
        shape.type = scene::ShapeType::kMesh;
        shape.mesh = 0;
        shape.material = 0;
        sc.shapes.push_back(shape);

        scene::Material m;
        m.name = "copper-ish";
        m.ka = {0.2f, 0.15f, 0.1f};
        m.kd = {0.7f, 0.45f, 0.3f};
        m.ks = {0.6f, 0.6f, 0.6f};
        m.shininess = 40;
        sc.materials.push_back(m);

        scene::Light key;
        key.type = scene::LightType::kPoint;
        key.position = {2.5f, 3.0f, 3.0f};
        key.diffuse = {1.0f, 0.95f, 0.85f};
        key.specular = {1, 1, 1};
        key.kl = 0.05f;
        sc.lights.push_back(key);
        scene::Light fill;
        fill.type = scene::LightType::kDirectional;
        fill.direction = normalize(Vec3f{1.0f, 0.3f, -0.5f});
        fill.diffuse = {0.25f, 0.3f, 0.4f};
        fill.specular = {0, 0, 0};
        sc.lights.push_back(fill);

        sc.camera.position = {0, 0.6f, 3.0f};
        sc.camera.look_at = {0, 0, 0};
        sc.camera.fov_y_deg = 45;
        sc.camera.z_near = 0.5f;
        sc.camera.z_far = 10;
        sc.background = {0.05f, 0.05f, 0.08f};
        sc.settings.width = kWidth;
        sc.settings.height = kHeight;
        return sc;
    }();
    return s;
}

// CPU time of every thread of the process: the work a frame costs, which (unlike wall time) hardly
// changes when other programs share the cores.
double process_cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

void set_cpu_counter(benchmark::State& state, double cpu_ms) {
    state.counters["cpu_ms"] = benchmark::Counter(cpu_ms, benchmark::Counter::kAvgIterations);
}

// A frame of a prepared scene, as Mesa draws from its buffer objects: the scene is tessellated,
// its materials converted and its lights moved to eye space once (raster::PreparedScene); the
// timed frame is the vertex stage, binning, rasterization and the film, into buffers the
// Rasterizer and the Film keep from frame to frame. One untimed frame first warms them.
void candela_frame(benchmark::State& state, raster::Shading shading) {
    const scene::Scene& s = bench_scene();
    static const raster::PreparedScene prepared(s);
    raster::Rasterizer rasterizer;
    film::Film film;
    rasterizer.render(prepared, s.camera, shading, kWidth, kHeight, 1, film);
    double cpu0 = process_cpu_ms();
    for (auto _ : state) {
        rasterizer.render(prepared, s.camera, shading, kWidth, kHeight, 1, film);
        benchmark::DoNotOptimize(film.rgb.data());
        benchmark::ClobberMemory();
    }
    set_cpu_counter(state, process_cpu_ms() - cpu0);
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(s.meshes[0].triangle_count()));
}

// The next frame of a render session (render/session.h) of the method: what a viewer pays per
// frame. The session was prepared once; one untimed frame warms its buffers.
void candela_session(benchmark::State& state, raster::Shading shading) {
    const scene::Scene& s = bench_scene();
    render::Settings options;
    options.width = kWidth;
    options.height = kHeight;
    std::unique_ptr<render::Session> session =
        raster::make_raster_method(shading)->prepare(s, options);
    const render::View view = render::scene_view(s, options);
    film::Frame frame;
    session->render(view, 0, 1, frame, nullptr);
    double cpu0 = process_cpu_ms();
    for (auto _ : state) {
        session->render(view, 0, 1, frame, nullptr);
        benchmark::DoNotOptimize(frame.film.rgb.data());
        benchmark::ClobberMemory();
    }
    set_cpu_counter(state, process_cpu_ms() - cpu0);
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(s.meshes[0].triangle_count()));
}

// Everything raster::render_scene does for one frame from the scene alone: the tessellation copy
// of the mesh, new buffers, the film.
void candela_render_scene(benchmark::State& state, raster::Shading shading) {
    const scene::Scene& s = bench_scene();
    render::Settings options;
    options.width = kWidth;
    options.height = kHeight;
    double cpu0 = process_cpu_ms();
    for (auto _ : state) {
        film::Film film = raster::render_scene(s, shading, options);
        benchmark::DoNotOptimize(film.rgb.data());
        benchmark::ClobberMemory();
    }
    set_cpu_counter(state, process_cpu_ms() - cpu0);
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(s.meshes[0].triangle_count()));
}

// One OSMesa context for the whole run (creating one per benchmark would be fine too, but the
// upload of 1M triangles is not what is being measured).
struct MesaState {
    mesa::Context context{kWidth, kHeight};
    mesa::GLScene scene{bench_scene()};
};
MesaState& mesa_state() {
    static MesaState m;
    return m;
}

void mesa_frame(benchmark::State& state, mesa::ShadeModel shade) {
    MesaState& m = mesa_state();
    m.context.make_current();
    m.scene.apply_state(shade, kWidth, kHeight);
    m.scene.bind_single();
    m.scene.draw_bound();  // a warm-up frame: Mesa compiles its shader variant on first use
    mesa::finish();
    double cpu0 = process_cpu_ms();
    for (auto _ : state) {
        m.scene.draw_bound();
        mesa::finish();
    }
    set_cpu_counter(state, process_cpu_ms() - cpu0);
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.scene.triangle_count()));
    state.SetLabel(m.context.renderer());
}

// Prints the console table as usual, remembers each benchmark's median (or mean) wall time, and
// at the end prints the Candela/Mesa ratios.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    // Colour only on a terminal (a reporter passed in does not see --benchmark_color).
    RatioReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular) {}
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs) {
            const std::string& name = r.run_name.function_name;
            auto cpu = r.counters.find("cpu_ms");
            Times t{r.GetAdjustedRealTime(), cpu != r.counters.end() ? double(cpu->second) : 0.0};
            if (r.run_type == Run::RT_Aggregate) {
                if (r.aggregate_name == "median") medians_[name] = t;
            } else {
                Times& sum = sums_[name];
                sum.wall += t.wall;
                sum.cpu += t.cpu;
                ++counts_[name];
            }
        }
    }
    void Finalize() override {
        ConsoleReporter::Finalize();
        const char* basis = medians_.empty() ? "means" : "medians";
        auto times = [&](const std::string& name) -> Times {
            if (auto it = medians_.find(name); it != medians_.end()) return it->second;
            if (auto it = sums_.find(name); it != sums_.end())
                return {it->second.wall / counts_[name], it->second.cpu / counts_[name]};
            return {};
        };
        std::printf("\nCandela / Mesa, %s in ms (ratio > 1: Candela slower)\n", basis);
        std::printf("  %-28s %-16s %8s %8s %7s   %8s %8s %7s\n", "candela", "mesa", "wall", "wall",
                    "ratio", "cpu", "cpu", "ratio");
        const std::pair<const char*, const char*> pairs[] = {
            {"candela/flat", "mesa/flat"},
            {"candela/gouraud", "mesa/smooth"},
            {"candela/phong", "mesa/smooth"},
            {"candela/session/gouraud", "mesa/smooth"},
            {"candela/render_scene/gouraud", "mesa/smooth"},
            {"candela/phong", "candela/gouraud"}};
        for (const auto& [c, m] : pairs) {
            Times tc = times(c), tm = times(m);
            if (tc.wall > 0 && tm.wall > 0)
                std::printf("  %-28s %-16s %8.1f %8.1f %7.2f   %8.1f %8.1f %7.2f\n", c, m, tc.wall,
                            tm.wall, tc.wall / tm.wall, tc.cpu, tm.cpu,
                            tm.cpu > 0 ? tc.cpu / tm.cpu : 0.0);
        }
        std::printf("  (cpu: CPU time of all the process's threads per frame; the last row is "
                    "Phong / Gouraud)\n");
        std::fflush(stdout);
    }

private:
    struct Times {
        double wall = 0, cpu = 0;
    };
    std::map<std::string, Times> medians_;
    std::map<std::string, Times> sums_;
    std::map<std::string, int> counts_;
};

void register_benchmarks() {
    auto reg = [](const char* name, auto fn) {
        benchmark::RegisterBenchmark(name, fn)->Unit(benchmark::kMillisecond)->UseRealTime();
    };
    reg("candela/flat", [](benchmark::State& s) { candela_frame(s, raster::Shading::kFlat); });
    reg("candela/gouraud",
        [](benchmark::State& s) { candela_frame(s, raster::Shading::kGouraud); });
    reg("candela/phong", [](benchmark::State& s) { candela_frame(s, raster::Shading::kPhong); });
    reg("candela/session/gouraud",
        [](benchmark::State& s) { candela_session(s, raster::Shading::kGouraud); });
    reg("candela/render_scene/gouraud",
        [](benchmark::State& s) { candela_render_scene(s, raster::Shading::kGouraud); });
    reg("mesa/flat", [](benchmark::State& s) { mesa_frame(s, mesa::ShadeModel::kFlat); });
    reg("mesa/smooth", [](benchmark::State& s) { mesa_frame(s, mesa::ShadeModel::kSmooth); });
}

}  // namespace

int main(int argc, char** argv) {
    // CANDELA_BENCH_THREADS=N runs both sides on N threads (Candela's task arena, llvmpipe's
    // LP_NUM_THREADS unless that is set already); single-threaded figures are steadier on a shared
    // machine. llvmpipe reads the variable when the first context is created, after this.
    if (const char* t = std::getenv("CANDELA_BENCH_THREADS"); t && std::atoi(t) > 0) {
        set_thread_count(std::atoi(t));
        setenv("LP_NUM_THREADS", t, 0);
    }
    register_benchmarks();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::AddCustomContext("mesh", "sphere, 1048576 triangles");
    benchmark::AddCustomContext("resolution", "1920x1080");
    benchmark::AddCustomContext("candela_threads", std::to_string(thread_count()));
    const char* lp = std::getenv("LP_NUM_THREADS");
    benchmark::AddCustomContext("LP_NUM_THREADS", lp ? lp : "(all cores)");
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();
    return 0;
}
