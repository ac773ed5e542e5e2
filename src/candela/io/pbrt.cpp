#include "candela/io/pbrt.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/checker_bake.h"
#include "candela/io/files.h"
#include "candela/io/image.h"
#include "candela/io/pbrt_envmap.h"
#include "candela/io/pbrt_spectra.h"
#include "candela/io/ply.h"
#include "candela/scene/conductors.h"
#include "candela/scene/loop_subdiv.h"

namespace candela::io {

namespace fs = std::filesystem;

namespace {

// A number from the file for a message: as written when it is an integer a double holds
// exactly, else in %g (a cast of 5.6e104 to an integer type is undefined: fuzz finding F12).
std::string format_number(double d) {
    if (std::isfinite(d) && std::fabs(d) < 0x1p53 && d == std::floor(d))
        return std::to_string(int64_t(d));
    char text[32];
    std::snprintf(text, sizeof text, "%g", d);
    return text;
}

struct Loc {
    int file = 0, line = 0, col = 0;
};

enum class Kind { kEnd, kWord, kString, kNumber, kOpen, kClose };

struct Token {
    Kind kind = Kind::kEnd;
    std::string_view text;  // strings without their quotes (escapes resolved)
    Loc loc;
};

struct Source {
    int file = 0;
    std::string text;
    size_t pos = 0;
    int line = 1, col = 1;
};

// One parameter of a directive: "type name" and its values, as written.
struct Param {
    std::string type, name;
    std::vector<double> nums;
    std::vector<std::string> strs;
    std::vector<bool> bools;
    Loc loc;
    bool used = false;
};

struct AreaLight {
    Vec3f L{1, 1, 1};
    bool two_sided = false;
    int id = 0;
};

// A Texture directive's result, as a material's reflectance uses it.
struct NamedTexture {
    Vec3f value{1, 1, 1};   // kd under the texture (a constant texture: its colour)
    int texture = -1;       // into Scene::textures (an image, or the checkerboard baked)
    bool checker = false;
    scene::Checker pattern;
    scene::UvTransform uv;  // pbrt's uv mapping (uscale, vscale, udelta, vdelta)
};

struct GraphicsState {
    Mat4 ctm;
    bool reverse = false;
    int material = -1;  // into scene.materials; -1 = pbrt's default (diffuse 0.5)
    std::optional<AreaLight> area;
    Loc begin;  // where the AttributeBegin was
};

Vec3f vec3_at(const std::vector<double>& v, size_t i) {
    return Vec3f(float(v[i]), float(v[i + 1]), float(v[i + 2]));
}

double det3(const Mat4& m) {
    return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
           m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

// pbrt-v4's roughness → GGX alpha (remaproughness: alpha = √roughness), then Candela's
// perceptual roughness (alpha = roughness²).
float candela_roughness(float r, bool remap) {
    const float alpha = remap ? std::sqrt(std::max(r, 0.0f)) : r;
    return std::min(1.0f, std::sqrt(std::max(alpha, 0.0f)));
}

// The file's bytes in one read (a 10⁷-triangle scene is hundreds of MB); false if it cannot be
// opened or read.
bool read_whole_file(const std::string& path, std::string* out) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return false;
    const std::streamoff size = in.tellg();
    if (size < 0) return false;
    out->resize(size_t(size));
    in.seekg(0);
    return bool(in.read(out->data(), size)) || size == 0;
}

class Parser {
public:
    Parser(const std::string& path, const LoadOptions& options) : options_(options) {
        files_.push_back(path);
        base_ = fs::path(path).parent_path();
    }

    scene::Scene parse(std::string text) {
        scene_.source_path = files_[0];
        scene_.settings.method = "path";
        scene_.settings.path.max_depth = 5;  // pbrt-v4's default integrator: maxdepth 5
        scene_.settings.spp = 16;
        scene_.settings.width = 1280;
        scene_.settings.height = 720;
        scene_.settings.path.filter = scene::FilterKind::kGaussian;  // pbrt's default filter
        scene_.settings.path.filter_radius = 1.5f;
        scene_.background = Vec3f(0);
        auto src = std::make_unique<Source>();
        src->text = std::move(text);
        stack_.push_back(std::move(src));
        set_camera(Mat4::identity(), 90, Loc{});
        run();
        finish();
        return std::move(scene_);
    }

private:
    // ---- errors ----
    [[noreturn]] void fail(const Loc& l, const std::string& msg) const {
        throw Error(files_[size_t(l.file)], l.line, l.col, msg);
    }
    // What Candela cannot honour: an error, or one warning per kind when lenient.
    void unsupported(const Loc& l, const std::string& kind, const std::string& msg) {
        if (!options_.lenient)
            fail(l, msg + " (Candela cannot honour it; --lenient skips it with a warning)");
        if (warned_.insert(kind).second)
            warn(Error::format(files_[size_t(l.file)], l.line, l.col,
                               msg + "; skipped (--lenient)"));
    }
    // What maps approximately: one warning and one line of Scene::approximations per kind.
    void approximate(const std::string& kind, const std::string& msg) {
        if (warned_.insert("approx " + kind).second) {
            warn(files_[0] + ": " + msg);
            scene_.approximations.push_back(msg);
        }
    }

    // ---- tokens ----
    Token lex() {
        while (!stack_.empty()) {
            Source& s = *stack_.back();
            const std::string& t = s.text;
            // Skip white space and comments.
            while (s.pos < t.size()) {
                const char c = t[s.pos];
                if (c == '\n') {
                    ++s.line;
                    s.col = 1;
                    ++s.pos;
                } else if (c == ' ' || c == '\t' || c == '\r') {
                    ++s.col;
                    ++s.pos;
                } else if (c == '#') {
                    while (s.pos < t.size() && t[s.pos] != '\n') ++s.pos;
                } else {
                    break;
                }
            }
            if (s.pos >= t.size()) {
                stack_.pop_back();
                continue;
            }
            Token tok;
            tok.loc = Loc{s.file, s.line, s.col};
            const char c = t[s.pos];
            if (c == '[' || c == ']') {
                tok.kind = c == '[' ? Kind::kOpen : Kind::kClose;
                tok.text = std::string_view(t).substr(s.pos, 1);
                ++s.pos;
                ++s.col;
                return tok;
            }
            if (c == '"') {
                size_t e = s.pos + 1;
                bool escaped = false;
                while (e < t.size() && t[e] != '"') {
                    if (t[e] == '\n')
                        fail(tok.loc, "unterminated string (a newline before its closing \")");
                    if (t[e] == '\\') {
                        escaped = true;
                        ++e;
                    }
                    ++e;
                }
                if (e >= t.size()) fail(tok.loc, "unterminated string");
                tok.kind = Kind::kString;
                std::string_view body = std::string_view(t).substr(s.pos + 1, e - s.pos - 1);
                if (escaped) {
                    std::string u;
                    for (size_t i = 0; i < body.size(); ++i) {
                        if (body[i] == '\\' && i + 1 < body.size()) {
                            ++i;
                            const char x = body[i];
                            u += x == 'n' ? '\n' : x == 't' ? '\t' : x;
                        } else {
                            u += body[i];
                        }
                    }
                    strings_.push_back(std::move(u));
                    body = strings_.back();
                }
                tok.text = body;
                s.col += int(e + 1 - s.pos);
                s.pos = e + 1;
                return tok;
            }
            size_t e = s.pos;
            while (e < t.size() && t[e] != ' ' && t[e] != '\t' && t[e] != '\r' && t[e] != '\n' &&
                   t[e] != '"' && t[e] != '[' && t[e] != ']' && t[e] != '#')
                ++e;
            tok.text = std::string_view(t).substr(s.pos, e - s.pos);
            const char f = tok.text[0];
            tok.kind = (f >= '0' && f <= '9') || f == '-' || f == '+' || f == '.' ? Kind::kNumber
                                                                                  : Kind::kWord;
            s.col += int(e - s.pos);
            s.pos = e;
            return tok;
        }
        Token end;
        end.loc = last_;
        return end;
    }
    const Token& peek() {
        if (!peeked_) {
            peek_ = lex();
            peeked_ = true;
        }
        return peek_;
    }
    Token next() {
        Token t = peek();
        peeked_ = false;
        last_ = t.loc;
        return t;
    }
    double number(const Token& t) {
        if (t.kind != Kind::kNumber)
            fail(t.loc, "expected a number, got \"" + std::string(t.text) + "\"");
        std::string_view s = t.text;
        if (s[0] == '+') s.remove_prefix(1);
        double v = 0;
        auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
            fail(t.loc, "\"" + std::string(t.text) + "\" is not a number");
        return v;
    }
    float next_number() { return float(number(next())); }
    std::string next_string(const char* what) {
        Token t = next();
        if (t.kind != Kind::kString)
            fail(t.loc, std::string("expected ") + what + " as a quoted string, got \"" +
                            std::string(t.text) + "\"");
        return std::string(t.text);
    }
    // n numbers, optionally bracketed (Transform [ ... ], LookAt without brackets).
    std::vector<double> numbers(size_t n) {
        const bool bracket = peek().kind == Kind::kOpen;
        if (bracket) next();
        std::vector<double> v;
        for (size_t i = 0; i < n; ++i) v.push_back(number(next()));
        if (bracket) {
            Token t = next();
            if (t.kind != Kind::kClose)
                fail(t.loc, "expected ] after " + std::to_string(n) + " numbers");
        }
        return v;
    }

    // ---- parameters ----
    std::vector<Param> params() {
        std::vector<Param> ps;
        while (peek().kind == Kind::kString) {
            Token decl = next();
            Param p;
            p.loc = decl.loc;
            std::string_view d = decl.text;
            size_t a = d.find_first_not_of(" \t");
            size_t b = a == std::string_view::npos ? a : d.find_first_of(" \t", a);
            size_t c = b == std::string_view::npos ? b : d.find_first_not_of(" \t", b);
            size_t e = c == std::string_view::npos ? c : d.find_first_of(" \t", c);
            if (c == std::string_view::npos ||
                (e != std::string_view::npos &&
                 d.find_first_not_of(" \t", e) != std::string_view::npos))
                fail(decl.loc,
                     "expected a parameter \"type name\", got \"" + std::string(d) + "\"");
            p.type = std::string(d.substr(a, b - a));
            p.name = std::string(d.substr(c, e == std::string_view::npos ? e : e - c));
            static const std::set<std::string> kTypes = {
                "integer",   "float",  "point2", "vector2", "point3", "vector3",
                "normal3",   "normal", "point",  "vector",  "rgb",    "spectrum",
                "blackbody", "bool",   "string", "texture"};
            if (!kTypes.count(p.type)) fail(decl.loc, "unknown parameter type \"" + p.type + "\"");
            // Each value is converted as it is read: a mesh's millions of numbers go straight
            // into `nums`, with no list of tokens in between.
            const bool numeric = p.type != "bool" && p.type != "string" && p.type != "texture";
            const bool integer = p.type == "integer";
            const bool bracket = peek().kind == Kind::kOpen;
            if (bracket) next();
            for (bool first = true;; first = false) {
                if (bracket) {
                    const Kind k = peek().kind;
                    if (k == Kind::kClose) {
                        next();
                        break;
                    }
                    if (k == Kind::kEnd || k == Kind::kOpen)
                        fail(peek().loc, "expected ] to close the values of \"" + p.name + "\"");
                } else if (!first) {
                    break;
                }
                const Token v = next();
                if (numeric && v.kind == Kind::kNumber) {
                    const double x = number(v);
                    if (integer && x != std::floor(x))
                        fail(v.loc, "\"integer " + p.name + "\" must hold integers, got " +
                                        std::string(v.text));
                    p.nums.push_back(x);
                    continue;
                }
                if (p.type == "bool") {
                    if (v.text == "true" || v.text == "false")
                        p.bools.push_back(v.text == "true");
                    else
                        fail(v.loc, "\"bool " + p.name + "\" must be true or false");
                } else if (v.kind == Kind::kString &&
                           (p.type == "string" || p.type == "texture" || p.type == "spectrum")) {
                    p.strs.emplace_back(v.text);
                } else {
                    fail(v.loc, "\"" + p.type + " " + p.name + "\": value \"" +
                                    std::string(v.text) + "\" is not of type " + p.type);
                }
            }
            if (!p.strs.empty() && !p.nums.empty())
                fail(p.loc, "\"" + p.name + "\" mixes strings and numbers");
            ps.push_back(std::move(p));
        }
        return ps;
    }

    Param* find(std::vector<Param>& ps, const std::string& name,
                std::initializer_list<const char*> types) {
        for (Param& p : ps) {
            if (p.name != name) continue;
            bool ok = false;
            std::string list;
            for (const char* t : types) {
                ok |= p.type == t;
                list += std::string(list.empty() ? "" : " or ") + t;
            }
            if (!ok)
                fail(p.loc, "parameter \"" + name + "\" must be of type " + list + ", got \"" +
                                p.type + " " + name + "\"");
            p.used = true;
            return &p;
        }
        return nullptr;
    }
    float get_float(std::vector<Param>& ps, const std::string& name, float def) {
        Param* p = find(ps, name, {"float"});
        if (!p) return def;
        if (p->nums.size() != 1) fail(p->loc, "\"float " + name + "\" takes one value");
        return float(p->nums[0]);
    }
    int get_int(std::vector<Param>& ps, const std::string& name, int def) {
        Param* p = find(ps, name, {"integer"});
        if (!p) return def;
        if (p->nums.size() != 1) fail(p->loc, "\"integer " + name + "\" takes one value");
        if (std::fabs(p->nums[0]) > 1e9) fail(p->loc, "\"integer " + name + "\" is out of range");
        return int(p->nums[0]);
    }
    bool get_bool(std::vector<Param>& ps, const std::string& name, bool def) {
        Param* p = find(ps, name, {"bool"});
        if (!p) return def;
        if (p->bools.size() != 1) fail(p->loc, "\"bool " + name + "\" takes one value");
        return p->bools[0];
    }
    std::string get_string(std::vector<Param>& ps, const std::string& name,
                           const std::string& def) {
        Param* p = find(ps, name, {"string"});
        if (!p) return def;
        if (p->strs.size() != 1) fail(p->loc, "\"string " + name + "\" takes one value");
        return p->strs[0];
    }
    Vec3f get_point(std::vector<Param>& ps, const std::string& name, Vec3f def) {
        Param* p = find(ps, name, {"point3", "point"});
        if (!p) return def;
        if (p->nums.size() != 3) fail(p->loc, "\"" + name + "\" takes 3 numbers");
        return Vec3f(float(p->nums[0]), float(p->nums[1]), float(p->nums[2]));
    }
    // A colour: "rgb" or a constant "spectrum"; for an emitter (`illuminant`) also "blackbody"
    // and the named illuminants (pbrt_spectra.h), as RGB at luminance 1 (pbrt's normalisation).
    Vec3f get_color(std::vector<Param>& ps, const std::string& name, Vec3f def,
                    const std::string& where, bool illuminant = false) {
        for (Param& p : ps)
            if (p.name == name && p.type == "blackbody") {
                p.used = true;
                if (!illuminant) {
                    unsupported(p.loc, "blackbody",
                                "\"blackbody " + name + "\" of " + where +
                                    " (a blackbody is read for emitters only)");
                    return def;
                }
                if (p.nums.size() != 1 || !(p.nums[0] > 0) || p.nums[0] > 1e6)
                    fail(p.loc, "\"blackbody " + name + "\" takes one temperature in kelvin");
                const Vec3f c = blackbody_rgb(float(p.nums[0]));
                approximate("blackbody " + std::to_string(p.nums[0]),
                            "blackbody " + std::to_string(int(p.nums[0])) + " K of " + where +
                                " → rgb (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                ", " + std::to_string(c.z) + ") at luminance 1 (spectral detail lost)");
                return c;
            }
        for (Param& p : ps)
            if (p.name == name && p.type == "spectrum" && p.strs.size() == 1 && illuminant) {
                const auto ns = named_spectrum(p.strs[0]);
                if (!ns || ns->kind != NamedSpectrum::Kind::kIlluminant) continue;
                p.used = true;
                const Vec3f c = ns->rgb;
                approximate("spectrum " + p.strs[0],
                            "spectrum \"" + p.strs[0] + "\" of " + where + " → rgb (" +
                                std::to_string(c.x) + ", " + std::to_string(c.y) + ", " +
                                std::to_string(c.z) + ") at luminance 1 (spectral detail lost)");
                return c;
            }
        Param* p = find(ps, name, {"rgb", "spectrum", "texture"});
        if (!p) return def;
        if (p->type == "texture") {
            unsupported(p->loc, "texture", "textures (\"texture " + name + "\" of " + where + ")");
            return def;
        }
        if (p->type == "rgb") {
            if (p->nums.size() != 3) fail(p->loc, "\"rgb " + name + "\" takes 3 numbers");
            return Vec3f(float(p->nums[0]), float(p->nums[1]), float(p->nums[2]));
        }
        if (p->nums.size() == 1) return Vec3f(float(p->nums[0]));
        if (!p->strs.empty()) {
            unsupported(p->loc, "named spectrum",
                        "named or file spectrum \"" + p->strs[0] + "\" for \"" + name +
                            "\" of " + where + " (known: " + named_spectrum_list() + ")");
            return def;
        }
        unsupported(
            p->loc, "sampled spectrum",
            "a sampled spectrum (wavelength, value pairs) for \"" + name + "\" of " + where);
        return def;
    }
    void check_unused(std::vector<Param>& ps, const std::string& where) {
        for (Param& p : ps)
            if (!p.used)
                unsupported(
                    p.loc, where + "/" + p.name,
                    "parameter \"" + p.type + " " + p.name + "\" of " + where + " is not read");
    }

    // ---- files ----
    std::string resolve(const std::string& name) const {
        fs::path p(name);
        if (p.is_relative()) p = base_ / p;
        return p.lexically_normal().string();
    }
    void include(const Loc& at, const std::string& name) {
        const std::string full = resolve(name);
        if (const std::string problem = file_problem(full); !problem.empty())
            fail(at, "included file \"" + full + "\" " + problem);
        if (stack_.size() > 64) fail(at, "Include nested more than 64 deep");
        auto src = std::make_unique<Source>();
        if (!read_whole_file(full, &src->text))
            fail(at, "cannot open included file \"" + full + "\"");
        src->file = int(files_.size());
        files_.push_back(full);
        stack_.push_back(std::move(src));
    }

    // ---- the world ----
    Mat4 mirror() const { return mirror_ ? scale(Vec3f(-1, 1, 1)) : Mat4::identity(); }

    void set_camera(const Mat4& camera_from_world, float fov, const Loc& at) {
        // Candela's eye space: x right, y up, looking down −z; pbrt's: looking down +z.
        const Mat4 g = scale(Vec3f(1, 1, -1)) * camera_from_world;
        mirror_ = det3(g) < 0;
        const Mat4 eye_from_world = g * mirror();
        Mat4 world_from_eye;
        if (!invert(eye_from_world, &world_from_eye)) fail(at, "the camera transform is singular");
        scene::Camera& c = scene_.camera;
        c.position = transform_point(world_from_eye, Vec3f(0, 0, 0));
        const Vec3f fwd = normalize(transform_vector(world_from_eye, Vec3f(0, 0, -1)));
        c.look_at = c.position + fwd;
        c.up = normalize(transform_vector(world_from_eye, Vec3f(0, 1, 0)));
        fov_ = fov;
    }

    int default_material() {
        if (default_material_ < 0) {
            scene::Material m;
            m.name = "pbrt-default-diffuse";
            m.model = scene::BsdfModel::kLambert;
            m.kd = Vec3f(0.5f);
            m.ka = m.kd;
            default_material_ = int(scene_.materials.size());
            scene_.materials.push_back(m);
        }
        return default_material_;
    }
    // The current material, with the current area light's emission when there is one.
    int shape_material() {
        const int base = gs_.material >= 0 ? gs_.material : default_material();
        if (!gs_.area) return base;
        if (object_) {
            // pbrt-v4 too: "Area lights not supported with object instancing"; it drops them.
            approximate("instanced area light",
                        "area lights on shapes inside ObjectBegin are dropped, as pbrt-v4 does");
            return base;
        }
        const std::pair<int, int> key{base, gs_.area->id};
        auto it = emissive_.find(key);
        if (it != emissive_.end()) return it->second;
        scene::Material m = scene_.materials[size_t(base)];
        m.name += "+area" + std::to_string(gs_.area->id);
        m.ke = gs_.area->L;
        m.emission_two_sided = gs_.area->two_sided;
        const int i = int(scene_.materials.size());
        scene_.materials.push_back(m);
        emissive_[key] = i;
        return i;
    }

    scene::Material read_material(const std::string& type, std::vector<Param>& ps, const Loc& at) {
        scene::Material m;
        const std::string where = "Material \"" + type + "\"";
        if (type == "diffuse") {
            m.model = scene::BsdfModel::kLambert;
            read_reflectance(ps, &m, Vec3f(0.5f), where);
        } else if (type == "coateddiffuse") {
            // pbrt's layered BSDF (a dielectric coat over a Lambertian base, interreflections
            // simulated) → glTF's metallic-roughness with metallic 0: GGX specular of F0 = 0.04
            // (a coat of index 1.5) over the diffuse base, without the interreflections.
            m.model = scene::BsdfModel::kMetallicRoughness;
            m.metallic = 0;
            read_reflectance(ps, &m, Vec3f(0.5f), where);
            m.base_color = m.kd;
            m.base_color_texture = m.diffuse_texture;
            m.base_color_uv = m.diffuse_uv;
            if (m.has_checker) {
                unsupported(at, "coateddiffuse checker", "a checkerboard reflectance of " + where);
                m.has_checker = false;
            }
            read_roughness(ps, &m, where);
            const float eta = get_float(ps, "eta", 1.5f);
            if (!(eta > 0)) fail(at, where + ": \"eta\" must be > 0");
            const float thickness = get_float(ps, "thickness", 0.01f);
            if (!(thickness > 0)) fail(at, where + ": \"thickness\" must be > 0");
            const Vec3f albedo = get_color(ps, "albedo", Vec3f(0), where);
            const float g = get_float(ps, "g", 0);
            get_int(ps, "maxdepth", 10);
            get_int(ps, "nsamples", 1);
            if (max_component(albedo) > 0 || g != 0)
                unsupported(at, "coat medium", "a scattering coat (\"albedo\", \"g\") of " + where);
            approximate("coateddiffuse",
                        "Material \"coateddiffuse\" → metallic-roughness with metallic 0 (GGX "
                        "specular F0 = 0.04 over the diffuse base, no interreflection in the coat" +
                            std::string(eta != 1.5f ? ", coat eta " + std::to_string(eta) +
                                                          " taken as 1.5"
                                                    : "") +
                            ")");
            m.ior = 1.5f;
        } else if (type == "conductor") {
            m.model = scene::BsdfModel::kConductor;
            m.eta = scene::conductor_preset("copper")->eta;  // pbrt's default: metal-Cu
            m.k = scene::conductor_preset("copper")->k;
            read_conductor_spectrum(ps, "eta", &m.eta, true, where);
            read_conductor_spectrum(ps, "k", &m.k, false, where);
            if (Param* p = find(ps, "reflectance", {"rgb", "spectrum", "texture"}))
                unsupported(p->loc, "conductor reflectance", "\"reflectance\" of " + where);
            read_roughness(ps, &m, where);
            Vec3f f0;
            for (int i = 0; i < 3; ++i) {
                const float n = m.eta[i], k = m.k[i];
                f0[i] = ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k);
            }
            m.kd = Vec3f(0);
            m.ka = Vec3f(0);
            m.ks = f0;
            m.kr = f0;
            const float alpha = std::max(m.roughness * m.roughness, 1e-3f);
            m.shininess = std::clamp(2 / (alpha * alpha) - 2, 0.0f, 128.0f);
        } else if (type == "dielectric") {
            m.model = scene::BsdfModel::kDielectric;
            float eta = 1.5f;
            eta = read_ior(ps, eta, where);
            if (!(eta > 0)) fail(at, where + ": \"eta\" must be > 0");
            m.ior = eta;
            read_roughness(ps, &m, where);
            m.kd = Vec3f(0);
            m.ka = Vec3f(0);
            m.ks = Vec3f(0);
            m.kr = Vec3f(0);
            m.kt = Vec3f(1);
            m.fresnel = true;
        } else if (type == "thindielectric") {
            // pbrt: a sheet reflecting R + T²R/(1 − R²) and passing the rest straight on. Candela
            // has no thin model: a clear dielectric of index 1 (no bending, no reflection) tinted
            // by the sheet's transmittance at normal incidence.
            const float eta = read_ior(ps, 1.5f, where);
            if (!(eta > 0)) fail(at, where + ": \"eta\" must be > 0");
            const float r = (eta - 1) * (eta - 1) / ((eta + 1) * (eta + 1));
            const float t = 1 - r;
            const float sheet_r = r + t * t * r / (1 - r * r);
            m.model = scene::BsdfModel::kDielectric;
            m.roughness = 0;
            m.ior = 1;
            m.kd = m.ka = m.ks = m.kr = Vec3f(0);
            m.kt = Vec3f(1 - sheet_r);
            approximate("thindielectric",
                        "Material \"thindielectric\" → a dielectric of index 1 passing " +
                            std::to_string(1 - sheet_r) +
                            " of the light straight on (its reflection at normal incidence, "
                            "dropped)");
        } else if (type == "mix") {
            Param* names = find(ps, "materials", {"string"});
            if (!names || names->strs.size() != 2)
                fail(at, where + " needs \"string materials\" with two named materials");
            int mi[2];
            for (int i = 0; i < 2; ++i) {
                auto it = named_.find(names->strs[size_t(i)]);
                if (it == named_.end())
                    fail(names->loc, where + ": no named material \"" + names->strs[size_t(i)] + "\"");
                mi[i] = it->second;
            }
            for (Param& p : ps)
                if (p.name == "amount" && p.type == "texture") {
                    p.used = true;
                    unsupported(p.loc, "mix texture", "a textured \"amount\" of " + where);
                }
            const float amount = std::clamp(get_float(ps, "amount", 0.5f), 0.0f, 1.0f);
            const scene::Material& a = scene_.materials[size_t(mi[0])];
            const scene::Material& b = scene_.materials[size_t(mi[1])];
            const bool lamberts = a.model == scene::BsdfModel::kLambert &&
                                  b.model == scene::BsdfModel::kLambert &&
                                  a.diffuse_texture < 0 && b.diffuse_texture < 0;
            if (lamberts) {
                // pbrt picks materials[1] with probability `amount` at each hit: two Lambertians
                // average to one of the mixed albedo.
                m = a;
                m.kd = a.kd * (1 - amount) + b.kd * amount;
                m.ka = m.kd;
            } else {
                m = amount < 0.5f ? a : b;
                if (amount != 0 && amount != 1)
                    approximate("mix",
                                "Material \"mix\" of non-Lambertian materials → the one of "
                                "larger weight, for the whole shape (pbrt picks one per hit)");
            }
        } else {
            unsupported(at, "material " + type, "material type \"" + type + "\"");
            m.model = scene::BsdfModel::kLambert;
            m.kd = Vec3f(0.5f);
            for (Param& p : ps)
                if (p.name == "reflectance" && p.type == "rgb" && p.nums.size() == 3)
                    m.kd = Vec3f(float(p.nums[0]), float(p.nums[1]), float(p.nums[2]));
            for (Param& p : ps) p.used = true;
        }
        check_unused(ps, where);
        return m;
    }
    void read_conductor_spectrum(std::vector<Param>& ps, const std::string& name, Vec3f* out,
                                 bool eta, const std::string& where) {
        for (Param& p : ps) {
            if (p.name != name || p.type != "spectrum" || p.strs.size() != 1) continue;
            p.used = true;
            // pbrt-v4's named metals, metal-<symbol>-eta / -k.
            static const std::pair<const char*, const char*> kMetals[] = {
                {"Au", "gold"}, {"Cu", "copper"}, {"Ag", "silver"}, {"Al", "aluminium"}};
            for (const auto& [sym, preset] : kMetals) {
                const std::string want = std::string("metal-") + sym + (eta ? "-eta" : "-k");
                if (p.strs[0] == want) {
                    const scene::ConductorPreset* c = scene::conductor_preset(preset);
                    *out = eta ? c->eta : c->k;
                    approximate("spectrum " + want, "spectrum \"" + want + "\" of " + where +
                                                        " → Candela's RGB " + preset +
                                                        " preset (spectral detail lost)");
                    return;
                }
            }
            unsupported(p.loc, "named spectrum " + p.strs[0],
                        "named spectrum \"" + p.strs[0] + "\" for \"" + name + "\" of " + where +
                            " (known: metal-Au, metal-Cu, metal-Ag, metal-Al)");
            return;
        }
        *out = get_color(ps, name, *out, where);
    }
    void read_roughness(std::vector<Param>& ps, scene::Material* m, const std::string& where) {
        const bool remap = get_bool(ps, "remaproughness", true);
        float r = get_float(ps, "roughness", 0);
        Param* u = find(ps, "uroughness", {"float"});
        Param* v = find(ps, "vroughness", {"float"});
        if (u || v) {
            const float ur = u && u->nums.size() == 1 ? float(u->nums[0]) : r;
            const float vr = v && v->nums.size() == 1 ? float(v->nums[0]) : r;
            if (ur != vr)
                unsupported(u ? u->loc : v->loc, "anisotropic roughness",
                            "anisotropic roughness (uroughness ≠ vroughness) of " + where);
            r = ur;
        }
        if (r < 0) fail(ps.empty() ? Loc{} : ps[0].loc, where + ": roughness must be ≥ 0");
        m->roughness = candela_roughness(r, remap);
        if (m->roughness * m->roughness < 1e-3f) m->roughness = 0;
    }

    // "reflectance": a colour (get_color) or a named texture (Texture directive) into kd.
    void read_reflectance(std::vector<Param>& ps, scene::Material* m, Vec3f def,
                          const std::string& where) {
        for (Param& p : ps) {
            if (p.name != "reflectance" || p.type != "texture") continue;
            p.used = true;
            if (p.strs.size() != 1) fail(p.loc, "\"texture reflectance\" takes one texture name");
            auto it = textures_.find(p.strs[0]);
            if (it == textures_.end()) fail(p.loc, "no texture named \"" + p.strs[0] + "\"");
            const NamedTexture& t = it->second;
            m->kd = t.value;
            m->diffuse_texture = t.texture;
            m->diffuse_uv = t.uv;
            m->has_checker = t.checker;
            if (t.checker) m->checker = t.pattern;
            m->ka = m->kd;
            return;
        }
        m->kd = get_color(ps, "reflectance", def, where);
        m->ka = m->kd;
    }
    // A dielectric's "eta": a float, a constant spectrum or a named glass (index at 587.6 nm).
    float read_ior(std::vector<Param>& ps, float def, const std::string& where) {
        for (Param& p : ps) {
            if (p.name != "eta" || p.type != "spectrum") continue;
            if (p.nums.size() == 1) {
                p.type = "float";  // a constant spectrum is a float here
            } else if (p.strs.size() == 1 && named_spectrum(p.strs[0]) &&
                       named_spectrum(p.strs[0])->kind == NamedSpectrum::Kind::kIor) {
                p.used = true;
                const float n = named_spectrum(p.strs[0])->ior;
                approximate("spectrum " + p.strs[0],
                            "spectrum \"" + p.strs[0] + "\" of " + where + " → index " +
                                std::to_string(n) + " at 587.6 nm (dispersion dropped)");
                return n;
            } else {
                p.used = true;
                unsupported(p.loc, "dispersion",
                            "a wavelength-dependent \"eta\" of " + where + " (dispersion)");
                return def;
            }
        }
        return get_float(ps, "eta", def);
    }

    // A triangle mesh in pbrt's object space → Candela's world (baked), facing as pbrt faces it.
    void add_mesh(scene::Mesh mesh, const Loc& at) {
        const Mat4 m = mirror() * gs_.ctm;
        Mat4 inv;
        if (!invert(m, &inv)) fail(at, "the shape's transform is singular");
        for (Vec3f& p : mesh.positions) p = transform_point(m, p);
        for (Vec3f& n : mesh.normals) {
            n = normalize(transform_normal(inv, n));
            if (gs_.reverse) n = -n;
        }
        const bool flip = (gs_.reverse != (det3(gs_.ctm) < 0)) != mirror_;
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            uint32_t* ix = &mesh.indices[t];
            bool swap = flip;
            if (!mesh.normals.empty()) {
                // pbrt turns the geometric normal to the side of the shading normals.
                const Vec3f g = cross(mesh.positions[ix[1]] - mesh.positions[ix[0]],
                                      mesh.positions[ix[2]] - mesh.positions[ix[0]]);
                const Vec3f s = mesh.normals[ix[0]] + mesh.normals[ix[1]] + mesh.normals[ix[2]];
                swap = dot(g, s) < 0;
            }
            if (swap) std::swap(ix[1], ix[2]);
        }
        add_ply_mesh(scene_, std::move(mesh), Mat4::identity(), shape_material());
    }

    // "point3 P", "integer indices", "normal N", "point2 uv" of a trianglemesh or bilinearmesh.
    scene::Mesh inline_mesh(std::vector<Param>& ps, const Loc& at, int corners,
                            const std::string& where) {
        scene::Mesh mesh;
        mesh.name = files_[size_t(at.file)] + ":" + std::to_string(at.line) + " " + where;
        Param* P = find(ps, "P", {"point3", "point"});
        if (!P) fail(at, where + " needs \"point3 P\"");
        if (P->nums.size() % 3 != 0 || P->nums.empty())
            fail(P->loc,
                 "\"P\" must hold 3 numbers per vertex, got " + std::to_string(P->nums.size()));
        const size_t nv = P->nums.size() / 3;
        for (size_t i = 0; i < nv; ++i)
            mesh.positions.emplace_back(float(P->nums[3 * i]), float(P->nums[3 * i + 1]),
                                        float(P->nums[3 * i + 2]));
        std::vector<uint32_t> idx;
        if (Param* I = find(ps, "indices", {"integer"})) {
            if (I->nums.size() % size_t(corners) != 0 || I->nums.empty())
                fail(I->loc, "\"indices\" must hold " + std::to_string(corners) + " per " +
                                 (corners == 3 ? "triangle" : "patch") + ", got " +
                                 std::to_string(I->nums.size()));
            for (double d : I->nums) {
                if (d < 0 || d >= double(nv))
                    fail(I->loc, "index " + format_number(d) + " is out of range (" +
                                     std::to_string(nv) + " vertices)");
                idx.push_back(uint32_t(d));
            }
        } else if (nv == size_t(corners)) {
            for (int i = 0; i < corners; ++i) idx.push_back(uint32_t(i));
        } else {
            fail(at,
                 where + " needs \"integer indices\" (it has " + std::to_string(nv) + " vertices)");
        }
        if (corners == 3) {
            mesh.indices = idx;
        } else {  // bilinear patch p00 p10 p01 p11 → (p00 p10 p11), (p00 p11 p01), facing ∂p/∂u ×
                  // ∂p/∂v
            for (size_t q = 0; q < idx.size(); q += 4)
                for (int k : {0, 1, 3, 0, 3, 2}) mesh.indices.push_back(idx[q + size_t(k)]);
        }
        if (Param* N = find(ps, "N", {"normal", "normal3"})) {
            if (N->nums.size() != 3 * nv) fail(N->loc, "\"N\" must hold one normal per vertex");
            for (size_t i = 0; i < nv; ++i)
                mesh.normals.emplace_back(float(N->nums[3 * i]), float(N->nums[3 * i + 1]),
                                          float(N->nums[3 * i + 2]));
        }
        if (Param* uv = find(ps, "uv", {"point2"})) {
            if (uv->nums.size() != 2 * nv) fail(uv->loc, "\"uv\" must hold one point2 per vertex");
            for (size_t i = 0; i < nv; ++i)
                mesh.uvs.emplace_back(float(uv->nums[2 * i]), float(uv->nums[2 * i + 1]));
        }
        return mesh;
    }

    void shape(const Loc& at) {
        const std::string type = next_string("a shape type");
        std::vector<Param> ps = params();
        const std::string where = "Shape \"" + type + "\"";
        need_world(at, "Shape");
        if (type == "trianglemesh" || type == "bilinearmesh") {
            scene::Mesh mesh = inline_mesh(ps, at, type == "trianglemesh" ? 3 : 4, where);
            check_unused(ps, where);
            add_mesh(std::move(mesh), at);
        } else if (type == "loopsubdiv") {
            const int levels = get_int(ps, "levels", 3);
            if (levels < 0 || levels > 10) fail(at, where + ": \"levels\" must be in [0, 10]");
            scene::Mesh mesh = inline_mesh(ps, at, 3, where);
            check_unused(ps, where);
            try {
                mesh = scene::loop_subdivide(mesh, levels);
            } catch (const Error& e) {
                fail(at, where + ": " + e.what());
            }
            add_mesh(std::move(mesh), at);
        } else if (type == "plymesh") {
            Param* f = find(ps, "filename", {"string"});
            if (!f || f->strs.size() != 1) fail(at, where + " needs one \"string filename\"");
            const std::string full = resolve(f->strs[0]);
            if (const std::string problem = file_problem(full); !problem.empty())
                fail(f->loc, "PLY file \"" + full + "\" " + problem);
            check_unused(ps, where);
            add_mesh(read_ply(full), at);
        } else if (type == "sphere") {
            const float r = get_float(ps, "radius", 1);
            if (!(r > 0)) fail(at, where + ": \"radius\" must be > 0");
            const float zmin = get_float(ps, "zmin", -r), zmax = get_float(ps, "zmax", r);
            const float phimax = get_float(ps, "phimax", 360);
            if (zmin > -r || zmax < r || phimax < 360)
                unsupported(at, "partial sphere", "a partial sphere (zmin, zmax or phimax)");
            check_unused(ps, where);
            const bool inward = gs_.reverse != (det3(gs_.ctm) < 0);
            const int mat = shape_material();
            const scene::Material& mm = scene_.materials[size_t(mat)];
            if (inward && (max_component(mm.ke) > 0 || mm.model == scene::BsdfModel::kDielectric))
                unsupported(at, "inward sphere",
                            "an emitting or dielectric sphere facing inwards (ReverseOrientation)");
            scene::Shape s;
            s.type = scene::ShapeType::kSphere;
            s.world_from_object = mirror() * gs_.ctm;
            s.center = Vec3f(0);
            s.radius = r;
            s.material = mat;
            scene_.shapes.push_back(s);
        } else if (type == "disk") {
            const float h = get_float(ps, "height", 0), r = get_float(ps, "radius", 1);
            const float ri = get_float(ps, "innerradius", 0), phimax = get_float(ps, "phimax", 360);
            if (!(r > 0) || ri < 0 || ri >= r) fail(at, where + ": needs 0 ≤ innerradius < radius");
            if (phimax < 360) unsupported(at, "partial disk", "a partial disk (phimax < 360)");
            check_unused(ps, where);
            scene::Shape s;
            s.type = scene::ShapeType::kDisk;
            s.world_from_object = mirror() * gs_.ctm;
            s.center = Vec3f(0, 0, h);
            s.normal = Vec3f(0, 0, gs_.reverse != (det3(gs_.ctm) < 0) ? -1.0f : 1.0f);
            s.radius = r;
            s.inner_radius = ri;
            s.material = shape_material();
            scene_.shapes.push_back(s);
        } else {
            for (Param& p : ps) p.used = true;
            unsupported(at, "shape " + type, "shape type \"" + type + "\"");
        }
    }

    // The shapes of an object, placed by the current transform: each a copy of its prototype's
    // Shape; a mesh's data is shared, not copied.
    void instance(const Loc& at, const std::string& name) {
        auto it = objects_.find(name);
        if (it == objects_.end()) fail(at, "no object named \"" + name + "\" (ObjectBegin defines one)");
        // The prototypes are in Candela's world (mirror()·ctm_def); pbrt places the instance at
        // ctm·ctm_def, i.e. mirror()·ctm·mirror() on top of the prototype.
        const Mat4 t = mirror() * gs_.ctm * mirror();
        // A mirroring instance: tessellation (scene/tessellate.h) restores a mesh's winding
        // under a negative determinant, as add_mesh does when it bakes one; a disk's side is its
        // object-space normal, flipped here as shape() flips it.
        const bool flips = det3(gs_.ctm) < 0;
        for (scene::Shape s : it->second) {
            s.world_from_object = t * s.world_from_object;
            if (flips && s.type == scene::ShapeType::kDisk) s.normal = -s.normal;
            scene_.shapes.push_back(std::move(s));
        }
    }

    void light(const Loc& at) {
        const std::string type = next_string("a light type");
        std::vector<Param> ps = params();
        const std::string where = "LightSource \"" + type + "\"";
        need_world(at, "LightSource");
        const Mat4 m = mirror() * gs_.ctm;
        if (find(ps, "power", {"float"}))
            unsupported(at, "light power", "\"power\" of " + where + " (give I or L and scale)");
        const float sc = get_float(ps, "scale", 1);
        scene::Light l;
        l.ambient = Vec3f(0);
        if (type == "point" || type == "spot") {
            // pbrt's I is radiant intensity (W/sr); Candela's physical point light has π·I_gl.
            const Vec3f I = get_color(ps, "I", Vec3f(1), where, true) * sc;
            const Vec3f from = get_point(ps, "from", Vec3f(0));
            l.type = type == "point" ? scene::LightType::kPoint : scene::LightType::kSpot;
            l.position = transform_point(m, from);
            l.diffuse = l.specular = I / kPi;
            l.kc = 0;
            l.kl = 0;
            l.kq = 1;
            if (type == "spot") {
                const Vec3f to = get_point(ps, "to", Vec3f(0, 0, 1));
                const float cone = get_float(ps, "coneangle", 30);
                const float delta = get_float(ps, "conedeltaangle", 5);
                if (!(cone > 0 && cone <= 90) || delta < 0)
                    fail(at, where + ": needs 0 < coneangle ≤ 90 and conedeltaangle ≥ 0");
                l.spot_direction = normalize(transform_vector(m, to - from));
                // pbrt fades smoothly over the last conedeltaangle degrees; GL's spot has a hard
                // edge: at the middle of the fade, which keeps the power.
                l.spot_cutoff_deg = std::max(cone - 0.5f * std::min(delta, cone), 0.5f);
                l.spot_exponent = 0;
                if (delta > 0)
                    approximate("spot",
                                "spot lights: pbrt's smooth falloff over conedeltaangle "
                                "becomes a hard edge at its middle (docs/import.md)");
            }
        } else if (type == "distant") {
            const Vec3f L = get_color(ps, "L", Vec3f(1), where, true) * sc;
            const Vec3f from = get_point(ps, "from", Vec3f(0)),
                        to = get_point(ps, "to", Vec3f(0, 0, 1));
            l.type = scene::LightType::kDirectional;
            l.direction = normalize(transform_vector(m, to - from));
            // pbrt's L is the irradiance on a surface facing the light; Candela's is π·I_gl.
            l.diffuse = l.specular = L / kPi;
        } else if (type == "infinite") {
            if (Param* f = find(ps, "illuminance", {"float"}))
                unsupported(f->loc, "illuminance", "\"illuminance\" of " + where);
            if (Param* f = find(ps, "portal", {"point3", "point"}))
                unsupported(f->loc, "portal", "a portal (\"portal\") of " + where);
            if (Param* f = find(ps, "filename", {"string"})) {
                if (f->strs.size() != 1) fail(f->loc, "\"string filename\" takes one value");
                for (const Param& p : ps)
                    if (p.name == "L") fail(p.loc, where + ": give \"L\" or \"filename\", not both");
                infinite_map(f->loc, resolve(f->strs[0]), m, sc, where);
            } else {
                scene_.background =
                    scene_.background + get_color(ps, "L", Vec3f(1), where, true) * sc;
            }
            if (scene_.environment.texture >= 0 && max_component(scene_.background) > 0)
                unsupported(at, "infinite map and constant",
                            "an image infinite light beside a constant one");
            check_unused(ps, where);
            return;
        } else if (type == "goniometric" || type == "projection") {
            for (Param& p : ps) p.used = true;
            unsupported(at, "light " + type,
                        "light type \"" + type + "\" (Candela's lights are point, spot, "
                        "directional, area and environment; it has no " + type + " light)");
            return;
        } else {
            for (Param& p : ps) p.used = true;
            unsupported(at, "light " + type, "light type \"" + type + "\"");
            return;
        }
        check_unused(ps, where);
        scene_.lights.push_back(l);
    }

    // pbrt-v4's image infinite light: the map resampled into Candela's lat-long environment.
    void infinite_map(const Loc& at, const std::string& full, const Mat4& world_from_light,
                      float scale, const std::string& where) {
        if (scene_.environment.texture >= 0)
            unsupported(at, "second infinite map", "a second image infinite light");
        scene::Texture src;
        try {
            src = read_texture(full);
        } catch (const Error& e) {
            fail(at, e.what());
        }
        EnvironmentLayout layout = EnvironmentLayout::kEqualAreaOctahedral;
        if (src.width == 2 * src.height)
            layout = EnvironmentLayout::kPbrtV3LatLong;
        else if (src.width != src.height)
            fail(at, where + ": the map \"" + full + "\" is " + std::to_string(src.width) + "×" +
                         std::to_string(src.height) +
                         "; expected a square equal-area map (pbrt-v4) or a 2:1 lat-long map");
        Mat4 light_from_world;
        if (!invert(world_from_light, &light_from_world)) fail(at, where + ": singular transform");
        scene_.environment.texture = int(scene_.textures.size());
        scene_.textures.push_back(resample_environment(src, layout, light_from_world));
        scene_.environment.intensity = scale;
        scene_.environment.rotation_deg = 0;
        const scene::Texture& t = scene_.textures.back();
        approximate("infinite map " + full,
                    where + ": \"" + fs::path(full).filename().string() + "\" (" +
                        (layout == EnvironmentLayout::kEqualAreaOctahedral ? "equal-area octahedral"
                                                                           : "lat-long") +
                        ") resampled bilinearly into a " + std::to_string(t.width) + "×" +
                        std::to_string(t.height) + " lat-long map");
    }

    void area_light(const Loc& at) {
        const std::string type = next_string("an area light type");
        std::vector<Param> ps = params();
        const std::string where = "AreaLightSource \"" + type + "\"";
        need_world(at, "AreaLightSource");
        if (type != "diffuse") {
            for (Param& p : ps) p.used = true;
            unsupported(at, "area light " + type, "area light type \"" + type + "\"");
            return;
        }
        if (find(ps, "power", {"float"})) unsupported(at, "light power", "\"power\" of " + where);
        if (Param* f = find(ps, "filename", {"string"}))
            unsupported(f->loc, "area light image", "an image (\"filename\") of " + where);
        AreaLight a;
        a.L = get_color(ps, "L", Vec3f(1), where, true) * get_float(ps, "scale", 1);
        a.two_sided = get_bool(ps, "twosided", false);
        a.id = ++area_lights_;
        check_unused(ps, where);
        gs_.area = a;
    }

    void need_world(const Loc& at, const char* what) {
        if (!in_world_) fail(at, std::string(what) + " before WorldBegin");
    }

    void skip_arguments() {
        for (;;) {
            const Token& t = peek();
            if (t.kind == Kind::kEnd) return;
            if (t.kind == Kind::kWord && t.text != "true" && t.text != "false") return;
            next();
        }
    }

    void run() {
        for (;;) {
            Token t = next();
            if (t.kind == Kind::kEnd) break;
            if (t.kind != Kind::kWord)
                fail(t.loc, "expected a directive, got \"" + std::string(t.text) + "\"");
            const std::string d(t.text);
            if (d == "Include" || d == "Import") {
                // Nothing is peeked here, so the included file's tokens come next.
                const std::string name = next_string("a file name");
                include(t.loc, name);
            } else if (d == "LookAt") {
                const std::vector<double> v = numbers(9);
                const Vec3f eye = vec3_at(v, 0);
                const Vec3f look = vec3_at(v, 3);
                const Vec3f up = vec3_at(v, 6);
                const Vec3f dir = normalize(look - eye);
                if (!(length(look - eye) > 0) || !(length(cross(normalize(up), dir)) > 1e-6f))
                    fail(t.loc,
                         "LookAt: the up vector and the viewing direction must not be parallel");
                const Vec3f right = normalize(cross(normalize(up), dir));
                const Vec3f new_up = cross(dir, right);
                Mat4 world_from_camera;
                for (int r = 0; r < 3; ++r) {
                    world_from_camera(r, 0) = right[r];
                    world_from_camera(r, 1) = new_up[r];
                    world_from_camera(r, 2) = dir[r];
                    world_from_camera(r, 3) = eye[r];
                }
                Mat4 camera_from_world;
                invert(world_from_camera, &camera_from_world);
                gs_.ctm = gs_.ctm * camera_from_world;
            } else if (d == "Translate") {
                const std::vector<double> v = numbers(3);
                gs_.ctm = gs_.ctm * translate(Vec3f(float(v[0]), float(v[1]), float(v[2])));
            } else if (d == "Scale") {
                const std::vector<double> v = numbers(3);
                gs_.ctm = gs_.ctm * scale(Vec3f(float(v[0]), float(v[1]), float(v[2])));
            } else if (d == "Rotate") {
                const std::vector<double> v = numbers(4);
                const Vec3f axis = vec3_at(v, 1);
                if (!(length(axis) > 0)) fail(t.loc, "Rotate: the axis must not be zero");
                gs_.ctm = gs_.ctm * rotate(radians(float(v[0])), normalize(axis));
            } else if (d == "Transform" || d == "ConcatTransform") {
                const std::vector<double> v = numbers(16);
                float f[16];
                for (int i = 0; i < 16; ++i) f[i] = float(v[size_t(i)]);
                // pbrt's 16 numbers are the matrix column by column (it transposes a row-major
                // read).
                const Mat4 m = Mat4::from_column_major(f);
                gs_.ctm = d == "Transform" ? m : gs_.ctm * m;
            } else if (d == "Identity") {
                gs_.ctm = Mat4::identity();
            } else if (d == "AttributeBegin") {
                GraphicsState s = gs_;
                s.begin = t.loc;
                stack_gs_.push_back(s);
            } else if (d == "AttributeEnd") {
                if (stack_gs_.empty() || (object_ && stack_gs_.size() == object_->depth))
                    fail(t.loc, "AttributeEnd without a matching AttributeBegin");
                gs_ = stack_gs_.back();
                stack_gs_.pop_back();
            } else if (d == "ReverseOrientation") {
                gs_.reverse = !gs_.reverse;
            } else if (d == "WorldBegin") {
                if (in_world_) fail(t.loc, "WorldBegin given twice");
                in_world_ = true;
                gs_.ctm = Mat4::identity();
            } else if (d == "Camera") {
                camera(t.loc);
            } else if (d == "Film") {
                film(t.loc);
            } else if (d == "Sampler") {
                sampler(t.loc);
            } else if (d == "Integrator") {
                integrator(t.loc);
            } else if (d == "PixelFilter") {
                pixel_filter(t.loc);
            } else if (d == "Shape") {
                shape(t.loc);
            } else if (d == "Material") {
                const std::string type = next_string("a material type");
                std::vector<Param> ps = params();
                need_world(t.loc, "Material");
                gs_.material = int(scene_.materials.size());
                scene_.materials.push_back(read_material(type, ps, t.loc));
                scene_.materials.back().name = "material@" + std::to_string(t.loc.line);
            } else if (d == "MakeNamedMaterial") {
                const std::string name = next_string("a material name");
                std::vector<Param> ps = params();
                need_world(t.loc, "MakeNamedMaterial");
                const std::string type = get_string(ps, "type", "");
                if (type.empty())
                    fail(t.loc, "MakeNamedMaterial \"" + name + "\" needs \"string type\"");
                if (named_.count(name))
                    fail(t.loc, "named material \"" + name + "\" defined twice");
                scene::Material m = read_material(type, ps, t.loc);
                m.name = name;
                named_[name] = int(scene_.materials.size());
                scene_.materials.push_back(m);
            } else if (d == "NamedMaterial") {
                const std::string name = next_string("a material name");
                auto it = named_.find(name);
                if (it == named_.end()) fail(t.loc, "no named material \"" + name + "\"");
                gs_.material = it->second;
            } else if (d == "CoordinateSystem") {
                coords_[next_string("a coordinate system name")] = gs_.ctm;
            } else if (d == "CoordSysTransform") {
                const std::string name = next_string("a coordinate system name");
                auto it = coords_.find(name);
                if (it == coords_.end())
                    fail(t.loc, "no coordinate system \"" + name + "\" (CoordinateSystem names one; "
                                "\"camera\" exists after Camera)");
                gs_.ctm = it->second;
            } else if (d == "ObjectBegin") {
                const std::string name = next_string("an object name");
                need_world(t.loc, "ObjectBegin");
                if (object_) fail(t.loc, "ObjectBegin inside the ObjectBegin of \"" + object_->name + "\"");
                GraphicsState s = gs_;
                s.begin = t.loc;
                stack_gs_.push_back(s);
                object_ = OpenObject{name, scene_.shapes.size(), stack_gs_.size(), t.loc};
            } else if (d == "ObjectEnd") {
                if (!object_) fail(t.loc, "ObjectEnd without a matching ObjectBegin");
                if (stack_gs_.size() != object_->depth)
                    fail(t.loc, "ObjectEnd inside an AttributeBegin block of its object");
                std::vector<scene::Shape>& proto = objects_[object_->name];
                proto.assign(scene_.shapes.begin() + std::ptrdiff_t(object_->first),
                             scene_.shapes.end());
                scene_.shapes.resize(object_->first);
                gs_ = stack_gs_.back();
                stack_gs_.pop_back();
                object_.reset();
            } else if (d == "ObjectInstance") {
                const std::string name = next_string("an object name");
                need_world(t.loc, "ObjectInstance");
                if (object_) fail(t.loc, "ObjectInstance inside ObjectBegin");
                instance(t.loc, name);
            } else if (d == "Texture") {
                texture(t.loc);
            } else if (d == "LightSource") {
                light(t.loc);
            } else if (d == "AreaLightSource") {
                area_light(t.loc);
            } else {
                unsupported(t.loc, "directive " + d,
                            "unknown or unsupported directive \"" + d + "\"");
                skip_arguments();
            }
        }
        if (object_) fail(object_->at, "ObjectBegin without a matching ObjectEnd");
        if (!stack_gs_.empty())
            fail(stack_gs_.back().begin, "AttributeBegin without a matching AttributeEnd");
    }

    // Texture "name" "spectrum" "imagemap" | "checkerboard" | "constant" …
    void texture(const Loc& at) {
        const std::string name = next_string("a texture name");
        const std::string kind = next_string("a texture type (\"spectrum\" or \"float\")");
        const std::string cls = next_string("a texture class");
        std::vector<Param> ps = params();
        need_world(at, "Texture");
        const std::string where = "Texture \"" + name + "\" (\"" + cls + "\")";
        if (kind != "spectrum" && kind != "float")
            fail(at, "texture type must be \"spectrum\" or \"float\", got \"" + kind + "\"");
        if (kind == "float") {
            for (Param& p : ps) p.used = true;
            unsupported(at, "float texture", "a float texture (" + where + ")");
            return;
        }
        NamedTexture t;
        const std::string mapping = get_string(ps, "mapping", "uv");
        if (mapping != "uv")
            unsupported(at, "texture mapping " + mapping, "mapping \"" + mapping + "\" of " + where);
        const float su = get_float(ps, "uscale", 1), sv = get_float(ps, "vscale", 1);
        const float du = get_float(ps, "udelta", 0), dv = get_float(ps, "vdelta", 0);
        if (su == 0 || sv == 0) fail(at, where + ": uscale and vscale must not be 0");
        if (cls == "imagemap") {
            Param* f = find(ps, "filename", {"string"});
            if (!f || f->strs.size() != 1) fail(at, where + " needs one \"string filename\"");
            const std::string full = resolve(f->strs[0]);
            const std::string encoding = get_string(ps, "encoding", "sRGB");
            float gamma = 0;
            if (encoding.rfind("gamma ", 0) == 0) {
                const std::string g = encoding.substr(6);
                auto [e, ec] = std::from_chars(g.data(), g.data() + g.size(), gamma);
                if (ec != std::errc() || e != g.data() + g.size() || !(gamma > 0))
                    fail(at, where + ": bad \"encoding\" \"" + encoding + "\"");
            } else if (encoding != "sRGB" && encoding != "linear") {
                fail(at, where + ": \"encoding\" must be sRGB, linear or \"gamma g\", got \"" +
                             encoding + "\"");
            }
            const float sc = get_float(ps, "scale", 1);
            const bool invert = get_bool(ps, "invert", false);
            const std::string filter = get_string(ps, "filter", "bilinear");
            const std::string wrap = get_string(ps, "wrap", "repeat");
            get_float(ps, "maxanisotropy", 8);
            scene::Texture tex;
            try {
                tex = read_texture(full, encoding != "sRGB");
            } catch (const Error& e) {
                fail(f->loc, e.what());
            }
            for (size_t i = 0; i < tex.rgba.size(); ++i) {
                if (i % 4 == 3) continue;
                float& v = tex.rgba[i];
                if (gamma > 0) v = std::pow(std::max(v, 0.0f), gamma);
                v *= sc;
                if (invert) v = 1 - v;
                v = std::clamp(v, 0.0f, 1.0f);  // pbrt: RGBAlbedoSpectrum(Clamp(rgb, 0, 1))
            }
            if (filter == "point") {
                tex.sampler.mag_filter = scene::TextureFilter::kNearest;
                tex.sampler.min_filter = scene::TextureFilter::kNearest;
            } else if (filter == "bilinear") {
                tex.sampler.min_filter = scene::TextureFilter::kLinear;
            } else if (filter == "trilinear" || filter == "ewa") {
                if (filter == "ewa")
                    approximate("ewa", "texture filter \"ewa\" → trilinear mipmapping");
            } else {
                fail(at, where + ": \"filter\" must be point, bilinear, trilinear or ewa");
            }
            if (wrap == "repeat") {
            } else if (wrap == "clamp" || wrap == "black") {
                tex.sampler.wrap_s = tex.sampler.wrap_t = scene::TextureWrap::kClampToEdge;
                if (wrap == "black")
                    approximate("wrap black",
                                "texture wrap \"black\" → clamp to the edge texels");
            } else {
                fail(at, where + ": \"wrap\" must be repeat, black or clamp");
            }
            t.texture = int(scene_.textures.size());
            scene_.textures.push_back(std::move(tex));
            t.uv = scene::UvTransform{su, 0, du, 0, sv, dv};
        } else if (cls == "checkerboard") {
            if (get_int(ps, "dimension", 2) != 2)
                unsupported(at, "checkerboard 3d", "a 3D checkerboard (" + where + ")");
            t.checker = true;
            t.pattern.a = texture_color(ps, "tex1", Vec3f(1), where);
            t.pattern.b = texture_color(ps, "tex2", Vec3f(0), where);
            // pbrt: square (floor(su·u + du) + floor(sv·v + dv)) even → tex1.
            t.pattern.scale = Vec2f(su, sv);
            t.uv = scene::UvTransform{1, 0, du / su, 0, 1, dv / sv};
            t.texture = int(scene_.textures.size());
            scene_.textures.push_back(bake_checker(t.pattern));
        } else if (cls == "constant") {
            t.value = texture_color(ps, "value", Vec3f(1), where);
        } else {
            for (Param& p : ps) p.used = true;
            unsupported(at, "texture " + cls, "texture class \"" + cls + "\"");
        }
        check_unused(ps, where);
        textures_[name] = t;
    }
    // A colour parameter of a texture: rgb, spectrum or float ("float tex1" 0.2 is grey).
    Vec3f texture_color(std::vector<Param>& ps, const std::string& name, Vec3f def,
                        const std::string& where) {
        for (Param& p : ps)
            if (p.name == name && p.type == "float") {
                p.used = true;
                if (p.nums.size() != 1) fail(p.loc, "\"float " + name + "\" takes one value");
                return Vec3f(float(p.nums[0]));
            }
        return get_color(ps, name, def, where);
    }

    void camera(const Loc& at) {
        const std::string type = next_string("a camera type");
        std::vector<Param> ps = params();
        if (in_world_) fail(at, "Camera inside the world block (after WorldBegin)");
        const std::string where = "Camera \"" + type + "\"";
        ortho_ = type == "orthographic";
        if (type != "perspective" && !ortho_) {
            for (Param& p : ps) p.used = true;
            unsupported(at, "camera " + type, "camera type \"" + type + "\"");
        }
        const float fov = ortho_ ? 90 : get_float(ps, "fov", 90);
        if (!(fov > 0 && fov < 180)) fail(at, where + ": \"fov\" must be in (0, 180)");
        window_.reset();
        if (Param* w = find(ps, "screenwindow", {"float"})) {
            if (w->nums.size() != 4) fail(w->loc, "\"screenwindow\" takes 4 numbers");
            window_ = {float(w->nums[0]), float(w->nums[1]), float(w->nums[2]),
                       float(w->nums[3])};
            window_at_ = w->loc;
            if (!((*window_)[1] > (*window_)[0] && (*window_)[3] > (*window_)[2]))
                fail(w->loc, "\"screenwindow\" must be [xmin xmax ymin ymax] with min < max");
            if (!ortho_)
                unsupported(w->loc, "perspective screenwindow",
                            "\"screenwindow\" of a perspective camera");
        }
        get_float(ps, "shutteropen", 0);
        get_float(ps, "shutterclose", 1);
        if (get_float(ps, "lensradius", 0) != 0)
            unsupported(at, "lensradius", "a thin lens (\"lensradius\" > 0) of " + where);
        get_float(ps, "focaldistance", 1e6f);
        check_unused(ps, where);
        set_camera(gs_.ctm, fov, at);
        Mat4 world_from_camera;
        if (invert(gs_.ctm, &world_from_camera)) coords_["camera"] = world_from_camera;
    }

    void film(const Loc& at) {
        const std::string type = next_string("a film type");
        std::vector<Param> ps = params();
        const std::string where = "Film \"" + type + "\"";
        if (type != "rgb") {
            for (Param& p : ps) p.used = true;
            unsupported(at, "film " + type, "film type \"" + type + "\"");
            return;
        }
        const int w = get_int(ps, "xresolution", 1280), h = get_int(ps, "yresolution", 720);
        if (w < 1 || h < 1 || w > 65536 || h > 65536)
            fail(at, where + ": resolution must be in [1, 65536]");
        get_string(ps, "filename", "");  // the output is named by `candela render -o`
        check_unused(ps, where);
        scene_.settings.width = w;
        scene_.settings.height = h;
    }

    void sampler(const Loc& at) {
        const std::string type = next_string("a sampler type");
        std::vector<Param> ps = params();
        const std::string where = "Sampler \"" + type + "\"";
        static const std::set<std::string> kQuasi = {"halton",      "sobol",   "zsobol",
                                                     "paddedsobol", "pmj02bn", "stratified"};
        int spp = 16;
        if (type == "independent") {
            scene_.settings.path.sampler = scene::SamplerKind::kIndependent;
        } else if (kQuasi.count(type)) {
            scene_.settings.path.sampler = scene::SamplerKind::kSobol;
        } else {
            for (Param& p : ps) p.used = true;
            unsupported(at, "sampler " + type, "sampler type \"" + type + "\"");
        }
        if (type == "stratified") {
            spp = get_int(ps, "xsamples", 4) * get_int(ps, "ysamples", 4);
            get_bool(ps, "jitter", true);
        } else {
            spp = get_int(ps, "pixelsamples", 16);
        }
        if (Param* p = find(ps, "randomization", {"string"})) p->used = true;
        const int seed = get_int(ps, "seed", 0);
        if (spp < 1 || spp > (1 << 20))
            fail(at, where + ": samples per pixel must be in [1, 2^20]");
        check_unused(ps, where);
        scene_.settings.spp = spp;
        scene_.settings.seed = uint64_t(seed);
    }

    void integrator(const Loc& at) {
        const std::string type = next_string("an integrator type");
        std::vector<Param> ps = params();
        const std::string where = "Integrator \"" + type + "\"";
        if (type != "path") {
            for (Param& p : ps) p.used = true;
            unsupported(at, "integrator " + type,
                        "integrator \"" + type + "\" (Candela's path tracer stands in)");
        }
        const int depth = get_int(ps, "maxdepth", 5);
        if (depth < 0 || depth > 1024) fail(at, where + ": \"maxdepth\" must be in [0, 1024]");
        if (get_bool(ps, "regularize", false))
            unsupported(at, "regularize", "\"regularize\" of " + where);
        // Candela samples lights its own way (trace/); pbrt's choice of light sampler does not
        // change the expected image.
        get_string(ps, "lightsampler", "bvh");
        check_unused(ps, where);
        scene_.settings.method = "path";
        scene_.settings.path.max_depth = depth;
    }

    void pixel_filter(const Loc& at) {
        const std::string type = next_string("a filter type");
        std::vector<Param> ps = params();
        const std::string where = "PixelFilter \"" + type + "\"";
        scene::FilterKind k = scene::FilterKind::kGaussian;
        float def = 1.5f;
        if (type == "box") {
            k = scene::FilterKind::kBox;
            def = 0.5f;
        } else if (type == "mitchell") {
            k = scene::FilterKind::kMitchell;
            def = 2;
        } else if (type != "gaussian") {
            for (Param& p : ps) p.used = true;
            unsupported(at, "filter " + type, "pixel filter \"" + type + "\"");
            return;
        }
        const float xr = get_float(ps, "xradius", def), yr = get_float(ps, "yradius", def);
        if (xr != yr) unsupported(at, "filter radii", "different x and y radii of " + where);
        if (!(xr > 0)) fail(at, where + ": radius must be > 0");
        check_unused(ps, where);
        scene_.settings.path.filter = k;
        scene_.settings.path.filter_radius = xr;
    }

    void finish() {
        const float w = float(scene_.settings.width), h = float(scene_.settings.height);
        // pbrt's fov spans the shorter image axis; Candela's is vertical.
        scene_.camera.fov_y_deg =
            w >= h ? fov_ : degrees(2 * std::atan(std::tan(radians(fov_) / 2) * h / w));
        if (ortho_) {
            // pbrt's screen window is in camera-space units; by default [-1, 1] on the shorter
            // image axis. Candela's orthographic view is centred with the image's aspect.
            const float a = w / h;
            std::array<float, 4> win = a >= 1 ? std::array<float, 4>{-a, a, -1, 1}
                                              : std::array<float, 4>{-1, 1, -1 / a, 1 / a};
            if (window_) {
                win = *window_;
                const float ww = win[1] - win[0], wh = win[3] - win[2];
                const bool centred = std::fabs(win[0] + win[1]) <= 1e-4f * ww &&
                                     std::fabs(win[2] + win[3]) <= 1e-4f * wh;
                if (!centred || std::fabs(ww / wh - a) > 1e-3f * a)
                    unsupported(window_at_, "screenwindow",
                                "an off-centre \"screenwindow\", or one whose aspect is not the "
                                "film's");
            }
            scene_.camera.projection = scene::Camera::Projection::kOrthographic;
            scene_.camera.ortho_height = win[3] - win[2];
            scene_.camera.z_near = 0;  // pbrt's orthographic rays start on the camera plane
        }
        if (scene_.shapes.empty() && scene_.lights.empty())
            throw Error(files_[0], 0, 0, "no shapes or lights: nothing to render");
        const Bounds3f b = scene_.world_bounds();
        if (!scene_.shapes.empty() && !b.empty()) {
            const float reach = length(b.diagonal()) + length(scene_.camera.position - b.center());
            scene_.camera.z_far = std::max(scene_.camera.z_far, 2 * reach);
        }
    }

    LoadOptions options_;
    std::vector<std::string> files_;
    fs::path base_;
    std::vector<std::unique_ptr<Source>> stack_;
    std::deque<std::string> strings_;
    Token peek_;
    bool peeked_ = false;
    Loc last_;
    std::set<std::string> warned_;
    scene::Scene scene_;
    GraphicsState gs_;
    std::vector<GraphicsState> stack_gs_;
    bool in_world_ = false;
    bool mirror_ = false;
    float fov_ = 90;
    bool ortho_ = false;
    std::optional<std::array<float, 4>> window_;  // Camera "screenwindow"
    Loc window_at_;
    int default_material_ = -1;
    int area_lights_ = 0;
    std::map<std::pair<int, int>, int> emissive_;
    std::map<std::string, int> named_;
    std::map<std::string, NamedTexture> textures_;
    std::map<std::string, Mat4> coords_;  // CoordinateSystem (and "camera")
    struct OpenObject {
        std::string name;
        size_t first = 0;  // its first shape in scene_.shapes
        size_t depth = 0;  // stack_gs_.size() inside it
        Loc at;
    };
    std::optional<OpenObject> object_;
    std::map<std::string, std::vector<scene::Shape>> objects_;
};

}  // namespace

scene::Scene parse_pbrt(std::string_view text, const std::string& path,
                        const LoadOptions& options) {
    return Parser(path, options).parse(std::string(text));
}

scene::Scene load_pbrt(const std::string& path, const LoadOptions& options) {
    if (const std::string problem = file_problem(path); !problem.empty())
        throw Error(path, 0, 0, "pbrt scene file " + problem);
    std::string text;
    if (!read_whole_file(path, &text)) throw Error(path, 0, 0, "cannot open the pbrt scene file");
    return Parser(path, options).parse(std::move(text));
}

}  // namespace candela::io
