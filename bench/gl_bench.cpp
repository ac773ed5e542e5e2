// gl_bench: the same immediate-mode GL program — a lit GL_SMOOTH sphere of 1,048,576 triangles
// (512 triangle strips of 2 050 vertices) at 1920×1080 — through Candela's GL façade
// (candela::gl) and through Mesa (OSMesa; llvmpipe unless GALLIUM_DRIVER says otherwise), in one
// run. A frame is glClear + 512 × {glBegin, 2 050 × (glNormal3fv, glVertex3fv), glEnd} + glFinish:
// both sides pay for their immediate-mode API, vertex stage, rasterization and fill.
//
// The frame is one function template over a table of the GL entry points (CandelaGL, MesaGL), so
// both run the very same call sequence; candela/gl/gl.h is included before <GL/gl.h>, whose
// macros would clash with the façade's constants. After the runs the program prints the
// Mesa/Candela ratio of the mean frame times (> 1: Candela is faster) and the fraction of pixels
// on which the two images agree within 2/255.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "candela/gl/gl.h"

namespace {

constexpr int kWidth = 1920;
constexpr int kHeight = 1080;
constexpr int kStacks = 512;
constexpr int kSlices = 1024;  // 2·512·1024 = 1,048,576 triangles

struct CandelaGL {
    using Enum = candela::gl::GLenum;
    static constexpr Enum kTriangleStrip = candela::gl::GL_TRIANGLE_STRIP;
    static constexpr Enum kClearBits =
        candela::gl::GL_COLOR_BUFFER_BIT | candela::gl::GL_DEPTH_BUFFER_BIT;
    static constexpr Enum kProjection = candela::gl::GL_PROJECTION;
    static constexpr Enum kModelview = candela::gl::GL_MODELVIEW;
    static constexpr Enum kLighting = candela::gl::GL_LIGHTING;
    static constexpr Enum kLight0 = candela::gl::GL_LIGHT0;
    static constexpr Enum kDepthTest = candela::gl::GL_DEPTH_TEST;
    static constexpr Enum kPosition = candela::gl::GL_POSITION;
    static constexpr Enum kFront = candela::gl::GL_FRONT;
    static constexpr Enum kDiffuse = candela::gl::GL_DIFFUSE;
    static constexpr Enum kSpecular = candela::gl::GL_SPECULAR;
    static constexpr Enum kShininess = candela::gl::GL_SHININESS;
    static constexpr Enum kSmooth = candela::gl::GL_SMOOTH;
    static constexpr Enum kRgba = candela::gl::GL_RGBA;
    static constexpr Enum kUnsignedByte = candela::gl::GL_UNSIGNED_BYTE;
    static void glBegin(Enum m) { candela::gl::glBegin(m); }
    static void glEnd() { candela::gl::glEnd(); }
    static void glNormal3fv(const float* v) { candela::gl::glNormal3fv(v); }
    static void glVertex3fv(const float* v) { candela::gl::glVertex3fv(v); }
    static void glClear(Enum m) { candela::gl::glClear(m); }
    static void glClearColor(float r, float g, float b, float a) {
        candela::gl::glClearColor(r, g, b, a);
    }
    static void glEnable(Enum c) { candela::gl::glEnable(c); }
    static void glShadeModel(Enum m) { candela::gl::glShadeModel(m); }
    static void glViewport(int x, int y, int w, int h) { candela::gl::glViewport(x, y, w, h); }
    static void glMatrixMode(Enum m) { candela::gl::glMatrixMode(m); }
    static void glLoadIdentity() { candela::gl::glLoadIdentity(); }
    static void glFrustum(double l, double r, double b, double t, double n, double f) {
        candela::gl::glFrustum(l, r, b, t, n, f);
    }
    static void glTranslatef(float x, float y, float z) { candela::gl::glTranslatef(x, y, z); }
    static void glLightfv(Enum l, Enum p, const float* v) { candela::gl::glLightfv(l, p, v); }
    static void glMaterialfv(Enum f, Enum p, const float* v) { candela::gl::glMaterialfv(f, p, v); }
    static void glMaterialf(Enum f, Enum p, float v) { candela::gl::glMaterialf(f, p, v); }
    static void glFinish() { candela::gl::glFinish(); }
    static void glReadPixels(int x, int y, int w, int h, Enum f, Enum t, void* p) {
        candela::gl::glReadPixels(x, y, w, h, f, t, p);
    }
};

}  // namespace

// After the façade's names: from here on GL_* are <GL/gl.h>'s macros.
#include <GL/gl.h>

#include "mesa/osmesa_render.h"

namespace {

struct MesaGL {
    using Enum = GLenum;
    static constexpr Enum kTriangleStrip = GL_TRIANGLE_STRIP;
    static constexpr Enum kClearBits = GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT;
    static constexpr Enum kProjection = GL_PROJECTION;
    static constexpr Enum kModelview = GL_MODELVIEW;
    static constexpr Enum kLighting = GL_LIGHTING;
    static constexpr Enum kLight0 = GL_LIGHT0;
    static constexpr Enum kDepthTest = GL_DEPTH_TEST;
    static constexpr Enum kPosition = GL_POSITION;
    static constexpr Enum kFront = GL_FRONT;
    static constexpr Enum kDiffuse = GL_DIFFUSE;
    static constexpr Enum kSpecular = GL_SPECULAR;
    static constexpr Enum kShininess = GL_SHININESS;
    static constexpr Enum kSmooth = GL_SMOOTH;
    static constexpr Enum kRgba = GL_RGBA;
    static constexpr Enum kUnsignedByte = GL_UNSIGNED_BYTE;
    static void glBegin(Enum m) { ::glBegin(m); }
    static void glEnd() { ::glEnd(); }
    static void glNormal3fv(const float* v) { ::glNormal3fv(v); }
    static void glVertex3fv(const float* v) { ::glVertex3fv(v); }
    static void glClear(Enum m) { ::glClear(m); }
    static void glClearColor(float r, float g, float b, float a) { ::glClearColor(r, g, b, a); }
    static void glEnable(Enum c) { ::glEnable(c); }
    static void glShadeModel(Enum m) { ::glShadeModel(m); }
    static void glViewport(int x, int y, int w, int h) { ::glViewport(x, y, w, h); }
    static void glMatrixMode(Enum m) { ::glMatrixMode(m); }
    static void glLoadIdentity() { ::glLoadIdentity(); }
    static void glFrustum(double l, double r, double b, double t, double n, double f) {
        ::glFrustum(l, r, b, t, n, f);
    }
    static void glTranslatef(float x, float y, float z) { ::glTranslatef(x, y, z); }
    static void glLightfv(Enum l, Enum p, const float* v) { ::glLightfv(l, p, v); }
    static void glMaterialfv(Enum f, Enum p, const float* v) { ::glMaterialfv(f, p, v); }
    static void glMaterialf(Enum f, Enum p, float v) { ::glMaterialf(f, p, v); }
    static void glFinish() { ::glFinish(); }
    static void glReadPixels(int x, int y, int w, int h, Enum f, Enum t, void* p) {
        ::glReadPixels(x, y, w, h, f, t, p);
    }
};

// The sphere's strips, precomputed so that neither side pays for trigonometry: per stack,
// 2·(kSlices + 1) unit vectors, each the normal and (radius 1) the position.
const std::vector<float>& sphere_strips() {
    static const std::vector<float> v = [] {
        std::vector<float> out;
        out.reserve(size_t(kStacks) * (kSlices + 1) * 2 * 3);
        const double pi = 3.14159265358979323846;
        for (int i = 0; i < kStacks; ++i) {
            double a0 = pi * (-0.5 + double(i) / kStacks),
                   a1 = pi * (-0.5 + double(i + 1) / kStacks);
            for (int j = 0; j <= kSlices; ++j) {
                double lon = 2 * pi * j / kSlices;
                for (double a : {a1, a0}) {
                    out.push_back(float(std::cos(a) * std::sin(lon)));
                    out.push_back(float(std::sin(a)));
                    out.push_back(float(std::cos(a) * std::cos(lon)));
                }
            }
        }
        return out;
    }();
    return v;
}

template <class G>
void setup() {
    const float light[4] = {1, 1.5f, 2, 0};
    const float diffuse[4] = {0.7f, 0.5f, 0.3f, 1}, specular[4] = {0.5f, 0.5f, 0.5f, 1};
    G::glViewport(0, 0, kWidth, kHeight);
    G::glClearColor(0.1f, 0.12f, 0.15f, 1);
    G::glEnable(G::kDepthTest);
    G::glShadeModel(G::kSmooth);
    G::glMatrixMode(G::kProjection);
    G::glLoadIdentity();
    const double t = 0.36, a = double(kWidth) / kHeight;  // ≈ 40° vertical field of view
    G::glFrustum(-a * t, a * t, -t, t, 1, 10);
    G::glMatrixMode(G::kModelview);
    G::glLoadIdentity();
    G::glEnable(G::kLighting);
    G::glEnable(G::kLight0);
    G::glLightfv(G::kLight0, G::kPosition, light);
    G::glMaterialfv(G::kFront, G::kDiffuse, diffuse);
    G::glMaterialfv(G::kFront, G::kSpecular, specular);
    G::glMaterialf(G::kFront, G::kShininess, 32);
    G::glTranslatef(0, 0, -3.2f);
}

template <class G>
void frame() {
    const std::vector<float>& v = sphere_strips();
    G::glClear(G::kClearBits);
    const size_t per_strip = size_t(kSlices + 1) * 2;
    for (int i = 0; i < kStacks; ++i) {
        G::glBegin(G::kTriangleStrip);
        const float* p = &v[size_t(i) * per_strip * 3];
        for (size_t k = 0; k < per_strip; ++k, p += 3) {
            G::glNormal3fv(p);
            G::glVertex3fv(p);
        }
        G::glEnd();
    }
    G::glFinish();
}

template <class G>
std::vector<uint8_t> read_back() {
    std::vector<uint8_t> px(size_t(kWidth) * kHeight * 4);
    G::glReadPixels(0, 0, kWidth, kHeight, G::kRgba, G::kUnsignedByte, px.data());
    return px;
}

struct Result {
    double seconds = 0;
    int64_t frames = 0;
    std::vector<uint8_t> image;
};
Result g_candela, g_mesa;

template <class G>
void run(benchmark::State& state, Result& r) {
    setup<G>();
    frame<G>();  // warm-up
    for (auto _ : state) {
        auto t0 = std::chrono::steady_clock::now();
        frame<G>();
        r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++r.frames;
    }
    r.image = read_back<G>();
    state.counters["Mtri/s"] = benchmark::Counter(
        double(state.iterations()) * 2.0 * kStacks * kSlices / 1e6, benchmark::Counter::kIsRate);
}

void BM_Candela(benchmark::State& state) {
    candela::gl::Context ctx(kWidth, kHeight);
    ctx.make_current();
    run<CandelaGL>(state, g_candela);
}

void BM_Mesa(benchmark::State& state) {
    candela::mesa::Context ctx(kWidth, kHeight);
    run<MesaGL>(state, g_mesa);
}

BENCHMARK(BM_Candela)
    ->Name("gl/candela/smooth_sphere_1M")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Mesa)->Name("gl/mesa/smooth_sphere_1M")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    if (g_candela.frames > 0 && g_mesa.frames > 0) {
        double c = g_candela.seconds / double(g_candela.frames);
        double m = g_mesa.seconds / double(g_mesa.frames);
        std::printf("mean frame: candela %.1f ms, mesa %.1f ms; mesa/candela = %.2fx\n", c * 1e3,
                    m * 1e3, m / c);
        size_t same = 0, n = size_t(kWidth) * kHeight;
        for (size_t p = 0; p < n; ++p) {
            int d = 0;
            for (int k = 0; k < 4; ++k)
                d = std::max(d,
                             std::abs(int(g_candela.image[p * 4 + k]) - g_mesa.image[p * 4 + k]));
            same += d <= 2;
        }
        std::printf("images agree within 2/255 on %.3f %% of pixels\n", 100.0 * same / n);
    }
    return 0;
}
