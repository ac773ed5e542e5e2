// The JSON scene reader: nlohmann::json parses the text, PositionIndex (json_positions.h) locates
// its keys and values for messages, and SceneReader checks and converts each part of the format.

#include "candela/io/scene_json.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "candela/core/error.h"
#include "candela/core/excerpt.h"
#include "candela/io/checker_bake.h"
#include "candela/io/files.h"
#include "candela/io/gltf.h"
#include "candela/io/json_positions.h"
#include "candela/io/merl.h"
#include "candela/io/obj.h"
#include "candela/io/ply.h"
#include "candela/io/patch_file.h"
#include "candela/io/suggest.h"
#include "candela/scene/conductors.h"
#include "candela/scene/mesh_ops.h"
#include "candela/scene/teapot_data.h"

namespace candela::io {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A file path as messages quote it: whole up to a file name's longest (255 bytes), not a
// hostile value's 200 MB.
// (Built with append(): GCC 12 reports a false -Wrestrict for "x" + std::string, bug 105329.)
std::string quoted_path(const std::string& p) {
    return std::string("\"").append(excerpt(p, 255)).append("\"");
}

// What a loader's exception says, without the file name a candela::Error about `file` starts with.
std::string error_text(const std::exception& e, const std::string& file) {
    if (const auto* ce = dynamic_cast<const Error*>(&e); ce && ce->file() == file)
        return ce->message();
    return e.what();
}

constexpr int kMaxResolution = 32768;
constexpr int kMaxSpp = 1 << 20;
constexpr size_t kNpos = std::string::npos;

std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
}

// Key paths as messages name them: `camera.fov`, `shapes[2]`.
std::string member(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
}
std::string element(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
}

// Every kind of shape, in the order messages list them, with the keys it takes besides "type",
// "material" and "transform".
const std::vector<std::pair<std::string, std::vector<std::string>>>& shape_kinds() {
    static const std::vector<std::pair<std::string, std::vector<std::string>>> kKinds = {
        {"mesh", {"file", "positions", "indices", "normals", "uvs"}},
        {"sphere", {"center", "radius"}},
        {"quad", {"center", "u", "v"}},
        {"plane", {"point", "normal", "size"}},
        {"box", {"min", "max"}},
        {"cylinder", {"radius", "height"}},
        {"cone", {"radius", "height"}},
        {"paraboloid", {"radius", "height"}},
        {"hyperboloid", {"radius", "waist", "height"}},
        {"ellipsoid", {"radii"}},
        {"disk", {"center", "normal", "radius", "inner_radius"}},
        {"polygon", {"vertices"}},
        {"bezier", {"file", "patches"}},
        {"teapot", {}},
        {"gltf", {"file"}}};
    return kKinds;
}

// nlohmann's DOM builder behind a SAX handler that remembers, when the text is not valid, where
// the error is and the key path of the value being read. json::parse's exceptions carry neither
// for a number that overflows a double, and only a byte count for a syntax error; they are not
// candela::Error, and the text they leave is no use to PositionIndex (which needs valid JSON).
class LocatingSax {
public:
    using Dom = nlohmann::detail::json_sax_dom_parser<json>;
    explicit LocatingSax(json& root) : dom_(root, /*allow_exceptions_=*/false) {}

    bool null() { return done(dom_.null()); }
    bool boolean(bool v) { return done(dom_.boolean(v)); }
    bool number_integer(json::number_integer_t v) { return done(dom_.number_integer(v)); }
    bool number_unsigned(json::number_unsigned_t v) { return done(dom_.number_unsigned(v)); }
    bool number_float(json::number_float_t v, const std::string& s) {
        return done(dom_.number_float(v, s));
    }
    bool string(std::string& v) { return done(dom_.string(v)); }
    bool binary(json::binary_t& v) { return done(dom_.binary(v)); }
    bool start_object(size_t n) {
        frames_.push_back({false, 0, {}});
        return dom_.start_object(n);
    }
    bool key(std::string& k) {
        frames_.back().key = k;
        return dom_.key(k);
    }
    bool end_object() {
        frames_.pop_back();
        return done(dom_.end_object());
    }
    bool start_array(size_t n) {
        frames_.push_back({true, 0, {}});
        return dom_.start_array(n);
    }
    bool end_array() {
        frames_.pop_back();
        return done(dom_.end_array());
    }
    template <class Exception>
    bool parse_error(size_t position, const std::string& token, const Exception& ex) {
        error_position = position;
        error_token = token;
        error_id = ex.id;
        error_message = ex.what();
        error_path = path();
        return dom_.parse_error(position, token, ex);
    }

    // Set by parse_error: the characters read so far, the last token, nlohmann's exception id
    // and message, and the key path of the value being read (as messages name it).
    size_t error_position = 0;
    std::string error_token, error_message, error_path;
    int error_id = 0;

private:
    struct Frame {
        bool array;
        size_t index;     // of the element being read (arrays)
        std::string key;  // of the member being read (objects)
    };
    bool done(bool ok) {  // after a whole value: the next element of an array
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        return ok;
    }
    std::string path() const {
        std::string p;
        for (const Frame& f : frames_) {
            if (f.array)
                p.append("[").append(std::to_string(f.index)).append("]");
            else
                p.append(p.empty() ? "" : ".").append(f.key);
        }
        return p;
    }

    Dom dom_;
    std::vector<Frame> frames_;
};

// One scene text to a scene::Scene: typed accessors that check a value and fail with its
// file:line:col, then one function per part of the format (render, materials, shapes, lights…).
class SceneReader {
public:
    SceneReader(std::string text, const std::string& file, const std::vector<std::string>& methods)
        : text_(std::move(text)), file_(file), methods_(methods), lines_(text_) {
        base_dir_ = fs::path(file).parent_path();
    }

    scene::Scene read() {
        parse();
        index_ = std::make_unique<PositionIndex>(text_, file_, lines_);
        scene_.source_path = file_;
        read_root();
        return std::move(scene_);
    }

    // A camera path: the root is an array of cameras, each read as the scene's "camera" is,
    // starting from `base`.
    std::vector<scene::Camera> read_cameras(const scene::Camera& base) {
        parse();
        index_ = std::make_unique<PositionIndex>(text_, file_, lines_);
        if (!root_.is_array() || root_.empty())
            fail("", "a camera path must be a non-empty JSON array of cameras, e.g. "
                     "[{\"position\": [0, 1, 5], \"look_at\": [0, 0, 0]}, ...]");
        std::vector<scene::Camera> out;
        for (size_t i = 0; i < root_.size(); ++i) {
            scene_.camera = base;
            read_camera(root_[i], element("", i),
                        base.projection == scene::Camera::Projection::kOrthographic
                            ? "orthographic"
                            : "perspective");
            out.push_back(scene_.camera);
        }
        return out;
    }

private:
    // The text into root_, or a candela::Error at the real line and column: nothing nlohmann
    // throws reaches the caller.
    void parse() {
        LocatingSax sax(root_);
        bool ok = false;
        try {
            ok = json::sax_parse(text_, &sax);
        } catch (const json::exception& e) {  // nlohmann's own limits (excessive sizes)
            throw Error(file_, 0, 0, "JSON: " + excerpt(e.what(), 200));
        }
        if (ok) return;
        if (sax.error_id == 406) {
            // A number that overflows a double: its token ends where the parser stopped.
            const size_t n = sax.error_token.size();
            const size_t start = sax.error_position >= n ? sax.error_position - n : 0;
            const std::string& path = sax.error_path;
            fail_at(start, (path.empty() ? std::string("the number") : path) +
                               " must be a finite number, got " + excerpt(sax.error_token) +
                               " (it overflows)");
        }
        // nlohmann counts the characters read; the error is at the last one.
        const size_t offset = sax.error_position > 0 ? sax.error_position - 1 : 0;
        std::string msg = sax.error_message;
        // "[json.exception.parse_error.101] parse error at line 1, column 6: syntax error ..."
        if (size_t colon = msg.find(": "); colon != kNpos) msg = msg.substr(colon + 2);
        // "...; last read: '<token>'": the token may be a whole (unterminated) string.
        const std::string last = "; last read: '";
        if (size_t lr = msg.find(last); lr != kNpos) {
            std::string token = msg.substr(lr + last.size());
            if (!token.empty() && token.back() == '\'') token.pop_back();
            msg = msg.substr(0, lr + last.size()) + excerpt(token) + "'";
        }
        fail_at(offset, "JSON syntax error: " + excerpt(msg, 300));
    }

    // ---- positions and errors ----
    [[noreturn]] void fail_at(size_t offset, const std::string& msg) const {
        int line = 0, col = 0;
        if (offset != kNpos) lines_.locate(offset, &line, &col);
        throw Error(file_, line, col, msg);
    }
    [[noreturn]] void fail(const std::string& path, const std::string& msg) const {
        fail_at(index_->find(path).value, msg);
    }
    [[noreturn]] void fail_key(const std::string& path, const std::string& msg) const {
        PositionIndex::Pos p = index_->find(path);
        fail_at(p.key != kNpos ? p.key : p.value, msg);
    }
    std::string where(const std::string& path) const {
        int line = 0, col = 0;
        size_t off = index_->find(path).value;
        if (off != kNpos) lines_.locate(off, &line, &col);
        return Error::format(file_, line, col, "");
    }
    // The value as the user wrote it, for messages (so 1e999 reads as 1e999, not inf), at most
    // about 80 characters of it.
    std::string source(const std::string& path, const json& j) const {
        constexpr size_t kMax = 80;
        const size_t off = index_->find(path).value;
        if (j.is_string()) {
            const std::string& str = j.get_ref<const std::string&>();
            return str.size() > kMax ? "\"" + excerpt(str, kMax) + "\"" : j.dump();
        }
        if (off == kNpos)
            return j.is_structured() ? std::string(j.is_array() ? "an array" : "an object")
                                     : j.dump();
        // The text from the value's first character to its end, or to kMax characters.
        size_t end = off;
        if (j.is_structured()) {
            int depth = 0;
            bool in_string = false;
            for (; end < text_.size() && end - off <= kMax; ++end) {
                const char c = text_[end];
                if (in_string) {
                    if (c == '\\') {
                        ++end;  // an escaped character
                    } else if (c == '"') {
                        in_string = false;
                    }
                } else if (c == '"') {
                    in_string = true;
                } else if (c == '[' || c == '{') {
                    ++depth;
                } else if ((c == ']' || c == '}') && --depth == 0) {
                    ++end;
                    break;
                }
            }
            end = std::min(end, text_.size());
        } else {
            while (end < text_.size() && end - off <= kMax &&
                   !std::strchr(",]} \t\r\n", text_[end]))
                ++end;
        }
        return excerpt(std::string_view(text_).substr(off, end - off), kMax);
    }
    static std::string name_of(const std::string& path) {
        return path.empty() ? "the scene" : path;
    }

    // ---- typed accessors ----
    void check_keys(const json& j, const std::string& path,
                    const std::vector<std::string>& allowed) {
        if (!j.is_object()) fail(path, name_of(path) + " must be an object");
        for (auto it = j.begin(); it != j.end(); ++it) {
            if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
            fail_key(member(path, it.key()),
                     "unknown key \"" + excerpt(it.key()) + "\" in " +
                         (path.empty() ? std::string("the top level") : path) +
                         did_you_mean(it.key(), allowed));
        }
    }
    const json* get(const json& obj, const std::string& key) const {
        auto it = obj.find(key);
        return it == obj.end() ? nullptr : &*it;
    }
    const json& require(const json& obj, const std::string& path, const std::string& key) const {
        const json* v = get(obj, key);
        if (!v) fail(path, name_of(path) + " is missing the required key \"" + key + "\"");
        return *v;
    }
    // Every number of the format is stored as a float: one finite as a double is not enough
    // (a light of intensity 1e308 is +inf as a float, and so is every pixel it lights).
    float number(const json& j, const std::string& path) const {
        if (!j.is_number()) fail(path, path + " must be a number, got " + source(path, j));
        const double v = j.get<double>();
        if (!std::isfinite(v))
            fail(path, path + " must be a finite number, got " + source(path, j) + " (overflows)");
        if (!(std::fabs(v) <= double(std::numeric_limits<float>::max())))
            fail(path, path +
                           " must be a number of magnitude at most 3.4e38 (a 32-bit float), got " +
                           source(path, j));
        return static_cast<float>(v);
    }
    // A number in a range; `range` is the text shown to the user, e.g. "(0, 180)".
    float number_in(const json& j, const std::string& path, double lo, double hi, bool lo_open,
                    bool hi_open, const std::string& range) const {
        double v = number(j, path);
        bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
        if (!ok) fail(path, path + " must be a number in " + range + ", got " + source(path, j));
        return static_cast<float>(v);
    }
    float positive(const json& j, const std::string& path) const {
        double v = number(j, path);
        if (!(v > 0)) fail(path, path + " must be a number > 0, got " + source(path, j));
        return static_cast<float>(v);
    }
    float non_negative(const json& j, const std::string& path) const {
        double v = number(j, path);
        if (!(v >= 0)) fail(path, path + " must be a number >= 0, got " + source(path, j));
        return static_cast<float>(v);
    }
    int64_t integer_in(const json& j, const std::string& path, int64_t lo, int64_t hi) const {
        std::string want = path + " must be an integer in [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "], got " + source(path, j);
        if (!j.is_number_integer()) fail(path, want);
        if (j.is_number_unsigned()) {
            uint64_t u = j.get<uint64_t>();
            if (u > static_cast<uint64_t>(hi) || (lo > 0 && u < static_cast<uint64_t>(lo)))
                fail(path, want);
            return static_cast<int64_t>(u);
        }
        int64_t v = j.get<int64_t>();
        if (v < lo || v > hi) fail(path, want);
        return v;
    }
    bool boolean(const json& j, const std::string& path) const {
        if (!j.is_boolean()) fail(path, path + " must be true or false, got " + source(path, j));
        return j.get<bool>();
    }
    std::string string(const json& j, const std::string& path) const {
        if (!j.is_string()) fail(path, path + " must be a string, got " + source(path, j));
        return j.get<std::string>();
    }
    std::string one_of(const json& j, const std::string& path,
                       const std::vector<std::string>& options) const {
        std::string s = string(j, path);
        if (std::find(options.begin(), options.end(), s) == options.end()) {
            fail(path, path + " must be one of " + join(options) + ", got \"" + excerpt(s) + "\"" +
                           did_you_mean(s, options));
        }
        return s;
    }
    Vec3f vec3(const json& j, const std::string& path) const {
        if (!j.is_array() || j.size() != 3)
            fail(path, path + " must be an array of 3 numbers, got " + source(path, j));
        Vec3f v;
        for (int i = 0; i < 3; ++i) {
            std::string p = element(path, i);
            v[i] = static_cast<float>(number(j[i], p));
        }
        return v;
    }
    Vec3f direction(const json& j, const std::string& path) const {
        Vec3f v = vec3(j, path);
        if (!(length(v) > 0)) fail(path, path + " must be a non-zero vector");
        return v;
    }
    Vec2f vec2(const json& j, const std::string& path) const {
        if (!j.is_array() || j.size() != 2)
            fail(path, path + " must be an array of 2 numbers, got " + source(path, j));
        return {static_cast<float>(number(j[0], element(path, 0))),
                static_cast<float>(number(j[1], element(path, 1)))};
    }
    Vec3f color(const json& j, const std::string& path) const {
        const std::string want =
            path + " must be a colour, [r, g, b] or one number, each >= 0, got " + source(path, j);
        if (j.is_number()) {
            double v = number(j, path);
            if (!(v >= 0)) fail(path, want);
            return Vec3f(static_cast<float>(v));
        }
        if (!j.is_array() || j.size() != 3) fail(path, want);
        Vec3f c;
        for (int i = 0; i < 3; ++i) {
            std::string p = element(path, i);
            double v = number(j[i], p);
            if (!(v >= 0))
                fail(p, p + " must be >= 0 (a colour coefficient), got " + source(p, j[i]));
            c[i] = static_cast<float>(v);
        }
        return c;
    }
    const json& array(const json& j, const std::string& path) const {
        if (!j.is_array()) fail(path, path + " must be an array, got " + source(path, j));
        return j;
    }
    std::string resolve(const std::string& rel) const {
        fs::path p(rel);
        if (p.is_relative()) p = base_dir_ / p;
        return p.lexically_normal().string();
    }

    // ---- the format ----
    void read_root() {
        const json& r = root_;
        check_keys(r, "",
                   {"version", "camera", "lights", "materials", "shapes", "fog", "render",
                    "global_ambient", "background", "environment"});
        const json& ver = require(r, "", "version");
        if (!ver.is_number_integer() || ver.get<int64_t>() != 1) {
            fail("version", "unsupported scene version " + source("version", ver) +
                                " (this Candela reads version 1)");
        }
        if (const json* v = get(r, "render")) read_render(*v, "render");
        if (const json* v = get(r, "global_ambient"))
            scene_.global_ambient = color(*v, "global_ambient");
        if (const json* v = get(r, "background")) scene_.background = color(*v, "background");
        if (const json* v = get(r, "environment")) read_environment(*v, "environment");
        if (const json* v = get(r, "materials")) read_materials(*v, "materials");
        if (const json* v = get(r, "shapes")) {
            const json& a = array(*v, "shapes");
            for (size_t i = 0; i < a.size(); ++i) read_shape(a[i], element("shapes", i));
        }
        if (const json* v = get(r, "lights")) {
            const json& a = array(*v, "lights");
            for (size_t i = 0; i < a.size(); ++i) read_light(a[i], element("lights", i), i);
        }
        if (const json* v = get(r, "fog")) read_fog(*v, "fog");
        if (const json* v = get(r, "camera")) {
            read_camera(*v, "camera");
        } else {
            scene_.camera = scene::frame_bounds(scene_.world_bounds());
        }
    }

    void read_render(const json& j, const std::string& path) {
        check_keys(j, path,
                   {"method", "width", "height", "spp", "seed", "highlight", "local_viewer",
                    "two_sided_lighting", "flat_color_at", "normals", "crease_angle",
                    "fog_per_vertex", "cull_back_faces", "mipmaps", "exposure", "tonemap",
                    "max_depth", "min_contribution", "shadows", "transmissive_shadows", "fresnel",
                    "adaptive", "adaptive_threshold", "adaptive_depth", "area_light_samples",
                    "glossy", "aperture", "focus_distance", "path", "photon", "sppm"});
        scene::RenderSettings& s = scene_.settings;
        if (const json* v = get(j, "method"))
            s.method = methods_.empty() ? string(*v, member(path, "method"))
                                        : one_of(*v, member(path, "method"), methods_);
        if (const json* v = get(j, "width"))
            s.width = static_cast<int>(integer_in(*v, member(path, "width"), 1, kMaxResolution));
        if (const json* v = get(j, "height"))
            s.height = static_cast<int>(integer_in(*v, member(path, "height"), 1, kMaxResolution));
        if (const json* v = get(j, "spp"))
            s.spp = static_cast<int>(integer_in(*v, member(path, "spp"), 1, kMaxSpp));
        if (const json* v = get(j, "seed"))
            s.seed = static_cast<uint64_t>(
                integer_in(*v, member(path, "seed"), 0, std::numeric_limits<int64_t>::max()));
        read_local_settings(j, path);
        read_whitted_settings(j, path);
        if (const json* v = get(j, "path")) read_path_settings(*v, member(path, "path"));
        if (const json* v = get(j, "photon")) read_photon_settings(*v, member(path, "photon"));
        if (const json* v = get(j, "sppm")) read_sppm_settings(*v, member(path, "sppm"));
    }

    // The keys of "render" for the local methods (OpenGL's state) and for the film's exposure
    // and tone mapping.
    void read_local_settings(const json& j, const std::string& path) {
        scene::RenderSettings& s = scene_.settings;
        if (const json* v = get(j, "highlight"))
            s.highlight = one_of(*v, member(path, "highlight"), {"blinn-phong", "phong"}) == "phong"
                              ? scene::Highlight::kPhong
                              : scene::Highlight::kBlinnPhong;
        if (const json* v = get(j, "local_viewer"))
            s.local_viewer = boolean(*v, member(path, "local_viewer"));
        if (const json* v = get(j, "two_sided_lighting"))
            s.two_sided_lighting = boolean(*v, member(path, "two_sided_lighting"));
        if (const json* v = get(j, "flat_color_at"))
            s.flat_color_at =
                one_of(*v, member(path, "flat_color_at"), {"provoking", "centroid"}) == "centroid"
                    ? scene::FlatColorAt::kCentroid
                    : scene::FlatColorAt::kProvokingVertex;
        if (const json* v = get(j, "normals")) {
            std::string n =
                one_of(*v, member(path, "normals"), {"file", "face", "average", "area", "angle"});
            s.normals = n == "file"      ? scene::NormalMode::kFromFile
                        : n == "face"    ? scene::NormalMode::kFace
                        : n == "average" ? scene::NormalMode::kAverage
                        : n == "area"    ? scene::NormalMode::kAreaWeighted
                                         : scene::NormalMode::kAngleWeighted;
        }
        if (const json* v = get(j, "crease_angle"))
            s.crease_angle_deg =
                number_in(*v, member(path, "crease_angle"), 0, 180, false, false, "[0, 180]");
        if (const json* v = get(j, "fog_per_vertex"))
            s.fog_per_vertex = boolean(*v, member(path, "fog_per_vertex"));
        if (const json* v = get(j, "cull_back_faces"))
            s.cull_back_faces = boolean(*v, member(path, "cull_back_faces"));
        if (const json* v = get(j, "mipmaps"))
            s.textures_mipmapped = boolean(*v, member(path, "mipmaps"));
        if (const json* v = get(j, "exposure")) s.exposure = positive(*v, member(path, "exposure"));
        if (const json* v = get(j, "tonemap"))
            s.tonemap =
                one_of(*v, member(path, "tonemap"), {"clamp", "reinhard", "aces", "filmic"});
    }

    // The keys of "render" for Whitted ray tracing.
    void read_whitted_settings(const json& j, const std::string& path) {
        scene::WhittedSettings& w = scene_.settings.whitted;
        if (const json* v = get(j, "max_depth"))
            w.max_depth = static_cast<int>(integer_in(*v, member(path, "max_depth"), 0, 64));
        if (const json* v = get(j, "min_contribution"))
            w.min_contribution = number_in(*v, member(path, "min_contribution"), 0, 1, false,
                                           false, "[0, 1]");
        if (const json* v = get(j, "shadows")) w.shadows = boolean(*v, member(path, "shadows"));
        if (const json* v = get(j, "transmissive_shadows"))
            w.transmissive_shadows = boolean(*v, member(path, "transmissive_shadows"));
        if (const json* v = get(j, "fresnel")) {
            std::string f = one_of(*v, member(path, "fresnel"), {"off", "schlick", "exact"});
            w.fresnel = f == "off"       ? scene::Fresnel::kOff
                        : f == "schlick" ? scene::Fresnel::kSchlick
                                         : scene::Fresnel::kExact;
        }
        if (const json* v = get(j, "adaptive")) w.adaptive = boolean(*v, member(path, "adaptive"));
        if (const json* v = get(j, "adaptive_threshold"))
            w.adaptive_threshold = number_in(*v, member(path, "adaptive_threshold"), 0, 1, true,
                                             false, "(0, 1]");
        if (const json* v = get(j, "adaptive_depth"))
            w.adaptive_depth =
                static_cast<int>(integer_in(*v, member(path, "adaptive_depth"), 1, 4));
        if (const json* v = get(j, "area_light_samples"))
            w.area_light_samples =
                static_cast<int>(integer_in(*v, member(path, "area_light_samples"), 1, 32));
        if (const json* v = get(j, "glossy")) w.glossy = boolean(*v, member(path, "glossy"));
        if (const json* v = get(j, "aperture"))
            w.aperture = non_negative(*v, member(path, "aperture"));
        if (const json* v = get(j, "focus_distance"))
            w.focus_distance = positive(*v, member(path, "focus_distance"));
    }

    void read_path_settings(const json& j, const std::string& path) {
        check_keys(j, path,
                   {"max_depth", "roulette_depth", "sampler", "filter", "filter_radius",
                    "time_limit"});
        scene::PathSettings& p = scene_.settings.path;
        if (const json* v = get(j, "max_depth"))
            p.max_depth = static_cast<int>(integer_in(*v, member(path, "max_depth"), 0, 1024));
        if (const json* v = get(j, "roulette_depth"))
            p.roulette_depth =
                static_cast<int>(integer_in(*v, member(path, "roulette_depth"), 0, 1024));
        if (const json* v = get(j, "sampler"))
            p.sampler = one_of(*v, member(path, "sampler"), {"independent", "sobol"}) == "sobol"
                            ? scene::SamplerKind::kSobol
                            : scene::SamplerKind::kIndependent;
        if (const json* v = get(j, "filter")) {
            const std::string f = one_of(*v, member(path, "filter"), {"box", "gaussian", "mitchell"});
            p.filter = f == "box"        ? scene::FilterKind::kBox
                       : f == "gaussian" ? scene::FilterKind::kGaussian
                                         : scene::FilterKind::kMitchell;
        }
        if (const json* v = get(j, "filter_radius"))
            p.filter_radius =
                number_in(*v, member(path, "filter_radius"), 0, 8, true, false, "(0, 8]");
        if (const json* v = get(j, "time_limit"))
            p.time_limit_s = non_negative(*v, member(path, "time_limit"));
    }

    // "photon": {"photons", "caustic_photons", "k", "gather_rays", "max_depth"} — photon mapping
    // (docs/photon-mapping.md).
    void read_photon_settings(const json& j, const std::string& path) {
        check_keys(j, path, {"photons", "caustic_photons", "k", "gather_rays", "max_depth"});
        scene::PhotonSettings& p = scene_.settings.photon;
        if (const json* v = get(j, "photons"))
            p.photons = static_cast<int>(integer_in(*v, member(path, "photons"), 0, 1 << 28));
        if (const json* v = get(j, "caustic_photons"))
            p.caustic_photons =
                static_cast<int>(integer_in(*v, member(path, "caustic_photons"), 0, 1 << 28));
        if (const json* v = get(j, "k"))
            p.k = static_cast<int>(integer_in(*v, member(path, "k"), 1, 4096));
        if (const json* v = get(j, "gather_rays"))
            p.gather_rays = static_cast<int>(integer_in(*v, member(path, "gather_rays"), 0, 4096));
        if (const json* v = get(j, "max_depth"))
            p.max_depth = static_cast<int>(integer_in(*v, member(path, "max_depth"), 0, 1024));
    }

    // "sppm": {"photons", "radius", "alpha", "max_depth"} — stochastic progressive photon mapping
    // (docs/photon-mapping.md).
    void read_sppm_settings(const json& j, const std::string& path) {
        check_keys(j, path, {"photons", "radius", "alpha", "max_depth"});
        scene::SppmSettings& p = scene_.settings.sppm;
        if (const json* v = get(j, "photons"))
            p.photons = static_cast<int>(integer_in(*v, member(path, "photons"), 1, 1 << 28));
        if (const json* v = get(j, "radius")) p.radius = non_negative(*v, member(path, "radius"));
        if (const json* v = get(j, "alpha"))
            p.alpha = number_in(*v, member(path, "alpha"), 0, 1, true, true, "(0, 1)");
        if (const json* v = get(j, "max_depth"))
            p.max_depth = static_cast<int>(integer_in(*v, member(path, "max_depth"), 0, 1024));
    }

    // "environment": {"map": "sky.hdr", "intensity": 1, "rotation": 0} — an equirectangular map
    // (trace/environment.h), relative to the scene file, kept linear.
    void read_environment(const json& j, const std::string& path) {
        check_keys(j, path, {"map", "intensity", "rotation"});
        scene::Environment& e = scene_.environment;
        if (const json* v = get(j, "intensity")) e.intensity = non_negative(*v, member(path, "intensity"));
        if (const json* v = get(j, "rotation"))
            e.rotation_deg =
                number_in(*v, member(path, "rotation"), -360, 360, false, false, "[-360, 360]");
        if (const json* v = get(j, "map")) {
            const std::string mp = member(path, "map");
            const std::string full = resolve(string(*v, mp));
            if (std::string problem = file_problem(full); !problem.empty())
                fail(mp, mp + ": environment map " + quoted_path(full) + " " + problem);
            try {
                e.texture = add_texture(scene_, full);
            } catch (const std::exception& ex) {
                fail(mp, mp + ": cannot read environment map " + quoted_path(full) + ": " +
                             error_text(ex, full));
            }
        }
    }

    void read_materials(const json& j, const std::string& path) {
        const json& a = array(j, path);
        std::vector<std::pair<size_t, int>> backs;  // (array index, material), resolved at the end
        for (size_t i = 0; i < a.size(); ++i) {
            scene::Material mat = read_material(a[i], element(path, i));
            if (get(a[i], "back")) backs.emplace_back(i, static_cast<int>(scene_.materials.size()));
            material_by_name_[mat.name] = static_cast<int>(scene_.materials.size());
            scene_.materials.push_back(std::move(mat));
        }
        for (auto [i, index] : backs) {
            scene_.materials[index].back =
                material_ref(a[i][std::string("back")], member(element(path, i), "back"));
        }
    }

    // One element of "materials" (its "back" is resolved once all are read).
    scene::Material read_material(const json& m, const std::string& p) {
        check_keys(m, p,
                   {"name", "ka", "kd", "ks", "ke", "emission_two_sided", "shininess", "alpha",
                    "kr", "kt", "ior", "illum", "fresnel", "two_sided", "back", "diffuse_texture",
                    "checker", "gloss", "model",
                    "base_color", "metallic", "roughness", "eta", "k", "conductor",
                    "transmission", "measured", "cull_back_faces"});
        scene::Material mat;
        mat.name = string(require(m, p, "name"), member(p, "name"));
        if (material_by_name_.count(mat.name)) {
            fail(member(p, "name"), member(p, "name") + ": a material named \"" +
                                        excerpt(mat.name) + "\" is already defined");
        }
        if (const json* v = get(m, "ka")) mat.ka = color(*v, member(p, "ka"));
        if (const json* v = get(m, "kd")) mat.kd = color(*v, member(p, "kd"));
        if (const json* v = get(m, "ks")) mat.ks = color(*v, member(p, "ks"));
        if (const json* v = get(m, "ke")) mat.ke = color(*v, member(p, "ke"));
        if (const json* v = get(m, "kr")) mat.kr = color(*v, member(p, "kr"));
        if (const json* v = get(m, "kt")) mat.kt = color(*v, member(p, "kt"));
        if (const json* v = get(m, "shininess"))
            mat.shininess = number_in(*v, member(p, "shininess"), 0, 128, false, false, "[0, 128]");
        if (const json* v = get(m, "alpha"))
            mat.alpha = number_in(*v, member(p, "alpha"), 0, 1, false, false, "[0, 1]");
        if (const json* v = get(m, "ior")) mat.ior = positive(*v, member(p, "ior"));
        if (const json* v = get(m, "illum"))
            mat.illum = static_cast<int>(integer_in(*v, member(p, "illum"), 0, 10));
        if (const json* v = get(m, "two_sided")) mat.two_sided = boolean(*v, member(p, "two_sided"));
        if (const json* v = get(m, "emission_two_sided"))
            mat.emission_two_sided = boolean(*v, member(p, "emission_two_sided"));
        if (const json* v = get(m, "fresnel")) mat.fresnel = boolean(*v, member(p, "fresnel"));
        if (const json* v = get(m, "cull_back_faces"))
            mat.cull_back_faces = boolean(*v, member(p, "cull_back_faces"));
        if (const json* v = get(m, "diffuse_texture"))
            mat.diffuse_texture = read_texture(*v, member(p, "diffuse_texture"));
        if (const json* v = get(m, "gloss"))
            mat.gloss = number_in(*v, member(p, "gloss"), 0, 1e6, false, false, "[0, 1e6]");
        read_physical_material(m, p, &mat);
        if (const json* v = get(m, "checker")) {
            std::string cp = member(p, "checker");
            if (get(m, "diffuse_texture"))
                fail_key(cp, cp + ": give either checker or diffuse_texture, not both");
            mat.has_checker = true;
            mat.checker = read_checker(*v, cp);
            scene_.textures.push_back(bake_checker(mat.checker));
            mat.diffuse_texture = static_cast<int>(scene_.textures.size()) - 1;
        }
        return mat;
    }

    // A texture file named relative to the scene file, added to the scene; returns its index.
    int read_texture(const json& v, const std::string& tp) {
        std::string full = resolve(string(v, tp));
        if (std::string problem = file_problem(full); !problem.empty())
            fail(tp, tp + ": texture file " + quoted_path(full) + " " + problem);
        try {
            return add_texture(scene_, full);
        } catch (const std::exception& e) {
            fail(tp,
                 tp + ": cannot read texture " + quoted_path(full) + ": " + error_text(e, full));
        }
    }

    // "checker": {"colors": [a, b], "scale": s or [su, sv]} (scene::Checker).
    scene::Checker read_checker(const json& j, const std::string& cp) {
        check_keys(j, cp, {"colors", "scale"});
        scene::Checker checker;
        if (const json* c = get(j, "colors")) {
            std::string colp = member(cp, "colors");
            if (!c->is_array() || c->size() != 2)
                fail(colp, colp + " must be an array of 2 colours, got " + source(colp, *c));
            checker.a = color((*c)[0], element(colp, 0));
            checker.b = color((*c)[1], element(colp, 1));
        }
        if (const json* sc = get(j, "scale")) {
            std::string sp = member(cp, "scale");
            if (sc->is_number()) {
                float f = positive(*sc, sp);
                checker.scale = {f, f};
            } else {
                if (!sc->is_array() || sc->size() != 2)
                    fail(sp, sp + " must be a number or [su, sv], got " + source(sp, *sc));
                checker.scale = {positive((*sc)[0], element(sp, 0)),
                                 positive((*sc)[1], element(sp, 1))};
            }
            if (checker.scale.x > 1024 || checker.scale.y > 1024)
                fail(sp, sp + " must be at most 1024 squares per texture unit");
        }
        return checker;
    }

    // The physical face of a material (scene.h, BsdfModel; the path tracer's trace/bsdf/).
    void read_physical_material(const json& m, const std::string& p, scene::Material* mat) {
        static const std::vector<std::pair<std::string, scene::BsdfModel>> kModels = {
            {"auto", scene::BsdfModel::kAuto},
            {"lambert", scene::BsdfModel::kLambert},
            {"phong", scene::BsdfModel::kPhong},
            {"blinn-phong", scene::BsdfModel::kBlinnPhong},
            {"conductor", scene::BsdfModel::kConductor},
            {"dielectric", scene::BsdfModel::kDielectric},
            {"metallic-roughness", scene::BsdfModel::kMetallicRoughness},
            {"measured", scene::BsdfModel::kMeasured}};
        if (const json* v = get(m, "model")) {
            std::vector<std::string> names;
            for (const auto& [n, model] : kModels) names.push_back(n);
            const std::string name = one_of(*v, member(p, "model"), names);
            for (const auto& [n, model] : kModels)
                if (n == name) mat->model = model;
        }
        if (const json* v = get(m, "base_color"))
            mat->base_color = color(*v, member(p, "base_color"));
        if (const json* v = get(m, "metallic"))
            mat->metallic = number_in(*v, member(p, "metallic"), 0, 1, false, false, "[0, 1]");
        if (const json* v = get(m, "roughness"))
            mat->roughness = number_in(*v, member(p, "roughness"), 0, 1, false, false, "[0, 1]");
        if (const json* v = get(m, "transmission")) {
            mat->transmission =
                number_in(*v, member(p, "transmission"), 0, 1, false, false, "[0, 1]");
        }
        if (const json* v = get(m, "conductor")) read_conductor(m, *v, member(p, "conductor"), mat);
        if (const json* v = get(m, "eta")) {
            const std::string ep = member(p, "eta");
            if (v->is_number()) {
                mat->eta = Vec3f(positive(*v, ep));
            } else {
                const Vec3f e = vec3(*v, ep);
                for (int i = 0; i < 3; ++i)
                    if (!(e[i] > 0)) fail(element(ep, i), element(ep, i) + " must be a number > 0");
                mat->eta = e;
            }
        }
        if (const json* v = get(m, "k")) mat->k = color(*v, member(p, "k"));
        if (const json* v = get(m, "measured")) read_measured(m, *v, member(p, "measured"), mat);
        if (mat->model == scene::BsdfModel::kMeasured && mat->measured.empty())
            fail_key(member(p, "model"), p + ": model \"measured\" needs a \"measured\" file");
    }

    // "conductor": a preset name (scene/conductors.h) for eta and k; implies model "conductor".
    void read_conductor(const json& m, const json& v, const std::string& cp,
                        scene::Material* mat) const {
        if (get(m, "eta") || get(m, "k"))
            fail_key(cp, cp + ": give either a conductor preset or eta and k, not both");
        const std::string name = string(v, cp);
        const scene::ConductorPreset* preset = scene::conductor_preset(name);
        if (!preset) {
            const std::vector<std::string> names = {"gold", "copper", "silver", "aluminium"};
            fail(cp, cp + " must be one of " + join(names) + ", got \"" + excerpt(name) + "\"" +
                         did_you_mean(name, names));
        }
        mat->eta = preset->eta;
        mat->k = preset->k;
        if (!get(m, "model")) mat->model = scene::BsdfModel::kConductor;
    }

    // "measured": a MERL file, read once per scene however many materials name it; implies model
    // "measured".
    void read_measured(const json& m, const json& v, const std::string& mp, scene::Material* mat) {
        const std::string full = resolve(string(v, mp));
        if (std::string problem = file_problem(full); !problem.empty())
            fail(mp, mp + ": measured BRDF file " + quoted_path(full) + " " + problem);
        mat->measured = full;
        mat->measured_brdf = -1;
        for (size_t t = 0; t < scene_.measured_brdfs.size(); ++t)
            if (scene_.measured_brdfs[t].path == full) mat->measured_brdf = int(t);
        if (mat->measured_brdf < 0) {
            mat->measured_brdf = int(scene_.measured_brdfs.size());
            scene_.measured_brdfs.push_back(read_merl(full));
        }
        if (!get(m, "model")) mat->model = scene::BsdfModel::kMeasured;
    }

    int material_ref(const json& v, const std::string& path) {
        std::string name = string(v, path);
        auto it = material_by_name_.find(name);
        if (it == material_by_name_.end()) {
            std::vector<std::string> names;
            for (const auto& [n, i] : material_by_name_) names.push_back(n);
            fail(path, path + ": no material named \"" + excerpt(name) + "\"" +
                           (names.empty() ? std::string(" (the scene defines no materials)")
                                          : did_you_mean(name, names)));
        }
        return it->second;
    }

    // The material of shapes that name none: the user's "default" if there is one, else GL's.
    int default_material() {
        auto it = material_by_name_.find("default");
        if (it != material_by_name_.end()) return it->second;
        scene::Material m;
        m.name = "default";
        material_by_name_["default"] = static_cast<int>(scene_.materials.size());
        scene_.materials.push_back(m);
        return static_cast<int>(scene_.materials.size()) - 1;
    }

    Mat4 read_transform(const json& j, const std::string& path) {
        const json& a = array(j, path);
        Mat4 m = Mat4::identity();
        for (size_t i = 0; i < a.size(); ++i) {
            const std::string p = element(path, i);
            const json& op = a[i];
            check_keys(op, p, {"translate", "rotate", "scale", "matrix"});
            if (op.size() != 1)
                fail(p, p + " must hold exactly one of translate, rotate, scale, matrix");
            const std::string key = op.begin().key();
            const std::string vp = member(p, key);
            const json& v = op.begin().value();
            Mat4 t;
            if (key == "translate") {
                t = translate(vec3(v, vp));
            } else if (key == "rotate") {
                check_keys(v, vp, {"angle", "axis"});
                float angle =
                    static_cast<float>(number(require(v, vp, "angle"), member(vp, "angle")));
                Vec3f axis = direction(require(v, vp, "axis"), member(vp, "axis"));
                t = rotate(radians(angle), normalize(axis));
            } else if (key == "scale") {
                Vec3f s = v.is_number() ? Vec3f(static_cast<float>(number(v, vp))) : vec3(v, vp);
                if (s.x == 0 || s.y == 0 || s.z == 0) fail(vp, vp + " must not be zero (singular)");
                t = scale(s);
            } else {
                if (!v.is_array() || v.size() != 16)
                    fail(vp, vp + " must be an array of 16 numbers (column-major), got " +
                                 source(vp, v));
                float f[16];
                for (int k = 0; k < 16; ++k)
                    f[k] = static_cast<float>(number(v[k], element(vp, k)));
                t = Mat4::from_column_major(f);
                Mat4 inv;
                if (!invert(t, &inv)) fail(vp, vp + " is singular");
            }
            m = m * t;  // GL call order: the last op listed acts on the object first
        }
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                if (!std::isfinite(m(r, c)))
                    fail(path, path + " overflows a 32-bit float (3.4e38) when composed");
        Mat4 inv;
        if (!invert(m, &inv)) fail(path, path + " is singular");
        return m;
    }

    void read_shape(const json& j, const std::string& path) {
        if (!j.is_object()) fail(path, path + " must be an object");
        std::vector<std::string> kinds;
        for (const auto& [kind, keys] : shape_kinds()) kinds.push_back(kind);
        const std::string type = one_of(require(j, path, "type"), member(path, "type"), kinds);
        std::vector<std::string> keys = {"type", "material", "transform"};
        for (const auto& [kind, extra] : shape_kinds())
            if (kind == type) keys.insert(keys.end(), extra.begin(), extra.end());
        check_keys(j, path, keys);

        scene::Shape s;
        if (const json* v = get(j, "transform"))
            s.world_from_object = read_transform(*v, member(path, "transform"));
        int material = -1;
        if (const json* v = get(j, "material"))
            material = material_ref(*v, member(path, "material"));

        if (type == "mesh") {
            read_mesh_shape(j, path, s, material);
            return;
        }
        if (type == "gltf") {
            read_gltf_shape(j, path, s, material);
            return;
        }
        s.material = material >= 0 ? material : default_material();
        if (type == "sphere") {
            read_sphere(j, path, &s);
        } else if (type == "quad") {
            read_quad(j, path, &s);
        } else if (type == "plane") {
            read_plane(j, path, &s);
        } else if (type == "box") {
            read_box(j, path, &s);
        } else if (type == "ellipsoid") {
            read_ellipsoid(j, path, &s);
        } else if (type == "disk") {
            read_disk(j, path, &s);
        } else if (type == "polygon") {
            read_polygon(j, path, &s);
        } else if (type == "bezier") {
            read_bezier(j, path, &s);
        } else if (type == "teapot") {
            read_teapot(&s);
        } else {
            read_quadric(j, path, type, &s);
        }
        scene_.shapes.push_back(s);
    }

    // The model's default scene under this transform; its lights come along, its cameras do not
    // (the scene has its own).
    void read_gltf_shape(const json& j, const std::string& path, const scene::Shape& s,
                         int material) {
        std::string fp = member(path, "file");
        std::string full = resolve(string(require(j, path, "file"), fp));
        if (std::string problem = file_problem(full); !problem.empty())
            fail(fp, fp + ": glTF file " + quoted_path(full) + " " + problem);
        add_gltf(scene_, full, s.world_from_object, material);
    }

    void read_sphere(const json& j, const std::string& path, scene::Shape* s) {
        s->type = scene::ShapeType::kSphere;
        if (const json* v = get(j, "center")) s->center = vec3(*v, member(path, "center"));
        if (const json* v = get(j, "radius")) s->radius = positive(*v, member(path, "radius"));
    }

    void read_quad(const json& j, const std::string& path, scene::Shape* s) {
        s->type = scene::ShapeType::kQuad;
        if (const json* v = get(j, "center")) s->center = vec3(*v, member(path, "center"));
        if (const json* v = get(j, "u")) s->u = direction(*v, member(path, "u"));
        if (const json* v = get(j, "v")) s->v = direction(*v, member(path, "v"));
        if (!(length(cross(s->u, s->v)) > 0)) fail(path, path + ": u and v must not be parallel");
    }

    // A plane is a quad given by a point, a normal and a size.
    void read_plane(const json& j, const std::string& path, scene::Shape* s) {
        s->type = scene::ShapeType::kQuad;
        Vec3f point{0, 0, 0}, n{0, 1, 0};
        float w = 1, h = 1;
        if (const json* v = get(j, "point")) point = vec3(*v, member(path, "point"));
        if (const json* v = get(j, "normal")) n = normalize(direction(*v, member(path, "normal")));
        if (const json* v = get(j, "size")) {
            std::string sp = member(path, "size");
            if (v->is_number()) {
                w = h = positive(*v, sp);
            } else {
                if (!v->is_array() || v->size() != 2)
                    fail(sp, sp + " must be a number or [width, height], got " + source(sp, *v));
                w = positive((*v)[0], element(sp, 0));
                h = positive((*v)[1], element(sp, 1));
            }
        }
        // u ⊥ n with v = n × u, so u × v = n: the quad faces along the normal.
        Vec3f u = std::abs(n.y) < 0.999f ? normalize(cross(Vec3f{0, 1, 0}, n))
                                         : normalize(cross(n, Vec3f{0, 0, 1}));
        Vec3f v = cross(n, u);
        s->center = point;
        s->u = u * w;
        s->v = v * h;
    }

    // Cylinder, cone, paraboloid and hyperboloid.
    void read_quadric(const json& j, const std::string& path, const std::string& type,
                      scene::Shape* s) {
        s->type = scene::ShapeType::kQuadric;
        s->quadric = type == "cylinder"     ? scene::QuadricType::kCylinder
                     : type == "cone"       ? scene::QuadricType::kCone
                     : type == "paraboloid" ? scene::QuadricType::kParaboloid
                                            : scene::QuadricType::kHyperboloid;
        if (const json* v = get(j, "radius")) s->radius = positive(*v, member(path, "radius"));
        if (const json* v = get(j, "height")) s->height = positive(*v, member(path, "height"));
        if (s->quadric == scene::QuadricType::kHyperboloid) {
            s->waist = s->radius * 0.5f;
            if (const json* v = get(j, "waist")) {
                std::string wp = member(path, "waist");
                s->waist = positive(*v, wp);
                if (!(s->waist < s->radius))
                    fail(wp, wp + " must be less than radius (" + std::to_string(s->radius) +
                                 "), got " + source(wp, *v));
            }
        }
    }

    void read_ellipsoid(const json& j, const std::string& path, scene::Shape* s) {
        s->type = scene::ShapeType::kQuadric;
        s->quadric = scene::QuadricType::kEllipsoid;
        if (const json* v = get(j, "radii")) {
            std::string rp = member(path, "radii");
            if (v->is_number()) {
                s->radii = Vec3f(positive(*v, rp));
            } else {
                s->radii = vec3(*v, rp);
                for (int k = 0; k < 3; ++k)
                    if (!(s->radii[k] > 0))
                        fail(element(rp, k), element(rp, k) + " must be a number > 0, got " +
                                                 source(element(rp, k), (*v)[k]));
            }
        }
    }

    void read_disk(const json& j, const std::string& path, scene::Shape* s) {
        s->type = scene::ShapeType::kDisk;
        if (const json* v = get(j, "center")) s->center = vec3(*v, member(path, "center"));
        if (const json* v = get(j, "normal"))
            s->normal = normalize(direction(*v, member(path, "normal")));
        if (const json* v = get(j, "radius")) s->radius = positive(*v, member(path, "radius"));
        if (const json* v = get(j, "inner_radius")) {
            std::string ip = member(path, "inner_radius");
            s->inner_radius = non_negative(*v, ip);
            if (!(s->inner_radius < s->radius))
                fail(ip, ip + " must be less than radius, got " + source(ip, *v));
        }
    }

    void read_polygon(const json& j, const std::string& path, scene::Shape* s) {
        s->type = scene::ShapeType::kPolygon;
        const std::string vp = member(path, "vertices");
        const json& va = array(require(j, path, "vertices"), vp);
        if (va.size() < 3)
            fail(vp, vp + " must hold at least 3 vertices, got " + std::to_string(va.size()));
        for (size_t i = 0; i < va.size(); ++i) s->points.push_back(vec3(va[i], element(vp, i)));
        check_polygon(s->points, vp);
    }

    // Bézier patches from a Newell patch file (io/patch_file.h) or inline, 16 points per patch.
    void read_bezier(const json& j, const std::string& path, scene::Shape* s) {
        s->type = scene::ShapeType::kBezier;
        const json* file = get(j, "file");
        const json* patches = get(j, "patches");
        if ((file != nullptr) == (patches != nullptr))
            fail(path, path + ": a bezier shape needs either \"file\" or \"patches\" (and not "
                              "both)");
        if (file) {
            std::string fp = member(path, "file");
            std::string full = resolve(string(*file, fp));
            if (std::string problem = file_problem(full); !problem.empty())
                fail(fp, fp + ": patch file " + quoted_path(full) + " " + problem);
            s->points = read_newell_patches(full);
            return;
        }
        const std::string pp = member(path, "patches");
        const json& pa = array(*patches, pp);
        if (pa.empty()) fail(pp, pp + " must hold at least one patch");
        for (size_t i = 0; i < pa.size(); ++i) {
            const std::string ep = element(pp, i);
            const json& cp = array(pa[i], ep);
            if (cp.size() != 16)
                fail(ep, ep + " must hold 16 control points (4 rows of 4), got " +
                             std::to_string(cp.size()));
            for (size_t k = 0; k < 16; ++k) s->points.push_back(vec3(cp[k], element(ep, k)));
        }
    }

    // Newell's teapot, z up, about 3 units across (scene/teapot_data.h).
    static void read_teapot(scene::Shape* s) {
        s->type = scene::ShapeType::kBezier;
        for (int i = 0; i < scene::teapot::kPatchCount; ++i)
            for (int k = 0; k < 16; ++k) {
                const float* v = scene::teapot::kVertices[scene::teapot::kPatches[i][k] - 1];
                s->points.push_back({v[0], v[1], v[2]});
            }
    }

    void read_box(const json& j, const std::string& path, scene::Shape* s) {
        s->type = scene::ShapeType::kBox;
        if (const json* v = get(j, "min")) s->box_min = vec3(*v, member(path, "min"));
        if (const json* v = get(j, "max")) s->box_max = vec3(*v, member(path, "max"));
        for (int k = 0; k < 3; ++k)
            if (!(s->box_min[k] < s->box_max[k]))
                fail(member(path, "max"),
                     member(path, "max") + " must be greater than min in every coordinate");
    }

    // Planar within a small tolerance of the polygon's size, and not of zero area.
    void check_polygon(const std::vector<Vec3f>& v, const std::string& path) const {
        Vec3f n;
        Bounds3f b;
        for (size_t i = 0; i < v.size(); ++i) {
            const Vec3f& a = v[i];
            const Vec3f& c = v[(i + 1) % v.size()];
            n.x += (a.y - c.y) * (a.z + c.z);
            n.y += (a.z - c.z) * (a.x + c.x);
            n.z += (a.x - c.x) * (a.y + c.y);
            b.extend(a);
        }
        const float size = length(b.diagonal());
        if (!(length(n) > 1e-12f * size * size)) fail(path, path + ": the polygon has zero area");
        n = normalize(n);
        Vec3f c;
        for (const Vec3f& p : v) c += p / float(v.size());
        size_t worst = 0;
        float dev = 0;
        for (size_t i = 0; i < v.size(); ++i) {
            float e = std::fabs(dot(v[i] - c, n));
            if (e > dev) {
                dev = e;
                worst = i;
            }
        }
        if (dev > 1e-4f * size)
            fail(element(path, worst),
                 element(path, worst) + " is not in the plane of the polygon");
    }

    void read_mesh_shape(const json& j, const std::string& path, scene::Shape s, int material) {
        const json* file = get(j, "file");
        const json* positions = get(j, "positions");
        if ((file != nullptr) == (positions != nullptr))
            fail(path, path + ": a mesh needs either \"file\" or \"positions\" (and not both)");
        if (file) {
            read_obj_shape(j, *file, path, s, material);
            return;
        }
        scene::Mesh mesh = read_inline_mesh(j, *positions, path);
        scene::RepairReport r = scene::repair_mesh(mesh);
        if (r.degenerate_triangles > 0 || r.bad_normals > 0) {
            warn(where(path) + path + ": removed " + std::to_string(r.degenerate_triangles) +
                 " degenerate triangle(s), replaced " + std::to_string(r.bad_normals) +
                 " bad normal(s)");
        }
        s.type = scene::ShapeType::kMesh;
        s.mesh = static_cast<int>(scene_.meshes.size());
        s.material = material >= 0 ? material : default_material();
        scene_.meshes.push_back(std::move(mesh));
        scene_.shapes.push_back(s);
    }

    // A mesh from an OBJ file (io/obj.h), under the shape's transform.
    void read_obj_shape(const json& j, const json& file, const std::string& path,
                        const scene::Shape& s, int material) {
        for (const char* k : {"indices", "normals", "uvs"})
            if (get(j, k))
                fail_key(member(path, k),
                         member(path, k) + " is only for inline meshes (with \"positions\")");
        std::string fp = member(path, "file");
        std::string full = resolve(string(file, fp));
        if (std::string problem = file_problem(full); !problem.empty())
            fail(fp, fp + ": OBJ file " + quoted_path(full) + " " + problem);
        std::string ext = fs::path(full).extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (ext == ".ply") {
            add_ply_mesh(scene_, read_ply(full), s.world_from_object,
                         material >= 0 ? material : default_material());
            return;
        }
        if (ext != ".obj")
            fail(fp, fp + ": only .obj and .ply meshes are supported, got " + quoted_path(full));
        ObjModel model = read_obj(full);
        add_obj(scene_, model, s.world_from_object, material);
    }

    // "positions", "indices" and the optional "normals" and "uvs" of an inline mesh, unrepaired.
    scene::Mesh read_inline_mesh(const json& j, const json& positions, const std::string& path) {
        scene::Mesh mesh;
        mesh.name = path;
        const std::string pp = member(path, "positions");
        const json& pa = array(positions, pp);
        for (size_t i = 0; i < pa.size(); ++i)
            mesh.positions.push_back(vec3(pa[i], element(pp, i)));
        const std::string ip = member(path, "indices");
        const json& ia = array(require(j, path, "indices"), ip);
        if (ia.size() % 3 != 0)
            fail(ip, ip + " must hold 3 indices per triangle, got " + std::to_string(ia.size()));
        const int64_t n = static_cast<int64_t>(mesh.positions.size());
        for (size_t i = 0; i < ia.size(); ++i) {
            std::string ep = element(ip, i);
            if (n == 0) fail(ep, ep + " is out of range: the mesh has no positions");
            mesh.indices.push_back(static_cast<uint32_t>(integer_in(ia[i], ep, 0, n - 1)));
        }
        if (const json* v = get(j, "normals")) {
            std::string np = member(path, "normals");
            const json& na = array(*v, np);
            if (na.size() != mesh.positions.size())
                fail(np, np + " must have one normal per position (" +
                             std::to_string(mesh.positions.size()) + "), got " +
                             std::to_string(na.size()));
            for (size_t i = 0; i < na.size(); ++i)
                mesh.normals.push_back(vec3(na[i], element(np, i)));
        }
        if (const json* v = get(j, "uvs")) {
            std::string up = member(path, "uvs");
            const json& ua = array(*v, up);
            if (ua.size() != mesh.positions.size())
                fail(up, up + " must have one uv per position (" +
                             std::to_string(mesh.positions.size()) + "), got " +
                             std::to_string(ua.size()));
            for (size_t i = 0; i < ua.size(); ++i) mesh.uvs.push_back(vec2(ua[i], element(up, i)));
        }
        return mesh;
    }

    void read_light(const json& j, const std::string& path, size_t index) {
        if (!j.is_object()) fail(path, path + " must be an object");
        const std::string type = one_of(require(j, path, "type"), member(path, "type"),
                                        {"point", "directional", "spot", "area"});
        std::vector<std::string> keys = {"type",     "ambient", "diffuse",
                                         "specular", "color",   "intensity"};
        const std::map<std::string, std::vector<std::string>> extra = {
            {"point", {"position", "attenuation"}},
            {"directional", {"direction"}},
            {"spot", {"position", "attenuation", "direction", "cutoff", "exponent"}},
            {"area", {"position", "u", "v", "emission", "emission_two_sided", "attenuation"}}};
        for (const std::string& k : extra.at(type)) keys.push_back(k);
        check_keys(j, path, keys);

        scene::Light l;
        l.type = type == "point"         ? scene::LightType::kPoint
                 : type == "directional" ? scene::LightType::kDirectional
                 : type == "spot"        ? scene::LightType::kSpot
                                         : scene::LightType::kArea;
        if (const json* v = get(j, "ambient")) l.ambient = color(*v, member(path, "ambient"));
        read_light_colors(j, path, &l);
        if (const json* v = get(j, "position")) l.position = vec3(*v, member(path, "position"));
        if (const json* v = get(j, "direction")) {
            Vec3f d = normalize(direction(*v, member(path, "direction")));
            if (l.type == scene::LightType::kSpot) {
                l.spot_direction = d;
            } else {
                l.direction = d;
            }
        }
        if (const json* v = get(j, "attenuation"))
            read_attenuation(*v, member(path, "attenuation"), &l);
        if (const json* v = get(j, "cutoff")) {
            std::string cp = member(path, "cutoff");
            double d = number(*v, cp);
            if (!((d >= 0 && d <= 90) || d == 180))
                fail(cp, cp + " must be a number in [0, 90] or exactly 180, got " + source(cp, *v));
            l.spot_cutoff_deg = static_cast<float>(d);
        }
        if (const json* v = get(j, "exponent"))
            l.spot_exponent =
                number_in(*v, member(path, "exponent"), 0, 128, false, false, "[0, 128]");
        if (l.type == scene::LightType::kArea) read_area_light(j, path, index, &l);
        scene_.lights.push_back(l);
    }

    // GL's diffuse and specular colours, or one colour times an intensity for both.
    void read_light_colors(const json& j, const std::string& path, scene::Light* l) const {
        const json* c = get(j, "color");
        const json* in = get(j, "intensity");
        if (c || in) {
            for (const char* k : {"diffuse", "specular"})
                if (get(j, k))
                    fail_key(member(path, k),
                             member(path, k) + ": give either color/intensity or diffuse/specular");
            Vec3f col = c ? color(*c, member(path, "color")) : Vec3f(1);
            float inten = in ? non_negative(*in, member(path, "intensity")) : 1.0f;
            l->diffuse = l->specular = col * inten;
            if (!is_finite(l->diffuse))
                fail(in ? member(path, "intensity") : member(path, "color"),
                     path + ": color x intensity overflows a 32-bit float (3.4e38)");
        }
        if (const json* v = get(j, "diffuse")) l->diffuse = color(*v, member(path, "diffuse"));
        if (const json* v = get(j, "specular")) l->specular = color(*v, member(path, "specular"));
    }

    // "attenuation": {"constant": kc, "linear": kl, "quadratic": kq}, GL's constants.
    void read_attenuation(const json& j, const std::string& ap, scene::Light* l) {
        check_keys(j, ap, {"constant", "linear", "quadratic"});
        if (const json* x = get(j, "constant")) l->kc = non_negative(*x, member(ap, "constant"));
        if (const json* x = get(j, "linear")) l->kl = non_negative(*x, member(ap, "linear"));
        if (const json* x = get(j, "quadratic")) l->kq = non_negative(*x, member(ap, "quadratic"));
        if (l->kc == 0 && l->kl == 0 && l->kq == 0) fail(ap, ap + " must not be all zero");
    }

    // An area light's quad (position, u, v) and emission; the light is also an emissive quad
    // shape of its own material, area_light_<index>.
    void read_area_light(const json& j, const std::string& path, size_t index, scene::Light* l) {
        if (const json* v = get(j, "u")) l->u = direction(*v, member(path, "u"));
        if (const json* v = get(j, "v")) l->v = direction(*v, member(path, "v"));
        if (!(length(cross(l->u, l->v)) > 0)) fail(path, path + ": u and v must not be parallel");
        l->emission = color(require(j, path, "emission"), member(path, "emission"));
        if (const json* v = get(j, "emission_two_sided"))
            l->two_sided = boolean(*v, member(path, "emission_two_sided"));
        scene::Material m;
        m.name = "area_light_" + std::to_string(index);
        m.ka = m.kd = m.ks = Vec3f(0);
        m.ke = l->emission;
        m.emission_two_sided = l->two_sided;
        scene::Shape q;
        q.type = scene::ShapeType::kQuad;
        q.center = l->position;
        q.u = l->u;
        q.v = l->v;
        q.material = static_cast<int>(scene_.materials.size());
        scene_.materials.push_back(m);
        l->shape = static_cast<int>(scene_.shapes.size());
        scene_.shapes.push_back(q);
    }

    void read_fog(const json& j, const std::string& path) {
        check_keys(j, path, {"mode", "color", "density", "start", "end"});
        scene::Fog& f = scene_.fog;
        std::string mode = one_of(require(j, path, "mode"), member(path, "mode"),
                                  {"none", "linear", "exp", "exp2"});
        f.mode = mode == "linear" ? scene::Fog::Mode::kLinear
                 : mode == "exp"  ? scene::Fog::Mode::kExp
                 : mode == "exp2" ? scene::Fog::Mode::kExp2
                                  : scene::Fog::Mode::kNone;
        if (const json* v = get(j, "color")) f.color = color(*v, member(path, "color"));
        if (const json* v = get(j, "density"))
            f.density = non_negative(*v, member(path, "density"));
        if (const json* v = get(j, "start"))
            f.start = static_cast<float>(number(*v, member(path, "start")));
        if (const json* v = get(j, "end"))
            f.end = static_cast<float>(number(*v, member(path, "end")));
        if (f.mode == scene::Fog::Mode::kLinear && f.start == f.end)
            fail(get(j, "end") ? member(path, "end") : path,
                 member(path, "end") + " must differ from start for linear fog");
    }

    // `type` defaults to `default_type` (a camera path's: its base camera's projection).
    void read_camera(const json& j, const std::string& path,
                     const std::string& default_type = "perspective") {
        if (!j.is_object()) fail(path, path + " must be an object");
        std::string type = default_type;
        if (const json* v = get(j, "type"))
            type = one_of(*v, member(path, "type"), {"perspective", "orthographic"});
        std::vector<std::string> keys = {"type",   "position", "look_at", "up",
                                         "aspect", "near",     "far"};
        keys.push_back(type == "perspective" ? "fov" : "height");
        check_keys(j, path, keys);
        scene::Camera& c = scene_.camera;
        c.projection = type == "perspective" ? scene::Camera::Projection::kPerspective
                                             : scene::Camera::Projection::kOrthographic;
        if (const json* v = get(j, "position")) c.position = vec3(*v, member(path, "position"));
        if (const json* v = get(j, "look_at")) c.look_at = vec3(*v, member(path, "look_at"));
        if (const json* v = get(j, "up")) c.up = direction(*v, member(path, "up"));
        if (const json* v = get(j, "fov"))
            c.fov_y_deg = number_in(*v, member(path, "fov"), 0, 180, true, true, "(0, 180)");
        if (const json* v = get(j, "height")) c.ortho_height = positive(*v, member(path, "height"));
        if (const json* v = get(j, "aspect")) c.aspect = positive(*v, member(path, "aspect"));
        if (const json* v = get(j, "near")) {
            c.z_near = static_cast<float>(number(*v, member(path, "near")));
            if (type == "perspective" && !(c.z_near > 0))
                fail(member(path, "near"), member(path, "near") + " must be a number > 0, got " +
                                               source(member(path, "near"), *v));
        }
        if (const json* v = get(j, "far"))
            c.z_far = static_cast<float>(number(*v, member(path, "far")));
        if (!(c.z_far > c.z_near))
            fail(get(j, "far") ? member(path, "far") : path,
                 member(path, "far") + " must be greater than near");
        Vec3f view = c.look_at - c.position;
        if (!(length(view) > 0))
            fail(get(j, "look_at") ? member(path, "look_at") : path,
                 member(path, "look_at") + " must differ from the camera position");
        if (!(length(cross(normalize(view), normalize(c.up))) > 1e-6f))
            fail(get(j, "up") ? member(path, "up") : path,
                 member(path, "up") + " must not be parallel to the view direction");
    }

    std::string text_;
    std::string file_;
    std::vector<std::string> methods_;
    LineMap lines_;
    fs::path base_dir_;
    json root_;
    std::unique_ptr<PositionIndex> index_;
    scene::Scene scene_;
    std::map<std::string, int> material_by_name_;
};

}  // namespace

scene::Scene parse_scene_json(const std::string& text, const std::string& path,
                              const std::vector<std::string>& methods) {
    SceneReader reader(text, path, methods);
    return reader.read();
}

std::vector<scene::Camera> read_camera_path_json(const std::string& path,
                                                 const scene::Camera& base) {
    SceneReader reader(read_file_text(path, "camera path"), path, {});
    return reader.read_cameras(base);
}

scene::Scene read_scene_json(const std::string& path, const std::vector<std::string>& methods) {
    SceneReader reader(read_file_text(path, "scene file"), path, methods);
    return reader.read();
}

}  // namespace candela::io
