#include "candela/io/mitsuba.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/spectrum.h"
#include "candela/io/files.h"
#include "candela/io/obj.h"
#include "candela/io/ply.h"
#include "candela/scene/conductors.h"

namespace candela::io {

namespace fs = std::filesystem;

namespace {

// Mitsuba's path integrator with max_depth −1 has no bound; Candela's path tracer stops at its
// largest depth (Russian roulette ends paths long before).
constexpr int kUnboundedDepth = 1024;
constexpr int kMaxIncludeDepth = 16;
// Elements nested deeper than this are refused before anything walks them recursively.
constexpr int kMaxNesting = 64;

// One XML file: its text (pugixml's offsets index it) and where its lines start.
struct Doc {
    std::string path, text;
    pugi::xml_document xml;
    std::vector<size_t> line_starts{0};

    void index_lines() {
        for (size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') line_starts.push_back(i + 1);
    }
    // 1-based line and column (bytes) of a byte offset; 0, 0 when unknown. pugixml gives an
    // element's offset as that of its name: the column is that of its '<'.
    std::pair<int, int> line_col(ptrdiff_t offset) const {
        if (offset < 0) return {0, 0};
        size_t off = std::min(size_t(offset), text.size());
        if (off > 0 && text[off - 1] == '<') --off;
        const auto it = std::upper_bound(line_starts.begin(), line_starts.end(), off);
        const size_t line = size_t(it - line_starts.begin());
        return {int(line), int(off - line_starts[line - 1]) + 1};
    }
};

// An element and the file it is in.
struct XNode {
    pugi::xml_node n;
    int doc = 0;
};

// A child element of an object: a property (<float name="fov" .../>), a nested object or a ref.
struct Prop {
    XNode x;
    std::string tag, name;
    bool used = false;
};

// An object element (<bsdf type="diffuse">) and its children.
struct Obj {
    XNode x;
    std::string tag, type, where;
    std::vector<Prop> props;
};

const std::set<std::string>& object_tags() {
    static const std::set<std::string> kTags = {"integrator", "sensor", "shape",  "bsdf",
                                                "emitter",    "texture", "film",  "sampler",
                                                "rfilter",    "medium",  "phase", "volume"};
    return kTags;
}

// Mitsuba 3's named indices of refraction (include/mitsuba/render/ior.h).
const std::map<std::string, float>& named_iors() {
    static const std::map<std::string, float> kIors = {
        {"vacuum", 1.0f},          {"helium", 1.00004f},
        {"hydrogen", 1.00013f},    {"air", 1.00028f},
        {"carbon dioxide", 1.00045f}, {"water", 1.3330f},
        {"acetone", 1.36f},        {"ethanol", 1.361f},
        {"carbon tetrachloride", 1.461f}, {"glycerol", 1.4729f},
        {"benzene", 1.501f},       {"silicone oil", 1.52045f},
        {"bromine", 1.661f},       {"water ice", 1.31f},
        {"fused quartz", 1.458f},  {"pyrex", 1.470f},
        {"acrylic glass", 1.49f},  {"polypropylene", 1.49f},
        {"bk7", 1.5046f},          {"sodium chloride", 1.544f},
        {"amber", 1.55f},          {"pet", 1.5750f},
        {"diamond", 2.419f}};
    return kIors;
}

double det3(const Mat4& m) {
    return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
           m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

// A conductor's classic face (for the methods that do not path trace), as the pbrt loader
// derives it: the Fresnel reflectance at normal incidence as specular and mirror colour.
void conductor_classic_face(scene::Material* m) {
    Vec3f f0;
    for (int i = 0; i < 3; ++i) {
        const float n = m->eta[i], k = m->k[i];
        f0[i] = ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k);
    }
    m->kd = Vec3f(0);
    m->ka = Vec3f(0);
    m->ks = f0;
    m->kr = f0;
    const float alpha = std::max(m->roughness * m->roughness, 1e-3f);
    m->shininess = std::clamp(2 / (alpha * alpha) - 2, 0.0f, 128.0f);
}

void flip_winding(scene::Mesh* mesh) {
    for (size_t t = 0; t + 2 < mesh->indices.size(); t += 3)
        std::swap(mesh->indices[t + 1], mesh->indices[t + 2]);
    for (Vec3f& n : mesh->normals) n = -n;
}

// Mitsuba's face_normals: every triangle shaded with its own geometric normal. Candela shades a
// mesh without normals smoothly, so the triangles get vertices of their own carrying that normal.
void use_face_normals(scene::Mesh* mesh) {
    scene::Mesh flat;
    flat.name = mesh->name;
    for (size_t t = 0; t + 2 < mesh->indices.size(); t += 3) {
        const uint32_t* ix = &mesh->indices[t];
        const Vec3f p0 = mesh->positions[ix[0]], p1 = mesh->positions[ix[1]],
                    p2 = mesh->positions[ix[2]];
        const Vec3f n = normalize(cross(p1 - p0, p2 - p0));
        for (int k = 0; k < 3; ++k) {
            flat.indices.push_back(uint32_t(flat.positions.size()));
            flat.positions.push_back(mesh->positions[ix[k]]);
            flat.normals.push_back(n);
            if (!mesh->uvs.empty()) flat.uvs.push_back(mesh->uvs[ix[k]]);
        }
    }
    *mesh = std::move(flat);
}

class Loader {
public:
    Loader(const std::string& path, const LoadOptions& options) : options_(options) {
        main_dir_ = fs::path(path).parent_path();
        scene_.source_path = path;
    }

    scene::Scene parse(std::string_view text, const std::string& path) {
        scene::RenderSettings& rs = scene_.settings;
        rs.method = "path";
        rs.width = 768;  // hdrfilm's defaults
        rs.height = 576;
        rs.spp = 4;  // the independent sampler's default sample_count
        rs.path.max_depth = kUnboundedDepth;  // Mitsuba's default integrator: path, max_depth −1
        rs.path.roulette_depth = 5;
        rs.path.sampler = scene::SamplerKind::kIndependent;
        rs.path.filter = scene::FilterKind::kGaussian;  // hdrfilm's default rfilter
        rs.path.filter_radius = 1.5f;
        scene_.background = Vec3f(0);
        set_camera(Mat4::identity(), Loc{});
        const int d = load_doc(path, std::string(text), Loc{-1, -1});
        collect(d, 0);
        find_illuminant();
        for (const XNode& x : top_) instantiate_top(x);
        finish();
        return std::move(scene_);
    }

private:
    struct Loc {
        int doc = -1;
        ptrdiff_t offset = -1;
    };
    static Loc loc(const XNode& x) { return Loc{x.doc, x.n.offset_debug()}; }

    // ---- errors ----
    [[noreturn]] void fail(const Loc& l, const std::string& msg) const {
        if (l.doc < 0) throw Error(scene_.source_path, 0, 0, msg);
        const Doc& d = *docs_[size_t(l.doc)];
        const auto [line, col] = d.line_col(l.offset);
        throw Error(d.path, line, col, msg);
    }
    [[noreturn]] void fail(const XNode& x, const std::string& msg) const { fail(loc(x), msg); }
    // What Candela cannot honour: an error, or one warning per kind when lenient.
    void unsupported(const XNode& x, const std::string& kind, const std::string& msg) {
        if (!options_.lenient)
            fail(x, msg + " (Candela cannot honour it; --lenient skips it with a warning)");
        if (warned_.insert(kind).second) {
            const Doc& d = *docs_[size_t(x.doc)];
            const auto [line, col] = d.line_col(x.n.offset_debug());
            warn(Error::format(d.path, line, col, msg + "; skipped (--lenient)"));
        }
    }
    // What maps approximately: one line per kind in Scene::approximations, and one warning.
    void approximate(const std::string& kind, const std::string& msg) {
        if (!warned_.insert("approx " + kind).second) return;
        scene_.approximations.push_back(msg);
        warn(scene_.source_path + ": " + msg);
    }

    // ---- files ----
    int load_doc(const std::string& path, std::string text, const Loc& from) {
        auto d = std::make_unique<Doc>();
        d->path = path;
        d->text = std::move(text);
        d->index_lines();
        const int index = int(docs_.size());
        docs_.push_back(std::move(d));
        Doc& doc = *docs_.back();
        const pugi::xml_parse_result r =
            doc.xml.load_buffer(doc.text.data(), doc.text.size(), pugi::parse_default,
                                pugi::encoding_utf8);
        if (!r)
            fail(Loc{index, ptrdiff_t(r.offset)},
                 std::string("malformed XML: ") + r.description());
        (void)from;
        check_nesting(XNode{doc.xml, index}, 0);
        return index;
    }
    void check_nesting(const XNode& x, int depth) const {
        for (pugi::xml_node c : x.n.children()) {
            if (c.type() != pugi::node_element) continue;
            if (depth >= kMaxNesting)
                fail(XNode{c, x.doc}, "elements nested deeper than " + std::to_string(kMaxNesting));
            check_nesting(XNode{c, x.doc}, depth + 1);
        }
    }
    // A file named in `x`'s document: relative to that document's folder, then to the main
    // scene's folder (Mitsuba's file resolver); an error at `x` when neither has it.
    std::string resolve(const XNode& x, const std::string& name, const std::string& what) const {
        fs::path p(name);
        if (p.is_absolute()) {
            if (!fs::is_regular_file(p)) fail(x, what + " \"" + name + "\" not found");
            return p.string();
        }
        const fs::path here = fs::path(docs_[size_t(x.doc)]->path).parent_path() / p;
        if (fs::is_regular_file(here)) return here.lexically_normal().string();
        const fs::path main = main_dir_ / p;
        if (fs::is_regular_file(main)) return main.lexically_normal().string();
        fail(x, what + " \"" + name + "\" not found (looked for " +
                    here.lexically_normal().string() + ")");
    }

    // ---- pass 1: the top-level objects, ids, defaults and includes ----
    void collect(int d, int depth) {
        const XNode root{docs_[size_t(d)]->xml.document_element(), d};
        if (!root.n || std::string(root.n.name()) != "scene")
            fail(root.n ? root : XNode{docs_[size_t(d)]->xml, d},
                 "expected a <scene> root element");
        const std::string version = root.n.attribute("version").value();
        if (version.empty()) fail(root, "<scene> needs a version attribute (version=\"3.0.0\")");
        const int major = std::atoi(version.c_str());
        if (major < 2 || major > 3)
            fail(root, "scene version \"" + version +
                           "\": Candela reads Mitsuba 2 and 3 scenes (version 2.x or 3.x)");
        for (pugi::xml_node c : root.n.children()) {
            if (c.type() != pugi::node_element) continue;
            const XNode x{c, d};
            const std::string tag = c.name();
            if (tag == "default") {
                const std::string name = c.attribute("name").value();
                if (name.empty() || !c.attribute("value"))
                    fail(x, "<default> needs name and value attributes");
                defaults_.emplace(name, c.attribute("value").value());
            } else if (tag == "include") {
                if (depth >= kMaxIncludeDepth)
                    fail(x, "includes nested deeper than " + std::to_string(kMaxIncludeDepth) +
                                " (does a file include itself?)");
                const std::string name = attr(x, "filename");
                if (name.empty()) fail(x, "<include> needs a filename attribute");
                const std::string full = resolve(x, name, "include file");
                std::ifstream in(full, std::ios::binary);
                if (!in) fail(x, "cannot open include file \"" + full + "\"");
                std::string text((std::istreambuf_iterator<char>(in)),
                                 std::istreambuf_iterator<char>());
                collect(load_doc(full, std::move(text), loc(x)), depth + 1);
            } else if (object_tags().count(tag)) {
                register_ids(x);
                top_.push_back(x);
            } else {
                unsupported(x, "top-level " + tag, "<" + tag + "> at the top level of a scene");
            }
        }
    }
    void register_ids(const XNode& x) {
        if (pugi::xml_attribute id = x.n.attribute("id")) {
            const std::string name = id.value();
            auto [it, fresh] = ids_.emplace(name, x);
            if (!fresh) {
                const Doc& d = *docs_[size_t(it->second.doc)];
                const auto [line, col] = d.line_col(it->second.n.offset_debug());
                fail(x, "id \"" + name + "\" is already defined at " +
                            Error::format(d.path, line, col, "").substr(
                                0, Error::format(d.path, line, col, "").size() - 2));
            }
        }
        for (pugi::xml_node c : x.n.children())
            if (c.type() == pugi::node_element && object_tags().count(c.name()))
                register_ids(XNode{c, x.doc});
    }

    // An attribute with $name replaced by the <default> of that name.
    std::string attr(const XNode& x, const char* name) const {
        const std::string raw = x.n.attribute(name).value();
        if (raw.find('$') == std::string::npos) return raw;
        std::string out;
        for (size_t i = 0; i < raw.size(); ++i) {
            if (raw[i] != '$') {
                out += raw[i];
                continue;
            }
            size_t e = i + 1;
            while (e < raw.size() && (std::isalnum(static_cast<unsigned char>(raw[e])) ||
                                      raw[e] == '_'))
                ++e;
            const std::string key = raw.substr(i + 1, e - i - 1);
            auto it = defaults_.find(key);
            if (key.empty() || it == defaults_.end())
                fail(x, "$" + key + " in attribute " + name + " has no <default name=\"" + key +
                            "\" value=\"...\"/>");
            out += it->second;
            i = e - 1;
        }
        return out;
    }

    // ---- objects and their properties ----
    Obj object(const XNode& x) {
        Obj o;
        o.x = x;
        o.tag = x.n.name();
        o.type = attr(x, "type");
        if (o.type.empty()) fail(x, "<" + o.tag + "> needs a type attribute");
        o.where = "<" + o.tag + " type=\"" + o.type + "\">";
        std::set<std::string> names;
        for (pugi::xml_node c : x.n.children()) {
            if (c.type() != pugi::node_element) continue;
            Prop p;
            p.x = XNode{c, x.doc};
            p.tag = c.name();
            p.name = attr(p.x, "name");
            if (!p.name.empty() && !names.insert(p.name).second)
                fail(p.x, o.where + ": property \"" + p.name + "\" is given twice");
            o.props.push_back(std::move(p));
        }
        return o;
    }
    Prop* find(Obj& o, const std::string& name) {
        for (Prop& p : o.props)
            if (p.name == name && p.tag != "ref") return &p;
        for (Prop& p : o.props)
            if (p.name == name) return &p;
        return nullptr;
    }
    // The nested objects (or refs to objects) with a tag, e.g. a shape's bsdf.
    std::vector<XNode> children(Obj& o, const std::string& tag) {
        std::vector<XNode> out;
        for (Prop& p : o.props) {
            if (p.tag == tag) {
                p.used = true;
                out.push_back(p.x);
            } else if (p.tag == "ref") {
                const XNode target = deref(p.x);
                if (std::string(target.n.name()) == tag) {
                    p.used = true;
                    out.push_back(target);
                }
            }
        }
        return out;
    }
    XNode deref(const XNode& ref) {
        const std::string id = attr(ref, "id");
        if (id.empty()) fail(ref, "<ref> needs an id attribute");
        auto it = ids_.find(id);
        if (it == ids_.end()) fail(ref, "<ref id=\"" + id + "\">: no object has this id");
        return it->second;
    }
    void check_unused(Obj& o) {
        for (Prop& p : o.props) {
            if (p.used) continue;
            p.used = true;
            const std::string what = p.name.empty() ? "<" + p.tag + ">" : "\"" + p.name + "\"";
            unsupported(p.x, "parameter " + p.name + " of " + o.type,
                        o.where + ": " + what + " (<" + p.tag + ">) is not read");
        }
    }

    [[noreturn]] void wrong_type(const Obj& o, const Prop& p, const std::string& want) const {
        fail(p.x, o.where + ": \"" + p.name + "\" must be " + want + ", got <" + p.tag + ">");
    }
    std::string value_of(const Prop& p) const {
        if (!p.x.n.attribute("value")) fail(p.x, "<" + p.tag + " name=\"" + p.name +
                                                     "\"> needs a value attribute");
        return attr(p.x, "value");
    }
    double number(const XNode& x, const std::string& s, const std::string& what) const {
        const char* b = s.c_str();
        while (*b == ' ' || *b == '\t' || *b == '\n' || *b == '\r') ++b;
        char* e = nullptr;
        const double v = std::strtod(b, &e);
        while (e && (*e == ' ' || *e == '\t' || *e == '\n' || *e == '\r')) ++e;
        if (e == b || !e || *e != '\0' || !std::isfinite(v) || std::fabs(v) > 3.4e38)
            fail(x, what + ": expected a finite number, got \"" + s + "\"");
        return v;
    }
    // Numbers separated by commas and/or white space.
    std::vector<double> numbers(const XNode& x, const std::string& s, const std::string& what) {
        std::vector<double> out;
        std::string cur;
        for (size_t i = 0; i <= s.size(); ++i) {
            const char c = i < s.size() ? s[i] : ',';
            if (c == ',' || c == ' ' || c == '\t' || c == '\n' || c == '\r') {
                if (!cur.empty()) out.push_back(number(x, cur, what));
                cur.clear();
            } else {
                cur += c;
            }
        }
        return out;
    }

    float get_float(Obj& o, const std::string& name, float def) {
        Prop* p = find(o, name);
        if (!p) return def;
        p->used = true;
        if (p->tag != "float" && p->tag != "integer") wrong_type(o, *p, "a <float>");
        return float(number(p->x, value_of(*p), o.where + " \"" + name + "\""));
    }
    int get_int(Obj& o, const std::string& name, int def) {
        Prop* p = find(o, name);
        if (!p) return def;
        p->used = true;
        if (p->tag != "integer") wrong_type(o, *p, "an <integer>");
        const double v = number(p->x, value_of(*p), o.where + " \"" + name + "\"");
        if (v != std::floor(v) || std::fabs(v) > 2e9)
            fail(p->x, o.where + " \"" + name + "\": expected an integer, got \"" +
                           value_of(*p) + "\"");
        return int(v);
    }
    bool get_bool(Obj& o, const std::string& name, bool def) {
        Prop* p = find(o, name);
        if (!p) return def;
        p->used = true;
        if (p->tag != "boolean") wrong_type(o, *p, "a <boolean>");
        const std::string v = value_of(*p);
        if (v == "true") return true;
        if (v == "false") return false;
        fail(p->x, o.where + " \"" + name + "\": expected true or false, got \"" + v + "\"");
    }
    std::string get_string(Obj& o, const std::string& name, const std::string& def) {
        Prop* p = find(o, name);
        if (!p) return def;
        p->used = true;
        if (p->tag != "string") wrong_type(o, *p, "a <string>");
        return value_of(*p);
    }
    Vec3f xyz(const XNode& x, const std::string& what, float def) {
        if (x.n.attribute("value")) {
            const std::vector<double> v = numbers(x, attr(x, "value"), what);
            if (v.size() == 1) return Vec3f(float(v[0]));
            if (v.size() != 3) fail(x, what + ": expected 3 numbers, got " +
                                           std::to_string(v.size()));
            return Vec3f(float(v[0]), float(v[1]), float(v[2]));
        }
        Vec3f r(def);
        const char* axes[3] = {"x", "y", "z"};
        for (int k = 0; k < 3; ++k)
            if (x.n.attribute(axes[k])) r[k] = float(number(x, attr(x, axes[k]), what));
        return r;
    }
    std::optional<Vec3f> get_point(Obj& o, const std::string& name) {
        Prop* p = find(o, name);
        if (!p) return std::nullopt;
        p->used = true;
        if (p->tag != "point" && p->tag != "vector") wrong_type(o, *p, "a <point> or <vector>");
        return xyz(p->x, o.where + " \"" + name + "\"", 0);
    }

    // "λ:v, λ:v, ..." with increasing wavelengths, at least two.
    SampledSpectrum pairs(const XNode& x, const std::string& s, const std::string& what) {
        SampledSpectrum sp;
        std::string item;
        for (size_t i = 0; i <= s.size(); ++i) {
            if (i < s.size() && s[i] != ',') {
                item += s[i];
                continue;
            }
            const size_t colon = item.find(':');
            if (colon == std::string::npos)
                fail(x, what + ": expected wavelength:value pairs, got \"" + item + "\"");
            sp.wavelengths.push_back(number(x, item.substr(0, colon), what + " (wavelength)"));
            sp.values.push_back(number(x, item.substr(colon + 1), what + " (value)"));
            if (sp.wavelengths.size() > 1 &&
                !(sp.wavelengths.back() > sp.wavelengths[sp.wavelengths.size() - 2]))
                fail(x, what + ": wavelengths must increase");
            if (sp.values.back() < 0) fail(x, what + ": values must be ≥ 0");
            item.clear();
        }
        if (sp.wavelengths.size() < 2)
            fail(x, what + ": a spectrum needs at least two λ:v pairs");
        return sp;
    }

    // The scene's illuminant for reflectance spectra: the emission spectrum when every emitter
    // that has a colour gives the same λ:v spectrum (Mitsuba's Cornell box), else none (D65).
    void find_illuminant() {
        std::set<std::string> spectra;
        bool other = false;
        std::function<void(const XNode&, int)> visit = [&](const XNode& x, int depth) {
            for (pugi::xml_node c : x.n.children()) {
                if (c.type() != pugi::node_element) continue;
                const XNode cx{c, x.doc};
                if (depth > kMaxNesting)
                    fail(cx, "elements nested deeper than " + std::to_string(kMaxNesting));
                if (std::string(c.name()) == "emitter") {
                    for (pugi::xml_node p : c.children()) {
                        const std::string tag = p.name(), name = p.attribute("name").value();
                        if (name != "radiance" && name != "intensity" && name != "irradiance")
                            continue;
                        const std::string v = attr(XNode{p, x.doc}, "value");
                        if (tag == "spectrum" && v.find(':') != std::string::npos)
                            spectra.insert(v);
                        else
                            other = true;
                    }
                }
                visit(cx, depth + 1);
            }
        };
        for (int d = 0; d < int(docs_.size()); ++d) visit(XNode{docs_[size_t(d)]->xml, d}, 0);
        if (spectra.size() != 1 || other) return;
        illuminant_ = pairs(XNode{docs_[0]->xml.document_element(), 0}, *spectra.begin(),
                            "the emission spectrum");
    }

    // A colour property: <rgb>, <spectrum> (constant or λ:v pairs), <float>; a <texture
    // type="bitmap"> where `texture` may take one.
    Vec3f get_color(Obj& o, const std::string& name, Vec3f def, SpectrumUse use,
                    int* texture = nullptr) {
        Prop* p = find(o, name);
        if (!p) return def;
        p->used = true;
        const std::string what = o.where + " \"" + name + "\"";
        XNode tex = p->x;
        if (p->tag == "ref") {
            tex = deref(p->x);
            if (std::string(tex.n.name()) != "texture")
                fail(p->x, what + ": the ref names a <" + std::string(tex.n.name()) +
                               ">, expected a texture");
        }
        if (p->tag == "float") return Vec3f(float(number(p->x, value_of(*p), what)));
        if (p->tag == "rgb") {
            const std::vector<double> v = numbers(p->x, value_of(*p), what);
            if (v.size() != 1 && v.size() != 3)
                fail(p->x, what + ": <rgb> needs 3 numbers (or 1), got " +
                               std::to_string(v.size()));
            const Vec3f c = v.size() == 1 ? Vec3f(float(v[0]))
                                          : Vec3f(float(v[0]), float(v[1]), float(v[2]));
            if (!(std::min({c.x, c.y, c.z}) >= 0)) fail(p->x, what + ": must be ≥ 0");
            return c;
        }
        if (p->tag == "spectrum") {
            if (p->x.n.attribute("type") || p->x.n.attribute("filename")) {
                unsupported(p->x, "spectrum plugin",
                            what + ": a spectrum plugin or file (give value=\"λ:v, ...\")");
                return def;
            }
            const std::string s = value_of(*p);
            if (s.find(':') == std::string::npos) {
                const double v = number(p->x, s, what);
                if (v < 0) fail(p->x, what + ": must be ≥ 0");
                return Vec3f(float(v));
            }
            const SampledSpectrum sp = pairs(p->x, s, what);
            if (use == SpectrumUse::kEmission) {
                approximate("spectrum emission",
                            "emission spectra are integrated to linear sRGB (CIE 1931 2°, "
                            "luminance-normalised, as Mitsuba's RGB variants)");
            } else if (illuminant_) {
                approximate("spectrum reflectance",
                            "reflectance spectra become linear sRGB under the scene's one "
                            "emission spectrum (the first bounce as a spectral render gives it; "
                            "later bounces, products of RGB, differ slightly)");
            } else {
                approximate("spectrum reflectance",
                            "reflectance spectra become linear sRGB under D65, as Mitsuba's "
                            "RGB variants (the scene has no single emission spectrum)");
            }
            return spectrum_to_rgb(sp.wavelengths, sp.values, use,
                                   illuminant_ ? &*illuminant_ : nullptr);
        }
        if (std::string(tex.n.name()) == "texture") {
            Obj t = object(tex);
            if (texture && t.type == "bitmap") {
                const std::string f = get_string(t, "filename", "");
                if (f.empty()) fail(tex, t.where + " needs a \"filename\"");
                const std::string full = resolve(tex, f, "texture file");
                try {
                    *texture = add_texture(scene_, full);
                } catch (const Error& e) {
                    fail(tex, t.where + ": cannot read \"" + full + "\": " + e.message());
                }
                for (const char* k : {"filter_type", "wrap_mode", "raw"}) {
                    if (Prop* q = find(t, k)) q->used = true;
                }
                check_unused(t);
                return Vec3f(1);
            }
            unsupported(tex, "texture " + t.type,
                        what + ": a <texture type=\"" + t.type + "\">" +
                            (texture ? "" : " here (only a diffuse reflectance takes a bitmap)"));
            return def;
        }
        wrong_type(o, *p, "an <rgb>, <spectrum> or <float>");
    }

    // <transform name="to_world">: its operations, each applied after those above it.
    Mat4 get_transform(Obj& o, const std::string& name) {
        Prop* p = find(o, name);
        if (!p) return Mat4::identity();
        p->used = true;
        if (p->tag != "transform") wrong_type(o, *p, "a <transform>");
        Mat4 m = Mat4::identity();
        for (pugi::xml_node c : p->x.n.children()) {
            if (c.type() != pugi::node_element) continue;
            const XNode x{c, p->x.doc};
            const std::string op = c.name();
            const std::string what = "<" + op + ">";
            Mat4 t;
            if (op == "translate") {
                t = translate(xyz(x, what, 0));
            } else if (op == "scale") {
                const Vec3f s = xyz(x, what, 1);
                if (s.x == 0 || s.y == 0 || s.z == 0) fail(x, what + ": a zero scale factor");
                t = scale(s);
            } else if (op == "rotate") {
                const Vec3f axis = xyz(x, what, 0);
                if (!(length(axis) > 0)) fail(x, what + ": needs a non-zero axis");
                t = rotate(radians(float(number(x, attr(x, "angle"), what + " angle"))), axis);
            } else if (op == "matrix") {
                const std::vector<double> v = numbers(x, attr(x, "value"), what);
                if (v.size() != 16 && v.size() != 9)
                    fail(x, what + ": expected 16 numbers (or 9), row by row, got " +
                                std::to_string(v.size()));
                const int n = v.size() == 16 ? 4 : 3;
                t = Mat4::identity();
                for (int r = 0; r < n; ++r)
                    for (int k = 0; k < n; ++k) t(r, k) = float(v[size_t(r * n + k)]);
            } else if (op == "lookat") {
                const auto vec = [&](const char* a) {
                    const std::vector<double> v = numbers(x, attr(x, a), what + " " + a);
                    if (v.size() != 3) fail(x, what + ": \"" + a + "\" needs 3 numbers");
                    return Vec3f(float(v[0]), float(v[1]), float(v[2]));
                };
                if (!x.n.attribute("up")) {
                    unsupported(x, "lookat up", what + " without \"up\"");
                    continue;
                }
                const Vec3f origin = vec("origin"), target = vec("target"), up = vec("up");
                const Vec3f dir = normalize(target - origin);
                const Vec3f left = normalize(cross(normalize(up), dir));
                if (!(length(target - origin) > 0) || !is_finite(left) || !(length(left) > 0.5f))
                    fail(x, what + ": origin equals target, or up is along the view direction");
                const Vec3f new_up = cross(dir, left);
                t = Mat4::identity();
                for (int r = 0; r < 3; ++r) {
                    t(r, 0) = left[r];
                    t(r, 1) = new_up[r];
                    t(r, 2) = dir[r];
                    t(r, 3) = origin[r];
                }
            } else {
                unsupported(x, "transform " + op, "transform operation <" + op + ">");
                continue;
            }
            m = t * m;
        }
        Mat4 inv;
        if (!invert(m, &inv)) fail(p->x, o.where + ": \"" + name + "\" is singular");
        return m;
    }

    // ---- pass 2: instantiation ----
    void instantiate_top(const XNode& x) {
        const std::string tag = x.n.name();
        if (tag == "integrator") {
            integrator(x);
        } else if (tag == "sensor") {
            sensor(x);
        } else if (tag == "shape") {
            shape(x);
        } else if (tag == "emitter") {
            Obj o = object(x);
            if (o.type == "area") {
                if (!x.n.attribute("id"))
                    fail(x, "an area emitter must be inside a <shape> (or given an id that a "
                            "shape refers to)");
                return;  // a definition; shapes that ref it instantiate it
            }
            emitter(o);
        } else if (tag == "bsdf" || tag == "texture") {
            object(x);  // definitions, instantiated where referenced (a type is required)
        } else {
            unsupported(x, "top-level " + tag, "<" + tag + "> at the top level of a scene");
        }
    }

    void integrator(const XNode& x) {
        Obj o = object(x);
        scene::RenderSettings& rs = scene_.settings;
        if (o.type == "direct") {
            // Mitsuba's direct illumination = its path tracer with max_depth 2 = Candela's 1.
            rs.path.max_depth = 1;
            for (const char* k : {"emitter_samples", "bsdf_samples", "shading_samples"})
                if (Prop* p = find(o, k)) p->used = true;
            approximate("direct", "<integrator type=\"direct\"> renders as the path tracer at "
                                  "max_depth 1 (direct light; the same expected image)");
            check_unused(o);
            return;
        }
        if (o.type != "path") {
            for (Prop& p : o.props) p.used = true;
            unsupported(x, "integrator " + o.type,
                        "integrator \"" + o.type + "\" (Candela's path tracer stands in)");
        }
        const int depth = get_int(o, "max_depth", -1);
        if (depth == 0 || depth < -1)
            fail(x, o.where + ": \"max_depth\" must be −1 (unbounded) or ≥ 1 (1: only emitters "
                              "seen directly), got " + std::to_string(depth));
        // Mitsuba counts path vertices after the camera (1 = emitters seen directly, 2 = direct
        // light); Candela counts bounces (0 = emitters seen directly, 1 = direct light).
        rs.path.max_depth = depth < 0 ? kUnboundedDepth : std::min(depth - 1, kUnboundedDepth);
        const int rr = get_int(o, "rr_depth", 5);
        if (rr < 1) fail(x, o.where + ": \"rr_depth\" must be ≥ 1");
        rs.path.roulette_depth = std::min(rr, kUnboundedDepth);
        if (get_bool(o, "hide_emitters", false))
            unsupported(x, "hide_emitters", o.where + ": \"hide_emitters\" true");
        if (o.type == "path") check_unused(o);
    }

    void set_camera(const Mat4& to_world, const Loc&) {
        scene::Camera& c = scene_.camera;
        c.position = transform_point(to_world, Vec3f(0));
        c.look_at = c.position + normalize(transform_vector(to_world, Vec3f(0, 0, 1)));
        c.up = normalize(transform_vector(to_world, Vec3f(0, 1, 0)));
    }

    void sensor(const XNode& x) {
        if (have_sensor_) {
            unsupported(x, "second sensor", "a second <sensor> (Candela renders one camera)");
            return;
        }
        have_sensor_ = true;
        Obj o = object(x);
        if (o.type != "perspective") {
            unsupported(x, "sensor " + o.type,
                        "sensor \"" + o.type + "\" (a perspective pinhole stands in)");
            for (Prop& p : o.props)
                if (p.tag != "film" && p.tag != "sampler" && p.name != "to_world" &&
                    p.name != "fov" && p.name != "fov_axis")
                    p.used = true;
        }
        if (find(o, "focal_length") && !find(o, "fov"))
            unsupported(find(o, "focal_length")->x, "focal_length",
                        o.where + ": \"focal_length\" (give \"fov\")");
        fov_ = get_float(o, "fov", 45);
        if (!(fov_ > 0 && fov_ < 180)) fail(x, o.where + ": \"fov\" must be in (0, 180)");
        fov_axis_ = get_string(o, "fov_axis", "x");
        if (fov_axis_ != "x" && fov_axis_ != "y" && fov_axis_ != "diagonal" &&
            fov_axis_ != "smaller" && fov_axis_ != "larger")
            fail(find(o, "fov_axis")->x, o.where + ": \"fov_axis\" must be x, y, diagonal, "
                                                   "smaller or larger, got \"" + fov_axis_ + "\"");
        // Clipping planes reach the rasterizer; the ray tracers do not clip. A thin lens's
        // focus distance means nothing to a pinhole.
        near_ = get_float(o, "near_clip", 0.01f);
        far_ = get_float(o, "far_clip", 10000.0f);
        if (!(near_ > 0 && far_ > near_))
            fail(x, o.where + ": needs 0 < near_clip < far_clip");
        get_float(o, "focus_distance", 0);
        const Mat4 to_world = get_transform(o, "to_world");
        if (det3(to_world) < 0)
            unsupported(x, "mirrored sensor",
                        o.where + ": a to_world that mirrors (negative determinant) — Candela's "
                                  "camera cannot flip the image");
        set_camera(to_world, loc(x));
        for (const XNode& f : children(o, "film")) film(f);
        for (const XNode& s : children(o, "sampler")) sampler(s);
        check_unused(o);
    }

    void film(const XNode& x) {
        Obj o = object(x);
        if (o.type != "hdrfilm") {
            unsupported(x, "film " + o.type, "film \"" + o.type + "\" (hdrfilm stands in)");
            for (Prop& p : o.props)
                if (p.name != "width" && p.name != "height" && p.tag != "rfilter") p.used = true;
        }
        const int w = get_int(o, "width", 768), h = get_int(o, "height", 576);
        if (w < 1 || h < 1 || w > 32768 || h > 32768)
            fail(x, o.where + ": width and height must be in [1, 32768]");
        scene_.settings.width = w;
        scene_.settings.height = h;
        // Output encodings: Candela's own (-o names the file and its format).
        for (const char* k : {"file_format", "pixel_format", "component_format", "banner",
                              "sample_border", "compensate", "high_quality_edges"})
            if (Prop* p = find(o, k)) p->used = true;
        for (const char* k : {"crop_offset_x", "crop_offset_y", "crop_width", "crop_height"})
            if (Prop* p = find(o, k)) {
                p->used = true;
                unsupported(p->x, "crop", o.where + ": a crop window");
            }
        for (const XNode& f : children(o, "rfilter")) rfilter(f);
        check_unused(o);
    }

    void rfilter(const XNode& x) {
        Obj o = object(x);
        scene::PathSettings& ps = scene_.settings.path;
        if (o.type == "box") {
            ps.filter = scene::FilterKind::kBox;
            ps.filter_radius = 0.5f;
        } else if (o.type == "gaussian") {
            // Mitsuba's Gaussian of σ (stddev, 0.5) is cut at 4σ; Candela's has σ = radius/3.
            const float sd = get_float(o, "stddev", 0.5f);
            if (!(sd > 0)) fail(x, o.where + ": \"stddev\" must be > 0");
            ps.filter = scene::FilterKind::kGaussian;
            ps.filter_radius = std::min(3 * sd, 8.0f);
            approximate("gaussian", "rfilter gaussian: Mitsuba cuts it at 4σ, Candela at 3σ "
                                    "(and shifts it to 0 there)");
        } else if (o.type == "tent") {
            // The Gaussian of the tent's variance r²/6.
            const float r = get_float(o, "radius", 1);
            if (!(r > 0)) fail(x, o.where + ": \"radius\" must be > 0");
            ps.filter = scene::FilterKind::kGaussian;
            ps.filter_radius = std::min(3 * r / std::sqrt(6.0f), 8.0f);
            approximate("tent", "rfilter tent: a Gaussian of the same variance stands in");
        } else if (o.type == "mitchell" || o.type == "catmullrom" || o.type == "lanczos") {
            if (o.type == "mitchell") {
                if (get_float(o, "B", 1.0f / 3) != 1.0f / 3 || get_float(o, "C", 1.0f / 3) != 1.0f / 3)
                    unsupported(x, "mitchell B C", o.where + ": B and C other than 1/3");
            } else {
                for (Prop& p : o.props) p.used = true;
                approximate("filter " + o.type,
                            "rfilter " + o.type + ": Mitchell–Netravali (B = C = 1/3) stands in");
            }
            ps.filter = scene::FilterKind::kMitchell;
            ps.filter_radius = 2;
        } else {
            for (Prop& p : o.props) p.used = true;
            unsupported(x, "rfilter " + o.type, "rfilter \"" + o.type + "\"");
            return;
        }
        check_unused(o);
    }

    void sampler(const XNode& x) {
        Obj o = object(x);
        const int spp = get_int(o, "sample_count", 4);
        if (spp < 1 || spp > (1 << 20))
            fail(x, o.where + ": \"sample_count\" must be in [1, 2^20]");
        scene_.settings.spp = spp;
        const int seed = get_int(o, "seed", 0);
        if (seed < 0) fail(x, o.where + ": \"seed\" must be ≥ 0");
        scene_.settings.seed = uint64_t(seed);
        if (o.type == "independent") {
            scene_.settings.path.sampler = scene::SamplerKind::kIndependent;
        } else {
            scene_.settings.path.sampler = scene::SamplerKind::kSobol;
            if (Prop* p = find(o, "scramble_seed")) p->used = true;
            if (Prop* p = find(o, "jitter")) p->used = true;
            approximate("sampler", "sampler \"" + o.type +
                                       "\": Candela's Owen-scrambled Sobol sampler stands in "
                                       "(different noise, the same expected image)");
        }
        check_unused(o);
    }

    // ---- BSDFs ----
    int default_material() {
        if (default_material_ < 0) {
            scene::Material m;
            m.name = "mitsuba-default-diffuse";
            m.model = scene::BsdfModel::kLambert;
            m.kd = m.ka = Vec3f(0.5f);
            default_material_ = int(scene_.materials.size());
            scene_.materials.push_back(m);
            one_sided_note();
        }
        return default_material_;
    }
    void one_sided_note() {
        approximate("one-sided",
                    "one-sided BSDFs: Mitsuba's are black seen from behind, Candela's path "
                    "tracer shades a back face as its front (the same image where no back face "
                    "is seen, e.g. a closed room from inside)");
    }

    int bsdf(const XNode& x, bool in_twosided = false) {
        const auto key = std::make_pair(x.n.internal_object(), in_twosided);
        if (auto it = bsdfs_.find(key); it != bsdfs_.end()) return it->second;
        Obj o = object(x);
        scene::Material m;
        const std::string id = x.n.attribute("id").value();
        m.name = !id.empty() ? id : o.type + "@" + std::to_string(
                                                       docs_[size_t(x.doc)]->line_col(
                                                           x.n.offset_debug()).first);
        if (o.type == "twosided") {
            const std::vector<XNode> inner = children(o, "bsdf");
            if (inner.empty()) fail(x, o.where + " needs a nested <bsdf>");
            if (inner.size() > 1)
                unsupported(inner[1], "twosided two bsdfs",
                            o.where + " with a different BSDF for the back (both faces get the "
                                      "first)");
            check_unused(o);
            const int i = bsdf(inner[0], true);
            bsdfs_[key] = i;
            return i;
        }
        bool one_sided = true;
        if (o.type == "diffuse") {
            m.model = scene::BsdfModel::kLambert;
            m.kd = get_color(o, "reflectance", Vec3f(0.5f), SpectrumUse::kReflectance,
                             &m.diffuse_texture);
            m.ka = m.kd;
        } else if (o.type == "conductor" || o.type == "roughconductor") {
            m.model = scene::BsdfModel::kConductor;
            read_conductor(o, &m);
            m.roughness = 0;
            if (o.type == "roughconductor") read_alpha(o, &m);
            conductor_classic_face(&m);
        } else if (o.type == "dielectric" || o.type == "roughdielectric") {
            m.model = scene::BsdfModel::kDielectric;
            m.ior = read_ior(o, "int_ior", 1.5046f) / read_ior(o, "ext_ior", 1.00028f);
            m.roughness = 0;
            if (o.type == "roughdielectric") read_alpha(o, &m);
            if (get_color(o, "specular_reflectance", Vec3f(1), SpectrumUse::kReflectance) !=
                Vec3f(1))
                unsupported(find(o, "specular_reflectance")->x, "specular_reflectance",
                            o.where + ": \"specular_reflectance\" other than 1");
            const Vec3f kt =
                get_color(o, "specular_transmittance", Vec3f(1), SpectrumUse::kReflectance);
            m.kd = m.ka = m.ks = m.kr = Vec3f(0);
            m.kt = kt;
            m.fresnel = true;
            one_sided = false;  // a boundary between two media: both sides are defined
        } else if (o.type == "plastic") {
            // Nearest Candela model: Lambert under a smooth coat of constant reflectance F0.
            const float eta = read_ior(o, "int_ior", 1.49f) / read_ior(o, "ext_ior", 1.00028f);
            const float f0 = (eta - 1) * (eta - 1) / ((eta + 1) * (eta + 1));
            m.model = scene::BsdfModel::kAuto;
            m.kd = get_color(o, "diffuse_reflectance", Vec3f(0.5f), SpectrumUse::kReflectance,
                             &m.diffuse_texture);
            m.ka = m.kd;
            const Vec3f spec =
                get_color(o, "specular_reflectance", Vec3f(1), SpectrumUse::kReflectance);
            m.kr = spec * f0;
            m.ks = Vec3f(0);
            m.ior = eta;
            m.fresnel = true;
            get_bool(o, "nonlinear", false);
            approximate("plastic",
                        "plastic: Lambert kd under a smooth mirror coat of constant reflectance "
                        "F0 = ((η−1)/(η+1))² (Candela's auto model); Mitsuba's coat follows "
                        "Fresnel, brighter at grazing angles, with internal scattering");
        } else {
            for (Prop& p : o.props) p.used = true;
            unsupported(x, "bsdf " + o.type,
                        "bsdf \"" + o.type + "\" (a grey diffuse stands in)");
            m.model = scene::BsdfModel::kLambert;
            m.kd = m.ka = Vec3f(0.5f);
        }
        check_unused(o);
        if (one_sided && !in_twosided) one_sided_note();
        const int i = int(scene_.materials.size());
        scene_.materials.push_back(m);
        bsdfs_[key] = i;
        return i;
    }

    float read_ior(Obj& o, const std::string& name, float def) {
        Prop* p = find(o, name);
        if (!p) return def;
        if (p->tag == "string") {
            const std::string v = get_string(o, name, "");
            auto it = named_iors().find(v);
            if (it == named_iors().end())
                fail(p->x, o.where + ": unknown index of refraction \"" + v +
                               "\" (known: Mitsuba's list, e.g. air, water, bk7, diamond)");
            return it->second;
        }
        const float v = get_float(o, name, def);
        if (!(v > 0)) fail(p->x, o.where + ": \"" + name + "\" must be > 0");
        return v;
    }
    void read_alpha(Obj& o, scene::Material* m) {
        const std::string dist = get_string(o, "distribution", "beckmann");
        if (dist != "beckmann" && dist != "ggx")
            fail(find(o, "distribution")->x,
                 o.where + ": \"distribution\" must be beckmann or ggx, got \"" + dist + "\"");
        if (dist == "beckmann")
            approximate("beckmann", "microfacet distribution beckmann (Mitsuba's default): "
                                    "Candela's GGX of the same alpha stands in");
        float alpha = get_float(o, "alpha", 0.1f);
        if (find(o, "alpha_u") || find(o, "alpha_v")) {
            const float au = get_float(o, "alpha_u", alpha), av = get_float(o, "alpha_v", alpha);
            if (au != av)
                unsupported(o.x, "anisotropic", o.where + ": anisotropic alpha_u ≠ alpha_v");
            alpha = au;
        }
        if (!(alpha >= 0)) fail(o.x, o.where + ": \"alpha\" must be ≥ 0");
        get_bool(o, "sample_visible", true);
        // Candela's perceptual roughness: alpha = roughness².
        m->roughness = std::min(1.0f, std::sqrt(alpha));
        if (alpha < 1e-3f) m->roughness = 0;
    }
    void read_conductor(Obj& o, scene::Material* m) {
        const std::string name = get_string(o, "material", find(o, "eta") ? "" : "none");
        if (!name.empty()) {
            static const std::map<std::string, std::string> kMetals = {
                {"Au", "gold"}, {"Cu", "copper"}, {"Ag", "silver"}, {"Al", "aluminium"}};
            if (name == "none") {
                // Mitsuba's "none": a perfect mirror (η 0 + 1i). Candela's conductor needs
                // η > 0: at η = 10⁻³ it reflects ≥ 99.8 %.
                m->eta = Vec3f(1e-3f);
                m->k = Vec3f(1);
                approximate("conductor none", "conductor material \"none\" (a 100 % mirror) "
                                              "reflects 99.8 % (η = 0.001 + 1i)");
            } else if (auto it = kMetals.find(name); it != kMetals.end()) {
                const scene::ConductorPreset* c = scene::conductor_preset(it->second);
                m->eta = c->eta;
                m->k = c->k;
            } else {
                unsupported(find(o, "material")->x, "conductor " + name,
                            o.where + ": conductor material \"" + name +
                                "\" (known: none, Au, Cu, Ag, Al; or give eta and k)");
                m->eta = scene::conductor_preset("copper")->eta;
                m->k = scene::conductor_preset("copper")->k;
            }
        }
        if (find(o, "eta") || find(o, "k")) {
            if (find(o, "material"))
                fail(find(o, "material")->x, o.where + ": give material or eta/k, not both");
            m->eta = get_color(o, "eta", Vec3f(0), SpectrumUse::kUnbounded);
            m->k = get_color(o, "k", Vec3f(1), SpectrumUse::kUnbounded);
            if (!(std::min({m->eta.x, m->eta.y, m->eta.z}) > 0))
                fail(o.x, o.where + ": \"eta\" must be > 0 in every channel");
        }
        if (get_color(o, "specular_reflectance", Vec3f(1), SpectrumUse::kReflectance) != Vec3f(1))
            unsupported(find(o, "specular_reflectance")->x, "specular_reflectance",
                        o.where + ": \"specular_reflectance\" other than 1");
    }

    // ---- shapes ----
    void shape(const XNode& x) {
        Obj o = object(x);
        const std::vector<XNode> bs = children(o, "bsdf");
        const std::vector<XNode> es = children(o, "emitter");
        if (bs.size() > 1) fail(bs[1], o.where + " has more than one bsdf");
        if (es.size() > 1) fail(es[1], o.where + " has more than one emitter");
        int mat = bs.empty() ? default_material() : bsdf(bs[0]);
        if (!es.empty()) mat = emissive(mat, es[0]);
        const Mat4 to_world = get_transform(o, "to_world");
        const bool flip = get_bool(o, "flip_normals", false);
        if (o.type == "obj" || o.type == "ply") {
            const std::string f = get_string(o, "filename", "");
            if (f.empty()) fail(x, o.where + " needs a \"filename\"");
            const std::string full = resolve(x, f, o.type == "obj" ? "OBJ file" : "PLY file");
            const bool face_normals = get_bool(o, "face_normals", false);
            const bool flip_uv = get_bool(o, "flip_tex_coords", true);
            // Mitsuba flips OBJ/PLY texcoords to its top-left image origin by default, which
            // is Candela's bottom-left origin without a flip; flip_tex_coords false flips.
            const auto prepare = [&](scene::Mesh* mesh) {
                if (flip) flip_winding(mesh);
                if (face_normals) use_face_normals(mesh);
                if (!flip_uv)
                    for (Vec2f& uv : mesh->uvs) uv.y = 1 - uv.y;
            };
            check_unused(o);
            if (o.type == "obj") {
                ObjModel model = read_obj(full);
                for (scene::Mesh& mesh : model.meshes) prepare(&mesh);
                add_obj(scene_, model, to_world, mat);
            } else {
                scene::Mesh mesh = read_ply(full);
                prepare(&mesh);
                add_ply_mesh(scene_, std::move(mesh), to_world, mat);
            }
            return;
        }
        scene::Shape s;
        s.world_from_object = to_world;
        s.material = mat;
        if (o.type == "sphere") {
            s.type = scene::ShapeType::kSphere;
            s.center = get_point(o, "center").value_or(Vec3f(0));
            s.radius = get_float(o, "radius", 1);
            if (!(s.radius > 0)) fail(x, o.where + ": \"radius\" must be > 0");
            if (flip)
                unsupported(x, "inward sphere", o.where + " with flip_normals (facing inwards)");
        } else if (o.type == "rectangle") {
            // [−1, 1]² in the z = 0 plane, facing +z.
            s.type = scene::ShapeType::kQuad;
            s.center = Vec3f(0);
            s.u = Vec3f(2, 0, 0);
            s.v = Vec3f(0, 2, 0);
            if (flip) std::swap(s.u, s.v);
        } else if (o.type == "cube") {
            s.type = scene::ShapeType::kBox;
            s.box_min = Vec3f(-1);
            s.box_max = Vec3f(1);
            if (flip) unsupported(x, "inward cube", o.where + " with flip_normals (facing inwards)");
        } else if (o.type == "disk") {
            // The unit disk in the z = 0 plane, facing +z.
            s.type = scene::ShapeType::kDisk;
            s.center = Vec3f(0);
            s.normal = Vec3f(0, 0, flip ? -1.0f : 1.0f);
            s.radius = 1;
        } else {
            for (Prop& p : o.props) p.used = true;
            unsupported(x, "shape " + o.type, "shape \"" + o.type + "\"");
            return;
        }
        check_unused(o);
        scene_.shapes.push_back(s);
    }

    // The shape's material with an area emitter's radiance, one per (material, emitter).
    int emissive(int base, const XNode& e) {
        const auto key = std::make_pair(base, e.n.internal_object());
        if (auto it = emissive_.find(key); it != emissive_.end()) return it->second;
        Obj o = object(e);
        if (o.type != "area") fail(e, o.where + " inside a shape: only area emitters attach "
                                             "to shapes");
        scene::Material m = scene_.materials[size_t(base)];
        m.ke = get_color(o, "radiance", Vec3f(1), SpectrumUse::kEmission);
        m.name += "+emitter";
        check_unused(o);
        const int i = int(scene_.materials.size());
        scene_.materials.push_back(m);
        emissive_[key] = i;
        return i;
    }

    // ---- emitters not on shapes ----
    void emitter(Obj& o) {
        scene::Light l;
        l.ambient = Vec3f(0);
        if (o.type == "point" || o.type == "spot") {
            // Mitsuba's intensity is radiant intensity (W/sr); Candela's physical point light
            // has π·I_gl (DESIGN.md "Light units").
            const Vec3f I = get_color(o, "intensity", Vec3f(1), SpectrumUse::kEmission);
            const Mat4 to_world = get_transform(o, "to_world");
            l.type = o.type == "point" ? scene::LightType::kPoint : scene::LightType::kSpot;
            l.position = transform_point(to_world, Vec3f(0));
            if (o.type == "point") {
                if (auto p = get_point(o, "position")) l.position = *p;
            }
            l.diffuse = l.specular = I / kPi;
            l.kc = 0;
            l.kl = 0;
            l.kq = 1;
            if (o.type == "spot") {
                const float cutoff = get_float(o, "cutoff_angle", 20);
                const float beam = get_float(o, "beam_width", cutoff * 0.75f);
                if (!(cutoff > 0 && cutoff <= 90) || !(beam >= 0 && beam <= cutoff))
                    fail(o.x, o.where + ": needs 0 < cutoff_angle ≤ 90, 0 ≤ beam_width ≤ "
                                        "cutoff_angle");
                l.spot_direction = normalize(transform_vector(to_world, Vec3f(0, 0, 1)));
                l.spot_cutoff_deg = std::max(0.5f * (beam + cutoff), 0.5f);
                l.spot_exponent = 0;
                approximate("spot", "spot lights: Mitsuba's smooth falloff from beam_width to "
                                    "cutoff_angle becomes a hard edge halfway");
            }
        } else if (o.type == "directional") {
            const Vec3f E = get_color(o, "irradiance", Vec3f(1), SpectrumUse::kEmission);
            const Mat4 to_world = get_transform(o, "to_world");
            Vec3f d = transform_vector(to_world, Vec3f(0, 0, 1));
            if (auto p = get_point(o, "direction")) d = *p;
            if (!(length(d) > 0)) fail(o.x, o.where + ": a zero direction");
            l.type = scene::LightType::kDirectional;
            l.direction = normalize(d);
            // Irradiance E on a surface facing it; Candela's directional light gives π·I_gl.
            l.diffuse = l.specular = E / kPi;
        } else if (o.type == "constant") {
            scene_.background =
                scene_.background + get_color(o, "radiance", Vec3f(1), SpectrumUse::kEmission);
            check_unused(o);
            return;
        } else if (o.type == "envmap") {
            envmap(o);
            return;
        } else {
            for (Prop& p : o.props) p.used = true;
            unsupported(o.x, "emitter " + o.type, "emitter \"" + o.type + "\"");
            return;
        }
        check_unused(o);
        scene_.lights.push_back(l);
    }

    void envmap(Obj& o) {
        if (scene_.environment.texture >= 0) {
            for (Prop& p : o.props) p.used = true;
            unsupported(o.x, "second envmap", "a second envmap");
            return;
        }
        const std::string f = get_string(o, "filename", "");
        if (f.empty()) fail(o.x, o.where + " needs a \"filename\"");
        const std::string full = resolve(o.x, f, "environment map");
        const float sc = get_float(o, "scale", 1);
        if (!(sc >= 0)) fail(o.x, o.where + ": \"scale\" must be ≥ 0");
        const Mat4 m = get_transform(o, "to_world");
        // Mitsuba looks up u = atan2(x, −z)/2π in the map's frame; Candela's u is ½ more, so a
        // rotation about +y by a becomes Candela's rotation a − 180°.
        const float eps = 1e-4f;
        const bool about_y = std::fabs(m(1, 1) - 1) < eps && std::fabs(m(0, 1)) < eps &&
                             std::fabs(m(2, 1)) < eps && std::fabs(m(1, 0)) < eps &&
                             std::fabs(m(1, 2)) < eps && std::fabs(det3(m) - 1) < 1e-3;
        float a = 0;
        if (about_y) {
            a = degrees(std::atan2(m(0, 2), m(0, 0)));
        } else {
            unsupported(o.x, "envmap rotation",
                        o.where + ": a to_world other than a rotation about +y");
        }
        for (const char* k : {"filter_type", "mis_compensation"})
            if (Prop* p = find(o, k)) p->used = true;
        check_unused(o);
        try {
            scene_.environment.texture = add_texture(scene_, full);
        } catch (const Error& e) {
            fail(o.x, o.where + ": cannot read \"" + full + "\": " + e.message());
        }
        scene_.environment.intensity = sc;
        float rot = a - 180;
        if (rot < -360) rot += 360;
        scene_.environment.rotation_deg = rot;
    }

    void finish() {
        const float w = float(scene_.settings.width), h = float(scene_.settings.height);
        const float t = std::tan(radians(fov_) / 2);
        std::string axis = fov_axis_;
        if (axis == "smaller") axis = w <= h ? "x" : "y";
        if (axis == "larger") axis = w >= h ? "x" : "y";
        float ty = t;  // tan of half the vertical field of view
        if (axis == "x") ty = t * h / w;
        if (axis == "diagonal") ty = t * h / std::sqrt(w * w + h * h);
        scene_.camera.fov_y_deg = degrees(2 * std::atan(ty));
        scene_.camera.z_near = near_;
        scene_.camera.z_far = far_;
        if (scene_.shapes.empty() && scene_.lights.empty() && scene_.environment.texture < 0 &&
            !(max_component(scene_.background) > 0))
            throw Error(scene_.source_path, 0, 0, "no shapes or emitters: nothing to render");
        const Bounds3f b = scene_.world_bounds();
        if (!scene_.shapes.empty() && !b.empty()) {
            const float reach = length(b.diagonal()) + length(scene_.camera.position - b.center());
            scene_.camera.z_far = std::max(scene_.camera.z_far, 2 * reach);
        }
    }

    LoadOptions options_;
    fs::path main_dir_;
    std::deque<std::unique_ptr<Doc>> docs_;
    std::map<std::string, std::string> defaults_;
    std::vector<XNode> top_;
    std::map<std::string, XNode> ids_;
    std::set<std::string> warned_;
    scene::Scene scene_;
    std::map<std::pair<void*, bool>, int> bsdfs_;
    std::map<std::pair<int, void*>, int> emissive_;
    std::optional<SampledSpectrum> illuminant_;
    int default_material_ = -1;
    bool have_sensor_ = false;
    float fov_ = 45;
    std::string fov_axis_ = "x";
    float near_ = 0.01f, far_ = 10000.0f;
};

}  // namespace

scene::Scene parse_mitsuba(std::string_view text, const std::string& path,
                           const LoadOptions& options) {
    return Loader(path, options).parse(text, path);
}

scene::Scene load_mitsuba(const std::string& path, const LoadOptions& options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, 0, 0, "cannot open the Mitsuba scene file");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parse_mitsuba(text, path, options);
}

}  // namespace candela::io
