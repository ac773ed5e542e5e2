// Unit tests of the GL façade's state machine: errors and their "no effect" rule, the matrix
// stacks, light positions in eye space, glGet, texture completeness and glReadPixels. Pixel
// conformance with Mesa is in tests/gl/.
#include "candela/gl/gl.h"
#include "candela/raster/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using namespace candela::gl;

std::vector<uint8_t> read_rgba(int w, int h) {
    std::vector<uint8_t> px(size_t(w) * h * 4, 0);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    return px;
}

TEST(GLFacade, NoContextDoesNothing) {
    Context c(4, 4);  // not current
    glEnable(GL_LIGHTING);
    glBegin(GL_TRIANGLES);
    glVertex3f(0, 0, 0);
    glEnd();
    GLfloat m[16] = {};
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    EXPECT_EQ(glGetString(GL_RENDERER), nullptr);
    c.make_current();
    EXPECT_EQ(glIsEnabled(GL_LIGHTING), GL_FALSE);
}

TEST(GLFacade, InvalidEnumHasNoEffect) {
    Context c(4, 4);
    c.make_current();
    glEnable(0x1234);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    glShadeModel(GL_LIGHTING);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
    GLint mode = 0;
    glGetIntegerv(GL_SHADE_MODEL, &mode);
    EXPECT_EQ(mode, GLint(GL_SMOOTH));
    glLightf(GL_LIGHT0 + 8, GL_SPOT_CUTOFF, 30);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
    const GLfloat pos[4] = {1, 2, 3, 1};
    glLightf(GL_LIGHT0, GL_POSITION, 1);  // a vector parameter through the scalar call
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
    glLightfv(GL_LIGHT0, GL_POSITION, pos);
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    glMaterialf(GL_FRONT, GL_DIFFUSE, 1);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
    glMatrixMode(GL_LIGHT0);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
    glBegin(GL_POLYGON + 1);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
    glVertex3f(0, 0, 0);  // not recording: no effect, no error
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

TEST(GLFacade, InvalidValueHasNoEffect) {
    Context c(4, 4);
    c.make_current();
    glLightf(GL_LIGHT1, GL_SPOT_CUTOFF, 95);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    GLfloat v = 0;
    glGetLightfv(GL_LIGHT1, GL_SPOT_CUTOFF, &v);
    EXPECT_EQ(v, 180);
    glLightf(GL_LIGHT1, GL_SPOT_EXPONENT, 129);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    glLightf(GL_LIGHT1, GL_LINEAR_ATTENUATION, -1);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    glMaterialf(GL_FRONT, GL_SHININESS, 200);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    glGetMaterialfv(GL_FRONT, GL_SHININESS, &v);
    EXPECT_EQ(v, 0);
    glViewport(0, 0, -1, 4);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    GLint vp[4] = {};
    glGetIntegerv(GL_VIEWPORT, vp);
    EXPECT_EQ(vp[2], 4);
    glFrustum(-1, 1, -1, 1, 0, 10);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    glOrtho(-1, -1, -1, 1, 0, 10);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    GLfloat m[16];
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    EXPECT_EQ(m[0], 1);
    glClear(0x1);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    glFogf(GL_FOG_DENSITY, -1);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, -1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    glGenTextures(-1, nullptr);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
}

TEST(GLFacade, FirstErrorSticks) {
    Context c(4, 4);
    c.make_current();
    glEnable(0x1234);                         // INVALID_ENUM
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, -1);  // INVALID_VALUE, not recorded
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

TEST(GLFacade, InvalidOperationBetweenBeginAndEnd) {
    Context c(4, 4);
    c.make_current();
    glEnd();
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_OPERATION));
    glBegin(GL_TRIANGLES);
    glBegin(GL_TRIANGLES);
    glEnable(GL_LIGHTING);
    glTranslatef(1, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glColor3f(1, 0, 0);  // allowed
    glNormal3f(0, 1, 0);
    const GLfloat red[4] = {1, 0, 0, 1};
    glMaterialfv(GL_FRONT, GL_DIFFUSE, red);  // allowed
    EXPECT_EQ(glGetError(), 0u);              // not allowed either: returns 0, records the error
    glEnd();
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_OPERATION));
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    EXPECT_EQ(glIsEnabled(GL_LIGHTING), GL_FALSE);
    GLfloat m[16];
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    EXPECT_EQ(m[12], 0);
    GLfloat d[4];
    glGetMaterialfv(GL_FRONT, GL_DIFFUSE, d);
    EXPECT_EQ(d[0], 1);
    EXPECT_EQ(d[1], 0);
}

TEST(GLFacade, MatrixStacksOverflowAndUnderflow) {
    Context c(4, 4);
    c.make_current();
    glPopMatrix();
    EXPECT_EQ(glGetError(), GLenum(GL_STACK_UNDERFLOW));
    GLint max = 0;
    glGetIntegerv(GL_MAX_MODELVIEW_STACK_DEPTH, &max);
    EXPECT_EQ(max, 32);
    glTranslatef(1, 2, 3);
    for (int i = 1; i < max; ++i) glPushMatrix();
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    glScalef(2, 2, 2);
    glPushMatrix();
    EXPECT_EQ(glGetError(), GLenum(GL_STACK_OVERFLOW));
    GLint depth = 0;
    glGetIntegerv(GL_MODELVIEW_STACK_DEPTH, &depth);
    EXPECT_EQ(depth, max);
    for (int i = 1; i < max; ++i) glPopMatrix();
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    GLfloat m[16];
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    EXPECT_EQ(m[0], 1);
    EXPECT_EQ(m[13], 2);
    glMatrixMode(GL_TEXTURE);
    for (int i = 1; i < 10; ++i) glPushMatrix();
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    glPushMatrix();
    EXPECT_EQ(glGetError(), GLenum(GL_STACK_OVERFLOW));
}

TEST(GLFacade, MatricesComposeAsGL) {
    Context c(4, 4);
    c.make_current();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(1, 0, 0);
    glRotatef(90, 0, 0, 1);
    glScalef(2, 2, 2);
    GLfloat m[16];
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    // T·R·S: x maps to (1, 2, 0)
    EXPECT_NEAR(m[0], 0, 1e-6);
    EXPECT_NEAR(m[1], 2, 1e-6);
    EXPECT_NEAR(m[12], 1, 1e-6);
    glLoadIdentity();
    gluPerspective(90, 1, 1, 3);
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    EXPECT_NEAR(m[0], 1, 1e-6);
    EXPECT_NEAR(m[10], -2, 1e-6);
    EXPECT_NEAR(m[11], -1, 1e-6);
    EXPECT_NEAR(m[14], -3, 1e-6);
    glLoadIdentity();
    gluLookAt(0, 0, 5, 0, 0, 0, 0, 1, 0);
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    EXPECT_NEAR(m[14], -5, 1e-6);
}

TEST(GLFacade, LightPositionIsFrozenInEyeSpace) {
    Context c(4, 4);
    c.make_current();
    glMatrixMode(GL_MODELVIEW);
    glTranslatef(0, 0, -5);
    const GLfloat pos[4] = {1, 0, 0, 1};
    glLightfv(GL_LIGHT0, GL_POSITION, pos);
    const GLfloat dir[3] = {0, 0, -1};
    glRotatef(90, 0, 1, 0);
    glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, dir);
    glLoadIdentity();  // later model-view changes do not move it
    GLfloat p[4], d[3];
    glGetLightfv(GL_LIGHT0, GL_POSITION, p);
    glGetLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, d);
    EXPECT_FLOAT_EQ(p[0], 1);
    EXPECT_FLOAT_EQ(p[2], -5);
    EXPECT_FLOAT_EQ(p[3], 1);
    EXPECT_NEAR(d[0], -1, 1e-6);  // −z turned 90° about +y
    EXPECT_NEAR(d[2], 0, 1e-6);
}

TEST(GLFacade, ClearAndReadPixelsRoundHalfToEven) {
    Context c(3, 2);
    c.make_current();
    glClearColor(0.5f, 0.3f, 1.0f, 0.0f);  // 127.5 → 128, 76.5 → 76 (float: 76.49999)
    glClear(GL_COLOR_BUFFER_BIT);
    std::vector<uint8_t> px = read_rgba(3, 2);
    EXPECT_EQ(px[0], 128);
    EXPECT_EQ(px[1], 76);
    EXPECT_EQ(px[2], 255);
    EXPECT_EQ(px[3], 0);
    // GL_RGB rows are padded to GL_PACK_ALIGNMENT = 4: 9 bytes → 12.
    std::vector<uint8_t> rgb(24, 7);
    glReadPixels(0, 0, 3, 2, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
    EXPECT_EQ(rgb[9], 7);
    EXPECT_EQ(rgb[12], 128);
    glReadPixels(0, 0, 3, 2, GL_BGRA, GL_UNSIGNED_BYTE, rgb.data());
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
}

TEST(GLFacade, UnlitTriangleFillsPixelCentres) {
    Context c(8, 8);
    c.make_current();
    glClear(GL_COLOR_BUFFER_BIT);
    glColor3f(1, 0, 0);
    glBegin(GL_QUADS);  // the left half of NDC
    glVertex2f(-1, -1);
    glVertex2f(0, -1);
    glVertex2f(0, 1);
    glVertex2f(-1, 1);
    glEnd();
    std::vector<uint8_t> px = read_rgba(8, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            EXPECT_EQ(px[(y * 8 + x) * 4], x < 4 ? 255 : 0) << x << "," << y;
}

TEST(GLFacade, ViewportClipsToItsRectangle) {
    Context c(8, 8);
    c.make_current();
    glViewport(2, 2, 4, 4);
    glClear(GL_COLOR_BUFFER_BIT);
    glColor3f(0, 1, 0);
    glBegin(GL_TRIANGLES);  // covers far more than the view volume
    glVertex2f(-10, -10);
    glVertex2f(10, -10);
    glVertex2f(0, 10);
    glEnd();
    std::vector<uint8_t> px = read_rgba(8, 8);
    int inside = 0;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            bool in_vp = x >= 2 && x < 6 && y >= 2 && y < 6;
            inside += px[(y * 8 + x) * 4 + 1] == 255;
            EXPECT_EQ(px[(y * 8 + x) * 4 + 1], in_vp ? 255 : 0) << x << "," << y;
        }
    EXPECT_EQ(inside, 16);
}

TEST(GLFacade, IncompleteTextureDisablesTexturing) {
    Context c(4, 4);
    c.make_current();
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    const uint8_t black[4] = {0, 0, 0, 255};
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, black);
    // A 1×1 texture is complete even with a mip-map filter: one level is the whole pyramid.
    uint8_t two[16] = {};
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 2, 2, 0, GL_RGBA, GL_UNSIGNED_BYTE, two);
    glEnable(GL_TEXTURE_2D);  // default min filter GL_NEAREST_MIPMAP_LINEAR, no level 1: incomplete
    glColor3f(1, 1, 1);
    glBegin(GL_TRIANGLE_STRIP);
    glVertex2f(-1, -1);
    glVertex2f(1, -1);
    glVertex2f(-1, 1);
    glVertex2f(1, 1);
    glEnd();
    std::vector<uint8_t> px = read_rgba(4, 4);
    EXPECT_EQ(px[0], 255);                                             // untextured white
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);  // complete now: black
    glBegin(GL_TRIANGLE_STRIP);
    glVertex2f(-1, -1);
    glVertex2f(1, -1);
    glVertex2f(-1, 1);
    glVertex2f(1, 1);
    glEnd();
    px = read_rgba(4, 4);
    EXPECT_EQ(px[0], 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LIGHTING);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
}

TEST(GLFacade, NonFiniteVerticesDoNotCrash) {
    Context c(16, 16);
    c.make_current();
    glBegin(GL_TRIANGLES);
    glVertex3f(NAN, 0, 0);
    glVertex3f(1, INFINITY, 0);
    glVertex3f(0, 1, 0);
    glVertex3f(1e30f, -1e30f, 0);
    glVertex3f(-1e30f, -1e30f, 0);
    glVertex3f(0, 1e30f, 0);
    glEnd();
    glViewport(-5, -5, 30, 30);
    glBegin(GL_TRIANGLES);
    glVertex3f(NAN, 0, 0);
    glVertex3f(1e30f, -1e30f, 0);
    glVertex3f(0, 1e30f, 0);
    glEnd();
    read_rgba(16, 16);
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

}  // namespace

namespace {

// GL_COLOR_MATERIAL on GL_BACK only, with the colour set between glBegin and glEnd: the back face
// is lit with the colour as its diffuse, the front keeps its material (GL 2.1 §2.14.3). Mesa 22.3
// gets this case wrong (raster/gl/README.md), so it is checked by hand here rather than against
// Mesa.
TEST(GLFacade, ColorMaterialBackOnly) {
    Context c(20, 10);
    c.make_current();
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);  // directional from +z, diffuse 1
    const GLfloat none[4] = {0, 0, 0, 1}, green[4] = {0, 1, 0, 1}, blue[4] = {0, 0, 1, 1};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, none);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, none);
    glMaterialfv(GL_BACK, GL_DIFFUSE, green);
    glMaterialfv(GL_FRONT, GL_DIFFUSE, blue);
    glColorMaterial(GL_BACK, GL_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
    glBegin(GL_QUADS);  // front-facing, left half
    glColor3f(0.3f, 0.6f, 0.9f);
    glNormal3f(0, 0, 1);
    glVertex3f(-0.9f, -0.5f, 0), glVertex3f(-0.1f, -0.5f, 0), glVertex3f(-0.1f, 0.5f, 0),
        glVertex3f(-0.9f, 0.5f, 0);
    glNormal3f(0, 0, -1);  // back-facing (clockwise), right half: lit with −n = +z
    glVertex3f(0.1f, -0.5f, 0), glVertex3f(0.1f, 0.5f, 0), glVertex3f(0.9f, 0.5f, 0),
        glVertex3f(0.9f, -0.5f, 0);
    glEnd();
    std::vector<uint8_t> px = read_rgba(20, 10);
    const uint8_t* front = &px[(5 * 20 + 5) * 4];
    const uint8_t* back = &px[(5 * 20 + 15) * 4];
    EXPECT_EQ(front[0], 0);
    EXPECT_EQ(front[1], 0);
    EXPECT_EQ(front[2], 255);
    EXPECT_EQ(back[0], 76);  // 0.3·255 = 76.5 → 76 (0.3f is a little below 0.3)
    EXPECT_EQ(back[1], 153);
    EXPECT_EQ(back[2], 230);
    GLfloat d[4];
    glGetMaterialfv(GL_BACK, GL_DIFFUSE, d);  // the last colour stays in the back material
    EXPECT_FLOAT_EQ(d[2], 0.9f);
    glGetMaterialfv(GL_FRONT, GL_DIFFUSE, d);
    EXPECT_FLOAT_EQ(d[2], 1.0f);
}

}  // namespace

// The filters and wrap modes raster/texture.h gained for the façade (GL 2.1 §3.8.7–3.8.9).
namespace {

candela::raster::MipTexture ramp_texture() {
    // 4×1 level 0 with values 0, 1, 2, 3; a 2×1 level 1 of 10, 20 and a 1×1 level 2 of 100.
    candela::raster::MipTexture t;
    auto level = [](std::vector<float> v) {
        candela::raster::MipLevel l;
        l.width = static_cast<int>(v.size());
        l.height = 1;
        for (float x : v) l.texels.push_back(candela::Vec4f{x, x, x, 1});
        return l;
    };
    t.levels = {level({0, 1, 2, 3}), level({10, 20}), level({100})};
    return t;
}

TEST(RasterTextureFilters, NearestAndWrapModes) {
    using namespace candela::raster;
    MipTexture t = ramp_texture();
    t.mag_filter = TextureFilter::kNearest;
    EXPECT_EQ(sample_texture(t, {0.3f, 0.5f}, -1).x, 1);
    EXPECT_EQ(sample_texture(t, {1.3f, 0.5f}, -1).x, 1);  // repeat
    t.wrap_s = TextureWrap::kClampToEdge;
    EXPECT_EQ(sample_texture(t, {1.3f, 0.5f}, -1).x, 3);
    EXPECT_EQ(sample_texture(t, {-0.3f, 0.5f}, -1).x, 0);
    t.wrap_s = TextureWrap::kMirroredRepeat;
    EXPECT_EQ(sample_texture(t, {1.3f, 0.5f}, -1).x, 2);  // 1.3 mirrors to 0.7
    t.mag_filter = TextureFilter::kLinear;
    t.wrap_s = TextureWrap::kClamp;  // the border (0) blends in at the edge
    t.border = candela::Vec4f{0, 0, 0, 0};
    EXPECT_FLOAT_EQ(sample_texture(t, {1.0f, 0.5f}, -1).x, 1.5f);  // halfway texel 3 / border
    t.wrap_s = TextureWrap::kClampToEdge;
    EXPECT_FLOAT_EQ(sample_texture(t, {1.0f, 0.5f}, -1).x, 3);
}

TEST(RasterTextureFilters, MipmapSelection) {
    using namespace candela::raster;
    MipTexture t = ramp_texture();
    t.wrap_s = TextureWrap::kClampToEdge;
    t.mag_filter = TextureFilter::kLinear;
    t.min_filter = TextureFilter::kNearestMipmapNearest;
    // c = 0.5 with a linear magnification: λ = 0.4 still magnifies (bilinear on level 0).
    EXPECT_FLOAT_EQ(sample_texture(t, {0.25f, 0.5f}, 0.4f).x, 0.5f);
    EXPECT_EQ(sample_texture(t, {0.3f, 0.5f}, 1.2f).x, 10);    // d = ⌈1.7⌉ − 1 = 1
    EXPECT_EQ(sample_texture(t, {0.3f, 0.5f}, 1.6f).x, 100);   // d = 2
    EXPECT_EQ(sample_texture(t, {0.3f, 0.5f}, 9.0f).x, 100);   // clamped to the last level
    t.min_filter = TextureFilter::kNearestMipmapLinear;
    EXPECT_FLOAT_EQ(sample_texture(t, {0.3f, 0.5f}, 1.25f).x, 10 * 0.75f + 100 * 0.25f);
    t.min_filter = TextureFilter::kNearest;  // no mip-maps: level 0 at any λ
    EXPECT_EQ(sample_texture(t, {0.3f, 0.5f}, 5.0f).x, 1);
}

}  // namespace
