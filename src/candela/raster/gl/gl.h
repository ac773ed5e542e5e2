// The OpenGL 1.x fixed-function façade: glLight/glMaterial/glBegin programs drawn by Candela's
// software rasterizer (raster/rasterizer.h) with the one GL lighting equation (shading/lighting.h).
// Names, enum values and semantics are OpenGL 2.1's (compatibility profile), so a textbook program
// compiles by including <candela/gl/gl.h> instead of <GL/gl.h> and adding
// `using namespace candela::gl;`. GLU's gluPerspective and gluLookAt are here too.
//
// What it follows, as Mesa does (raster/gl/README.md; conformance tests in tests/gl/):
// - per-vertex lighting in eye space with the light positions and spot directions transformed by
//   the model-view current at glLightfv time; colours clamped per vertex; GL_NORMALIZE and
//   GL_RESCALE_NORMAL; two-sided lighting; GL_COLOR_MATERIAL per vertex;
// - GL_LAST_VERTEX_CONVENTION flat shading (GL_POLYGON: the first vertex), quads split as llvmpipe
//   splits them; fog per fragment from |z_eye| at each vertex; GL_MODULATE/GL_REPLACE texturing
//   with GL's filters, wrap modes and texture completeness; the GL_LESS depth test;
// - errors: an invalid enum or value records GL_INVALID_ENUM/VALUE and the call has no effect,
//   calls not allowed between glBegin and glEnd record GL_INVALID_OPERATION, matrix stacks record
//   GL_STACK_OVERFLOW/UNDERFLOW; the first error sticks until glGetError reads it. Without a
//   current context every call does nothing.
// Not here: points and lines (glBegin accepts them and draws nothing), display lists, vertex
// arrays, blending, stencil, glDepthFunc other than GL_LESS, texture environments other than
// GL_MODULATE and GL_REPLACE, GL_SEPARATE_SPECULAR_COLOR (accepted, drawn as GL_SINGLE_COLOR).
//
// Framebuffer values are what GL writes: the lit colours, unencoded, read back by glReadPixels
// as c·255 rounded to nearest (half to even). Row 0 is the bottom row, as in GL.
#pragma once

#include <cstdint>
#include <memory>

#include "candela/raster/framebuffer.h"

namespace candela::gl {

using GLenum = unsigned int;
using GLboolean = unsigned char;
using GLbitfield = unsigned int;
using GLvoid = void;
using GLbyte = signed char;
using GLshort = short;
using GLint = int;
using GLubyte = unsigned char;
using GLushort = unsigned short;
using GLuint = unsigned int;
using GLsizei = int;
using GLfloat = float;
using GLclampf = float;
using GLdouble = double;
using GLclampd = double;

constexpr GLboolean GL_FALSE = 0;
constexpr GLboolean GL_TRUE = 1;
constexpr GLbitfield GL_DEPTH_BUFFER_BIT = 0x00000100;
constexpr GLbitfield GL_ACCUM_BUFFER_BIT = 0x00000200;
constexpr GLbitfield GL_STENCIL_BUFFER_BIT = 0x00000400;
constexpr GLbitfield GL_COLOR_BUFFER_BIT = 0x00004000;
constexpr GLenum GL_NO_ERROR = 0;
constexpr GLenum GL_INVALID_ENUM = 0x0500;
constexpr GLenum GL_INVALID_VALUE = 0x0501;
constexpr GLenum GL_INVALID_OPERATION = 0x0502;
constexpr GLenum GL_STACK_OVERFLOW = 0x0503;
constexpr GLenum GL_STACK_UNDERFLOW = 0x0504;
constexpr GLenum GL_OUT_OF_MEMORY = 0x0505;
constexpr GLenum GL_POINTS = 0x0000;
constexpr GLenum GL_LINES = 0x0001;
constexpr GLenum GL_LINE_LOOP = 0x0002;
constexpr GLenum GL_LINE_STRIP = 0x0003;
constexpr GLenum GL_TRIANGLES = 0x0004;
constexpr GLenum GL_TRIANGLE_STRIP = 0x0005;
constexpr GLenum GL_TRIANGLE_FAN = 0x0006;
constexpr GLenum GL_QUADS = 0x0007;
constexpr GLenum GL_QUAD_STRIP = 0x0008;
constexpr GLenum GL_POLYGON = 0x0009;
constexpr GLenum GL_LIGHTING = 0x0B50;
constexpr GLenum GL_LIGHT0 = 0x4000;
constexpr GLenum GL_NORMALIZE = 0x0BA1;
constexpr GLenum GL_RESCALE_NORMAL = 0x803A;
constexpr GLenum GL_COLOR_MATERIAL = 0x0B57;
constexpr GLenum GL_DEPTH_TEST = 0x0B71;
constexpr GLenum GL_CULL_FACE = 0x0B44;
constexpr GLenum GL_FOG = 0x0B60;
constexpr GLenum GL_TEXTURE_2D = 0x0DE1;
constexpr GLenum GL_AMBIENT = 0x1200;
constexpr GLenum GL_DIFFUSE = 0x1201;
constexpr GLenum GL_SPECULAR = 0x1202;
constexpr GLenum GL_POSITION = 0x1203;
constexpr GLenum GL_SPOT_DIRECTION = 0x1204;
constexpr GLenum GL_SPOT_EXPONENT = 0x1205;
constexpr GLenum GL_SPOT_CUTOFF = 0x1206;
constexpr GLenum GL_CONSTANT_ATTENUATION = 0x1207;
constexpr GLenum GL_LINEAR_ATTENUATION = 0x1208;
constexpr GLenum GL_QUADRATIC_ATTENUATION = 0x1209;
constexpr GLenum GL_EMISSION = 0x1600;
constexpr GLenum GL_SHININESS = 0x1601;
constexpr GLenum GL_AMBIENT_AND_DIFFUSE = 0x1602;
constexpr GLenum GL_COLOR_INDEXES = 0x1603;
constexpr GLenum GL_FRONT = 0x0404;
constexpr GLenum GL_BACK = 0x0405;
constexpr GLenum GL_FRONT_AND_BACK = 0x0408;
constexpr GLenum GL_LIGHT_MODEL_AMBIENT = 0x0B53;
constexpr GLenum GL_LIGHT_MODEL_LOCAL_VIEWER = 0x0B51;
constexpr GLenum GL_LIGHT_MODEL_TWO_SIDE = 0x0B52;
constexpr GLenum GL_LIGHT_MODEL_COLOR_CONTROL = 0x81F8;
constexpr GLenum GL_SINGLE_COLOR = 0x81F9;
constexpr GLenum GL_SEPARATE_SPECULAR_COLOR = 0x81FA;
constexpr GLenum GL_FLAT = 0x1D00;
constexpr GLenum GL_SMOOTH = 0x1D01;
constexpr GLenum GL_CW = 0x0900;
constexpr GLenum GL_CCW = 0x0901;
constexpr GLenum GL_MODELVIEW = 0x1700;
constexpr GLenum GL_PROJECTION = 0x1701;
constexpr GLenum GL_TEXTURE = 0x1702;
constexpr GLenum GL_MODELVIEW_MATRIX = 0x0BA6;
constexpr GLenum GL_PROJECTION_MATRIX = 0x0BA7;
constexpr GLenum GL_TEXTURE_MATRIX = 0x0BA8;
constexpr GLenum GL_MODELVIEW_STACK_DEPTH = 0x0BA3;
constexpr GLenum GL_PROJECTION_STACK_DEPTH = 0x0BA4;
constexpr GLenum GL_TEXTURE_STACK_DEPTH = 0x0BA5;
constexpr GLenum GL_MAX_MODELVIEW_STACK_DEPTH = 0x0D36;
constexpr GLenum GL_MAX_PROJECTION_STACK_DEPTH = 0x0D38;
constexpr GLenum GL_MAX_TEXTURE_STACK_DEPTH = 0x0D39;
constexpr GLenum GL_MATRIX_MODE = 0x0BA0;
constexpr GLenum GL_VIEWPORT = 0x0BA2;
constexpr GLenum GL_MAX_LIGHTS = 0x0D31;
constexpr GLenum GL_CURRENT_COLOR = 0x0B00;
constexpr GLenum GL_CURRENT_NORMAL = 0x0B02;
constexpr GLenum GL_CURRENT_TEXTURE_COORDS = 0x0B03;
constexpr GLenum GL_COLOR_CLEAR_VALUE = 0x0C22;
constexpr GLenum GL_DEPTH_CLEAR_VALUE = 0x0B73;
constexpr GLenum GL_FOG_MODE = 0x0B65;
constexpr GLenum GL_FOG_DENSITY = 0x0B62;
constexpr GLenum GL_FOG_START = 0x0B63;
constexpr GLenum GL_FOG_END = 0x0B64;
constexpr GLenum GL_FOG_COLOR = 0x0B66;
constexpr GLenum GL_FOG_INDEX = 0x0B61;
constexpr GLenum GL_FOG_HINT = 0x0C54;
constexpr GLenum GL_FOG_COORD_SRC = 0x8450;
constexpr GLenum GL_FOG_COORDINATE_SOURCE = 0x8450;
constexpr GLenum GL_FRAGMENT_DEPTH = 0x8452;
constexpr GLenum GL_LINEAR = 0x2601;
constexpr GLenum GL_EXP = 0x0800;
constexpr GLenum GL_EXP2 = 0x0801;
constexpr GLenum GL_NEAREST = 0x2600;
constexpr GLenum GL_NEAREST_MIPMAP_NEAREST = 0x2700;
constexpr GLenum GL_LINEAR_MIPMAP_NEAREST = 0x2701;
constexpr GLenum GL_NEAREST_MIPMAP_LINEAR = 0x2702;
constexpr GLenum GL_LINEAR_MIPMAP_LINEAR = 0x2703;
constexpr GLenum GL_TEXTURE_MAG_FILTER = 0x2800;
constexpr GLenum GL_TEXTURE_MIN_FILTER = 0x2801;
constexpr GLenum GL_TEXTURE_WRAP_S = 0x2802;
constexpr GLenum GL_TEXTURE_WRAP_T = 0x2803;
constexpr GLenum GL_REPEAT = 0x2901;
constexpr GLenum GL_CLAMP = 0x2900;
constexpr GLenum GL_CLAMP_TO_EDGE = 0x812F;
constexpr GLenum GL_MIRRORED_REPEAT = 0x8370;
constexpr GLenum GL_TEXTURE_BINDING_2D = 0x8069;
constexpr GLenum GL_RGB = 0x1907;
constexpr GLenum GL_RGBA = 0x1908;
constexpr GLenum GL_LUMINANCE = 0x1909;
constexpr GLenum GL_LUMINANCE_ALPHA = 0x190A;
constexpr GLenum GL_ALPHA = 0x1906;
constexpr GLenum GL_RGB8 = 0x8051;
constexpr GLenum GL_RGBA8 = 0x8058;
constexpr GLenum GL_UNSIGNED_BYTE = 0x1401;
constexpr GLenum GL_FLOAT = 0x1406;
constexpr GLenum GL_PACK_ALIGNMENT = 0x0D05;
constexpr GLenum GL_UNPACK_ALIGNMENT = 0x0CF5;
constexpr GLenum GL_TEXTURE_ENV = 0x2300;
constexpr GLenum GL_TEXTURE_ENV_MODE = 0x2200;
constexpr GLenum GL_MODULATE = 0x2100;
constexpr GLenum GL_REPLACE = 0x1E01;
constexpr GLenum GL_DECAL = 0x2101;
constexpr GLenum GL_MAX_TEXTURE_SIZE = 0x0D33;
constexpr GLenum GL_SHADE_MODEL = 0x0B54;
constexpr GLenum GL_FRONT_FACE = 0x0B46;
constexpr GLenum GL_CULL_FACE_MODE = 0x0B45;
constexpr GLenum GL_DEPTH_WRITEMASK = 0x0B72;
constexpr GLenum GL_COLOR_MATERIAL_FACE = 0x0B55;
constexpr GLenum GL_COLOR_MATERIAL_PARAMETER = 0x0B56;
constexpr GLenum GL_BGRA = 0x80E1;
constexpr GLenum GL_DONT_CARE = 0x1100;
constexpr GLenum GL_FASTEST = 0x1101;
constexpr GLenum GL_NICEST = 0x1102;
constexpr GLenum GL_PERSPECTIVE_CORRECTION_HINT = 0x0C50;
constexpr GLenum GL_DITHER = 0x0BD0;
constexpr GLenum GL_LIGHT1 = 0x4001;
constexpr GLenum GL_LIGHT2 = 0x4002;
constexpr GLenum GL_LIGHT3 = 0x4003;
constexpr GLenum GL_LIGHT4 = 0x4004;
constexpr GLenum GL_LIGHT5 = 0x4005;
constexpr GLenum GL_LIGHT6 = 0x4006;
constexpr GLenum GL_LIGHT7 = 0x4007;
constexpr GLenum GL_VENDOR = 0x1F00;
constexpr GLenum GL_RENDERER = 0x1F01;
constexpr GLenum GL_VERSION = 0x1F02;
constexpr GLenum GL_TEXTURE_BORDER_COLOR = 0x1004;

// Owns the framebuffer (RGBA colour and depth, width×height, one sample per pixel) that the gl*
// calls draw into once it is current, and all GL state. One context is current per thread; a new
// context is not current until make_current(). Destroying the current context leaves none current.
class Context {
public:
    Context(int width, int height);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    void make_current();
    bool is_current() const;
    int width() const;
    int height() const;
    // The framebuffer after every pending primitive is drawn (glFinish).
    const raster::Framebuffer& framebuffer();

    struct State;  // raster/gl/state.h

private:
    std::unique_ptr<State> state_;
};

// ---- enable, errors, hints ---------------------------------------------------------------------
void glEnable(GLenum cap);
void glDisable(GLenum cap);
GLboolean glIsEnabled(GLenum cap);
GLenum glGetError();
void glHint(GLenum target, GLenum mode);
void glFinish();
void glFlush();
const GLubyte* glGetString(GLenum name);

// ---- lighting -----------------------------------------------------------------------------------
void glLightf(GLenum light, GLenum pname, GLfloat param);
void glLightfv(GLenum light, GLenum pname, const GLfloat* params);
void glLighti(GLenum light, GLenum pname, GLint param);
void glLightiv(GLenum light, GLenum pname, const GLint* params);
void glGetLightfv(GLenum light, GLenum pname, GLfloat* params);
void glMaterialf(GLenum face, GLenum pname, GLfloat param);
void glMaterialfv(GLenum face, GLenum pname, const GLfloat* params);
void glMateriali(GLenum face, GLenum pname, GLint param);
void glMaterialiv(GLenum face, GLenum pname, const GLint* params);
void glGetMaterialfv(GLenum face, GLenum pname, GLfloat* params);
void glLightModelf(GLenum pname, GLfloat param);
void glLightModelfv(GLenum pname, const GLfloat* params);
void glLightModeli(GLenum pname, GLint param);
void glLightModeliv(GLenum pname, const GLint* params);
void glColorMaterial(GLenum face, GLenum mode);
void glShadeModel(GLenum mode);

// ---- rasterization state ------------------------------------------------------------------------
void glFrontFace(GLenum mode);
void glCullFace(GLenum mode);
void glDepthMask(GLboolean flag);
void glViewport(GLint x, GLint y, GLsizei width, GLsizei height);
void glClearColor(GLclampf r, GLclampf g, GLclampf b, GLclampf a);
void glClearDepth(GLclampd depth);
void glClear(GLbitfield mask);
void glFogf(GLenum pname, GLfloat param);
void glFogfv(GLenum pname, const GLfloat* params);
void glFogi(GLenum pname, GLint param);
void glFogiv(GLenum pname, const GLint* params);

// ---- immediate mode -----------------------------------------------------------------------------
void glBegin(GLenum mode);
void glEnd();
void glColor3f(GLfloat r, GLfloat g, GLfloat b);
void glColor4f(GLfloat r, GLfloat g, GLfloat b, GLfloat a);
void glColor3fv(const GLfloat* v);
void glColor4fv(const GLfloat* v);
void glColor3ub(GLubyte r, GLubyte g, GLubyte b);
void glColor4ub(GLubyte r, GLubyte g, GLubyte b, GLubyte a);
void glNormal3f(GLfloat x, GLfloat y, GLfloat z);
void glNormal3fv(const GLfloat* v);
void glTexCoord2f(GLfloat s, GLfloat t);
void glTexCoord2fv(const GLfloat* v);
void glVertex2f(GLfloat x, GLfloat y);
void glVertex3f(GLfloat x, GLfloat y, GLfloat z);
void glVertex3fv(const GLfloat* v);
void glVertex4f(GLfloat x, GLfloat y, GLfloat z, GLfloat w);

// ---- matrices -----------------------------------------------------------------------------------
void glMatrixMode(GLenum mode);
void glLoadIdentity();
void glPushMatrix();
void glPopMatrix();
void glTranslatef(GLfloat x, GLfloat y, GLfloat z);
void glRotatef(GLfloat angle_deg, GLfloat x, GLfloat y, GLfloat z);
void glScalef(GLfloat x, GLfloat y, GLfloat z);
void glMultMatrixf(const GLfloat* m);  // column-major
void glLoadMatrixf(const GLfloat* m);
void glFrustum(GLdouble left, GLdouble right, GLdouble bottom, GLdouble top, GLdouble z_near,
               GLdouble z_far);
void glOrtho(GLdouble left, GLdouble right, GLdouble bottom, GLdouble top, GLdouble z_near,
             GLdouble z_far);
void gluPerspective(GLdouble fovy_deg, GLdouble aspect, GLdouble z_near, GLdouble z_far);
void gluLookAt(GLdouble eye_x, GLdouble eye_y, GLdouble eye_z, GLdouble center_x, GLdouble center_y,
               GLdouble center_z, GLdouble up_x, GLdouble up_y, GLdouble up_z);

// ---- queries ------------------------------------------------------------------------------------
void glGetFloatv(GLenum pname, GLfloat* params);
void glGetIntegerv(GLenum pname, GLint* params);
void glGetBooleanv(GLenum pname, GLboolean* params);

// ---- textures -----------------------------------------------------------------------------------
void glGenTextures(GLsizei n, GLuint* textures);
void glDeleteTextures(GLsizei n, const GLuint* textures);
void glBindTexture(GLenum target, GLuint texture);
GLboolean glIsTexture(GLuint texture);
void glTexImage2D(GLenum target, GLint level, GLint internal_format, GLsizei width, GLsizei height,
                  GLint border, GLenum format, GLenum type, const GLvoid* pixels);
void glTexParameteri(GLenum target, GLenum pname, GLint param);
void glTexParameterf(GLenum target, GLenum pname, GLfloat param);
void glTexParameterfv(GLenum target, GLenum pname, const GLfloat* params);
void glTexEnvi(GLenum target, GLenum pname, GLint param);
void glTexEnvf(GLenum target, GLenum pname, GLfloat param);

// ---- pixels -------------------------------------------------------------------------------------
void glPixelStorei(GLenum pname, GLint param);
// Rows from y upwards (GL order), GL_RGBA or GL_RGB as GL_UNSIGNED_BYTE (c·255, round half to
// even) or GL_FLOAT, each row padded to GL_PACK_ALIGNMENT. Pixels outside the framebuffer are left
// as they are in `pixels`.
void glReadPixels(GLint x, GLint y, GLsizei width, GLsizei height, GLenum format, GLenum type,
                  GLvoid* pixels);

}  // namespace candela::gl
