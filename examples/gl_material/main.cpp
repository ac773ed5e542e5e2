// The classic "material" lesson of the OpenGL Programming Guide (chapter 5), ported to Candela:
// twelve lit spheres in three rows (no ambient, grey ambient, coloured ambient) and four columns
// (diffuse only; with a dull highlight; with a sharp highlight; with emission), under one
// directional light and a global ambient. The program is the textbook's GL 1.x code; the only
// changes are the include, `using namespace candela::gl;`, a Context instead of a GLUT window,
// and glReadPixels into a PNG instead of glutSwapBuffers.
//
//   gl_material [out.png] [width height]
#include <candela/gl/gl.h>  // was: #include <GL/gl.h>
#include <candela/io/image.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace candela::gl;

namespace {

// glutSolidSphere's role: a sphere of triangle strips with unit normals.
void solid_sphere(float radius, int slices, int stacks) {
    const float pi = 3.14159265f;
    for (int i = 0; i < stacks; ++i) {
        float lat0 = pi * (-0.5f + float(i) / float(stacks));
        float lat1 = pi * (-0.5f + float(i + 1) / float(stacks));
        glBegin(GL_TRIANGLE_STRIP);
        for (int j = 0; j <= slices; ++j) {
            float lon = 2 * pi * float(j) / float(slices);
            for (float lat : {lat1, lat0}) {
                float x = std::cos(lat) * std::sin(lon), y = std::sin(lat);
                float z = std::cos(lat) * std::cos(lon);
                glNormal3f(x, y, z);
                glVertex3f(radius * x, radius * y, radius * z);
            }
        }
        glEnd();
    }
}

void init() {
    GLfloat ambient[] = {0.0f, 0.0f, 0.0f, 1.0f};
    GLfloat diffuse[] = {1.0f, 1.0f, 1.0f, 1.0f};
    GLfloat specular[] = {1.0f, 1.0f, 1.0f, 1.0f};
    GLfloat position[] = {0.0f, 3.0f, 2.0f, 0.0f};
    GLfloat lmodel_ambient[] = {0.4f, 0.4f, 0.4f, 1.0f};
    GLfloat local_view[] = {0.0f};

    glClearColor(0.0f, 0.1f, 0.1f, 0.0f);
    glEnable(GL_DEPTH_TEST);
    glShadeModel(GL_SMOOTH);

    glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
    glLightfv(GL_LIGHT0, GL_POSITION, position);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, lmodel_ambient);
    glLightModelfv(GL_LIGHT_MODEL_LOCAL_VIEWER, local_view);

    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
}

void display() {
    GLfloat no_mat[] = {0.0f, 0.0f, 0.0f, 1.0f};
    GLfloat mat_ambient[] = {0.7f, 0.7f, 0.7f, 1.0f};
    GLfloat mat_ambient_color[] = {0.8f, 0.8f, 0.2f, 1.0f};
    GLfloat mat_diffuse[] = {0.1f, 0.5f, 0.8f, 1.0f};
    GLfloat mat_specular[] = {1.0f, 1.0f, 1.0f, 1.0f};
    GLfloat no_shininess[] = {0.0f};
    GLfloat low_shininess[] = {5.0f};
    GLfloat high_shininess[] = {100.0f};
    GLfloat mat_emission[] = {0.3f, 0.2f, 0.2f, 0.0f};

    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    const GLfloat* row_ambient[3] = {no_mat, mat_ambient, mat_ambient_color};
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 4; ++col) {
            glPushMatrix();
            glTranslatef(-3.75f + 2.5f * float(col), 3.0f - 3.0f * float(row), 0.0f);
            glMaterialfv(GL_FRONT, GL_AMBIENT, row_ambient[row]);
            glMaterialfv(GL_FRONT, GL_DIFFUSE, mat_diffuse);
            glMaterialfv(GL_FRONT, GL_SPECULAR, col == 1 || col == 2 ? mat_specular : no_mat);
            glMaterialfv(GL_FRONT, GL_SHININESS,
                         col == 1   ? low_shininess
                         : col == 2 ? high_shininess
                                    : no_shininess);
            glMaterialfv(GL_FRONT, GL_EMISSION, col == 3 ? mat_emission : no_mat);
            solid_sphere(1.0f, 48, 32);
            glPopMatrix();
        }
    }
    glFlush();
}

void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    if (w <= (h * 2))
        glOrtho(-6.0, 6.0, -3.0 * (GLfloat(h) * 2) / GLfloat(w),
                3.0 * (GLfloat(h) * 2) / GLfloat(w), -10.0, 10.0);
    else
        glOrtho(-6.0 * GLfloat(w) / (GLfloat(h) * 2), 6.0 * GLfloat(w) / (GLfloat(h) * 2), -3.0,
                3.0, -10.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

}  // namespace

int main(int argc, char** argv) {
    const char* out = argc > 1 ? argv[1] : "gl_material.png";
    int w = argc > 3 ? std::atoi(argv[2]) : 800;
    int h = argc > 3 ? std::atoi(argv[3]) : 600;
    if (w <= 0 || h <= 0) {
        std::fprintf(stderr, "usage: gl_material [out.png] [width height]\n");
        return 2;
    }

    Context context(w, h);  // was: glutInitWindowSize + glutCreateWindow
    context.make_current();
    init();
    reshape(w, h);
    display();

    std::vector<GLubyte> rgba(size_t(w) * h * 4);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    if (GLenum e = glGetError(); e != GL_NO_ERROR) {
        std::fprintf(stderr, "gl_material: GL error 0x%x\n", e);
        return 1;
    }
    std::vector<uint8_t> rgb(size_t(w) * h * 3);  // GL rows run bottom-up, PNG rows top-down
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < 3; ++k)
                rgb[(size_t(h - 1 - y) * w + x) * 3 + k] = rgba[(size_t(y) * w + x) * 4 + k];
    try {
        candela::io::write_png(out, w, h, rgb);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gl_material: %s\n", e.what());
        return 1;
    }
    std::printf("wrote %s (%dx%d)\n", out, w, h);
    return 0;
}
