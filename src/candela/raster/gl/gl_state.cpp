// The façade's state-setting calls: enables, lights, materials, light model, rasterization state,
// fog, matrices, queries and errors (GL 2.1 §2.11–§2.14, §3.5–§3.10, §6).
#include <cmath>
#include <cstring>

#include "candela/raster/gl/state.h"

namespace candela::gl {

namespace {

thread_local Context::State* g_current = nullptr;

// GL 2.1 Table 2.9: a signed integer colour component maps linearly onto [−1, 1].
inline float int_to_float(GLint i) { return float((2.0 * i + 1.0) / 4294967295.0); }

inline Vec4f v4(const GLfloat* p) { return {p[0], p[1], p[2], p[3]}; }

inline Vec4f clamp4(Vec4f c) { return shading::clamp_color(c); }

// The light a GLenum names, or −1.
inline int light_index(GLenum light) {
    return light >= GL_LIGHT0 && light < GL_LIGHT0 + kMaxLights ? int(light - GL_LIGHT0) : -1;
}

// Faces a GL_FRONT/GL_BACK/GL_FRONT_AND_BACK names as a bit mask (1 front, 2 back), 0 if invalid.
inline int face_mask(GLenum face) {
    switch (face) {
        case GL_FRONT:
            return 1;
        case GL_BACK:
            return 2;
        case GL_FRONT_AND_BACK:
            return 3;
        default:
            return 0;
    }
}

inline bool is_color_material_mode(GLenum mode) {
    return mode == GL_EMISSION || mode == GL_AMBIENT || mode == GL_DIFFUSE || mode == GL_SPECULAR ||
           mode == GL_AMBIENT_AND_DIFFUSE;
}

// Whether GL_COLOR_MATERIAL currently tracks property `pname` of face f (0 front, 1 back).
bool tracked(const Context::State& s, int f, GLenum pname) {
    if (!s.color_material || !(face_mask(s.color_material_face) & (1 << f))) return false;
    GLenum m = s.color_material_mode;
    if (m == pname) return true;
    return m == GL_AMBIENT_AND_DIFFUSE && (pname == GL_AMBIENT || pname == GL_DIFFUSE);
}

}  // namespace

Context::State* current_state() { return g_current; }

// A call that is not allowed between glBegin and glEnd (GL 2.1 §2.6.3).
#define CANDELA_GL_OUTSIDE(ret)             \
    Context::State* s = g_current;          \
    if (!s) return ret;                     \
    if (s->in_begin) {                      \
        s->set_error(GL_INVALID_OPERATION); \
        return ret;                         \
    }

// ---- Context ------------------------------------------------------------------------------------

Context::State::State(int width, int height)
    : fb(std::max(width, 0), std::max(height, 0), 1, Vec4f{0, 0, 0, 0}) {
    viewport[0] = viewport[1] = 0;
    viewport[2] = fb.width;
    viewport[3] = fb.height;
    for (int i = 1; i < kMaxLights; ++i) {
        lights[i].diffuse = Vec3f{0, 0, 0};
        lights[i].specular = Vec3f{0, 0, 0};
    }
    for (auto& st : stacks) st.push_back(Mat4::identity());
    textures[0];  // the default texture object
    strings[0] = "Candela";
    strings[1] = "candela::gl software rasterizer";
    strings[2] = "2.1 candela::gl fixed-function subset";
}

Context::Context(int width, int height) : state_(std::make_unique<State>(width, height)) {}

Context::~Context() {
    if (g_current == state_.get()) g_current = nullptr;
}

void Context::make_current() { g_current = state_.get(); }
bool Context::is_current() const { return g_current == state_.get(); }
int Context::width() const { return state_->fb.width; }
int Context::height() const { return state_->fb.height; }

const raster::Framebuffer& Context::framebuffer() {
    state_->flush();
    return state_->fb;
}

// ---- enables, errors ----------------------------------------------------------------------------

namespace {

bool* cap_flag(Context::State& s, GLenum cap) {
    int li = light_index(cap);
    if (li >= 0) return &s.light_enabled[li];
    switch (cap) {
        case GL_LIGHTING:
            return &s.lighting;
        case GL_NORMALIZE:
            return &s.normalize;
        case GL_RESCALE_NORMAL:
            return &s.rescale_normal;
        case GL_COLOR_MATERIAL:
            return &s.color_material;
        case GL_DEPTH_TEST:
            return &s.depth_test;
        case GL_CULL_FACE:
            return &s.cull_face;
        case GL_FOG:
            return &s.fog;
        case GL_TEXTURE_2D:
            return &s.texture_2d;
        case GL_DITHER:
            return &s.dither;
        default:
            return nullptr;
    }
}

}  // namespace

// GL_COLOR_MATERIAL: the current colour becomes the tracked properties (Mesa does this when the
// mode changes or the tracking is enabled, and with every glColor while it is on).
shading::ColorMaterial color_material_mode(const Context::State& s) {
    switch (s.color_material_mode) {
        case GL_AMBIENT:
            return shading::ColorMaterial::kAmbient;
        case GL_DIFFUSE:
            return shading::ColorMaterial::kDiffuse;
        case GL_SPECULAR:
            return shading::ColorMaterial::kSpecular;
        case GL_EMISSION:
            return shading::ColorMaterial::kEmission;
        default:
            return shading::ColorMaterial::kAmbientAndDiffuse;
    }
}

void update_color_material(Context::State& s) {
    if (!s.color_material) return;
    int faces = face_mask(s.color_material_face);
    shading::ColorMaterial mode = color_material_mode(s);
    for (int f = 0; f < 2; ++f)
        if (faces & (1 << f))
            s.material[f] = shading::apply_color_material(s.material[f], mode, s.color);
    s.material_changed = true;
}

namespace {

void set_cap(GLenum cap, bool on) {
    CANDELA_GL_OUTSIDE();
    bool* flag = cap_flag(*s, cap);
    if (!flag) {
        s->set_error(GL_INVALID_ENUM);
        return;
    }
    *flag = on;
    if (cap == GL_COLOR_MATERIAL && on) update_color_material(*s);
}

}  // namespace

void glEnable(GLenum cap) { set_cap(cap, true); }
void glDisable(GLenum cap) { set_cap(cap, false); }

GLboolean glIsEnabled(GLenum cap) {
    CANDELA_GL_OUTSIDE(GL_FALSE);
    bool* flag = cap_flag(*s, cap);
    if (!flag) {
        s->set_error(GL_INVALID_ENUM);
        return GL_FALSE;
    }
    return *flag ? GL_TRUE : GL_FALSE;
}

GLenum glGetError() {
    CANDELA_GL_OUTSIDE(0);
    GLenum e = s->error;
    s->error = GL_NO_ERROR;
    return e;
}

void glHint(GLenum target, GLenum mode) {
    CANDELA_GL_OUTSIDE();
    if (target != GL_PERSPECTIVE_CORRECTION_HINT && target != GL_FOG_HINT) {
        s->set_error(GL_INVALID_ENUM);
        return;
    }
    if (mode != GL_FASTEST && mode != GL_NICEST && mode != GL_DONT_CARE)
        s->set_error(GL_INVALID_ENUM);
    // Both hints are satisfied at their nicest: perspective-correct attributes, fog per fragment.
}

void glFinish() {
    CANDELA_GL_OUTSIDE();
    s->flush();
}

void glFlush() {
    CANDELA_GL_OUTSIDE();
    s->flush();
}

const GLubyte* glGetString(GLenum name) {
    CANDELA_GL_OUTSIDE(nullptr);
    if (name < GL_VENDOR || name > GL_VERSION) {
        s->set_error(GL_INVALID_ENUM);
        return nullptr;
    }
    return reinterpret_cast<const GLubyte*>(s->strings[name - GL_VENDOR].c_str());
}

// ---- lights -------------------------------------------------------------------------------------

namespace {

// glLight with `n` values (1 for scalar calls, which accept only the scalar parameters).
void set_light(GLenum light, GLenum pname, const float* p, bool vector_call) {
    CANDELA_GL_OUTSIDE();
    int li = light_index(light);
    if (li < 0 || !p) {
        s->set_error(GL_INVALID_ENUM);
        return;
    }
    shading::GLLight& L = s->lights[li];
    const Mat4& mv = s->stacks[0].back();
    switch (pname) {
        case GL_SPOT_EXPONENT:
            if (p[0] < 0 || p[0] > 128) return s->set_error(GL_INVALID_VALUE);
            L.spot_exponent = p[0];
            return;
        case GL_SPOT_CUTOFF:
            if ((p[0] < 0 || p[0] > 90) && p[0] != 180) return s->set_error(GL_INVALID_VALUE);
            L.spot_cutoff_deg = p[0];
            return;
        case GL_CONSTANT_ATTENUATION:
        case GL_LINEAR_ATTENUATION:
        case GL_QUADRATIC_ATTENUATION:
            if (p[0] < 0) return s->set_error(GL_INVALID_VALUE);
            (pname == GL_CONSTANT_ATTENUATION ? L.kc
             : pname == GL_LINEAR_ATTENUATION ? L.kl
                                              : L.kq) = p[0];
            return;
        default:
            break;
    }
    if (!vector_call) return s->set_error(GL_INVALID_ENUM);
    switch (pname) {
        case GL_AMBIENT:
            L.ambient = Vec3f{p[0], p[1], p[2]};
            return;
        case GL_DIFFUSE:
            L.diffuse = Vec3f{p[0], p[1], p[2]};
            return;
        case GL_SPECULAR:
            L.specular = Vec3f{p[0], p[1], p[2]};
            return;
        // GL 2.1 §2.14.1: the position is transformed by the model-view current now, the spot
        // direction by its upper 3×3, and both are kept in eye coordinates.
        case GL_POSITION:
            L.position = mv * v4(p);
            return;
        case GL_SPOT_DIRECTION:
            L.spot_direction = transform_vector(mv, Vec3f{p[0], p[1], p[2]});
            return;
        default:
            s->set_error(GL_INVALID_ENUM);
            return;
    }
}

}  // namespace

void glLightf(GLenum light, GLenum pname, GLfloat param) { set_light(light, pname, &param, false); }
void glLightfv(GLenum light, GLenum pname, const GLfloat* params) {
    set_light(light, pname, params, true);
}
void glLighti(GLenum light, GLenum pname, GLint param) {
    float f = static_cast<float>(param);
    set_light(light, pname, &f, false);
}
void glLightiv(GLenum light, GLenum pname, const GLint* params) {
    if (!params) return set_light(light, pname, nullptr, true);
    float f[4];
    bool color = pname == GL_AMBIENT || pname == GL_DIFFUSE || pname == GL_SPECULAR;
    int n = pname == GL_POSITION || color ? 4 : pname == GL_SPOT_DIRECTION ? 3 : 1;
    for (int i = 0; i < n; ++i) f[i] = color ? int_to_float(params[i]) : float(params[i]);
    set_light(light, pname, f, true);
}

void glGetLightfv(GLenum light, GLenum pname, GLfloat* p) {
    CANDELA_GL_OUTSIDE();
    int li = light_index(light);
    if (li < 0 || !p) return s->set_error(GL_INVALID_ENUM);
    const shading::GLLight& L = s->lights[li];
    auto put3 = [&](Vec3f v, float w) { p[0] = v.x, p[1] = v.y, p[2] = v.z, p[3] = w; };
    switch (pname) {
        case GL_AMBIENT:
            put3(L.ambient, 1);
            return;
        case GL_DIFFUSE:
            put3(L.diffuse, 1);
            return;
        case GL_SPECULAR:
            put3(L.specular, 1);
            return;
        case GL_POSITION:
            put3(L.position.xyz(), L.position.w);
            return;
        case GL_SPOT_DIRECTION:
            p[0] = L.spot_direction.x, p[1] = L.spot_direction.y, p[2] = L.spot_direction.z;
            return;
        case GL_SPOT_EXPONENT:
            p[0] = L.spot_exponent;
            return;
        case GL_SPOT_CUTOFF:
            p[0] = L.spot_cutoff_deg;
            return;
        case GL_CONSTANT_ATTENUATION:
            p[0] = L.kc;
            return;
        case GL_LINEAR_ATTENUATION:
            p[0] = L.kl;
            return;
        case GL_QUADRATIC_ATTENUATION:
            p[0] = L.kq;
            return;
        default:
            s->set_error(GL_INVALID_ENUM);
            return;
    }
}

// ---- materials (allowed between glBegin and glEnd) ----------------------------------------------

namespace {

void set_material(GLenum face, GLenum pname, const float* p, bool vector_call) {
    Context::State* s = g_current;
    if (!s) return;
    int faces = face_mask(face);
    if (!faces || !p) return s->set_error(GL_INVALID_ENUM);
    if (pname == GL_SHININESS) {
        if (p[0] < 0 || p[0] > 128) return s->set_error(GL_INVALID_VALUE);
    } else if (!vector_call) {
        return s->set_error(GL_INVALID_ENUM);
    } else if (pname != GL_AMBIENT && pname != GL_DIFFUSE && pname != GL_SPECULAR &&
               pname != GL_EMISSION && pname != GL_AMBIENT_AND_DIFFUSE &&
               pname != GL_COLOR_INDEXES) {
        return s->set_error(GL_INVALID_ENUM);
    }
    for (int f = 0; f < 2; ++f) {
        if (!(faces & (1 << f))) continue;
        shading::GLMaterial& m = s->material[f];
        Vec3f c = pname == GL_SHININESS ? Vec3f{} : Vec3f{p[0], p[1], p[2]};
        // Mesa ignores glMaterial for the properties GL_COLOR_MATERIAL tracks.
        auto set = [&](GLenum which) { return !tracked(*s, f, which); };
        switch (pname) {
            case GL_AMBIENT:
                if (set(GL_AMBIENT)) m.ambient = c;
                break;
            case GL_DIFFUSE:
                if (set(GL_DIFFUSE)) m.diffuse = c, m.alpha = p[3];
                break;
            case GL_SPECULAR:
                if (set(GL_SPECULAR)) m.specular = c;
                break;
            case GL_EMISSION:
                if (set(GL_EMISSION)) m.emission = c;
                break;
            case GL_AMBIENT_AND_DIFFUSE:
                if (set(GL_AMBIENT)) m.ambient = c;
                if (set(GL_DIFFUSE)) m.diffuse = c, m.alpha = p[3];
                break;
            case GL_SHININESS:
                m.shininess = p[0];
                break;
            default:
                break;  // GL_COLOR_INDEXES: colour-index mode only
        }
    }
    s->material_changed = true;
}

}  // namespace

void glMaterialf(GLenum face, GLenum pname, GLfloat param) {
    set_material(face, pname, &param, false);
}
void glMaterialfv(GLenum face, GLenum pname, const GLfloat* params) {
    set_material(face, pname, params, true);
}
void glMateriali(GLenum face, GLenum pname, GLint param) {
    float f = static_cast<float>(param);
    set_material(face, pname, &f, false);
}
void glMaterialiv(GLenum face, GLenum pname, const GLint* params) {
    if (!params) return set_material(face, pname, nullptr, true);
    float f[4] = {0, 0, 0, 0};
    int n = pname == GL_SHININESS ? 1 : pname == GL_COLOR_INDEXES ? 3 : 4;
    for (int i = 0; i < n; ++i)
        f[i] = pname == GL_SHININESS || pname == GL_COLOR_INDEXES ? float(params[i])
                                                                  : int_to_float(params[i]);
    set_material(face, pname, f, true);
}

void glGetMaterialfv(GLenum face, GLenum pname, GLfloat* p) {
    CANDELA_GL_OUTSIDE();
    if ((face != GL_FRONT && face != GL_BACK) || !p) return s->set_error(GL_INVALID_ENUM);
    const shading::GLMaterial& m = s->material[face == GL_BACK ? 1 : 0];
    auto put3 = [&](Vec3f v, float w) { p[0] = v.x, p[1] = v.y, p[2] = v.z, p[3] = w; };
    switch (pname) {
        case GL_AMBIENT:
            put3(m.ambient, 1);
            return;
        case GL_DIFFUSE:
            put3(m.diffuse, m.alpha);
            return;
        case GL_SPECULAR:
            put3(m.specular, 1);
            return;
        case GL_EMISSION:
            put3(m.emission, 1);
            return;
        case GL_SHININESS:
            p[0] = m.shininess;
            return;
        default:
            s->set_error(GL_INVALID_ENUM);
            return;
    }
}

// ---- light model, colour material, shade model --------------------------------------------------

namespace {

void set_light_model(GLenum pname, const float* p, bool vector_call) {
    CANDELA_GL_OUTSIDE();
    if (!p) return s->set_error(GL_INVALID_ENUM);
    switch (pname) {
        case GL_LIGHT_MODEL_AMBIENT:
            if (!vector_call) return s->set_error(GL_INVALID_ENUM);
            s->global_ambient = Vec3f{p[0], p[1], p[2]};
            return;
        case GL_LIGHT_MODEL_LOCAL_VIEWER:
            s->local_viewer = p[0] != 0;
            return;
        case GL_LIGHT_MODEL_TWO_SIDE:
            s->two_side = p[0] != 0;
            return;
        case GL_LIGHT_MODEL_COLOR_CONTROL:
            if (p[0] != float(GL_SINGLE_COLOR) && p[0] != float(GL_SEPARATE_SPECULAR_COLOR))
                return s->set_error(GL_INVALID_ENUM);
            s->color_control = static_cast<GLenum>(p[0]);
            return;
        default:
            s->set_error(GL_INVALID_ENUM);
            return;
    }
}

}  // namespace

void glLightModelf(GLenum pname, GLfloat param) { set_light_model(pname, &param, false); }
void glLightModelfv(GLenum pname, const GLfloat* params) { set_light_model(pname, params, true); }
void glLightModeli(GLenum pname, GLint param) {
    float f = static_cast<float>(param);
    set_light_model(pname, &f, false);
}
void glLightModeliv(GLenum pname, const GLint* params) {
    if (!params) return set_light_model(pname, nullptr, true);
    float f[4];
    if (pname == GL_LIGHT_MODEL_AMBIENT)
        for (int i = 0; i < 4; ++i) f[i] = int_to_float(params[i]);
    else
        f[0] = static_cast<float>(params[0]);
    set_light_model(pname, f, true);
}

void glColorMaterial(GLenum face, GLenum mode) {
    CANDELA_GL_OUTSIDE();
    if (!face_mask(face) || !is_color_material_mode(mode)) return s->set_error(GL_INVALID_ENUM);
    s->color_material_face = face;
    s->color_material_mode = mode;
    update_color_material(*s);
}

void glShadeModel(GLenum mode) {
    CANDELA_GL_OUTSIDE();
    if (mode != GL_FLAT && mode != GL_SMOOTH) return s->set_error(GL_INVALID_ENUM);
    s->shade_model = mode;
}

// ---- rasterization state ------------------------------------------------------------------------

void glFrontFace(GLenum mode) {
    CANDELA_GL_OUTSIDE();
    if (mode != GL_CW && mode != GL_CCW) return s->set_error(GL_INVALID_ENUM);
    s->front_face = mode;
}

void glCullFace(GLenum mode) {
    CANDELA_GL_OUTSIDE();
    if (!face_mask(mode)) return s->set_error(GL_INVALID_ENUM);
    s->cull_mode = mode;
}

void glDepthMask(GLboolean flag) {
    CANDELA_GL_OUTSIDE();
    s->depth_mask = flag != GL_FALSE;
}

void glViewport(GLint x, GLint y, GLsizei width, GLsizei height) {
    CANDELA_GL_OUTSIDE();
    if (width < 0 || height < 0) return s->set_error(GL_INVALID_VALUE);
    s->viewport[0] = x;
    s->viewport[1] = y;
    s->viewport[2] = std::min<GLsizei>(width, kMaxTextureSize);  // GL_MAX_VIEWPORT_DIMS
    s->viewport[3] = std::min<GLsizei>(height, kMaxTextureSize);
}

void glClearColor(GLclampf r, GLclampf g, GLclampf b, GLclampf a) {
    CANDELA_GL_OUTSIDE();
    s->clear_color = clamp4(Vec4f{r, g, b, a});
}

void glClearDepth(GLclampd depth) {
    CANDELA_GL_OUTSIDE();
    s->clear_depth = std::clamp(static_cast<float>(depth), 0.0f, 1.0f);
}

void glClear(GLbitfield mask) {
    CANDELA_GL_OUTSIDE();
    constexpr GLbitfield kAll =
        GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT | GL_ACCUM_BUFFER_BIT;
    if (mask & ~kAll) return s->set_error(GL_INVALID_VALUE);
    s->flush();
    if (mask & GL_COLOR_BUFFER_BIT)
        std::fill(s->fb.color.begin(), s->fb.color.end(), s->clear_color);
    if (mask & GL_DEPTH_BUFFER_BIT)
        std::fill(s->fb.depth.begin(), s->fb.depth.end(), s->clear_depth);
}

// ---- fog ----------------------------------------------------------------------------------------

namespace {

void set_fog(GLenum pname, const float* p, bool vector_call) {
    CANDELA_GL_OUTSIDE();
    if (!p) return s->set_error(GL_INVALID_ENUM);
    switch (pname) {
        case GL_FOG_MODE: {
            GLenum m = static_cast<GLenum>(p[0]);
            if (float(m) != p[0] || (m != GL_LINEAR && m != GL_EXP && m != GL_EXP2))
                return s->set_error(GL_INVALID_ENUM);
            s->fog_mode = m;
            return;
        }
        case GL_FOG_DENSITY:
            if (p[0] < 0) return s->set_error(GL_INVALID_VALUE);
            s->fog_density = p[0];
            return;
        case GL_FOG_START:
            s->fog_start = p[0];
            return;
        case GL_FOG_END:
            s->fog_end = p[0];
            return;
        case GL_FOG_INDEX:
            return;  // colour-index mode only
        case GL_FOG_COORD_SRC:
            // Only the fragment depth |z_eye| is a fog coordinate here (no glFogCoord).
            if (p[0] != float(GL_FRAGMENT_DEPTH)) return s->set_error(GL_INVALID_ENUM);
            return;
        case GL_FOG_COLOR:
            if (!vector_call) return s->set_error(GL_INVALID_ENUM);
            s->fog_color = clamp4(v4(p));
            return;
        default:
            s->set_error(GL_INVALID_ENUM);
            return;
    }
}

}  // namespace

void glFogf(GLenum pname, GLfloat param) { set_fog(pname, &param, false); }
void glFogfv(GLenum pname, const GLfloat* params) { set_fog(pname, params, true); }
void glFogi(GLenum pname, GLint param) {
    float f = static_cast<float>(param);
    set_fog(pname, &f, false);
}
void glFogiv(GLenum pname, const GLint* params) {
    if (!params) return set_fog(pname, nullptr, true);
    float f[4];
    if (pname == GL_FOG_COLOR)
        for (int i = 0; i < 4; ++i) f[i] = int_to_float(params[i]);
    else
        f[0] = static_cast<float>(params[0]);
    set_fog(pname, f, true);
}

// ---- current attributes (allowed anywhere) ------------------------------------------------------

void glColor4f(GLfloat r, GLfloat g, GLfloat b, GLfloat a) {
    Context::State* s = g_current;
    if (!s) return;
    s->color = Vec4f{r, g, b, a};
    // While GL_COLOR_MATERIAL is on the colour goes on into the material too; between glBegin and
    // glEnd it is applied per vertex from the recorded colour instead.
    if (s->color_material && !s->in_begin) update_color_material(*s);
}
void glColor3f(GLfloat r, GLfloat g, GLfloat b) { glColor4f(r, g, b, 1); }
void glColor3fv(const GLfloat* v) {
    if (v) glColor4f(v[0], v[1], v[2], 1);
}
void glColor4fv(const GLfloat* v) {
    if (v) glColor4f(v[0], v[1], v[2], v[3]);
}
void glColor3ub(GLubyte r, GLubyte g, GLubyte b) { glColor4ub(r, g, b, 255); }
void glColor4ub(GLubyte r, GLubyte g, GLubyte b, GLubyte a) {
    glColor4f(r / 255.0f, g / 255.0f, b / 255.0f, a / 255.0f);
}

void glNormal3f(GLfloat x, GLfloat y, GLfloat z) {
    if (Context::State* s = g_current) s->normal = Vec3f{x, y, z};
}
void glNormal3fv(const GLfloat* v) {
    if (v) glNormal3f(v[0], v[1], v[2]);
}
void glTexCoord2f(GLfloat u, GLfloat v) {
    if (Context::State* s = g_current) s->texcoord = Vec4f{u, v, 0, 1};
}
void glTexCoord2fv(const GLfloat* v) {
    if (v) glTexCoord2f(v[0], v[1]);
}

// ---- matrices -----------------------------------------------------------------------------------

void glMatrixMode(GLenum mode) {
    CANDELA_GL_OUTSIDE();
    switch (mode) {
        case GL_MODELVIEW:
            s->matrix_mode = 0;
            return;
        case GL_PROJECTION:
            s->matrix_mode = 1;
            return;
        case GL_TEXTURE:
            s->matrix_mode = 2;
            return;
        default:
            s->set_error(GL_INVALID_ENUM);
            return;
    }
}

void glLoadIdentity() {
    CANDELA_GL_OUTSIDE();
    s->top() = Mat4::identity();
}

void glPushMatrix() {
    CANDELA_GL_OUTSIDE();
    const int max[3] = {kMaxModelviewDepth, kMaxProjectionDepth, kMaxTextureDepth};
    auto& st = s->stacks[s->matrix_mode];
    if (static_cast<int>(st.size()) >= max[s->matrix_mode]) return s->set_error(GL_STACK_OVERFLOW);
    st.push_back(st.back());
}

void glPopMatrix() {
    CANDELA_GL_OUTSIDE();
    auto& st = s->stacks[s->matrix_mode];
    if (st.size() <= 1) return s->set_error(GL_STACK_UNDERFLOW);
    st.pop_back();
}

void glMultMatrixf(const GLfloat* m) {
    CANDELA_GL_OUTSIDE();
    if (!m) return;
    s->top() = s->top() * Mat4::from_column_major(m);
}

void glLoadMatrixf(const GLfloat* m) {
    CANDELA_GL_OUTSIDE();
    if (!m) return;
    s->top() = Mat4::from_column_major(m);
}

void glTranslatef(GLfloat x, GLfloat y, GLfloat z) {
    CANDELA_GL_OUTSIDE();
    s->top() = s->top() * translate(Vec3f{x, y, z});
}

void glScalef(GLfloat x, GLfloat y, GLfloat z) {
    CANDELA_GL_OUTSIDE();
    s->top() = s->top() * scale(Vec3f{x, y, z});
}

void glRotatef(GLfloat angle_deg, GLfloat x, GLfloat y, GLfloat z) {
    CANDELA_GL_OUTSIDE();
    // As Mesa: an axis of (almost) zero length leaves the matrix as it is.
    if (std::sqrt(x * x + y * y + z * z) <= 1.0e-4f) return;
    s->top() = s->top() * rotate(radians(angle_deg), Vec3f{x, y, z});
}

void glFrustum(GLdouble l, GLdouble r, GLdouble b, GLdouble t, GLdouble n, GLdouble f) {
    CANDELA_GL_OUTSIDE();
    if (n <= 0 || f <= 0 || n == f || l == r || b == t) return s->set_error(GL_INVALID_VALUE);
    s->top() = s->top() * frustum(float(l), float(r), float(b), float(t), float(n), float(f));
}

void glOrtho(GLdouble l, GLdouble r, GLdouble b, GLdouble t, GLdouble n, GLdouble f) {
    CANDELA_GL_OUTSIDE();
    if (n == f || l == r || b == t) return s->set_error(GL_INVALID_VALUE);
    s->top() = s->top() * ortho(float(l), float(r), float(b), float(t), float(n), float(f));
}

void gluPerspective(GLdouble fovy, GLdouble aspect, GLdouble z_near, GLdouble z_far) {
    CANDELA_GL_OUTSIDE();
    // SGI GLU (libutil/project.c), computed in double as GLU does; degenerate input is ignored.
    double half = fovy / 2 * 3.14159265358979323846 / 180;
    double dz = z_far - z_near, sine = std::sin(half);
    if (dz == 0 || sine == 0 || aspect == 0) return;
    double cot = std::cos(half) / sine;
    Mat4 m;
    m.m[0][0] = float(cot / aspect);
    m.m[1][1] = float(cot);
    m.m[2][2] = float(-(z_far + z_near) / dz);
    m.m[2][3] = -1;
    m.m[3][2] = float(-2 * z_near * z_far / dz);
    m.m[3][3] = 0;
    s->top() = s->top() * m;
}

void gluLookAt(GLdouble ex, GLdouble ey, GLdouble ez, GLdouble cx, GLdouble cy, GLdouble cz,
               GLdouble ux, GLdouble uy, GLdouble uz) {
    CANDELA_GL_OUTSIDE();
    // SGI GLU: float vectors, the rotation multiplied on, then glTranslated(−eye).
    Vec3f forward = normalize(Vec3f{float(cx - ex), float(cy - ey), float(cz - ez)});
    Vec3f up{float(ux), float(uy), float(uz)};
    Vec3f side = normalize(cross(forward, up));
    up = cross(side, forward);
    Mat4 m;
    m.m[0][0] = side.x, m.m[1][0] = side.y, m.m[2][0] = side.z;
    m.m[0][1] = up.x, m.m[1][1] = up.y, m.m[2][1] = up.z;
    m.m[0][2] = -forward.x, m.m[1][2] = -forward.y, m.m[2][2] = -forward.z;
    s->top() = s->top() * m * translate(Vec3f{float(-ex), float(-ey), float(-ez)});
}

// ---- queries ------------------------------------------------------------------------------------

namespace {

// The values of a glGet parameter; false when pname is not one.
bool get_values(Context::State& s, GLenum pname, double* v, int* n) {
    auto mat = [&](const Mat4& m) {
        for (int i = 0; i < 16; ++i) v[i] = m.m[i / 4][i % 4];
        *n = 16;
    };
    auto vec = [&](Vec4f c, int k) {
        for (int i = 0; i < k; ++i) v[i] = c[i];
        *n = k;
    };
    auto one = [&](double x) {
        v[0] = x;
        *n = 1;
    };
    if (bool* flag = cap_flag(s, pname)) {
        one(*flag ? 1 : 0);
        return true;
    }
    switch (pname) {
        case GL_MODELVIEW_MATRIX:
            mat(s.stacks[0].back());
            return true;
        case GL_PROJECTION_MATRIX:
            mat(s.stacks[1].back());
            return true;
        case GL_TEXTURE_MATRIX:
            mat(s.stacks[2].back());
            return true;
        case GL_MODELVIEW_STACK_DEPTH:
            one(double(s.stacks[0].size()));
            return true;
        case GL_PROJECTION_STACK_DEPTH:
            one(double(s.stacks[1].size()));
            return true;
        case GL_TEXTURE_STACK_DEPTH:
            one(double(s.stacks[2].size()));
            return true;
        case GL_MAX_MODELVIEW_STACK_DEPTH:
            one(kMaxModelviewDepth);
            return true;
        case GL_MAX_PROJECTION_STACK_DEPTH:
            one(kMaxProjectionDepth);
            return true;
        case GL_MAX_TEXTURE_STACK_DEPTH:
            one(kMaxTextureDepth);
            return true;
        case GL_MATRIX_MODE: {
            const GLenum modes[3] = {GL_MODELVIEW, GL_PROJECTION, GL_TEXTURE};
            one(modes[s.matrix_mode]);
            return true;
        }
        case GL_VIEWPORT:
            for (int i = 0; i < 4; ++i) v[i] = s.viewport[i];
            *n = 4;
            return true;
        case GL_MAX_LIGHTS:
            one(kMaxLights);
            return true;
        case GL_MAX_TEXTURE_SIZE:
            one(kMaxTextureSize);
            return true;
        case GL_CURRENT_COLOR:
            vec(s.color, 4);
            return true;
        case GL_CURRENT_NORMAL:
            vec(Vec4f(s.normal, 0), 3);
            return true;
        case GL_CURRENT_TEXTURE_COORDS:
            vec(s.texcoord, 4);
            return true;
        case GL_COLOR_CLEAR_VALUE:
            vec(s.clear_color, 4);
            return true;
        case GL_DEPTH_CLEAR_VALUE:
            one(s.clear_depth);
            return true;
        case GL_DEPTH_WRITEMASK:
            one(s.depth_mask ? 1 : 0);
            return true;
        case GL_LIGHT_MODEL_AMBIENT:
            vec(Vec4f(s.global_ambient, 1), 4);
            return true;
        case GL_LIGHT_MODEL_LOCAL_VIEWER:
            one(s.local_viewer ? 1 : 0);
            return true;
        case GL_LIGHT_MODEL_TWO_SIDE:
            one(s.two_side ? 1 : 0);
            return true;
        case GL_LIGHT_MODEL_COLOR_CONTROL:
            one(s.color_control);
            return true;
        case GL_COLOR_MATERIAL_FACE:
            one(s.color_material_face);
            return true;
        case GL_COLOR_MATERIAL_PARAMETER:
            one(s.color_material_mode);
            return true;
        case GL_SHADE_MODEL:
            one(s.shade_model);
            return true;
        case GL_FRONT_FACE:
            one(s.front_face);
            return true;
        case GL_CULL_FACE_MODE:
            one(s.cull_mode);
            return true;
        case GL_FOG_MODE:
            one(s.fog_mode);
            return true;
        case GL_FOG_DENSITY:
            one(s.fog_density);
            return true;
        case GL_FOG_START:
            one(s.fog_start);
            return true;
        case GL_FOG_END:
            one(s.fog_end);
            return true;
        case GL_FOG_COLOR:
            vec(s.fog_color, 4);
            return true;
        case GL_TEXTURE_BINDING_2D:
            one(s.bound_texture);
            return true;
        case GL_PACK_ALIGNMENT:
            one(s.pack_alignment);
            return true;
        case GL_UNPACK_ALIGNMENT:
            one(s.unpack_alignment);
            return true;
        default:
            return false;
    }
}

}  // namespace

void glGetFloatv(GLenum pname, GLfloat* params) {
    CANDELA_GL_OUTSIDE();
    double v[16];
    int n = 0;
    if (!get_values(*s, pname, v, &n)) return s->set_error(GL_INVALID_ENUM);
    if (params)
        for (int i = 0; i < n; ++i) params[i] = static_cast<float>(v[i]);
}

void glGetIntegerv(GLenum pname, GLint* params) {
    CANDELA_GL_OUTSIDE();
    double v[16];
    int n = 0;
    if (!get_values(*s, pname, v, &n)) return s->set_error(GL_INVALID_ENUM);
    if (params)
        for (int i = 0; i < n; ++i) params[i] = static_cast<GLint>(std::lround(v[i]));
}

void glGetBooleanv(GLenum pname, GLboolean* params) {
    CANDELA_GL_OUTSIDE();
    double v[16];
    int n = 0;
    if (!get_values(*s, pname, v, &n)) return s->set_error(GL_INVALID_ENUM);
    if (params)
        for (int i = 0; i < n; ++i) params[i] = v[i] != 0 ? GL_TRUE : GL_FALSE;
}

}  // namespace candela::gl
