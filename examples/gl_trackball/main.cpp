// The lecture's virtual-trackball program — a GLUT program that turns mouse drags into rotations
// of a lit, coloured cube — ported to Candela's GL façade, with SDL2 for the window and the mouse
// in place of GLUT. The trackball is Gavin Bell's trackball.c (SGI 1988) as the GLUT examples
// carry it: the pointer lifted onto a sphere that turns into a hyperbolic sheet away from the
// centre, the rotation axis p1 × p2, quaternions added drag after drag, and build_rotmatrix's
// matrix multiplied onto the modelview. What changed from the GLUT program: the include,
// `using namespace candela::gl;`, a Context instead of glutCreateWindow, and glReadPixels into an
// SDL texture instead of glutSwapBuffers; the callbacks (init, reshape, display, mouse, motion)
// are the program's own.
//
//   gl_trackball [--frames N] [--screenshot FILE] [--turn DX] [--size WxH]
// --turn DX: before the first frame, a drag of DX pixels to the right through the centre, as the
// mouse would make it (for tests); --frames N: exit after N frames; --screenshot FILE: write the
// last frame as PNG.
#include <SDL.h>
#include <candela/gl/gl.h>  // was: #include <GL/glut.h>
#include <candela/io/image.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace candela::gl;

namespace {

// ---- trackball.c (Bell), as in the GLUT examples ----
constexpr float kTrackballSize = 0.8f;

void vcross(const float* a, const float* b, float* c) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}
float vdot(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
float vlength(const float* a) { return std::sqrt(vdot(a, a)); }

// The pointer (x, y in [−1, 1]) lifted onto the sphere of radius r, or the hyperbolic sheet
// z = r²/(2d) beyond d = r/√2, where the two meet.
float project_to_sphere(float r, float x, float y) {
    const float d = std::sqrt(x * x + y * y);
    if (d < r * 0.70710678f) return std::sqrt(r * r - d * d);
    const float t = r / 1.41421356f;
    return t * t / d;
}

// The quaternion q of the drag from (p1x, p1y) to (p2x, p2y).
void trackball(float q[4], float p1x, float p1y, float p2x, float p2y) {
    if (p1x == p2x && p1y == p2y) {
        q[0] = q[1] = q[2] = 0;
        q[3] = 1;
        return;
    }
    float p1[3] = {p1x, p1y, project_to_sphere(kTrackballSize, p1x, p1y)};
    float p2[3] = {p2x, p2y, project_to_sphere(kTrackballSize, p2x, p2y)};
    float a[3];
    vcross(p2, p1, a);
    float d[3] = {p1[0] - p2[0], p1[1] - p2[1], p1[2] - p2[2]};
    float t = vlength(d) / (2 * kTrackballSize);
    t = t > 1 ? 1 : t < -1 ? -1 : t;
    const float phi = 2 * std::asin(t);
    const float l = vlength(a);
    for (int i = 0; i < 3; ++i) q[i] = a[i] / l * std::sin(phi / 2);
    q[3] = std::cos(phi / 2);
}

// dest = q1 then q2 (Bell's add_quats), renormalized now and then against drift.
void add_quats(const float q1[4], const float q2[4], float dest[4]) {
    static int count = 0;
    float t1[3] = {q1[0] * q2[3], q1[1] * q2[3], q1[2] * q2[3]};
    float t2[3] = {q2[0] * q1[3], q2[1] * q1[3], q2[2] * q1[3]};
    float t3[3];
    vcross(q2, q1, t3);
    float tf[4] = {t1[0] + t2[0] + t3[0], t1[1] + t2[1] + t3[1], t1[2] + t2[2] + t3[2],
                   q1[3] * q2[3] - vdot(q1, q2)};
    std::memcpy(dest, tf, sizeof tf);
    if (++count > 97) {
        count = 0;
        const float n = std::sqrt(dest[0] * dest[0] + dest[1] * dest[1] + dest[2] * dest[2] +
                                  dest[3] * dest[3]);
        for (int i = 0; i < 4; ++i) dest[i] /= n;
    }
}

void build_rotmatrix(float m[16], const float q[4]) {
    m[0] = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
    m[1] = 2 * (q[0] * q[1] - q[2] * q[3]);
    m[2] = 2 * (q[2] * q[0] + q[1] * q[3]);
    m[3] = 0;
    m[4] = 2 * (q[0] * q[1] + q[2] * q[3]);
    m[5] = 1 - 2 * (q[2] * q[2] + q[0] * q[0]);
    m[6] = 2 * (q[1] * q[2] - q[0] * q[3]);
    m[7] = 0;
    m[8] = 2 * (q[2] * q[0] - q[1] * q[3]);
    m[9] = 2 * (q[1] * q[2] + q[0] * q[3]);
    m[10] = 1 - 2 * (q[1] * q[1] + q[0] * q[0]);
    m[11] = 0;
    m[12] = m[13] = m[14] = 0;
    m[15] = 1;
}

// ---- the GLUT program ----
int W = 400, H = 400;
float curquat[4] = {0, 0, 0, 1};
bool spinning = false, moving = false;
int beginx = 0, beginy = 0;

void init() {
    GLfloat light_position[] = {2.0f, 3.0f, 4.0f, 0.0f};
    GLfloat white[] = {1, 1, 1, 1};
    glClearColor(0.1f, 0.1f, 0.15f, 1);
    glEnable(GL_DEPTH_TEST);
    glShadeModel(GL_SMOOTH);
    glLightfv(GL_LIGHT0, GL_POSITION, light_position);
    glLightfv(GL_LIGHT0, GL_SPECULAR, white);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glColorMaterial(GL_FRONT, GL_AMBIENT_AND_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
    GLfloat shininess[] = {32};
    glMaterialfv(GL_FRONT, GL_SPECULAR, white);
    glMaterialfv(GL_FRONT, GL_SHININESS, shininess);
}

void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(40.0, double(w) / h, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
}

// A unit cube, one colour per face (the lecture's colour cube).
void cube() {
    static const GLfloat n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    static const GLfloat c[6][3] = {{0.9f, 0.2f, 0.2f}, {0.2f, 0.8f, 0.8f}, {0.2f, 0.9f, 0.2f},
                                    {0.8f, 0.2f, 0.8f}, {0.2f, 0.3f, 0.9f}, {0.9f, 0.9f, 0.2f}};
    glBegin(GL_QUADS);
    for (int f = 0; f < 6; ++f) {
        // Two axes spanning the face, counter-clockwise seen from outside.
        const int a = (f / 2 + 1) % 3, b = (f / 2 + 2) % 3;
        const float s = n[f][f / 2];
        glColor3fv(c[f]);
        glNormal3fv(n[f]);
        const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (int k = 0; k < 4; ++k) {
            const int kk = s > 0 ? k : 3 - k;
            GLfloat v[3];
            v[f / 2] = s;
            v[a] = corners[kk][0];
            v[b] = corners[kk][1];
            glVertex3f(0.6f * v[0], 0.6f * v[1], 0.6f * v[2]);
        }
    }
    glEnd();
}

void display() {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glLoadIdentity();
    gluLookAt(0, 0, 5, 0, 0, 0, 0, 1, 0);
    GLfloat m[16];
    build_rotmatrix(m, curquat);
    glMultMatrixf(m);
    cube();
    glFlush();
}

void mouse(bool down, int x, int y) {
    moving = down;
    spinning = false;
    beginx = x;
    beginy = y;
}

void motion(int x, int y) {
    if (!moving) return;
    float lastquat[4];
    trackball(lastquat, (2.0f * beginx - W) / W, (H - 2.0f * beginy) / H, (2.0f * x - W) / W,
              (H - 2.0f * y) / H);
    add_quats(lastquat, curquat, curquat);
    beginx = x;
    beginy = y;
}

}  // namespace

int main(int argc, char** argv) {
    long frames = 0;
    int turn = 0;
    std::string screenshot;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        if (a == "--frames" && more) frames = std::atol(argv[++i]);
        else if (a == "--screenshot" && more) screenshot = argv[++i];
        else if (a == "--turn" && more) turn = std::atoi(argv[++i]);
        else if (a == "--size" && more && std::sscanf(argv[++i], "%dx%d", &W, &H) == 2 && W > 0 && H > 0) {}
        else {
            std::fprintf(stderr, "usage: gl_trackball [--frames N] [--screenshot FILE] [--turn DX] [--size WxH]\n");
            return 2;
        }
    }
    SDL_SetHint(SDL_HINT_RENDER_DRIVER, "software");  // no OpenGL context: the façade draws
    SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");  // nor one behind the window surface
    if (SDL_Init(SDL_INIT_VIDEO) != 0) {  // was: glutInit
        std::fprintf(stderr, "gl_trackball: no display: %s\n", SDL_GetError());
        return 2;
    }
    SDL_Window* window = SDL_CreateWindow("gl_trackball", SDL_WINDOWPOS_CENTERED,
                                          SDL_WINDOWPOS_CENTERED, W, H, SDL_WINDOW_SHOWN);
    SDL_Renderer* renderer = window ? SDL_CreateRenderer(window, -1, SDL_RENDERER_SOFTWARE) : nullptr;
    SDL_Texture* texture = renderer ? SDL_CreateTexture(renderer, SDL_PIXELFORMAT_RGBA32,
                                                        SDL_TEXTUREACCESS_STREAMING, W, H)
                                    : nullptr;
    if (!texture) {
        std::fprintf(stderr, "gl_trackball: %s\n", SDL_GetError());
        SDL_Quit();
        return 1;
    }
    Context context(W, H);  // was: glutCreateWindow
    context.make_current();
    init();
    reshape(W, H);
    if (turn != 0) {  // the drag a mouse would make: press at the centre, move right, release
        mouse(true, W / 2, H / 2);
        for (int k = 1; k <= 10; ++k) motion(W / 2 + turn * k / 10, H / 2);
        mouse(false, W / 2 + turn, H / 2);
    }
    std::vector<GLubyte> rgba(size_t(W) * H * 4), flipped(rgba.size());
    int rc = 0;
    for (long f = 0; frames == 0 || f < frames; ++f) {
        SDL_Event e;  // was: glutMouseFunc, glutMotionFunc
        bool quit = false;
        while (SDL_PollEvent(&e)) {
            if (e.type == SDL_QUIT || (e.type == SDL_KEYDOWN && e.key.keysym.sym == SDLK_ESCAPE))
                quit = true;
            if (e.type == SDL_MOUSEBUTTONDOWN && e.button.button == SDL_BUTTON_LEFT)
                mouse(true, e.button.x, e.button.y);
            if (e.type == SDL_MOUSEBUTTONUP && e.button.button == SDL_BUTTON_LEFT)
                mouse(false, e.button.x, e.button.y);
            if (e.type == SDL_MOUSEMOTION) motion(e.motion.x, e.motion.y);
        }
        if (quit) break;
        display();
        // was: glutSwapBuffers — the framebuffer into the window, rows flipped (GL's run up).
        glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        for (int y = 0; y < H; ++y)
            std::memcpy(&flipped[size_t(H - 1 - y) * W * 4], &rgba[size_t(y) * W * 4], size_t(W) * 4);
        SDL_UpdateTexture(texture, nullptr, flipped.data(), W * 4);
        SDL_RenderClear(renderer);
        SDL_RenderCopy(renderer, texture, nullptr, nullptr);
        SDL_RenderPresent(renderer);
        if (frames == 0) SDL_Delay(10);
    }
    if (glGetError() != GL_NO_ERROR) rc = 1;
    if (!screenshot.empty()) {
        std::vector<uint8_t> rgb(size_t(W) * H * 3);
        for (size_t i = 0; i < size_t(W) * H; ++i)
            for (int k = 0; k < 3; ++k) rgb[i * 3 + k] = flipped[i * 4 + k];
        try {
            candela::io::write_png(screenshot, W, H, rgb);
        } catch (const std::exception& ex) {
            std::fprintf(stderr, "gl_trackball: %s\n", ex.what());
            rc = 1;
        }
    }
    SDL_DestroyTexture(texture);
    SDL_DestroyRenderer(renderer);
    SDL_DestroyWindow(window);
    SDL_Quit();
    return rc;
}
