#include "candela/io/gltf.h"

// As in tiny_gltf_impl.cpp: tinygltf without its stb_image loader (images are decoded here).
#define TINYGLTF_NO_STB_IMAGE
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <tuple>

#include "candela/core/error.h"
#include "candela/core/excerpt.h"
#include "candela/io/files.h"
#include "candela/io/image.h"
#include "candela/io/load.h"
#include "candela/scene/mesh_ops.h"

namespace candela::io {

namespace fs = std::filesystem;

namespace {

std::string trim(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
    return s;
}

// One "[...]" item per line of tinygltf's messages, joined with "; ".
std::string one_line(const std::string& s) {
    std::string out;
    for (char c : trim(s)) out += c == '\n' ? std::string("; ") : std::string(1, c);
    return out;
}

// glTF 2.0 §3.6.2.2 (accessor data types).
int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        case TINYGLTF_TYPE_MAT2:
            return 4;
        case TINYGLTF_TYPE_MAT3:
            return 9;
        case TINYGLTF_TYPE_MAT4:
            return 16;
    }
    return 0;
}

int component_size(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
    }
    return 0;
}

// One component as float; normalized integers map to [0, 1] or [−1, 1] (glTF 2.0 §3.11,
// "Animations" table of the normalization equations: f = max(c / (2^(b−1) − 1), −1) for signed).
float decode_component(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            float v = float(p[0]);
            return normalized ? v / 255.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            float v = float(int8_t(p[0]));
            return normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t u;
            std::memcpy(&u, p, 2);
            return normalized ? float(u) / 65535.0f : float(u);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t s;
            std::memcpy(&s, p, 2);
            return normalized ? std::max(float(s) / 32767.0f, -1.0f) : float(s);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t u;
            std::memcpy(&u, p, 4);
            return normalized ? float(double(u) / 4294967295.0) : float(u);
        }
    }
    return 0;
}

uint32_t decode_index(const unsigned char* p, int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t u;
            std::memcpy(&u, p, 2);
            return u;
        }
        default: {
            uint32_t u;
            std::memcpy(&u, p, 4);
            return u;
        }
    }
}

// A node's local transform: its matrix, or T·R·S (glTF 2.0 §3.5.3) with R from the unit
// quaternion (x, y, z, w) (Shoemake 1985).
Mat4 node_matrix(const tinygltf::Node& n) {
    Mat4 m;
    if (n.matrix.size() == 16) {
        float v[16];
        for (int i = 0; i < 16; ++i) v[i] = float(n.matrix[i]);
        return Mat4::from_column_major(v);
    }
    if (n.translation.size() == 3)
        m = translate(
            Vec3f(float(n.translation[0]), float(n.translation[1]), float(n.translation[2])));
    if (n.rotation.size() == 4) {
        double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
        double len = std::sqrt(x * x + y * y + z * z + w * w);
        if (len > 0) {
            x /= len, y /= len, z /= len, w /= len;
            Mat4 r;
            r(0, 0) = float(1 - 2 * (y * y + z * z));
            r(0, 1) = float(2 * (x * y - z * w));
            r(0, 2) = float(2 * (x * z + y * w));
            r(1, 0) = float(2 * (x * y + z * w));
            r(1, 1) = float(1 - 2 * (x * x + z * z));
            r(1, 2) = float(2 * (y * z - x * w));
            r(2, 0) = float(2 * (x * z - y * w));
            r(2, 1) = float(2 * (y * z + x * w));
            r(2, 2) = float(1 - 2 * (x * x + y * y));
            m = m * r;
        }
    }
    if (n.scale.size() == 3)
        m = m * scale(Vec3f(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
    return m;
}

float determinant3(const Mat4& m) {
    return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
           m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

double number(const tinygltf::Value& obj, const char* key, double fallback) {
    if (!obj.IsObject() || !obj.Has(key)) return fallback;
    const tinygltf::Value& v = obj.Get(key);
    return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

const tinygltf::Value* extension(const tinygltf::ExtensionMap& ext, const char* name) {
    auto it = ext.find(name);
    return it == ext.end() ? nullptr : &it->second;
}

Vec3f vec3(const std::vector<double>& v, Vec3f fallback) {
    if (v.size() < 3) return fallback;
    return {float(v[0]), float(v[1]), float(v[2])};
}

// The OpenGL spot exponent whose cosᵉ falloff crosses ½ where glTF's smooth falloff does.
// KHR_lights_punctual: scale = clamp((cos θ − cos outer)/(cos inner − cos outer), 0, 1)², which
// is ½ at cos θ½ = cos outer + (cos inner − cos outer)/√2; e = ln ½ / ln cos θ½, in GL's [0, 128].
float spot_exponent(double inner, double outer) {
    double co = std::cos(outer), ci = std::cos(std::min(inner, outer));
    double c_half = co + (ci - co) / std::sqrt(2.0);
    if (!(c_half < 1.0) || ci - co < 1e-6) return 0;
    return float(std::clamp(std::log(0.5) / std::log(c_half), 0.0, 128.0));
}

class Importer {
public:
    Importer(scene::Scene& scene, std::string path, const Mat4& world, int material_override)
        : scene_(scene), path_(std::move(path)), world_(world), override_(material_override) {}

    GltfImport run() {
        load();
        int si = model_.defaultScene >= 0 ? model_.defaultScene : 0;
        std::vector<int> roots;
        if (model_.scenes.empty()) {
            // No scene: the spec leaves rendering to the application; take every root node.
            std::vector<bool> child(model_.nodes.size(), false);
            for (const tinygltf::Node& n : model_.nodes)
                for (int c : n.children)
                    if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
            for (size_t i = 0; i < child.size(); ++i)
                if (!child[i]) roots.push_back(int(i));
        } else {
            if (size_t(si) >= model_.scenes.size())
                fail("the default scene " + std::to_string(si) + " does not exist (" +
                     std::to_string(model_.scenes.size()) + " scenes)");
            roots = model_.scenes[size_t(si)].nodes;
        }
        std::vector<bool> on_path(model_.nodes.size(), false);
        for (int r : roots) visit(r, world_, on_path);
        if (repaired_meshes_ > 0)
            warn(path_ + ": " + std::to_string(repaired_meshes_) + " mesh primitive(s) repaired: " +
                 "removed " + std::to_string(repaired_.degenerate_triangles) +
                 " degenerate triangle(s), replaced " + std::to_string(repaired_.bad_normals) +
                 " bad normal(s)");
        if (skipped_modes_ > 0)
            warn(path_ + ": skipped " + std::to_string(skipped_modes_) +
                 " primitive(s) that are not TRIANGLES (points, lines, strips and fans are not "
                 "drawn)");
        if (uv1_textures_ > 0)
            warn(path_ + ": " + std::to_string(uv1_textures_) +
                 " texture reference(s) use TEXCOORD_1; Candela's renderers read them with "
                 "TEXCOORD_0");
        if (result_.camera) {
            // look_at sets the thin lens's focus distance: the model's centre along the view,
            // or one unit ahead; an infinite far plane (zfar absent) covers the whole model.
            scene::Camera& c = *result_.camera;
            const Vec3f forward = normalize(c.look_at - c.position);
            const Bounds3f b = scene_.world_bounds();
            if (!b.empty()) {
                c.look_at =
                    c.position + forward * std::max(1.0f, dot(b.center() - c.position, forward));
                if (camera_far_missing_)
                    c.z_far = std::max(
                        c.z_far, 2 * (length(b.center() - c.position) + length(b.diagonal())));
            }
        }
        return result_;
    }

private:
    [[noreturn]] void fail(const std::string& what) const { throw Error(path_, 0, 0, what); }

    // tinygltf's image callback, which decodes nothing. tinygltf calls it while it parses, before
    // Candela has checked anything: for an image in a buffer view with the view's offset and
    // length straight from the JSON, unchecked against the buffer (a crafted view would have
    // stb_image read past the buffer's end). Those are left for texture(), which reads them
    // once view_bytes has checked the view; the bytes of a data URI or an external file, which
    // tinygltf read itself, are kept to be decoded, with the pixel budget, on first use.
    static bool keep_encoded_image(tinygltf::Image* image, int index, std::string*, std::string*,
                                   int, int, const unsigned char* bytes, int size, void* user) {
        if (image->bufferView >= 0) return true;
        auto& encoded = *static_cast<std::map<int, std::vector<unsigned char>>*>(user);
        if (bytes && size > 0) encoded[index].assign(bytes, bytes + size);
        return true;
    }

    // tinygltf's file reader, for the model, its buffers and its images: a folder or a device is
    // refused by name (tinygltf's own reader takes a folder's size as 2^63 bytes and throws
    // std::bad_alloc).
    static bool read_whole_file(std::vector<unsigned char>* out, std::string* err,
                                const std::string& path, void*) {
        try {
            *out = read_file_bytes(path, "file");
            if (!out->empty()) return true;
            if (err)
                *err += "File is empty: " + excerpt(path, 255) + "\n";  // tinygltf reads byte 0
            return false;
        } catch (const Error& e) {
            if (err) *err += e.what() + std::string("\n");
            return false;
        }
    }

    void load() {
        if (std::string p = file_problem(path_); !p.empty()) fail("glTF file " + p);
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(&Importer::keep_encoded_image, &encoded_images_);
        loader.SetFsCallbacks({&tinygltf::FileExists, &tinygltf::ExpandFilePath,
                               &Importer::read_whole_file, &tinygltf::WriteWholeFile, nullptr});
        std::string err, warnings;
        std::string ext = fs::path(path_).extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model_, &err, &warnings, path_)
                                : loader.LoadASCIIFromFile(&model_, &err, &warnings, path_);
        if (!ok) {
            std::string msg = one_line(err);
            if (!trim(warnings).empty()) msg += (msg.empty() ? "" : "; ") + one_line(warnings);
            fail("cannot read glTF: " +
                 (msg.empty() ? std::string("unknown error") : excerpt(msg, 400)));
        }
        warnings_ = one_line(warnings);
        // glTF 2.0 §3.12: a required extension the loader does not know makes the asset
        // unloadable; an unknown optional one is ignored, with a warning.
        static const std::set<std::string> supported = {
            "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_transmission",
            "KHR_materials_ior", "KHR_texture_transform"};
        for (const std::string& e : model_.extensionsRequired)
            if (!supported.count(e))
                fail("requires the extension " + excerpt(e) + ", which Candela does not support");
        std::string ignored;
        for (const std::string& e : model_.extensionsUsed)
            if (!supported.count(e)) ignored += (ignored.empty() ? "" : ", ") + e;
        if (!ignored.empty())
            warn(path_ + ": extensions not supported, ignored: " + excerpt(ignored, 400));
    }

    // ---- accessors ------------------------------------------------------------------------

    struct View {
        const unsigned char* data = nullptr;  // first element; null = all zeros (no bufferView)
        size_t stride = 0, count = 0;
        int ncomp = 0, component_type = 0;
        bool normalized = false;
    };

    std::string accessor_name(int a) const { return "accessor " + std::to_string(a); }

    // The bytes of `count` elements of `ncomp` components in buffer view `bv` from `offset`, all
    // checked: offset + (count − 1)·stride + element ≤ view length, view end ≤ buffer length.
    const unsigned char* view_bytes(int bv, size_t offset, size_t count, size_t element,
                                    size_t* stride, const std::string& who) const {
        if (bv < 0 || size_t(bv) >= model_.bufferViews.size())
            fail(who + ": buffer view " + std::to_string(bv) + " does not exist (" +
                 std::to_string(model_.bufferViews.size()) + " buffer views)");
        const tinygltf::BufferView& v = model_.bufferViews[size_t(bv)];
        const std::string vname = "buffer view " + std::to_string(bv);
        if (v.buffer < 0 || size_t(v.buffer) >= model_.buffers.size())
            fail(vname + ": buffer " + std::to_string(v.buffer) + " does not exist");
        const std::vector<unsigned char>& buf = model_.buffers[size_t(v.buffer)].data;
        if (v.byteOffset > buf.size() || v.byteLength > buf.size() - v.byteOffset)
            fail(who + ": " + vname + " (offset " + std::to_string(v.byteOffset) + ", length " +
                 std::to_string(v.byteLength) + ") runs past the end of buffer " +
                 std::to_string(v.buffer) + " (" + std::to_string(buf.size()) + " bytes)");
        size_t s = v.byteStride ? v.byteStride : element;
        if (s < element)
            fail(who + ": byteStride " + std::to_string(s) + " of " + vname +
                 " is smaller than an element (" + std::to_string(element) + " bytes)");
        *stride = s;
        if (count == 0) return buf.data() + v.byteOffset;
        const size_t len = v.byteLength;
        bool fits =
            offset <= len && element <= len - offset && (count - 1) <= (len - offset - element) / s;
        if (!fits)
            fail(who + " (offset " + std::to_string(offset) + ", " + std::to_string(count) +
                 " elements of " + std::to_string(element) + " bytes, stride " + std::to_string(s) +
                 ") runs past the end of " + vname + " (" + std::to_string(len) + " bytes)");
        return buf.data() + v.byteOffset + offset;
    }

    View view(int a) const {
        if (a < 0 || size_t(a) >= model_.accessors.size())
            fail(accessor_name(a) + " does not exist (" + std::to_string(model_.accessors.size()) +
                 " accessors)");
        const tinygltf::Accessor& acc = model_.accessors[size_t(a)];
        View out;
        out.ncomp = component_count(acc.type);
        int cs = component_size(acc.componentType);
        if (out.ncomp == 0 || cs == 0)
            fail(accessor_name(a) + " has an invalid type or component type");
        out.component_type = acc.componentType;
        out.normalized = acc.normalized;
        out.count = acc.count;
        const size_t element = size_t(out.ncomp) * size_t(cs);
        if (acc.bufferView >= 0) {
            out.data = view_bytes(acc.bufferView, acc.byteOffset, acc.count, element, &out.stride,
                                  accessor_name(a));
        } else if (acc.count > kMaxUnbackedCount) {
            // No buffer view: zeros (glTF 2.0 §3.6.2.3), maybe with sparse values. Nothing bounds
            // the count but good sense; refuse to allocate gigabytes of zeros.
            fail(accessor_name(a) + " has no buffer view and a count of " +
                 std::to_string(acc.count) + " (more than " + std::to_string(kMaxUnbackedCount) +
                 ")");
        }
        return out;
    }

    // Reads accessor `a` as floats, `want` components per element (which must match its
    // type), with sparse substitution (glTF 2.0 §3.6.2.3).
    std::vector<float> floats(int a, int want, const std::string& what) const {
        View v = view(a);
        if (v.ncomp != want)
            fail(what + " (" + accessor_name(a) + ") has " + std::to_string(v.ncomp) +
                 " components, expected " + std::to_string(want));
        const int cs = component_size(v.component_type);
        std::vector<float> out(v.count * size_t(want), 0.0f);
        if (v.data) {
            for (size_t i = 0; i < v.count; ++i)
                for (int c = 0; c < want; ++c)
                    out[i * size_t(want) + size_t(c)] = decode_component(
                        v.data + i * v.stride + size_t(c * cs), v.component_type, v.normalized);
        }
        const tinygltf::Accessor& acc = model_.accessors[size_t(a)];
        if (acc.sparse.isSparse) {
            const std::string who = accessor_name(a) + " (sparse)";
            if (acc.sparse.count < 0 || size_t(acc.sparse.count) > v.count)
                fail(who + ": sparse count " + std::to_string(acc.sparse.count) +
                     " exceeds the accessor count " + std::to_string(v.count));
            size_t n = size_t(acc.sparse.count);
            int ict = acc.sparse.indices.componentType;
            int ics = component_size(ict);
            if (ics == 0 || ict == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                ict == TINYGLTF_COMPONENT_TYPE_BYTE || ict == TINYGLTF_COMPONENT_TYPE_SHORT)
                fail(who + ": invalid index component type");
            size_t istride, vstride;
            const size_t element = size_t(want) * size_t(cs);
            const unsigned char* ip = view_bytes(acc.sparse.indices.bufferView,
                                                 size_t(std::max(0, acc.sparse.indices.byteOffset)),
                                                 n, size_t(ics), &istride, who + " indices");
            const unsigned char* vp = view_bytes(acc.sparse.values.bufferView,
                                                 size_t(std::max(0, acc.sparse.values.byteOffset)),
                                                 n, element, &vstride, who + " values");
            istride = size_t(ics), vstride = element;  // sparse arrays are tightly packed
            for (size_t k = 0; k < n; ++k) {
                uint32_t idx = decode_index(ip + k * istride, ict);
                if (idx >= v.count)
                    fail(who + ": index " + std::to_string(idx) + " is past the accessor count " +
                         std::to_string(v.count));
                for (int c = 0; c < want; ++c)
                    out[size_t(idx) * size_t(want) + size_t(c)] = decode_component(
                        vp + k * vstride + size_t(c * cs), v.component_type, v.normalized);
            }
        }
        return out;
    }

    std::vector<uint32_t> indices(int a, const std::string& what) const {
        View v = view(a);
        const tinygltf::Accessor& acc = model_.accessors[size_t(a)];
        if (v.ncomp != 1 || !(v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                              v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                              v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
            fail(what + " (" + accessor_name(a) + ") must be SCALAR unsigned byte, short or int");
        if (acc.sparse.isSparse || !v.data) {
            std::vector<float> f = floats(a, 1, what);  // exact below 2^24 — enough for indices
            return std::vector<uint32_t>(f.begin(), f.end());
        }
        std::vector<uint32_t> out(v.count);
        for (size_t i = 0; i < v.count; ++i)
            out[i] = decode_index(v.data + i * v.stride, v.component_type);
        return out;
    }

    // ---- textures and materials -----------------------------------------------------------

    // The scene texture for glTF texture `t`, decoded from sRGB when `srgb` (colour data) and
    // kept as it is otherwise (metallic-roughness, normals). Cached per (image, srgb).
    int texture(int t, bool srgb, const std::string& who) {
        if (t < 0) return -1;
        if (size_t(t) >= model_.textures.size())
            fail(who + ": texture " + std::to_string(t) + " does not exist (" +
                 std::to_string(model_.textures.size()) + " textures)");
        const tinygltf::Texture& tex = model_.textures[size_t(t)];
        scene::TextureSampler sampler;
        if (tex.sampler >= 0) {
            if (size_t(tex.sampler) >= model_.samplers.size())
                fail(who + ": texture " + std::to_string(t) + ": sampler " +
                     std::to_string(tex.sampler) + " does not exist (" +
                     std::to_string(model_.samplers.size()) + " samplers)");
            sampler = texture_sampler(tex.sampler);
        }
        int im = tex.source;
        if (im < 0 || size_t(im) >= model_.images.size())
            fail(who + ": texture " + std::to_string(t) + " has no image (source " +
                 std::to_string(im) + ")");
        // One scene texture per (image, colour space, sampler): an image sampled two ways (the
        // TextureSettingsTest reuses each image under several samplers) is decoded once per way.
        const TextureKey key{im, srgb, sampler_key(sampler)};
        if (auto it = texture_cache_.find(key); it != texture_cache_.end()) return it->second;
        const tinygltf::Image& img = model_.images[size_t(im)];
        std::string label;
        bool external = !img.uri.empty() && img.uri.rfind("data:", 0) != 0;
        if (external)
            label = (fs::path(path_).parent_path() / img.uri).lexically_normal().string();
        else
            label = path_ + "#images[" + std::to_string(im) + "]";
        const std::string iname = "image " + std::to_string(im) +
                                  (external ? " (\"" + excerpt(img.uri) + "\")" : std::string());
        // The encoded bytes: a buffer view's once checked against its buffer, or what tinygltf
        // read from a data URI or a file.
        const unsigned char* bytes = nullptr;
        size_t size = 0;
        if (img.bufferView >= 0) {
            size_t stride;
            bytes = view_bytes(img.bufferView, 0, 0, 1, &stride, who + ": " + iname);
            size = model_.bufferViews[size_t(img.bufferView)].byteLength;
        } else if (auto it = encoded_images_.find(im); it != encoded_images_.end()) {
            bytes = it->second.data();
            size = it->second.size();
        } else if (std::string p = external ? file_problem(label) : ""; !p.empty()) {
            fail(who + ": " + iname + ": file \"" + excerpt(label, 255) + "\" " + p);
        } else {
            fail(who + ": " + iname + " could not be read" +
                 (warnings_.empty() ? std::string() : ": " + excerpt(warnings_, 400)));
        }
        scene::Texture out;
        try {
            out = decode_image(bytes, size, label, !srgb);
        } catch (const Error& e) {
            fail(who + ": " + iname + ": " + e.message());
        }
        out.sampler = sampler;
        out.path = srgb ? label : label + " (linear)";
        int index = int(scene_.textures.size());
        scene_.textures.push_back(std::move(out));
        texture_cache_[key] = index;
        return index;
    }

    // glTF 2.0 §5.26: a sampler's wrap modes (default REPEAT) and filters (absent: the
    // renderer's defaults, scene::TextureSampler's); an unknown enum is an error.
    scene::TextureSampler texture_sampler(int si) const {
        const tinygltf::Sampler& g = model_.samplers[size_t(si)];
        const std::string who = "sampler " + std::to_string(si);
        auto wrap = [&](int w, const char* axis) {
            switch (w) {
                case TINYGLTF_TEXTURE_WRAP_REPEAT:
                    return scene::TextureWrap::kRepeat;
                case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
                    return scene::TextureWrap::kClampToEdge;
                case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
                    return scene::TextureWrap::kMirroredRepeat;
            }
            fail(who + ": " + axis + " " + std::to_string(w) +
                 " is not a wrap mode (expected 10497 REPEAT, 33071 CLAMP_TO_EDGE or 33648 "
                 "MIRRORED_REPEAT)");
        };
        scene::TextureSampler out;
        out.wrap_s = wrap(g.wrapS, "wrapS");
        out.wrap_t = wrap(g.wrapT, "wrapT");
        switch (g.magFilter) {
            case -1:
                break;
            case TINYGLTF_TEXTURE_FILTER_NEAREST:
                out.mag_filter = scene::TextureFilter::kNearest;
                break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR:
                out.mag_filter = scene::TextureFilter::kLinear;
                break;
            default:
                fail(who + ": magFilter " + std::to_string(g.magFilter) +
                     " is not a magnification filter (expected 9728 NEAREST or 9729 LINEAR)");
        }
        switch (g.minFilter) {
            case -1:
                break;
            case TINYGLTF_TEXTURE_FILTER_NEAREST:
                out.min_filter = scene::TextureFilter::kNearest;
                break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR:
                out.min_filter = scene::TextureFilter::kLinear;
                break;
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
                out.min_filter = scene::TextureFilter::kNearestMipmapNearest;
                break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
                out.min_filter = scene::TextureFilter::kLinearMipmapNearest;
                break;
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
                out.min_filter = scene::TextureFilter::kNearestMipmapLinear;
                break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
                out.min_filter = scene::TextureFilter::kLinearMipmapLinear;
                break;
            default:
                fail(who + ": minFilter " + std::to_string(g.minFilter) +
                     " is not a minification filter (expected 9728, 9729 or 9984–9987)");
        }
        return out;
    }

    static int sampler_key(const scene::TextureSampler& s) {
        return int(s.wrap_s) | int(s.wrap_t) << 4 | int(s.min_filter) << 8 |
               int(s.mag_filter) << 12;
    }

    // KHR_texture_transform (an object, or null): uv' = T·R·S·uv in glTF's texcoords (origin
    // top-left), T = translate(offset), R = [[cos r, sin r], [−sin r, cos r]], S = scale; its
    // texCoord replaces the reference's. Candela's v is 1 − v_glTF (build_mesh), so the map
    // becomes, in Candela's texcoords, with A = cos r·sx, B = sin r·sy, C = −sin r·sx,
    // D = cos r·sy:  u' = A·u − B·v + (B + ox),  v' = −C·u + D·v + (1 − D − oy).
    scene::UvTransform uv_transform(const tinygltf::Value* e, int* texcoord,
                                    const std::string& who) const {
        scene::UvTransform out;
        if (!e) return out;
        const std::string w = who + ": KHR_texture_transform";
        if (!e->IsObject()) fail(w + " must be an object");
        auto pair = [&](const char* key, double fallback, double* x, double* y) {
            *x = *y = fallback;
            if (!e->Has(key)) return;
            const tinygltf::Value& v = e->Get(key);
            if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
                fail(w + ": \"" + key + "\" must be an array of 2 numbers");
            *x = v.Get(0).GetNumberAsDouble();
            *y = v.Get(1).GetNumberAsDouble();
        };
        double ox, oy, sx, sy;
        pair("offset", 0.0, &ox, &oy);
        pair("scale", 1.0, &sx, &sy);
        if (e->Has("rotation") && !e->Get("rotation").IsNumber())
            fail(w + ": \"rotation\" must be a number (radians)");
        const double r = number(*e, "rotation", 0.0);
        if (e->Has("texCoord")) {
            const tinygltf::Value& tc = e->Get("texCoord");
            if (!tc.IsNumber() || tc.GetNumberAsDouble() < 0)
                fail(w + ": \"texCoord\" must be a non-negative integer");
            *texcoord = int(tc.GetNumberAsDouble());
        }
        if (!std::isfinite(ox) || !std::isfinite(oy) || !std::isfinite(sx) || !std::isfinite(sy) ||
            !std::isfinite(r))
            fail(w + ": offset, rotation and scale must be finite");
        const double A = std::cos(r) * sx, B = std::sin(r) * sy, C = -std::sin(r) * sx,
                     D = std::cos(r) * sy;
        out.a = float(A), out.b = float(-B), out.c = float(B + ox);
        out.d = float(-C), out.e = float(D), out.f = float(1 - D - oy);
        return out;
    }

    // A texture reference: its scene texture, and into *uv its KHR_texture_transform. A reference
    // on TEXCOORD_1 (after the transform's override) is read with TEXCOORD_0 (one warning).
    int texture_ref(int index, int texcoord, const tinygltf::Value* transform, bool srgb,
                    const std::string& who, scene::UvTransform* uv) {
        if (index < 0) return -1;
        *uv = uv_transform(transform, &texcoord, who + " texture " + std::to_string(index));
        if (texcoord != 0) ++uv1_textures_;
        return texture(index, srgb, who);
    }
    int texture_ref(const tinygltf::TextureInfo& info, bool srgb, const std::string& who,
                    scene::UvTransform* uv) {
        return texture_ref(info.index, info.texCoord,
                           extension(info.extensions, "KHR_texture_transform"), srgb, who, uv);
    }
    // A textureInfo inside an extension (tinygltf leaves those as JSON values).
    int texture_ref(const tinygltf::Value& info, bool srgb, const std::string& who,
                    scene::UvTransform* uv) {
        const std::string w = who + ": texture reference";
        if (!info.IsObject() || !info.Has("index") || !info.Get("index").IsNumber())
            fail(w + " must be an object with an \"index\"");
        const tinygltf::Value* transform = nullptr;
        if (info.Has("extensions") && info.Get("extensions").Has("KHR_texture_transform"))
            transform = &info.Get("extensions").Get("KHR_texture_transform");
        const double index = info.Get("index").GetNumberAsDouble();
        if (!(index >= 0) || index >= double(model_.textures.size()))
            fail(w + ": texture " + std::to_string(int64_t(index)) + " does not exist (" +
                 std::to_string(model_.textures.size()) + " textures)");
        return texture_ref(int(index), int(number(info, "texCoord", 0)), transform, srgb, who, uv);
    }

    scene::Material material(int mi) {
        const tinygltf::Material& g = model_.materials[size_t(mi)];
        const std::string who = "material " + std::to_string(mi);
        scene::Material m;
        m.name = g.name.empty() ? "material" + std::to_string(mi) : g.name;
        m.model = scene::BsdfModel::kMetallicRoughness;
        const tinygltf::PbrMetallicRoughness& pbr = g.pbrMetallicRoughness;
        Vec3f base = vec3(pbr.baseColorFactor, Vec3f(1));
        float base_alpha = pbr.baseColorFactor.size() == 4 ? float(pbr.baseColorFactor[3]) : 1;
        m.base_color = base;
        m.metallic = std::clamp(float(pbr.metallicFactor), 0.0f, 1.0f);
        m.roughness = std::clamp(float(pbr.roughnessFactor), 0.0f, 1.0f);
        m.base_color_texture = texture_ref(pbr.baseColorTexture, true, who, &m.base_color_uv);
        m.metallic_roughness_texture =
            texture_ref(pbr.metallicRoughnessTexture, false, who, &m.metallic_roughness_uv);
        if (g.normalTexture.index >= 0) {
            m.normal_texture =
                texture_ref(g.normalTexture.index, g.normalTexture.texCoord,
                            extension(g.normalTexture.extensions, "KHR_texture_transform"), false,
                            who, &m.normal_uv);
            m.normal_scale = float(g.normalTexture.scale);
        }
        float strength = 1;
        if (const tinygltf::Value* e = extension(g.extensions, "KHR_materials_emissive_strength"))
            strength = float(number(*e, "emissiveStrength", 1.0));
        m.ke = vec3(g.emissiveFactor, Vec3f(0)) * strength;
        m.emissive_texture = texture_ref(g.emissiveTexture, true, who, &m.emissive_uv);
        if (const tinygltf::Value* e = extension(g.extensions, "KHR_materials_transmission")) {
            m.transmission = std::clamp(float(number(*e, "transmissionFactor", 0.0)), 0.0f, 1.0f);
            // The texture's R channel multiplies the factor (linear data).
            if (e->Has("transmissionTexture"))
                m.transmission_texture =
                    texture_ref(e->Get("transmissionTexture"), false,
                                who + " KHR_materials_transmission", &m.transmission_uv);
        }
        m.ior = 1.5f;  // KHR_materials_ior's default, the glTF dielectric's
        if (const tinygltf::Value* e = extension(g.extensions, "KHR_materials_ior"))
            m.ior = float(number(*e, "ior", 1.5));
        // glTF 2.0 §3.9.5: doubleSided false culls back faces (in every method); true lights
        // back faces with the reversed normal, and an emissive double-sided surface emits from
        // both.
        m.two_sided = g.doubleSided;
        m.cull_back_faces = !g.doubleSided;
        m.emission_two_sided = g.doubleSided;
        // alphaMode (glTF 2.0 §3.9.4): the factor's alpha; MASK thresholds it at alphaCutoff.
        if (g.alphaMode == "BLEND")
            m.alpha = std::clamp(base_alpha, 0.0f, 1.0f);
        else if (g.alphaMode == "MASK")
            m.alpha = base_alpha >= float(g.alphaCutoff) ? 1.0f : 0.0f;
        else
            m.alpha = 1;
        // The classic face has no per-texel metallic or roughness: it takes the factors times
        // the texture's mean B (metallic) and G (roughness) channels.
        float metal = m.metallic, rough = m.roughness;
        const float transmission = m.transmission;
        if (m.transmission_texture >= 0) {  // likewise its transmission: the texture's mean R
            const std::vector<float>& px = scene_.textures[size_t(m.transmission_texture)].rgba;
            double r = 0;
            for (size_t i = 0; i + 3 < px.size(); i += 4) r += px[i];
            m.transmission *= float(r / double(std::max<size_t>(1, px.size() / 4)));
        }
        if (m.metallic_roughness_texture >= 0) {
            const std::vector<float>& px =
                scene_.textures[size_t(m.metallic_roughness_texture)].rgba;
            double g = 0, b = 0;
            for (size_t i = 0; i + 3 < px.size(); i += 4) g += px[i + 1], b += px[i + 2];
            const double n = double(std::max<size_t>(1, px.size() / 4));
            metal *= float(b / n);
            rough *= float(g / n);
        }
        classic_face(m, metal, rough);
        m.transmission = transmission;  // the physical face's factor (the texture modulates it)
        m.diffuse_texture = m.base_color_texture;
        m.diffuse_uv = m.base_color_uv;
        return m;
    }

    // DESIGN.md "Materials": kd = base·(1 − metallic), ks = mix(0.04, base, metallic),
    // shininess = 2/α² − 2 with α = roughness² (the Phong exponent whose lobe matches a Beckmann
    // distribution of slope α; Walter et al. 2007, §5.2), clamped to GL's [0, 128]; transmission
    // moves the dielectric part of kd into kt (KHR_materials_transmission: the base colour tints
    // what passes through). ka = kd + ks: GL's ambient term stands in for light arriving from
    // everywhere, which a surface returns by its whole albedo, diffuse and specular — so that a
    // metal (kd = 0) shows its colour under the global ambient as it does under the path tracer's
    // uniform environment (load_gltf), instead of going black.
    static void classic_face(scene::Material& m, float metal, float rough) {
        const Vec3f base = m.base_color;
        const float t = m.transmission;
        m.kd = base * ((1 - metal) * (1 - t));
        m.ks = lerp(Vec3f(0.04f), base, metal);
        m.ka = min(m.kd + m.ks, Vec3f(1));
        const float alpha = rough * rough;
        m.shininess = alpha > 0 ? std::clamp(2 / (alpha * alpha) - 2, 0.0f, 128.0f) : 128.0f;
        m.kt = base * ((1 - metal) * t);
        m.illum = 2;
    }

    int scene_material(int mi) {
        if (override_ >= 0) return override_;
        if (mi >= 0 && size_t(mi) < model_.materials.size()) {
            auto it = material_cache_.find(mi);
            if (it != material_cache_.end()) return it->second;
            scene::Material m = material(mi);
            int index = int(scene_.materials.size());
            scene_.materials.push_back(std::move(m));
            material_cache_[mi] = index;
            return index;
        }
        if (default_material_ < 0) {
            // glTF's default is a white rough metal (§3.9.6), which the classic face turns into
            // a black surface with a flat highlight; a neutral grey dielectric serves better.
            scene::Material m;
            m.name = "gltf-default";
            m.model = scene::BsdfModel::kMetallicRoughness;
            m.base_color = Vec3f(0.8f);
            m.metallic = 0;
            m.roughness = 0.5f;
            m.ior = 1.5f;
            classic_face(m, m.metallic, m.roughness);
            default_material_ = int(scene_.materials.size());
            scene_.materials.push_back(std::move(m));
        }
        return default_material_;
    }

    // ---- meshes -----------------------------------------------------------------------------

    // The scene mesh of primitive p of mesh mi, built on first use; -1 when it is skipped.
    int scene_mesh(int mi, size_t p, bool mirrored) {
        if (mirrored) {
            auto key = std::make_pair(mi, p);
            if (auto it = mirror_cache_.find(key); it != mirror_cache_.end()) return it->second;
            int base = scene_mesh(mi, p, false);
            int index = base;
            if (base >= 0) {
                scene::Mesh m = scene_.meshes[size_t(base)];
                m.name += "/mirrored";
                for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
                    std::swap(m.indices[t + 1], m.indices[t + 2]);
                for (Vec4f& tg : m.tangents) tg.w = -tg.w;
                index = int(scene_.meshes.size());
                scene_.meshes.push_back(std::move(m));
            }
            mirror_cache_[key] = index;
            return index;
        }
        auto key = std::make_pair(mi, p);
        if (auto it = mesh_cache_.find(key); it != mesh_cache_.end()) return it->second;
        const tinygltf::Mesh& gm = model_.meshes[size_t(mi)];
        const tinygltf::Primitive& prim = gm.primitives[p];
        const std::string who = "mesh " + std::to_string(mi) + " primitive " + std::to_string(p);
        int index = -1;
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
            ++skipped_modes_;
        } else if (!prim.attributes.count("POSITION")) {
            warn(path_ + ": " + who + " has no POSITION attribute; skipped");
        } else {
            index = int(scene_.meshes.size());
            scene_.meshes.push_back(
                build_mesh(prim, who, gm.name.empty() ? "mesh" + std::to_string(mi) : gm.name, p));
        }
        mesh_cache_[key] = index;
        return index;
    }

    scene::Mesh build_mesh(const tinygltf::Primitive& prim, const std::string& who,
                           const std::string& name, size_t p) {
        scene::Mesh mesh;
        mesh.name = fs::path(path_).stem().string() + "/" + name +
                    (p > 0 ? "/" + std::to_string(p) : std::string());
        auto attr = [&](const char* key) {
            auto it = prim.attributes.find(key);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        std::vector<float> pos = floats(attr("POSITION"), 3, who + " POSITION");
        const size_t n = pos.size() / 3;
        for (size_t i = 0; i < n; ++i)
            mesh.positions.push_back({pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]});
        auto same_count = [&](const std::vector<float>& v, int nc, const char* what) {
            if (v.size() != n * size_t(nc))
                fail(who + " " + what + " has " + std::to_string(v.size() / size_t(nc)) +
                     " elements, POSITION " + std::to_string(n));
        };
        if (int a = attr("NORMAL"); a >= 0) {
            std::vector<float> v = floats(a, 3, who + " NORMAL");
            same_count(v, 3, "NORMAL");
            for (size_t i = 0; i < n; ++i)
                mesh.normals.push_back({v[3 * i], v[3 * i + 1], v[3 * i + 2]});
        }
        // glTF's UV origin is the image's top-left, Candela's the bottom-left: v → 1 − v.
        auto read_uvs = [&](const char* key, std::vector<Vec2f>& out) {
            int a = attr(key);
            if (a < 0) return;
            std::vector<float> v = floats(a, 2, who + " " + key);
            same_count(v, 2, key);
            out.reserve(n);
            for (size_t i = 0; i < n; ++i) out.push_back({v[2 * i], 1.0f - v[2 * i + 1]});
        };
        read_uvs("TEXCOORD_0", mesh.uvs);
        read_uvs("TEXCOORD_1", mesh.uvs1);
        if (int a = attr("TANGENT"); a >= 0) {
            std::vector<float> v = floats(a, 4, who + " TANGENT");
            same_count(v, 4, "TANGENT");
            for (size_t i = 0; i < n; ++i)
                mesh.tangents.push_back({v[4 * i], v[4 * i + 1], v[4 * i + 2], v[4 * i + 3]});
        }
        if (prim.indices >= 0) {
            mesh.indices = indices(prim.indices, who + " indices");
            for (size_t i = 0; i < mesh.indices.size(); ++i)
                if (mesh.indices[i] >= n)
                    fail(who + ": index " + std::to_string(mesh.indices[i]) + " at position " +
                         std::to_string(i) + " of " + accessor_name(prim.indices) +
                         " is past the vertex count " + std::to_string(n));
        } else {
            mesh.indices.resize(n);
            for (size_t i = 0; i < n; ++i) mesh.indices[i] = uint32_t(i);
        }
        if (mesh.indices.size() % 3 != 0)
            fail(who + ": " + std::to_string(mesh.indices.size()) +
                 " indices is not a whole number of triangles");
        scene::RepairReport r = scene::repair_mesh(mesh);
        if (r.degenerate_triangles > 0 || r.bad_normals > 0) {
            ++repaired_meshes_;  // one warning per file, in run()
            repaired_.degenerate_triangles += r.degenerate_triangles;
            repaired_.bad_normals += r.bad_normals;
        }
        // glTF 2.0 §3.7.2.1: without normals, flat normals (and the tangents are then ignored).
        if (mesh.normals.empty()) {
            mesh.tangents.clear();
            scene::compute_vertex_normals(mesh, scene::NormalMode::kFace, 180);
        }
        return mesh;
    }

    // ---- nodes ------------------------------------------------------------------------------

    // What node ni itself holds (meshes, a camera, a punctual light), placed by `world`. Kept out
    // of visit, whose frame is then small: a hierarchy at the depth limit stays far from the end
    // of the stack also in sanitizer builds, whose frames are several times larger.
    [[gnu::noinline]] void add_node_contents(int ni, const tinygltf::Node& node, const Mat4& world) {
        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= model_.meshes.size())
                fail("node " + std::to_string(ni) + ": mesh " + std::to_string(node.mesh) +
                     " does not exist (" + std::to_string(model_.meshes.size()) + " meshes)");
            const tinygltf::Mesh& gm = model_.meshes[size_t(node.mesh)];
            // glTF 2.0 §3.7.2.1: a node whose world transform has a negative determinant (a
            // mirror) turns counter-clockwise triangles clockwise; such instances use a copy
            // with the winding reversed, so that front faces stay counter-clockwise in world
            // space (and the tangent frames' handedness, w, flips with them).
            const bool mirrored = determinant3(world) < 0;
            for (size_t p = 0; p < gm.primitives.size(); ++p) {
                int mesh = scene_mesh(node.mesh, p, mirrored);
                if (mesh < 0) continue;
                scene::Shape s;
                s.type = scene::ShapeType::kMesh;
                s.world_from_object = world;
                s.mesh = mesh;
                s.material = scene_material(gm.primitives[p].material);
                result_.shapes.push_back(int(scene_.shapes.size()));
                scene_.shapes.push_back(s);
            }
        }
        if (node.camera >= 0 && camera_node_ < 0) {
            if (size_t(node.camera) >= model_.cameras.size())
                fail("node " + std::to_string(ni) + ": camera " + std::to_string(node.camera) +
                     " does not exist");
            camera_node_ = ni;
            result_.camera = camera(model_.cameras[size_t(node.camera)], world);
        }
        if (const tinygltf::Value* e = extension(node.extensions, "KHR_lights_punctual")) {
            double li = number(*e, "light", -1);
            if (li < 0 || li >= double(model_.lights.size()))
                fail("node " + std::to_string(ni) + ": KHR_lights_punctual light " +
                     std::to_string(int(li)) + " does not exist (" +
                     std::to_string(model_.lights.size()) + " lights)");
            result_.lights.push_back(int(scene_.lights.size()));
            scene_.lights.push_back(light(model_.lights[size_t(li)], world, int(li)));
        }
    }

    // The errors a node can make in the hierarchy: too deep, missing, its own ancestor.
    [[gnu::noinline]] void check_node(int ni, const std::vector<bool>& on_path, int depth) {
        if (depth > kMaxDepth)
            fail("the node hierarchy is deeper than " + std::to_string(kMaxDepth) + " levels");
        if (ni < 0 || size_t(ni) >= model_.nodes.size())
            fail("node " + std::to_string(ni) + " does not exist (" +
                 std::to_string(model_.nodes.size()) + " nodes)");
        if (on_path[size_t(ni)])
            fail("node " + std::to_string(ni) + " is its own ancestor (the hierarchy has a cycle)");
    }

    void visit(int ni, const Mat4& parent, std::vector<bool>& on_path, int depth = 0) {
        check_node(ni, on_path, depth);
        on_path[size_t(ni)] = true;
        const tinygltf::Node& node = model_.nodes[size_t(ni)];
        const Mat4 world = parent * node_matrix(node);
        add_node_contents(ni, node, world);
        for (int c : node.children) visit(c, world, on_path, depth + 1);
        on_path[size_t(ni)] = false;
    }

    // A glTF camera looks down its node's −z with +y up (glTF 2.0 §3.10.1).
    scene::Camera camera(const tinygltf::Camera& g, const Mat4& world) {
        scene::Camera c;
        c.position = transform_point(world, Vec3f(0));
        Vec3f forward = normalize(transform_vector(world, Vec3f(0, 0, -1)));
        Vec3f up = normalize(transform_vector(world, Vec3f(0, 1, 0)));
        if (dot(forward, forward) == 0) forward = Vec3f(0, 0, -1);
        if (dot(up, up) == 0 || length(cross(up, forward)) < 1e-6f) up = Vec3f(0, 1, 0);
        c.up = up;
        c.look_at = c.position + forward;  // refined in run() once the bounds are known
        if (g.type == "orthographic") {
            c.projection = scene::Camera::Projection::kOrthographic;
            c.ortho_height = float(2 * std::abs(g.orthographic.ymag));
            if (g.orthographic.ymag != 0)
                c.aspect = float(std::abs(g.orthographic.xmag / g.orthographic.ymag));
            c.z_near = float(g.orthographic.znear);
            c.z_far = float(g.orthographic.zfar);
            if (!(c.z_far > c.z_near)) c.z_far = c.z_near + 1000;
        } else {
            c.projection = scene::Camera::Projection::kPerspective;
            c.fov_y_deg = std::clamp(degrees(float(g.perspective.yfov)), 1e-3f, 179.0f);
            c.aspect = float(std::max(0.0, g.perspective.aspectRatio));
            c.z_near = g.perspective.znear > 0 ? float(g.perspective.znear) : 0.01f;
            if (g.perspective.zfar > g.perspective.znear) {
                c.z_far = float(g.perspective.zfar);
            } else {
                c.z_far = std::max(1000.0f, c.z_near * 2);
                camera_far_missing_ = true;
            }
        }
        return c;
    }

    // KHR_lights_punctual → OpenGL light (DESIGN.md "Light units"): the physical renderers give
    // a point light radiant intensity π·I, so I = intensity/π makes it the glTF candela (lux for
    // directional lights). Point and spot lights fall off as 1/d² in every method (kq = 1).
    scene::Light light(const tinygltf::Light& g, const Mat4& world, int index) {
        scene::Light l;
        const Vec3f colour = vec3(g.color, Vec3f(1));
        l.diffuse = l.specular = colour * float(g.intensity / kPi);
        l.ambient = Vec3f(0);
        const Vec3f dir = normalize(transform_vector(world, Vec3f(0, 0, -1)));
        l.position = transform_point(world, Vec3f(0));
        if (g.type == "directional") {
            l.type = scene::LightType::kDirectional;
            l.direction = dir;
        } else if (g.type == "point" || g.type == "spot") {
            l.kc = 0, l.kl = 0, l.kq = 1;
            if (g.type == "spot") {
                l.type = scene::LightType::kSpot;
                l.spot_direction = dir;
                double outer = std::clamp(g.spot.outerConeAngle, 0.0, double(kPi) / 2);
                l.spot_cutoff_deg = float(outer * 180 / double(kPi));
                l.spot_exponent = spot_exponent(g.spot.innerConeAngle, outer);
            } else {
                l.type = scene::LightType::kPoint;
            }
        } else {
            fail("KHR_lights_punctual light " + std::to_string(index) + " has unknown type \"" +
                 excerpt(g.type) + "\"");
        }
        if (g.range > 0) ++ranged_lights_;
        return l;
    }

public:
    void report_ignored() const {
        if (ranged_lights_ > 0)
            warn(path_ + ": KHR_lights_punctual range is not supported; lights fall off as 1/d²");
    }

private:
    scene::Scene& scene_;
    std::string path_;
    Mat4 world_;
    int override_;
    tinygltf::Model model_;
    std::map<int, std::vector<unsigned char>> encoded_images_;  // by image index (not views)
    std::string warnings_;
    GltfImport result_;
    using TextureKey = std::tuple<int, bool, int>;  // image, sRGB, sampler_key
    std::map<TextureKey, int> texture_cache_;
    std::map<int, int> material_cache_;
    std::map<std::pair<int, size_t>, int> mesh_cache_, mirror_cache_;
    static constexpr size_t kMaxUnbackedCount = size_t(1) << 24;
    static constexpr int kMaxDepth = 1024;  // deeper hierarchies are an error, not a stack overflow
    int default_material_ = -1;
    int camera_node_ = -1;
    bool camera_far_missing_ = false;
    int skipped_modes_ = 0, uv1_textures_ = 0, repaired_meshes_ = 0;
    scene::RepairReport repaired_;
    int ranged_lights_ = 0;
};

}  // namespace

GltfImport add_gltf(scene::Scene& scene, const std::string& path, const Mat4& world_from_object,
                    int material_override) {
    Importer importer(scene, path, world_from_object, material_override);
    GltfImport result = importer.run();
    importer.report_ignored();
    return result;
}

scene::Scene load_gltf(const std::string& path) {
    scene::Scene s;
    s.source_path = path;
    GltfImport g = add_gltf(s, path);
    s.camera = g.camera ? *g.camera : scene::frame_bounds(s.world_bounds());
    s.global_ambient = Vec3f(0.2f);
    if (g.lights.empty()) {
        // A bare model names no lighting. One with emitters lights itself (add_model_lights:
        // stand-ins for the local methods only). One without gets the bare-OBJ default light
        // and, as glTF viewers light a model with an environment, for the global methods a
        // uniform environment of radiance equal to the local methods' global ambient: a white
        // Lambertian surface then gets kd·0.2 from it in every method (GL: ka·ambient; path:
        // ∫ kd/π·L cos θ dω = kd·L), and metals, which only mirror their surroundings, show
        // their colour instead of black.
        if (add_model_lights(s) == 0) s.background = s.global_ambient;
    }
    return s;
}

}  // namespace candela::io
