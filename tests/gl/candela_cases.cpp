// The conformance cases (cases.inc) drawn by candela::gl, the same source text as Mesa's
// (mesa_cases.cpp), with the façade's names brought in by `using namespace candela::gl;`.
#include <cmath>
#include <vector>

#include "candela/gl/gl.h"
#include "gl/gl_cases.h"

namespace candela::gl_conformance {
namespace {

using namespace candela::gl;

#include "gl/cases.inc"

using CaseFn = void (*)(int, int);
#define CANDELA_X(name) case_##name,
const CaseFn kCases[] = {CANDELA_GL_CASES(CANDELA_X)};
#undef CANDELA_X
#define CANDELA_X(name) #name,
const char* const kNames[] = {CANDELA_GL_CASES(CANDELA_X)};
const char* const kErrorNames[] = {CANDELA_GL_ERROR_CASES(CANDELA_X)};
#undef CANDELA_X
using ErrorFn = std::vector<long> (*)();
#define CANDELA_X(name) errors_##name,
const ErrorFn kErrorCases[] = {CANDELA_GL_ERROR_CASES(CANDELA_X)};
#undef CANDELA_X

}  // namespace

int case_count() { return int(sizeof(kCases) / sizeof(kCases[0])); }
const char* case_name(int i) { return kNames[i]; }
int error_case_count() { return int(sizeof(kErrorCases) / sizeof(kErrorCases[0])); }
const char* error_case_name(int i) { return kErrorNames[i]; }

std::vector<uint8_t> render_candela_case(int i, int w, int h) {
    candela::gl::Context ctx(w, h);
    ctx.make_current();
    kCases[i](w, h);
    glFinish();
    std::vector<uint8_t> px(size_t(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    return px;
}

std::vector<long> run_candela_error_case(int i) {
    candela::gl::Context ctx(8, 8);
    ctx.make_current();
    return kErrorCases[i]();
}

}  // namespace candela::gl_conformance
