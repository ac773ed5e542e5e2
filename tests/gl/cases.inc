// The GL conformance cases, written once with unqualified gl*/GL_* names and included by two
// translation units: mesa_cases.cpp (<GL/gl.h>, OSMesa) and candela_cases.cpp (candela/gl/gl.h
// with `using namespace candela::gl;`). Each case is a plain GL 1.x program drawing one frame of
// w×h; the list at the end (CANDELA_GL_CASES) names them. Error cases return the glGetError
// results of a call sequence (and values read back with glGet, to show the call had no effect).
//
// Needs, from the including file: the gl* functions and GL_* names, gluPerspective, gluLookAt,
// <cmath> and <vector>.

// ---- helpers ------------------------------------------------------------------------------------

static void lightv(GLenum light, GLenum pname, float a, float b, float c, float d) {
    const GLfloat v[4] = {a, b, c, d};
    glLightfv(light, pname, v);
}

static void matv(GLenum face, GLenum pname, float a, float b, float c, float d) {
    const GLfloat v[4] = {a, b, c, d};
    glMaterialfv(face, pname, v);
}

static void material(GLenum face, float dr, float dg, float db, float spec, float shininess) {
    matv(face, GL_AMBIENT, 0.2f, 0.2f, 0.2f, 1);
    matv(face, GL_DIFFUSE, dr, dg, db, 1);
    matv(face, GL_SPECULAR, spec, spec, spec, 1);
    glMaterialf(face, GL_SHININESS, shininess);
}

// Clear, depth test on, a perspective camera at `eye` looking at the origin.
static void begin_frame(int w, int h, float ex = 0, float ey = 0.5f, float ez = 4.5f) {
    glDisable(GL_DITHER);
    glViewport(0, 0, w, h);
    glClearColor(0.1f, 0.12f, 0.15f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(40, double(w) / double(h), 1, 30);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(ex, ey, ez, 0, 0, 0, 0, 1, 0);
}

// A sphere as triangle strips, latitude from lat0 to lat1 (degrees), with normals, texcoords and,
// when `colors`, a colour per vertex from its position.
static void sphere(float r, int slices, int stacks, bool colors = false, float lat0 = -90,
                   float lat1 = 90) {
    const float d2r = 3.14159265f / 180;
    for (int i = 0; i < stacks; ++i) {
        float a0 = (lat0 + (lat1 - lat0) * float(i) / float(stacks)) * d2r;
        float a1 = (lat0 + (lat1 - lat0) * float(i + 1) / float(stacks)) * d2r;
        glBegin(GL_TRIANGLE_STRIP);
        for (int j = 0; j <= slices; ++j) {
            float lon = 2 * 3.14159265f * float(j) / float(slices);
            for (int k = 0; k < 2; ++k) {
                float a = k == 0 ? a1 : a0;
                float x = std::cos(a) * std::sin(lon), y = std::sin(a),
                      z = std::cos(a) * std::cos(lon);
                if (colors) glColor3f(0.5f + 0.5f * x, 0.5f + 0.5f * y, 0.5f + 0.5f * z);
                glNormal3f(x, y, z);
                glTexCoord2f(float(j) / float(slices), float(i + 1 - k) / float(stacks));
                glVertex3f(r * x, r * y, r * z);
            }
        }
        glEnd();
    }
}

// A square [−s, s]² in the plane z = 0, normal +z, as n×n GL_QUADS, texcoords [0, t]².
static void grid(float s, int n, float t = 1) {
    glNormal3f(0, 0, 1);
    glBegin(GL_QUADS);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            float x0 = -s + 2 * s * float(j) / float(n), x1 = -s + 2 * s * float(j + 1) / float(n);
            float y0 = -s + 2 * s * float(i) / float(n), y1 = -s + 2 * s * float(i + 1) / float(n);
            float u0 = t * float(j) / float(n), u1 = t * float(j + 1) / float(n);
            float v0 = t * float(i) / float(n), v1 = t * float(i + 1) / float(n);
            glTexCoord2f(u0, v0);
            glVertex3f(x0, y0, 0);
            glTexCoord2f(u1, v0);
            glVertex3f(x1, y0, 0);
            glTexCoord2f(u1, v1);
            glVertex3f(x1, y1, 0);
            glTexCoord2f(u0, v1);
            glVertex3f(x0, y1, 0);
        }
    }
    glEnd();
}

static void one_light(float x, float y, float z, float w) {
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    lightv(GL_LIGHT0, GL_POSITION, x, y, z, w);
}

// An RGB checkerboard of n×n texels, cells of `cell` texels, colours a and b (bytes).
static std::vector<GLubyte> checker(int n, int cell, const GLubyte a[3], const GLubyte b[3]) {
    std::vector<GLubyte> px(size_t(n) * n * 3);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const GLubyte* c = ((x / cell + y / cell) & 1) ? a : b;
            for (int k = 0; k < 3; ++k) px[(size_t(y) * n + x) * 3 + k] = c[k];
        }
    return px;
}

// ---- light types, attenuation, spot -------------------------------------------------------------

static void case_directional(int w, int h) {
    begin_frame(w, h);
    one_light(-1, 0.8f, 1, 0);
    lightv(GL_LIGHT0, GL_DIFFUSE, 0.9f, 0.85f, 0.8f, 1);
    material(GL_FRONT, 0.7f, 0.5f, 0.3f, 0.5f, 32);
    sphere(1.2f, 48, 32);
}

static void case_point(int w, int h) {
    begin_frame(w, h);
    one_light(2, 2, 3, 1);
    material(GL_FRONT, 0.3f, 0.6f, 0.8f, 0.6f, 20);
    sphere(1.2f, 48, 32);
}

static void case_attenuation(int w, int h) {
    begin_frame(w, h);
    one_light(1.2f, 1, 1.8f, 1);
    glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, 0.3f);
    glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, 0.2f);
    glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, 0.15f);
    lightv(GL_LIGHT0, GL_AMBIENT, 0.2f, 0.2f, 0.2f, 1);
    material(GL_FRONT, 0.8f, 0.8f, 0.7f, 0.4f, 16);
    sphere(0.8f, 40, 24);
    glPushMatrix();
    glTranslatef(0, 0, -1.5f);
    grid(3, 48);
    glPopMatrix();
}

static void spot_plane(int w, int h, float cutoff, float exponent) {
    begin_frame(w, h, 0, 0, 5);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    lightv(GL_LIGHT0, GL_POSITION, 0.3f, 0.2f, 3, 1);
    const GLfloat dir[3] = {-0.15f, -0.1f, -1};
    glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, dir);
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, cutoff);
    glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, exponent);
    material(GL_FRONT, 0.9f, 0.8f, 0.6f, 0.3f, 10);
    grid(2.2f, 96);
}

static void case_spot_cutoff(int w, int h) { spot_plane(w, h, 25, 0); }
static void case_spot_exponent(int w, int h) { spot_plane(w, h, 60, 20); }

static void case_eight_lights(int w, int h) {
    begin_frame(w, h);
    glEnable(GL_LIGHTING);
    const float colors[8][3] = {{0.5f, 0.1f, 0.1f}, {0.1f, 0.5f, 0.1f}, {0.1f, 0.1f, 0.5f},
                                {0.4f, 0.4f, 0.1f}, {0.1f, 0.4f, 0.4f}, {0.4f, 0.1f, 0.4f},
                                {0.3f, 0.3f, 0.3f}, {0.2f, 0.3f, 0.4f}};
    for (int i = 0; i < 8; ++i) {
        GLenum l = GL_LIGHT0 + i;
        glEnable(l);
        float a = float(i) * 0.785f;
        lightv(l, GL_POSITION, 2.5f * std::cos(a), 1.5f * std::sin(2 * a), 2.5f * std::sin(a) + 1,
               i % 3 == 0 ? 0.0f : 1.0f);
        lightv(l, GL_DIFFUSE, colors[i][0], colors[i][1], colors[i][2], 1);
        lightv(l, GL_SPECULAR, colors[i][0], colors[i][1], colors[i][2], 1);
        if (i % 3 == 2) glLightf(l, GL_LINEAR_ATTENUATION, 0.2f);
        if (i == 7) {
            const GLfloat dir[3] = {-std::cos(a), 0, -std::sin(a) - 0.4f};
            glLightfv(l, GL_SPOT_DIRECTION, dir);
            glLightf(l, GL_SPOT_CUTOFF, 40);
            glLightf(l, GL_SPOT_EXPONENT, 4);
        }
    }
    material(GL_FRONT, 0.9f, 0.9f, 0.9f, 0.7f, 40);
    glPushMatrix();
    glTranslatef(-0.7f, 0, 0);
    sphere(0.8f, 40, 24);
    glTranslatef(1.4f, 0, -0.3f);
    sphere(0.7f, 40, 24);
    glPopMatrix();
}

// ---- light model, emission ----------------------------------------------------------------------

static void case_global_ambient(int w, int h) {
    begin_frame(w, h);
    glEnable(GL_LIGHTING);
    const GLfloat ga[4] = {0.5f, 0.3f, 0.2f, 1};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ga);
    glEnable(GL_LIGHT1);
    lightv(GL_LIGHT1, GL_POSITION, 0, 0, 2, 1);
    lightv(GL_LIGHT1, GL_AMBIENT, 0.3f, 0.3f, 0.6f, 1);
    lightv(GL_LIGHT1, GL_DIFFUSE, 0.4f, 0.4f, 0.4f, 1);
    glLightf(GL_LIGHT1, GL_LINEAR_ATTENUATION, 0.4f);  // attenuates the ambient term too
    matv(GL_FRONT, GL_AMBIENT, 0.8f, 0.9f, 0.5f, 1);
    matv(GL_FRONT, GL_DIFFUSE, 0.5f, 0.5f, 0.5f, 1);
    sphere(1.2f, 40, 24);
}

static void case_local_viewer(int w, int h) {
    begin_frame(w, h, 0, 0, 3);
    one_light(-1, 1, 2, 1);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
    material(GL_FRONT, 0.3f, 0.3f, 0.5f, 0.9f, 60);
    glPushMatrix();
    glTranslatef(0, 0, -1);
    grid(2.5f, 64);
    glPopMatrix();
    sphere(0.6f, 40, 24);
}

static void case_two_sided(int w, int h) {
    begin_frame(w, h, 0, 2.6f, 3);
    one_light(1, 3, 2, 1);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    material(GL_FRONT, 0.2f, 0.4f, 0.9f, 0.5f, 30);
    material(GL_BACK, 0.9f, 0.5f, 0.1f, 0.2f, 10);
    glRotatef(20, 1, 0, 0);
    sphere(1.2f, 48, 24, false, -90, 35);  // an open cup: its inside shows its back faces
}

static void case_emission(int w, int h) {
    begin_frame(w, h);
    one_light(2, 1, 2, 0);
    material(GL_FRONT, 0.4f, 0.4f, 0.4f, 0.3f, 12);
    matv(GL_FRONT, GL_EMISSION, 0.3f, 0.1f, 0.0f, 1);
    sphere(1.2f, 40, 24);
}

// ---- colour material ----------------------------------------------------------------------------

static void color_material_case(int w, int h, GLenum face, GLenum mode, float spec) {
    begin_frame(w, h);
    one_light(1.5f, 1.5f, 2, 1);
    material(GL_FRONT_AND_BACK, 0.5f, 0.5f, 0.5f, spec, 25);
    glColorMaterial(face, mode);
    glEnable(GL_COLOR_MATERIAL);
    sphere(1.2f, 40, 24, true);
}

static void case_cm_ambient_and_diffuse(int w, int h) {
    begin_frame(w, h);
    one_light(1.5f, 1.5f, 2, 1);
    material(GL_FRONT, 0.5f, 0.5f, 0.5f, 0.4f, 25);
    glEnable(GL_COLOR_MATERIAL);  // default: GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE
    glPushMatrix();
    glTranslatef(-0.7f, 0, 0);
    sphere(0.8f, 40, 24, true);
    glPopMatrix();
    // The last colour stays in the material after GL_COLOR_MATERIAL is off again.
    glColor3f(0.9f, 0.2f, 0.1f);
    glDisable(GL_COLOR_MATERIAL);
    glColor3f(0, 1, 0);
    glTranslatef(0.9f, 0, 0.2f);
    sphere(0.6f, 40, 24);
}

static void case_cm_diffuse(int w, int h) { color_material_case(w, h, GL_FRONT, GL_DIFFUSE, 0.3f); }
static void case_cm_ambient(int w, int h) { color_material_case(w, h, GL_FRONT, GL_AMBIENT, 0.3f); }
static void case_cm_specular(int w, int h) {
    color_material_case(w, h, GL_FRONT, GL_SPECULAR, 0.0f);
}
static void case_cm_emission(int w, int h) {
    begin_frame(w, h);
    one_light(1.5f, 1.5f, 2, 1);
    material(GL_FRONT, 0.3f, 0.3f, 0.3f, 0.3f, 25);
    glColorMaterial(GL_FRONT, GL_EMISSION);
    glEnable(GL_COLOR_MATERIAL);
    glPushMatrix();
    glScalef(1.2f, 1.2f, 1.2f);
    glEnable(GL_NORMALIZE);
    // Emission colours at half strength: the per-vertex colour is the emission itself.
    const float d2r = 3.14159265f / 180;
    for (int i = 0; i < 16; ++i) {
        float a0 = (-90 + 180 * float(i) / 16) * d2r, a1 = (-90 + 180 * float(i + 1) / 16) * d2r;
        glBegin(GL_QUAD_STRIP);
        for (int j = 0; j <= 32; ++j) {
            float lon = 2 * 3.14159265f * float(j) / 32;
            for (float a : {a1, a0}) {
                float x = std::cos(a) * std::sin(lon), y = std::sin(a),
                      z = std::cos(a) * std::cos(lon);
                glColor3f(0.25f + 0.25f * x, 0.25f + 0.25f * y, 0.25f * z + 0.25f);
                glNormal3f(x, y, z);
                glVertex3f(x, y, z);
            }
        }
        glEnd();
    }
    glPopMatrix();
}

// Both faces track the colour under two-sided lighting. (GL_BACK alone is left out: Mesa 22.3
// lights the back face with a wrong material when the colour was last set between glBegin and
// glEnd; see raster/gl/README.md and the GLFacade.ColorMaterialBackOnly unit test.)
static void case_cm_front_and_back(int w, int h) {
    begin_frame(w, h, 0, 2.6f, 3);
    one_light(1, 3, 2, 1);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    material(GL_FRONT, 0.2f, 0.4f, 0.9f, 0.5f, 30);
    material(GL_BACK, 0.9f, 0.5f, 0.1f, 0.2f, 10);
    glColorMaterial(GL_FRONT_AND_BACK, GL_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
    glRotatef(20, 1, 0, 0);
    sphere(1.2f, 48, 24, true, -90, 35);
}

// ---- normals and the model-view -----------------------------------------------------------------

static void case_normalize_scaled(int w, int h) {
    begin_frame(w, h);
    one_light(1, 1.5f, 2, 0);
    glEnable(GL_NORMALIZE);
    material(GL_FRONT, 0.6f, 0.7f, 0.3f, 0.5f, 30);
    glRotatef(30, 0, 0, 1);
    glScalef(1.6f, 0.7f, 1);
    sphere(1, 48, 32);
}

static void case_rescale_normal(int w, int h) {
    begin_frame(w, h);
    one_light(1, 1.5f, 2, 0);
    glEnable(GL_RESCALE_NORMAL);
    material(GL_FRONT, 0.6f, 0.4f, 0.7f, 0.5f, 30);
    glScalef(0.5f, 0.5f, 0.5f);
    sphere(2.4f, 48, 32);
}

static void case_unnormalized_scaled(int w, int h) {
    begin_frame(w, h);
    one_light(1, 1.5f, 2, 0);  // normals 1/0.6 long: diffuse and specular brighten (and clamp)
    material(GL_FRONT, 0.5f, 0.4f, 0.3f, 0.3f, 10);
    glScalef(0.6f, 0.6f, 0.6f);
    sphere(2, 48, 32);
}

static void case_light_before_lookat(int w, int h) {
    begin_frame(w, h);
    glLoadIdentity();
    one_light(-1, 1, 1, 0);  // model-view = identity: fixed to the eye
    lightv(GL_LIGHT1, GL_POSITION, 0, 0, 0, 1);
    glEnable(GL_LIGHT1);
    lightv(GL_LIGHT1, GL_DIFFUSE, 0.3f, 0.3f, 0.1f, 1);  // a head light at the eye
    gluLookAt(3, 1.5f, 3, 0, 0, 0, 0, 1, 0);
    material(GL_FRONT, 0.7f, 0.4f, 0.4f, 0.6f, 25);
    sphere(1.2f, 48, 32);
}

static void case_light_after_lookat(int w, int h) {
    begin_frame(w, h);
    glLoadIdentity();
    gluLookAt(3, 1.5f, 3, 0, 0, 0, 0, 1, 0);
    one_light(-1, 1, 1, 0);  // after gluLookAt: fixed in the world
    lightv(GL_LIGHT1, GL_POSITION, 2, 0, -1, 1);
    glEnable(GL_LIGHT1);
    lightv(GL_LIGHT1, GL_DIFFUSE, 0.3f, 0.3f, 0.1f, 1);
    material(GL_FRONT, 0.7f, 0.4f, 0.4f, 0.6f, 25);
    sphere(1.2f, 48, 32);
}

// ---- shading and primitives ---------------------------------------------------------------------

static void case_flat_sphere(int w, int h) {
    begin_frame(w, h);
    one_light(1, 1.5f, 2, 1);
    glShadeModel(GL_FLAT);
    material(GL_FRONT, 0.8f, 0.6f, 0.4f, 0.5f, 20);
    sphere(1.2f, 24, 16);
}

// Every polygon primitive, unlit, one vertex colour each, in a 3×2 layout under glOrtho.
static void primitives(int w, int h, GLenum shade) {
    glDisable(GL_DITHER);
    glViewport(0, 0, w, h);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, 3, 0, 2, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glShadeModel(shade);
    const float c[8][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0},
                           {0, 1, 1}, {1, 0, 1}, {1, 1, 1}, {0.5f, 0.2f, 0.8f}};
    auto v = [&](int i, float x, float y) {
        glColor3f(c[i % 8][0], c[i % 8][1], c[i % 8][2]);
        glVertex2f(x, y);
    };
    glBegin(GL_TRIANGLES);  // cell (0,0)
    v(0, 0.05f, 0.05f), v(1, 0.95f, 0.1f), v(2, 0.5f, 0.9f);
    v(3, 0.1f, 0.9f), v(4, 0.2f, 0.5f), v(5, 0.4f, 0.95f);
    glEnd();
    glBegin(GL_TRIANGLE_STRIP);  // cell (1,0)
    for (int i = 0; i < 6; ++i) v(i + 1, 1.05f + 0.18f * float(i), (i & 1) ? 0.1f : 0.9f);
    glEnd();
    glBegin(GL_TRIANGLE_FAN);  // cell (2,0)
    v(7, 2.5f, 0.5f);
    for (int i = 0; i < 6; ++i) {
        float a = 0.9f * float(i);
        v(i, 2.5f + 0.45f * std::cos(a), 0.5f + 0.45f * std::sin(a));
    }
    glEnd();
    glBegin(GL_QUADS);  // cell (0,1): two quads
    v(0, 0.05f, 1.05f), v(1, 0.45f, 1.1f), v(2, 0.4f, 1.9f), v(3, 0.1f, 1.8f);
    v(4, 0.55f, 1.1f), v(5, 0.95f, 1.05f), v(6, 0.9f, 1.95f), v(7, 0.6f, 1.7f);
    glEnd();
    glBegin(GL_QUAD_STRIP);  // cell (1,1)
    for (int i = 0; i < 4; ++i) {
        v(2 * i, 1.05f + 0.3f * float(i), 1.1f + 0.05f * float(i));
        v(2 * i + 1, 1.05f + 0.3f * float(i), 1.9f - 0.05f * float(i));
    }
    glEnd();
    glBegin(GL_POLYGON);  // cell (2,1): the first vertex gives the flat colour
    for (int i = 0; i < 7; ++i) {
        float a = 0.897f * float(i);
        v(i + 2, 2.5f + 0.45f * std::cos(a), 1.5f + 0.45f * std::sin(a));
    }
    glEnd();
}

static void case_flat_primitives(int w, int h) { primitives(w, h, GL_FLAT); }
static void case_smooth_primitives(int w, int h) { primitives(w, h, GL_SMOOTH); }

static void case_cull_and_front_face(int w, int h) {
    begin_frame(w, h);
    one_light(1, 1.5f, 2, 1);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    material(GL_FRONT, 0.8f, 0.6f, 0.4f, 0.5f, 20);
    material(GL_BACK, 0.3f, 0.7f, 0.4f, 0.5f, 20);
    glEnable(GL_CULL_FACE);
    glFrontFace(GL_CW);  // the sphere's outside is now its back: culled, the inside shows
    glCullFace(GL_BACK);
    glPushMatrix();
    glTranslatef(-0.7f, 0, 0);
    sphere(0.8f, 40, 24);
    glPopMatrix();
    glFrontFace(GL_CCW);
    glCullFace(GL_FRONT);
    glTranslatef(0.8f, 0, 0);
    sphere(0.7f, 40, 24);
}

// ---- fog ----------------------------------------------------------------------------------------

static void fog_case(int w, int h, GLint mode) {
    begin_frame(w, h, 0, 1, 3);
    one_light(1, 2, 2, 0);
    glEnable(GL_FOG);
    glFogi(GL_FOG_MODE, mode);
    const GLfloat fc[4] = {0.6f, 0.65f, 0.7f, 1};
    glFogfv(GL_FOG_COLOR, fc);
    glFogf(GL_FOG_START, 3);
    glFogf(GL_FOG_END, 14);
    glFogf(GL_FOG_DENSITY, mode == GL_EXP ? 0.15f : 0.12f);
    material(GL_FRONT, 0.8f, 0.3f, 0.2f, 0.4f, 20);
    for (int i = 0; i < 5; ++i) {
        glPushMatrix();
        glTranslatef(-1.6f + 0.9f * float(i), 0, -2.5f * float(i));
        sphere(0.7f, 32, 20);
        glPopMatrix();
    }
    glPushMatrix();  // a floor receding into the fog
    glTranslatef(0, -0.8f, -6);
    glRotatef(-90, 1, 0, 0);
    material(GL_FRONT, 0.5f, 0.6f, 0.5f, 0, 1);
    grid(8, 64);
    glPopMatrix();
}

static void case_fog_linear(int w, int h) { fog_case(w, h, GL_LINEAR); }
static void case_fog_exp(int w, int h) { fog_case(w, h, GL_EXP); }
static void case_fog_exp2(int w, int h) { fog_case(w, h, GL_EXP2); }

// ---- textures -----------------------------------------------------------------------------------

static void textured_plane(int w, int h, GLint filter, GLint wrap, float repeat, bool lit) {
    begin_frame(w, h, 0, 1.5f, 4);
    if (lit) one_light(1, 2, 2, 1);
    material(GL_FRONT, 0.9f, 0.9f, 0.9f, 0.3f, 20);
    const GLubyte a[3] = {230, 200, 40}, b[3] = {30, 60, 160};
    std::vector<GLubyte> tex = checker(8, 1, a, b);
    tex[3 * 9 + 0] = 255, tex[3 * 9 + 1] = 0, tex[3 * 9 + 2] = 0;  // one red texel marks (1,1)
    GLuint name = 0;
    glGenTextures(1, &name);
    glBindTexture(GL_TEXTURE_2D, name);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 8, 8, 0, GL_RGB, GL_UNSIGNED_BYTE, tex.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
    glEnable(GL_TEXTURE_2D);
    glColor3f(1, 0.9f, 0.8f);
    glRotatef(-50, 1, 0, 0);
    glRotatef(20, 0, 0, 1);
    grid(1.6f, 16, repeat);
}

static void case_texture_nearest(int w, int h) {
    textured_plane(w, h, GL_NEAREST, GL_REPEAT, 1, true);
}
static void case_texture_linear_repeat(int w, int h) {
    textured_plane(w, h, GL_LINEAR, GL_REPEAT, 2.5f, true);
}
static void case_texture_linear_clamp(int w, int h) {
    textured_plane(w, h, GL_LINEAR, GL_CLAMP_TO_EDGE, 1.5f, false);
}

// Two camera-facing squares under glOrtho with mip-mapped textures whose levels differ in colour:
// 64 texels over 32 pixels (λ = 1) and over 16 pixels (λ = 2).
static void case_texture_mipmap(int w, int h) {
    glDisable(GL_DITHER);
    glViewport(0, 0, w, h);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, w, 0, h, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    GLuint names[2];
    glGenTextures(2, names);
    // checker() packs rows tightly: the 2×2 level's 6-byte rows would be read with a stride of 8
    // under the default alignment of 4, past the end of the buffer.
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const GLubyte level_colors[7][3] = {{255, 0, 0},   {0, 255, 0},   {0, 0, 255},    {255, 255, 0},
                                        {0, 255, 255}, {255, 0, 255}, {128, 128, 128}};
    for (int t = 0; t < 2; ++t) {
        glBindTexture(GL_TEXTURE_2D, names[t]);
        for (int level = 0, n = 64; n >= 1; ++level, n /= 2) {
            const GLubyte dark[3] = {GLubyte(level_colors[level][0] / 3),
                                     GLubyte(level_colors[level][1] / 3),
                                     GLubyte(level_colors[level][2] / 3)};
            std::vector<GLubyte> px = checker(n, n >= 8 ? 4 : 1, level_colors[level], dark);
            glTexImage2D(GL_TEXTURE_2D, level, GL_RGB, n, n, 0, GL_RGB, GL_UNSIGNED_BYTE,
                         px.data());
        }
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                        t == 0 ? GL_NEAREST_MIPMAP_NEAREST : GL_LINEAR_MIPMAP_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    glEnable(GL_TEXTURE_2D);
    glColor3f(1, 1, 1);
    auto square = [](float x, float y, float s) {
        glBegin(GL_QUADS);
        glTexCoord2f(0, 0), glVertex2f(x, y);
        glTexCoord2f(1, 0), glVertex2f(x + s, y);
        glTexCoord2f(1, 1), glVertex2f(x + s, y + s);
        glTexCoord2f(0, 1), glVertex2f(x, y + s);
        glEnd();
    };
    glBindTexture(GL_TEXTURE_2D, names[0]);
    square(8, 8, 32);
    square(48, 8, 16);
    glBindTexture(GL_TEXTURE_2D, names[1]);
    square(8, 48, 32);
    square(48, 48, 16);
    // Magnified (λ < 0): level 0 with the magnification filter.
    square(72, 8, 80);
}

static void case_texture_incomplete(int w, int h) {
    // The default minification filter needs mip-maps; with level 0 alone the texture is
    // incomplete and texturing is off (GL 2.1 §3.8.10): the plane is drawn lit, untextured.
    begin_frame(w, h, 0, 1.5f, 4);
    one_light(1, 2, 2, 1);
    material(GL_FRONT, 0.9f, 0.9f, 0.9f, 0.3f, 20);
    const GLubyte a[3] = {230, 200, 40}, b[3] = {30, 60, 160};
    std::vector<GLubyte> tex = checker(8, 1, a, b);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 8, 8, 0, GL_RGB, GL_UNSIGNED_BYTE, tex.data());
    glEnable(GL_TEXTURE_2D);
    glRotatef(-50, 1, 0, 0);
    grid(1.6f, 16);
}

static void case_texture_replace_lit_sphere(int w, int h) {
    begin_frame(w, h);
    one_light(1, 1.5f, 2, 1);
    material(GL_FRONT, 0.8f, 0.6f, 0.4f, 0.5f, 20);
    std::vector<GLubyte> px(16 * 16 * 4);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            GLubyte* p = &px[size_t(y * 16 + x) * 4];
            p[0] = GLubyte(x * 16), p[1] = GLubyte(y * 16), p[2] = GLubyte(((x ^ y) & 1) * 200);
            p[3] = 255;
        }
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 16, 16, 0, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    glPushMatrix();
    glTranslatef(-0.7f, 0, 0);
    sphere(0.8f, 40, 24);
    glPopMatrix();
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glTranslatef(0.8f, 0, 0);
    sphere(0.7f, 40, 24);
}

// ---- viewport, depth, matrix stack --------------------------------------------------------------

static void case_viewport_depth(int w, int h) {
    glDisable(GL_DITHER);
    glViewport(0, 0, w, h);
    glClearColor(0.2f, 0.2f, 0.2f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glViewport(w / 8, h / 8, w / 2, h / 2);  // two interpenetrating quads, clipped to the viewport
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(-1, 1, -1, 1, -2, 2);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glBegin(GL_QUADS);
    glColor3f(1, 0.2f, 0.2f);
    glVertex3f(-1.4f, -0.8f, -1), glVertex3f(0.8f, -0.8f, 1), glVertex3f(0.8f, 0.8f, 1),
        glVertex3f(-1.4f, 0.8f, -1);
    glColor3f(0.2f, 0.3f, 1);
    glVertex3f(-0.8f, -1.3f, 1), glVertex3f(1.3f, -1.3f, -1), glVertex3f(1.3f, 1.3f, -1),
        glVertex3f(-0.8f, 1.3f, 1);
    glEnd();
    glViewport(w / 2, h / 3, w / 2 + w / 4, h / 2 + h / 4);  // reaches past the window
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(35, 1.3, 1, 10);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(0, 0, 4, 0, 0, 0, 0, 1, 0);
    one_light(1, 1, 2, 0);
    material(GL_FRONT, 0.4f, 0.8f, 0.4f, 0.5f, 20);
    sphere(1.4f, 40, 24);
}

static void case_matrix_stack(int w, int h) {
    begin_frame(w, h, 0, 2, 6);
    one_light(1, 2, 2, 0);
    glEnable(GL_NORMALIZE);
    const GLfloat shear[16] = {1, 0, 0, 0, 0.3f, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    for (int i = 0; i < 6; ++i) {
        glPushMatrix();
        glRotatef(60.0f * float(i), 0, 1, 0);
        glTranslatef(1.8f, 0, 0);
        glPushMatrix();
        glRotatef(25.0f * float(i), 1, 0, 0);
        if (i % 2) glMultMatrixf(shear);
        glScalef(0.4f + 0.05f * float(i), 0.5f, 0.4f);
        material(GL_FRONT, 0.2f + 0.13f * float(i), 0.8f - 0.1f * float(i), 0.5f, 0.5f, 20);
        sphere(1, 24, 16);
        glPopMatrix();
        glPopMatrix();
    }
    GLfloat mv[16];
    glGetFloatv(GL_MODELVIEW_MATRIX, mv);
    glPushMatrix();
    glLoadIdentity();
    glLoadMatrixf(mv);  // the same matrix back
    material(GL_FRONT, 0.9f, 0.9f, 0.9f, 0.5f, 20);
    sphere(0.6f, 32, 20);
    glPopMatrix();
}

// ---- the list -----------------------------------------------------------------------------------

#define CANDELA_GL_CASES(X)       \
    X(directional)                \
    X(point)                      \
    X(attenuation)                \
    X(spot_cutoff)                \
    X(spot_exponent)              \
    X(eight_lights)               \
    X(global_ambient)             \
    X(local_viewer)               \
    X(two_sided)                  \
    X(emission)                   \
    X(cm_ambient_and_diffuse)     \
    X(cm_diffuse)                 \
    X(cm_ambient)                 \
    X(cm_specular)                \
    X(cm_emission)                \
    X(cm_front_and_back)          \
    X(normalize_scaled)           \
    X(rescale_normal)             \
    X(unnormalized_scaled)        \
    X(light_before_lookat)        \
    X(light_after_lookat)         \
    X(flat_sphere)                \
    X(flat_primitives)            \
    X(smooth_primitives)          \
    X(cull_and_front_face)        \
    X(fog_linear)                 \
    X(fog_exp)                    \
    X(fog_exp2)                   \
    X(texture_nearest)            \
    X(texture_linear_repeat)      \
    X(texture_linear_clamp)       \
    X(texture_mipmap)             \
    X(texture_incomplete)         \
    X(texture_replace_lit_sphere) \
    X(viewport_depth)             \
    X(matrix_stack)

// ---- error cases --------------------------------------------------------------------------------

static void err(std::vector<long>& out) { out.push_back(long(glGetError())); }

static std::vector<long> errors_invalid_enum() {
    std::vector<long> e;
    const GLfloat v[4] = {1, 1, 1, 1};
    GLfloat f[16];
    GLubyte px[16];
    glEnable(0x1234), err(e);
    glDisable(0x1234), err(e);
    glShadeModel(GL_LIGHT0), err(e);
    glMatrixMode(GL_LIGHTING), err(e);
    glFrontFace(GL_FRONT), err(e);
    glCullFace(GL_CCW), err(e);
    glColorMaterial(GL_FRONT, GL_SHININESS), err(e);
    glColorMaterial(GL_LIGHT0, GL_DIFFUSE), err(e);
    glBegin(0x20), err(e);
    glFogi(GL_FOG_MODE, GL_LIGHTING), err(e);
    glLightfv(GL_LIGHT0 + 8, GL_DIFFUSE, v), err(e);
    glLightfv(GL_LIGHT0, GL_SHININESS, v), err(e);
    glMaterialfv(GL_LIGHT0, GL_DIFFUSE, v), err(e);
    glMaterialfv(GL_FRONT, GL_POSITION, v), err(e);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_LIGHTING), err(e);
    glLightModelfv(GL_SPOT_CUTOFF, v), err(e);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_REPEAT), err(e);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR_MIPMAP_LINEAR), err(e);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_LINEAR), err(e);
    glTexParameteri(GL_TEXTURE_2D, GL_LIGHTING, GL_LINEAR), err(e);
    glTexParameteri(GL_LIGHTING, GL_TEXTURE_MIN_FILTER, GL_LINEAR), err(e);
    glBindTexture(GL_LIGHTING, 1), err(e);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 1, 1, 0, GL_LIGHTING, GL_UNSIGNED_BYTE, px), err(e);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 1, 1, 0, GL_RGBA, GL_LIGHTING, px), err(e);
    glGetFloatv(0x1234, f), err(e);
    glReadPixels(0, 0, 1, 1, GL_RGBA, GL_LIGHTING, px), err(e);
    glHint(GL_FOG_HINT, GL_LIGHTING), err(e);
    glPixelStorei(GL_LIGHTING, 4), err(e);
    // No effect: the state is what it was.
    GLint i = 0;
    glGetIntegerv(GL_SHADE_MODEL, &i), e.push_back(i);
    glGetIntegerv(GL_MATRIX_MODE, &i), e.push_back(i);
    glGetIntegerv(GL_FRONT_FACE, &i), e.push_back(i);
    glGetIntegerv(GL_CULL_FACE_MODE, &i), e.push_back(i);
    glGetIntegerv(GL_COLOR_MATERIAL_PARAMETER, &i), e.push_back(i);
    glGetIntegerv(GL_FOG_MODE, &i), e.push_back(i);
    err(e);
    return e;
}

static std::vector<long> errors_invalid_value() {
    std::vector<long> e;
    GLubyte px[16] = {};
    GLuint names[2];
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 91), err(e);
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, -1), err(e);
    glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 129), err(e);
    glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, -1), err(e);
    glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, -1), err(e);
    glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, -0.5f), err(e);
    glMaterialf(GL_FRONT, GL_SHININESS, 129), err(e);
    glMaterialf(GL_FRONT, GL_SHININESS, -1), err(e);
    glViewport(0, 0, -1, 10), err(e);
    glFrustum(-1, 1, -1, 1, 0, 10), err(e);
    glFrustum(-1, 1, -1, 1, 1, -10), err(e);
    glFrustum(1, 1, -1, 1, 1, 10), err(e);
    glOrtho(-1, 1, -1, 1, 2, 2), err(e);
    glOrtho(-1, 1, 3, 3, -1, 1), err(e);
    glFogf(GL_FOG_DENSITY, -1), err(e);
    glTexImage2D(GL_TEXTURE_2D, -1, GL_RGBA, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, px), err(e);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, -1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, px), err(e);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 1, 1, 2, GL_RGBA, GL_UNSIGNED_BYTE, px), err(e);
    glTexImage2D(GL_TEXTURE_2D, 0, 77, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, px), err(e);
    glGenTextures(-1, names), err(e);
    glReadPixels(0, 0, -1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px), err(e);
    glClear(0x1), err(e);
    glPixelStorei(GL_PACK_ALIGNMENT, 3), err(e);
    GLfloat f[16] = {};
    glGetLightfv(GL_LIGHT0, GL_SPOT_CUTOFF, f), e.push_back(long(f[0]));
    glGetLightfv(GL_LIGHT0, GL_SPOT_EXPONENT, f), e.push_back(long(f[0]));
    glGetLightfv(GL_LIGHT0, GL_CONSTANT_ATTENUATION, f), e.push_back(long(f[0]));
    glGetMaterialfv(GL_FRONT, GL_SHININESS, f), e.push_back(long(f[0]));
    glGetFloatv(GL_PROJECTION_MATRIX, f), e.push_back(long(f[0])), e.push_back(long(f[15]));
    glGetFloatv(GL_FOG_DENSITY, f), e.push_back(long(f[0]));
    GLint i = 0;
    glGetIntegerv(GL_PACK_ALIGNMENT, &i), e.push_back(i);
    err(e);
    return e;
}

// Each call that GL does not allow between glBegin and glEnd records GL_INVALID_OPERATION and
// does nothing; the calls it allows record nothing.
static std::vector<long> errors_begin_end() {
    std::vector<long> e;
    const GLfloat v[4] = {0.5f, 0.5f, 0.5f, 1};
    GLfloat f[16];
    GLubyte px[16];
    glEnd(), err(e);
    auto inside = [&](auto call) {
        glBegin(GL_TRIANGLES);
        call();
        glEnd();
        err(e);
    };
    inside([] { glBegin(GL_TRIANGLES); });
    inside([] { glEnable(GL_LIGHTING); });
    inside([] { glDisable(GL_DITHER); });
    inside([&] { glLightfv(GL_LIGHT0, GL_DIFFUSE, v); });
    inside([] { glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE); });
    inside([] { glMatrixMode(GL_PROJECTION); });
    inside([] { glLoadIdentity(); });
    inside([] { glPushMatrix(); });
    inside([] { glPopMatrix(); });
    inside([] { glTranslatef(1, 2, 3); });
    inside([] { glRotatef(30, 0, 0, 1); });
    inside([] { glScalef(2, 2, 2); });
    inside([] { glViewport(0, 0, 2, 2); });
    inside([] { glClear(GL_COLOR_BUFFER_BIT); });
    inside([] { glClearColor(1, 0, 0, 1); });
    inside([] { glShadeModel(GL_FLAT); });
    inside([] { glFrontFace(GL_CW); });
    inside([] { glCullFace(GL_FRONT); });
    inside([] { glFogf(GL_FOG_START, 2); });
    inside([] { glColorMaterial(GL_FRONT, GL_EMISSION); });
    inside([] { glBindTexture(GL_TEXTURE_2D, 3); });
    inside([] { glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR); });
    inside([&] { glGetFloatv(GL_MODELVIEW_MATRIX, f); });
    inside([&] { glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px); });
    inside([] { glFinish(); });
    inside([] { glIsEnabled(GL_LIGHTING); });
    glBegin(GL_TRIANGLES);
    e.push_back(long(glGetError()));  // glGetError itself: returns 0, records the error
    glEnd();
    err(e);
    // Allowed between glBegin and glEnd.
    inside([] { glColor3f(1, 0, 0); });
    inside([] { glNormal3f(0, 1, 0); });
    inside([] { glTexCoord2f(0.5f, 0.5f); });
    inside([&] { glMaterialfv(GL_FRONT, GL_DIFFUSE, v); });
    inside([] { glVertex3f(0, 0, 0); });
    // No effect.
    GLint i = 0;
    glGetIntegerv(GL_MATRIX_MODE, &i), e.push_back(i);
    glGetIntegerv(GL_SHADE_MODEL, &i), e.push_back(i);
    glGetIntegerv(GL_MODELVIEW_STACK_DEPTH, &i), e.push_back(i);
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &i), e.push_back(i);
    e.push_back(glIsEnabled(GL_LIGHTING));
    glGetFloatv(GL_MODELVIEW_MATRIX, f), e.push_back(long(f[0])), e.push_back(long(f[12]));
    glGetFloatv(GL_COLOR_CLEAR_VALUE, f), e.push_back(long(f[0]));
    glGetFloatv(GL_FOG_START, f), e.push_back(long(f[0]));
    err(e);
    return e;
}

static std::vector<long> errors_stacks() {
    std::vector<long> e;
    const GLenum modes[3] = {GL_MODELVIEW, GL_PROJECTION, GL_TEXTURE};
    const GLenum depth[3] = {GL_MODELVIEW_STACK_DEPTH, GL_PROJECTION_STACK_DEPTH,
                             GL_TEXTURE_STACK_DEPTH};
    for (int m = 0; m < 3; ++m) {
        glMatrixMode(modes[m]);
        glPopMatrix(), err(e);  // underflow
        glTranslatef(1, 2, 3);
        int pushes = 0;
        while (pushes < 100) {
            glPushMatrix();
            GLenum x = glGetError();
            if (x != 0) {
                e.push_back(long(x));
                break;
            }
            ++pushes;
        }
        e.push_back(pushes);
        GLint d = 0;
        glGetIntegerv(depth[m], &d), e.push_back(d);
        for (int i = 0; i < pushes; ++i) glPopMatrix();
        err(e);
        glPopMatrix(), err(e);
        GLfloat f[16];
        glGetFloatv(m == 0   ? GL_MODELVIEW_MATRIX
                    : m == 1 ? GL_PROJECTION_MATRIX
                             : GL_TEXTURE_MATRIX,
                    f);
        e.push_back(long(f[13]));
    }
    return e;
}

#define CANDELA_GL_ERROR_CASES(X) \
    X(invalid_enum)               \
    X(invalid_value)              \
    X(begin_end)                  \
    X(stacks)
