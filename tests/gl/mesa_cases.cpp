// The conformance cases (cases.inc) drawn by Mesa through OSMesa: real <GL/gl.h>, so this file
// must not see candela/gl/gl.h. gluPerspective and gluLookAt are SGI GLU's own code (libGLU would
// call libGL's dispatch, not OSMesa's), written here with the GL calls they make.
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cmath>
#include <vector>

#include "gl/gl_cases.h"
#include "mesa/osmesa_render.h"

namespace candela::gl_conformance {
namespace {

void gluPerspective(GLdouble fovy, GLdouble aspect, GLdouble z_near, GLdouble z_far) {
    double half = fovy / 2 * 3.14159265358979323846 / 180;
    double dz = z_far - z_near, sine = std::sin(half);
    if (dz == 0 || sine == 0 || aspect == 0) return;
    double cot = std::cos(half) / sine;
    GLdouble m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    m[0][0] = cot / aspect;
    m[1][1] = cot;
    m[2][2] = -(z_far + z_near) / dz;
    m[2][3] = -1;
    m[3][2] = -2 * z_near * z_far / dz;
    m[3][3] = 0;
    glMultMatrixd(&m[0][0]);
}

void normalize3(float v[3]) {
    float r = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (r == 0) return;
    v[0] /= r, v[1] /= r, v[2] /= r;
}

void cross3(const float a[3], const float b[3], float r[3]) {
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

void gluLookAt(GLdouble ex, GLdouble ey, GLdouble ez, GLdouble cx, GLdouble cy, GLdouble cz,
               GLdouble ux, GLdouble uy, GLdouble uz) {
    float forward[3] = {float(cx - ex), float(cy - ey), float(cz - ez)};
    float up[3] = {float(ux), float(uy), float(uz)}, side[3];
    normalize3(forward);
    cross3(forward, up, side);
    normalize3(side);
    cross3(side, forward, up);
    GLfloat m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    m[0][0] = side[0], m[1][0] = side[1], m[2][0] = side[2];
    m[0][1] = up[0], m[1][1] = up[1], m[2][1] = up[2];
    m[0][2] = -forward[0], m[1][2] = -forward[1], m[2][2] = -forward[2];
    glMultMatrixf(&m[0][0]);
    glTranslated(-ex, -ey, -ez);
}

#include "gl/cases.inc"

using CaseFn = void (*)(int, int);
#define CANDELA_X(name) case_##name,
const CaseFn kCases[] = {CANDELA_GL_CASES(CANDELA_X)};
#undef CANDELA_X
using ErrorFn = std::vector<long> (*)();
#define CANDELA_X(name) errors_##name,
const ErrorFn kErrorCases[] = {CANDELA_GL_ERROR_CASES(CANDELA_X)};
#undef CANDELA_X

}  // namespace

std::vector<uint8_t> render_mesa_case(int i, int w, int h) {
    mesa::Context ctx(w, h);
    kCases[i](w, h);
    glFinish();
    std::vector<uint8_t> px(size_t(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    return px;
}

std::vector<long> run_mesa_error_case(int i) {
    mesa::Context ctx(8, 8);
    std::vector<long> e = kErrorCases[i]();
    glFinish();  // OSMesa 22.3 crashes destroying a context with unflushed glBegin/glEnd vertices
    return e;
}

std::string mesa_renderer() {
    mesa::Context ctx(8, 8);
    return ctx.renderer() + " | " + ctx.version();
}

}  // namespace candela::gl_conformance
