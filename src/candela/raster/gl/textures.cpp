// Texture objects (GL 2.1 §3.8: glGenTextures, glBindTexture, glTexImage2D, glTexParameter,
// texture completeness), the texture environment, and pixel transfer (glPixelStorei,
// glReadPixels). Texels are stored as GL's 8-bit internal formats hold them: c = round(255·v)/255.
#include <cmath>
#include <cstring>

#include "candela/raster/gl/state.h"

namespace candela::gl {

namespace {

#define CANDELA_GL_OUTSIDE(ret)             \
    Context::State* s = current_state();    \
    if (!s) return ret;                     \
    if (s->in_begin) {                      \
        s->set_error(GL_INVALID_OPERATION); \
        return ret;                         \
    }

// The base internal format an internal format names (GL 2.1 Table 3.15–3.16), or 0.
GLint base_format(GLint internal) {
    switch (internal) {
        case 1:
        case GL_LUMINANCE:
            return GL_LUMINANCE;
        case 2:
        case GL_LUMINANCE_ALPHA:
            return GL_LUMINANCE_ALPHA;
        case 3:
        case GL_RGB:
        case GL_RGB8:
            return GL_RGB;
        case 4:
        case GL_RGBA:
        case GL_RGBA8:
            return GL_RGBA;
        case GL_ALPHA:
            return GL_ALPHA;
        default:
            return 0;
    }
}

int components(GLenum format) {
    switch (format) {
        case GL_RGBA:
        case GL_BGRA:
            return 4;
        case GL_RGB:
            return 3;
        case GL_LUMINANCE_ALPHA:
            return 2;
        case GL_LUMINANCE:
        case GL_ALPHA:
            return 1;
        default:
            return 0;
    }
}

inline float unorm8(float v) { return std::nearbyint(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f; }

raster::TextureFilter to_filter(GLenum f) {
    switch (f) {
        case GL_NEAREST:
            return raster::TextureFilter::kNearest;
        case GL_LINEAR:
            return raster::TextureFilter::kLinear;
        case GL_NEAREST_MIPMAP_NEAREST:
            return raster::TextureFilter::kNearestMipmapNearest;
        case GL_LINEAR_MIPMAP_NEAREST:
            return raster::TextureFilter::kLinearMipmapNearest;
        case GL_NEAREST_MIPMAP_LINEAR:
            return raster::TextureFilter::kNearestMipmapLinear;
        default:
            return raster::TextureFilter::kLinearMipmapLinear;
    }
}

raster::TextureWrap to_wrap(GLenum w) {
    switch (w) {
        case GL_CLAMP:
            return raster::TextureWrap::kClamp;
        case GL_CLAMP_TO_EDGE:
            return raster::TextureWrap::kClampToEdge;
        case GL_MIRRORED_REPEAT:
            return raster::TextureWrap::kMirroredRepeat;
        default:
            return raster::TextureWrap::kRepeat;
    }
}

inline bool is_mipmap_filter(GLenum f) { return f != GL_NEAREST && f != GL_LINEAR; }

// GL 2.1 §3.8.10: the texture is complete when level 0 exists and, for a mip-map minification
// filter, every level down to 1×1 has the halved size and the same internal format.
void rebuild(TextureObject& t) {
    t.dirty = false;
    t.sampler = raster::MipTexture{};
    const TextureObject::Level& l0 = t.levels[0];
    if (l0.width <= 0 || l0.height <= 0) return;
    int count = 1;
    if (is_mipmap_filter(t.min_filter)) {
        int w = l0.width, h = l0.height;
        while (w > 1 || h > 1) {
            w = std::max(1, w / 2);
            h = std::max(1, h / 2);
            if (count >= kMaxTextureLevels) return;
            const TextureObject::Level& l = t.levels[count];
            if (l.width != w || l.height != h || l.internal_format != l0.internal_format) return;
            ++count;
        }
    }
    for (int i = 0; i < count; ++i) {
        raster::MipLevel m;
        m.width = t.levels[i].width;
        m.height = t.levels[i].height;
        m.texels = t.levels[i].texels;
        t.sampler.levels.push_back(std::move(m));
    }
    t.sampler.min_filter = to_filter(t.min_filter);
    t.sampler.mag_filter = to_filter(t.mag_filter);
    t.sampler.wrap_s = to_wrap(t.wrap_s);
    t.sampler.wrap_t = to_wrap(t.wrap_t);
    t.sampler.border = t.border;
}

}  // namespace

const raster::MipTexture* Context::State::active_texture() {
    if (!texture_2d) return nullptr;
    auto it = textures.find(bound_texture);
    if (it == textures.end()) return nullptr;
    TextureObject& t = it->second;
    if (t.dirty) {
        flush();  // the batch may point at the old sampler
        rebuild(t);
    }
    return t.sampler.empty() ? nullptr : &t.sampler;
}

void glGenTextures(GLsizei n, GLuint* names) {
    CANDELA_GL_OUTSIDE();
    if (n < 0) return s->set_error(GL_INVALID_VALUE);
    if (!names) return;
    for (GLsizei i = 0; i < n; ++i) {
        while (s->textures.count(s->next_texture_name)) ++s->next_texture_name;
        names[i] = s->next_texture_name;
        s->textures[names[i]];
        ++s->next_texture_name;
    }
}

void glDeleteTextures(GLsizei n, const GLuint* names) {
    CANDELA_GL_OUTSIDE();
    if (n < 0) return s->set_error(GL_INVALID_VALUE);
    if (!names) return;
    s->flush();
    for (GLsizei i = 0; i < n; ++i) {
        if (names[i] == 0) continue;
        s->textures.erase(names[i]);
        if (s->bound_texture == names[i]) s->bound_texture = 0;
    }
}

void glBindTexture(GLenum target, GLuint name) {
    CANDELA_GL_OUTSIDE();
    if (target != GL_TEXTURE_2D) return s->set_error(GL_INVALID_ENUM);
    s->textures[name];
    s->bound_texture = name;
}

GLboolean glIsTexture(GLuint name) {
    CANDELA_GL_OUTSIDE(GL_FALSE);
    return name != 0 && s->textures.count(name) ? GL_TRUE : GL_FALSE;
}

void glTexImage2D(GLenum target, GLint level, GLint internal_format, GLsizei width, GLsizei height,
                  GLint border, GLenum format, GLenum type, const GLvoid* pixels) {
    CANDELA_GL_OUTSIDE();
    if (target != GL_TEXTURE_2D) return s->set_error(GL_INVALID_ENUM);
    const int nc = components(format);
    if (nc == 0 || (type != GL_UNSIGNED_BYTE && type != GL_FLOAT))
        return s->set_error(GL_INVALID_ENUM);
    const GLint base = base_format(internal_format);
    if (level < 0 || level >= kMaxTextureLevels || base == 0 || border != 0 || width < 0 ||
        height < 0 || width > (kMaxTextureSize >> level) || height > (kMaxTextureSize >> level))
        return s->set_error(GL_INVALID_VALUE);
    s->flush();
    TextureObject& t = s->textures[s->bound_texture];
    TextureObject::Level& l = t.levels[level];
    l.width = width;
    l.height = height;
    l.internal_format = base;
    l.texels.assign(size_t(width) * height, Vec4f{0, 0, 0, 1});
    t.dirty = true;
    if (!pixels) return;
    const size_t type_size = type == GL_FLOAT ? 4 : 1;
    size_t row_bytes = size_t(width) * nc * type_size;
    const size_t a = size_t(s->unpack_alignment);
    row_bytes = (row_bytes + a - 1) / a * a;
    const auto* bytes = static_cast<const unsigned char*>(pixels);
    for (int y = 0; y < height; ++y) {
        const unsigned char* row = bytes + row_bytes * y;
        for (int x = 0; x < width; ++x) {
            float c[4];
            for (int k = 0; k < nc; ++k) {
                size_t i = size_t(x) * nc + k;
                if (type == GL_FLOAT) {
                    float f;
                    std::memcpy(&f, row + i * 4, 4);
                    c[k] = f;
                } else {
                    c[k] = row[i] / 255.0f;
                }
            }
            // The source pixel as RGBA (GL 2.1 §3.6.4, Table 3.15): L → (L,L,L,1), A → (0,0,0,A).
            Vec4f p;
            switch (format) {
                case GL_RGBA:
                    p = Vec4f{c[0], c[1], c[2], c[3]};
                    break;
                case GL_BGRA:
                    p = Vec4f{c[2], c[1], c[0], c[3]};
                    break;
                case GL_RGB:
                    p = Vec4f{c[0], c[1], c[2], 1};
                    break;
                case GL_LUMINANCE_ALPHA:
                    p = Vec4f{c[0], c[0], c[0], c[1]};
                    break;
                case GL_LUMINANCE:
                    p = Vec4f{c[0], c[0], c[0], 1};
                    break;
                default:
                    p = Vec4f{0, 0, 0, c[0]};
                    break;  // GL_ALPHA
            }
            // The texel as the internal format keeps it, expanded for GL_MODULATE: absent colour
            // components act as 1 (alpha textures keep the fragment colour), absent alpha as 1.
            Vec4f q;
            switch (base) {
                case GL_RGBA:
                    q = p;
                    break;
                case GL_RGB:
                    q = Vec4f{p.x, p.y, p.z, 1};
                    break;
                case GL_LUMINANCE_ALPHA:
                    q = Vec4f{p.x, p.x, p.x, p.w};
                    break;
                case GL_LUMINANCE:
                    q = Vec4f{p.x, p.x, p.x, 1};
                    break;
                default:
                    q = Vec4f{1, 1, 1, p.w};
                    break;  // GL_ALPHA
            }
            l.texels[size_t(y) * width + x] =
                Vec4f{unorm8(q.x), unorm8(q.y), unorm8(q.z), unorm8(q.w)};
        }
    }
}

namespace {

void set_tex_parameter(GLenum target, GLenum pname, const float* p, bool vector_call) {
    CANDELA_GL_OUTSIDE();
    if (target != GL_TEXTURE_2D || !p) return s->set_error(GL_INVALID_ENUM);
    TextureObject& t = s->textures[s->bound_texture];
    const GLenum v = static_cast<GLenum>(p[0]);
    switch (pname) {
        case GL_TEXTURE_MIN_FILTER:
            if (v != GL_NEAREST && v != GL_LINEAR && v != GL_NEAREST_MIPMAP_NEAREST &&
                v != GL_LINEAR_MIPMAP_NEAREST && v != GL_NEAREST_MIPMAP_LINEAR &&
                v != GL_LINEAR_MIPMAP_LINEAR)
                return s->set_error(GL_INVALID_ENUM);
            s->flush();
            t.min_filter = v;
            break;
        case GL_TEXTURE_MAG_FILTER:
            if (v != GL_NEAREST && v != GL_LINEAR) return s->set_error(GL_INVALID_ENUM);
            s->flush();
            t.mag_filter = v;
            break;
        case GL_TEXTURE_WRAP_S:
        case GL_TEXTURE_WRAP_T:
            if (v != GL_REPEAT && v != GL_CLAMP && v != GL_CLAMP_TO_EDGE && v != GL_MIRRORED_REPEAT)
                return s->set_error(GL_INVALID_ENUM);
            s->flush();
            (pname == GL_TEXTURE_WRAP_S ? t.wrap_s : t.wrap_t) = v;
            break;
        case GL_TEXTURE_BORDER_COLOR:
            if (!vector_call) return s->set_error(GL_INVALID_ENUM);
            s->flush();
            t.border = shading::clamp_color(Vec4f{p[0], p[1], p[2], p[3]});
            break;
        default:
            return s->set_error(GL_INVALID_ENUM);
    }
    t.dirty = true;
}

}  // namespace

void glTexParameteri(GLenum target, GLenum pname, GLint param) {
    float f = static_cast<float>(param);
    set_tex_parameter(target, pname, &f, false);
}
void glTexParameterf(GLenum target, GLenum pname, GLfloat param) {
    set_tex_parameter(target, pname, &param, false);
}
void glTexParameterfv(GLenum target, GLenum pname, const GLfloat* params) {
    set_tex_parameter(target, pname, params, true);
}

void glTexEnvi(GLenum target, GLenum pname, GLint param) {
    CANDELA_GL_OUTSIDE();
    if (target != GL_TEXTURE_ENV || pname != GL_TEXTURE_ENV_MODE)
        return s->set_error(GL_INVALID_ENUM);
    // GL_DECAL and GL_BLEND are not implemented; they are refused rather than drawn wrongly.
    if (param != GL_MODULATE && param != GL_REPLACE) return s->set_error(GL_INVALID_ENUM);
    s->tex_env_mode = static_cast<GLenum>(param);
}
void glTexEnvf(GLenum target, GLenum pname, GLfloat param) {
    glTexEnvi(target, pname, static_cast<GLint>(param));
}

void glPixelStorei(GLenum pname, GLint param) {
    CANDELA_GL_OUTSIDE();
    if (pname != GL_PACK_ALIGNMENT && pname != GL_UNPACK_ALIGNMENT)
        return s->set_error(GL_INVALID_ENUM);
    if (param != 1 && param != 2 && param != 4 && param != 8) return s->set_error(GL_INVALID_VALUE);
    (pname == GL_PACK_ALIGNMENT ? s->pack_alignment : s->unpack_alignment) = param;
}

void glReadPixels(GLint x, GLint y, GLsizei width, GLsizei height, GLenum format, GLenum type,
                  GLvoid* pixels) {
    CANDELA_GL_OUTSIDE();
    if (width < 0 || height < 0) return s->set_error(GL_INVALID_VALUE);
    if ((format != GL_RGBA && format != GL_RGB) || (type != GL_UNSIGNED_BYTE && type != GL_FLOAT))
        return s->set_error(GL_INVALID_ENUM);
    if (!pixels) return;
    s->flush();
    const int nc = format == GL_RGBA ? 4 : 3;
    const size_t type_size = type == GL_FLOAT ? 4 : 1;
    size_t row_bytes = size_t(width) * nc * type_size;
    const size_t a = size_t(s->pack_alignment);
    row_bytes = (row_bytes + a - 1) / a * a;
    auto* out = static_cast<unsigned char*>(pixels);
    const raster::Framebuffer& fb = s->fb;
    for (int j = 0; j < height; ++j) {
        int64_t fy = int64_t(y) + j;
        if (fy < 0 || fy >= fb.height) continue;
        unsigned char* row = out + row_bytes * j;
        for (int i = 0; i < width; ++i) {
            int64_t fx = int64_t(x) + i;
            if (fx < 0 || fx >= fb.width) continue;
            const Vec4f& c = fb.color[fb.index(int(fx), int(fy), 0)];
            for (int k = 0; k < nc; ++k) {
                float v = std::clamp(c[k], 0.0f, 1.0f);
                size_t o = (size_t(i) * nc + k) * type_size;
                if (type == GL_FLOAT) {
                    std::memcpy(row + o, &v, 4);
                } else {
                    // c·255 rounded to nearest, half to even (the default rounding mode), as Mesa.
                    row[o] = static_cast<unsigned char>(std::nearbyint(v * 255.0f));
                }
            }
        }
    }
}

}  // namespace candela::gl
