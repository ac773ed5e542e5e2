#include "mesa/osmesa_render.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <chrono>
#include <cstring>

#include "candela/core/error.h"

namespace candela::mesa {

// ---- Context ---------------------------------------------------------------------------------

struct Context::Impl {
    OSMesaContext ctx = nullptr;
    std::vector<uint8_t> buffer;  // OSMesa's colour buffer, row 0 at the bottom (OSMESA_Y_UP)
};

Context::Context(int width, int height)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
    if (width <= 0 || height <= 0) throw Error("mesa::Context: size must be positive");
    impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!impl_->ctx) throw Error("mesa::Context: OSMesaCreateContextExt failed");
    impl_->buffer.assign(size_t(width) * height * 4, 0);
    make_current();
}

Context::~Context() {
    if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

void Context::make_current() {
    if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_))
        throw Error("mesa::Context: OSMesaMakeCurrent failed");
}

std::string Context::renderer() const {
    const GLubyte* s = glGetString(GL_RENDERER);
    return s ? reinterpret_cast<const char*>(s) : "";
}

std::string Context::version() const {
    const GLubyte* s = glGetString(GL_VERSION);
    return s ? reinterpret_cast<const char*>(s) : "";
}

Image Context::read_image() const {
    glFinish();
    Image img;
    img.width = width_;
    img.height = height_;
    img.rgba.resize(impl_->buffer.size());
    size_t row = size_t(width_) * 4;
    for (int y = 0; y < height_; ++y)
        std::memcpy(&img.rgba[size_t(y) * row], &impl_->buffer[size_t(height_ - 1 - y) * row], row);
    return img;
}

void finish() { glFinish(); }

// ---- GL state from the scene -------------------------------------------------------------------

namespace {

void set4(GLenum face_or_light, GLenum pname, Vec3f v, float a, bool light) {
    const GLfloat p[4] = {v.x, v.y, v.z, a};
    if (light)
        glLightfv(face_or_light, pname, p);
    else
        glMaterialfv(face_or_light, pname, p);
}

void set_material(GLenum face, const scene::Material& m) {
    set4(face, GL_AMBIENT, m.ka, 1, false);
    set4(face, GL_DIFFUSE, m.kd, m.alpha, false);  // the diffuse alpha becomes the vertex alpha
    set4(face, GL_SPECULAR, m.ks, 1, false);
    set4(face, GL_EMISSION, m.ke, 1, false);
    glMaterialf(face, GL_SHININESS, std::clamp(m.shininess, 0.0f, 128.0f));
}

const scene::Material& material_of(const scene::Scene& s, int index) {
    static const scene::Material kDefault;
    return index >= 0 && index < static_cast<int>(s.materials.size()) ? s.materials[index]
                                                                      : kDefault;
}

// The model-view must already be eye_from_world: GL transforms positions and spot directions by
// the model-view current at glLightfv time.
void set_light(GLenum id, const scene::Light& l) {
    glEnable(id);
    set4(id, GL_AMBIENT, l.ambient, 1, true);
    set4(id, GL_DIFFUSE, l.diffuse, 1, true);
    set4(id, GL_SPECULAR, l.specular, 1, true);
    Vec4f pos = l.type == scene::LightType::kDirectional ? Vec4f(-l.direction, 0.0f)
                                                         : Vec4f(l.position, 1.0f);
    const GLfloat p[4] = {pos.x, pos.y, pos.z, pos.w};
    glLightfv(id, GL_POSITION, p);
    const GLfloat down[3] = {0, 0, -1};
    if (l.type == scene::LightType::kSpot) {
        const GLfloat d[3] = {l.spot_direction.x, l.spot_direction.y, l.spot_direction.z};
        glLightfv(id, GL_SPOT_DIRECTION, d);
        float cutoff =
            l.spot_cutoff_deg == 180 ? 180.0f : std::clamp(l.spot_cutoff_deg, 0.0f, 90.0f);
        glLightf(id, GL_SPOT_CUTOFF, cutoff);
        glLightf(id, GL_SPOT_EXPONENT, std::clamp(l.spot_exponent, 0.0f, 128.0f));
    } else {
        glLightfv(id, GL_SPOT_DIRECTION, down);
        glLightf(id, GL_SPOT_CUTOFF, 180);
        glLightf(id, GL_SPOT_EXPONENT, 0);
    }
    glLightf(id, GL_CONSTANT_ATTENUATION, l.kc);
    glLightf(id, GL_LINEAR_ATTENUATION, l.kl);
    glLightf(id, GL_QUADRATIC_ATTENUATION, l.kq);
}

void set_fog(const scene::Fog& fog) {
    if (fog.mode == scene::Fog::Mode::kNone) {
        glDisable(GL_FOG);
        return;
    }
    glEnable(GL_FOG);
    GLint mode = fog.mode == scene::Fog::Mode::kLinear ? GL_LINEAR
                 : fog.mode == scene::Fog::Mode::kExp  ? GL_EXP
                                                       : GL_EXP2;
    glFogi(GL_FOG_MODE, mode);
    const GLfloat c[4] = {fog.color.x, fog.color.y, fog.color.z, 1};
    glFogfv(GL_FOG_COLOR, c);
    glFogf(GL_FOG_DENSITY, fog.density);
    glFogf(GL_FOG_START, fog.start);
    glFogf(GL_FOG_END, fog.end);
    // Eye-plane distance |z_eye| (GL_FRAGMENT_DEPTH), evaluated per fragment by Mesa.
    glFogi(GL_FOG_COORDINATE_SOURCE, GL_FRAGMENT_DEPTH);
    glHint(GL_FOG_HINT, GL_NICEST);
}

constexpr GLsizei kStride = 6 * sizeof(GLfloat);  // interleaved position, normal

}  // namespace

// ---- GLScene -----------------------------------------------------------------------------------

GLScene::GLScene(const scene::Scene& s, const scene::TessellationOptions& tessellation)
    : scene_(s) {
    for (const scene::Shape& shape : s.shapes) {
        scene::Mesh mesh = scene::tessellate(s, shape, tessellation);
        if (mesh.indices.empty()) continue;
        std::vector<GLfloat> vertices(mesh.positions.size() * 6);
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            Vec3f p = mesh.positions[i];
            Vec3f n = i < mesh.normals.size() ? mesh.normals[i] : Vec3f{0, 0, 1};
            GLfloat* v = &vertices[i * 6];
            v[0] = p.x, v[1] = p.y, v[2] = p.z, v[3] = n.x, v[4] = n.y, v[5] = n.z;
        }
        Batch b;
        b.vertex_count = mesh.positions.size();
        b.index_count = mesh.indices.size();
        b.material = shape.material;
        glGenBuffers(1, &b.vbo);
        glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(GLfloat)),
                     vertices.data(), GL_STATIC_DRAW);
        glGenBuffers(1, &b.ibo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ibo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)),
                     mesh.indices.data(), GL_STATIC_DRAW);
        batches_.push_back(b);
    }
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
}

GLScene::~GLScene() {
    for (Batch& b : batches_) {
        glDeleteBuffers(1, &b.vbo);
        glDeleteBuffers(1, &b.ibo);
    }
}

size_t GLScene::triangle_count() const {
    size_t n = 0;
    for (const Batch& b : batches_) n += b.index_count / 3;
    return n;
}

void GLScene::apply_state(ShadeModel shade, int width, int height) const {
    const scene::Scene& s = scene_;
    glViewport(0, 0, width, height);
    glDisable(GL_DITHER);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glClearDepth(1.0);
    glClearColor(s.background.x, s.background.y, s.background.z, 1);
    glFrontFace(GL_CCW);
    if (s.settings.cull_back_faces) {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
    } else {
        glDisable(GL_CULL_FACE);
    }
    glShadeModel(shade == ShadeModel::kFlat ? GL_FLAT : GL_SMOOTH);
    glEnable(GL_NORMALIZE);
    glDisable(GL_COLOR_MATERIAL);

    glMatrixMode(GL_PROJECTION);
    Mat4 clip_from_eye = s.camera.clip_from_eye(float(width) / float(height));
    glLoadMatrixf(&clip_from_eye.m[0][0]);
    glMatrixMode(GL_MODELVIEW);
    Mat4 eye_from_world = s.camera.eye_from_world();
    glLoadMatrixf(&eye_from_world.m[0][0]);

    glEnable(GL_LIGHTING);
    GLint max_lights = 8;
    glGetIntegerv(GL_MAX_LIGHTS, &max_lights);
    for (int i = 0; i < max_lights; ++i) glDisable(GL_LIGHT0 + i);
    int n = std::min(static_cast<int>(s.lights.size()), static_cast<int>(max_lights));
    for (int i = 0; i < n; ++i) set_light(GL_LIGHT0 + i, s.lights[i]);

    const GLfloat ga[4] = {s.global_ambient.x, s.global_ambient.y, s.global_ambient.z, 1};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ga);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, s.settings.local_viewer ? GL_TRUE : GL_FALSE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, s.settings.two_sided_lighting ? GL_TRUE : GL_FALSE);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);

    set_fog(s.fog);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
}

void GLScene::bind_batch(const Batch& b) const {
    const scene::Material& front = material_of(scene_, b.material);
    set_material(GL_FRONT, front);
    set_material(GL_BACK, front.back >= 0 ? material_of(scene_, front.back) : front);
    glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ibo);
    glVertexPointer(3, GL_FLOAT, kStride, nullptr);
    glNormalPointer(GL_FLOAT, kStride, reinterpret_cast<const void*>(3 * sizeof(GLfloat)));
}

void GLScene::draw() const {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    for (const Batch& b : batches_) {
        bind_batch(b);
        glDrawElements(GL_TRIANGLES, GLsizei(b.index_count), GL_UNSIGNED_INT, nullptr);
    }
}

void GLScene::bind_single() const {
    if (batches_.size() != 1)
        throw Error("mesa::GLScene::bind_single: the scene has " + std::to_string(batches_.size()) +
                    " batches, not 1");
    bind_batch(batches_[0]);
}

void GLScene::draw_bound() const {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, GLsizei(batches_[0].index_count), GL_UNSIGNED_INT, nullptr);
}

// ---- one-shot render ---------------------------------------------------------------------------

Image render(const scene::Scene& scene, ShadeModel shade, int width, int height,
             const scene::TessellationOptions& tessellation, double* draw_seconds) {
    Context ctx(width, height);
    Image img;
    {
        GLScene gl(scene, tessellation);
        gl.apply_state(shade, width, height);
        auto t0 = std::chrono::steady_clock::now();
        gl.draw();
        glFinish();
        auto t1 = std::chrono::steady_clock::now();
        if (draw_seconds) *draw_seconds = std::chrono::duration<double>(t1 - t0).count();
        img = ctx.read_image();
        GLenum err = glGetError();
        if (err != GL_NO_ERROR) throw Error("mesa::render: GL error " + std::to_string(err));
    }
    return img;
}

}  // namespace candela::mesa
