// The public include of Candela's OpenGL fixed-function façade: write #include <candela/gl/gl.h>
// and `using namespace candela::gl;` where a program had #include <GL/gl.h>. The façade lives in
// raster/gl/ (it is a front end of the rasterizer); see raster/gl/gl.h for what it covers.
#pragma once

#include "candela/raster/gl/gl.h"
