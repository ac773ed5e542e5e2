// The GL conformance cases (tests/gl/cases.inc), rendered by Mesa (OSMesa) and by candela::gl.
// This header is neutral: it includes neither <GL/gl.h> nor candela/gl/gl.h, whose names clash
// (GL's are macros), so each renderer lives in its own translation unit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace candela::gl_conformance {

int case_count();
const char* case_name(int i);
// glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE) after case i, rows bottom to top.
std::vector<uint8_t> render_mesa_case(int i, int w, int h);
std::vector<uint8_t> render_candela_case(int i, int w, int h);

// Error cases: the glGetError results (and some glGet values) after each step of a sequence.
int error_case_count();
const char* error_case_name(int i);
std::vector<long> run_mesa_error_case(int i);
std::vector<long> run_candela_error_case(int i);

// GL_RENDERER of the OSMesa context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
std::string mesa_renderer();

}  // namespace candela::gl_conformance
