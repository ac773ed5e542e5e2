#include "candela/io/ply.h"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include "candela/core/error.h"
#include "candela/scene/mesh_ops.h"

namespace candela::io {

namespace {

enum class Type : uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

int size_of(Type t) {
    switch (t) {
        case Type::kInt8:
        case Type::kUint8:
            return 1;
        case Type::kInt16:
        case Type::kUint16:
            return 2;
        case Type::kInt32:
        case Type::kUint32:
        case Type::kFloat32:
            return 4;
        case Type::kFloat64:
            return 8;
    }
    return 1;
}

bool is_integer(Type t) { return t != Type::kFloat32 && t != Type::kFloat64; }

bool parse_type(std::string_view s, Type* t) {
    static const std::pair<std::string_view, Type> kNames[] = {
        {"char", Type::kInt8},      {"int8", Type::kInt8},       {"uchar", Type::kUint8},
        {"uint8", Type::kUint8},    {"short", Type::kInt16},     {"int16", Type::kInt16},
        {"ushort", Type::kUint16},  {"uint16", Type::kUint16},   {"int", Type::kInt32},
        {"int32", Type::kInt32},    {"uint", Type::kUint32},     {"uint32", Type::kUint32},
        {"float", Type::kFloat32},  {"float32", Type::kFloat32}, {"double", Type::kFloat64},
        {"float64", Type::kFloat64}};
    for (const auto& [n, ty] : kNames)
        if (n == s) {
            *t = ty;
            return true;
        }
    return false;
}

// What a vertex property is for; kSkip for everything Candela does not read.
enum Role : int { kSkip = -1, kX, kY, kZ, kNx, kNy, kNz, kU, kV, kIndices };

struct Property {
    std::string name;
    bool list = false;
    Type count_type = Type::kUint8;
    Type type = Type::kFloat32;
    int role = kSkip;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> props;
    int line = 0;
};

enum class Format { kAscii, kLittle, kBig };

std::vector<std::string_view> split(std::string_view line) {
    std::vector<std::string_view> w;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
        if (j > i) w.push_back(line.substr(i, j - i));
        i = j;
    }
    return w;
}

bool host_little() {
    const uint16_t one = 1;
    uint8_t b;
    std::memcpy(&b, &one, 1);
    return b == 1;
}

class Reader {
public:
    Reader(std::string_view bytes, const std::string& path) : bytes_(bytes), path_(path) {}

    scene::Mesh read() {
        read_header();
        for (const Element& e : elements_) {
            if (format_ == Format::kAscii)
                read_ascii(e);
            else
                read_binary(e);
        }
        if (format_ != Format::kAscii && pos_ != bytes_.size())
            warn(path_ + ": " + std::to_string(bytes_.size() - pos_) +
                 " byte(s) after the last element ignored");
        if (skipped_faces_ > 0)
            warn(path_ + ": skipped " + std::to_string(skipped_faces_) +
                 " face(s) with fewer than 3 vertices");
        return std::move(mesh_);
    }

private:
    [[noreturn]] void fail_line(int line, const std::string& msg) const {
        throw Error(path_, line, 0, msg);
    }
    [[noreturn]] void fail_byte(size_t offset, const std::string& msg) const {
        throw Error(path_, 0, 0, "byte offset " + std::to_string(offset) + ": " + msg);
    }

    void read_header() {
        size_t p = 0;
        int line = 0;
        bool have_format = false;
        auto next_line = [&](std::string_view* out) {
            if (p >= bytes_.size()) return false;
            size_t e = bytes_.find('\n', p);
            if (e == std::string_view::npos) e = bytes_.size();
            std::string_view l = bytes_.substr(p, e - p);
            if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
            p = e < bytes_.size() ? e + 1 : e;
            ++line;
            *out = l;
            return true;
        };
        std::string_view l;
        if (!next_line(&l) || l != "ply")
            fail_line(1, "not a PLY file: the first line must be \"ply\"");
        for (;;) {
            if (!next_line(&l)) fail_line(line, "the header has no \"end_header\" line");
            const std::vector<std::string_view> w = split(l);
            if (w.empty()) continue;
            if (w[0] == "end_header") break;
            if (w[0] == "comment" || w[0] == "obj_info") continue;
            if (w[0] == "format") {
                if (w.size() != 3 || w[2] != "1.0")
                    fail_line(line,
                              "expected \"format <ascii|binary_little_endian|"
                              "binary_big_endian> 1.0\"");
                if (w[1] == "ascii")
                    format_ = Format::kAscii;
                else if (w[1] == "binary_little_endian")
                    format_ = Format::kLittle;
                else if (w[1] == "binary_big_endian")
                    format_ = Format::kBig;
                else
                    fail_line(line, "unknown PLY format \"" + std::string(w[1]) + "\"");
                have_format = true;
            } else if (w[0] == "element") {
                if (w.size() != 3) fail_line(line, "expected \"element <name> <count>\"");
                Element e;
                e.name = std::string(w[1]);
                e.line = line;
                auto [ptr, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
                if (ec != std::errc() || ptr != w[2].data() + w[2].size())
                    fail_line(line, "element count \"" + std::string(w[2]) +
                                        "\" is not a non-negative integer");
                for (const Element& o : elements_)
                    if (o.name == e.name) fail_line(line, "element \"" + e.name + "\" given twice");
                elements_.push_back(std::move(e));
            } else if (w[0] == "property") {
                if (elements_.empty()) fail_line(line, "a property before any element");
                Property pr;
                if (w.size() == 5 && w[1] == "list") {
                    pr.list = true;
                    if (!parse_type(w[2], &pr.count_type) || !is_integer(pr.count_type))
                        fail_line(line, "list count type \"" + std::string(w[2]) +
                                            "\" must be an integer type");
                    if (!parse_type(w[3], &pr.type))
                        fail_line(line, "unknown property type \"" + std::string(w[3]) + "\"");
                    pr.name = std::string(w[4]);
                } else if (w.size() == 3) {
                    if (!parse_type(w[1], &pr.type))
                        fail_line(line, "unknown property type \"" + std::string(w[1]) + "\"");
                    pr.name = std::string(w[2]);
                } else {
                    fail_line(line,
                              "expected \"property <type> <name>\" or \"property list "
                              "<count type> <type> <name>\"");
                }
                elements_.back().props.push_back(std::move(pr));
            } else {
                fail_line(line, "unknown header keyword \"" + std::string(w[0]) + "\"");
            }
        }
        if (!have_format) fail_line(line, "the header has no \"format\" line");
        pos_ = p;
        line_ = line + 1;
        assign_roles();
    }

    void assign_roles() {
        for (Element& e : elements_) {
            if (e.name == "vertex") {
                vertex_count_ = e.count;
                have_vertices_ = true;
                const std::pair<std::string_view, std::string_view> kUv[] = {
                    {"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
                int uv_pair = -1;
                for (int k = 0; k < 4 && uv_pair < 0; ++k) {
                    bool hu = false, hv = false;
                    for (const Property& p : e.props) {
                        hu |= p.name == kUv[k].first;
                        hv |= p.name == kUv[k].second;
                    }
                    if (hu && hv) uv_pair = k;
                }
                bool seen[kIndices] = {};
                for (Property& p : e.props) {
                    int r = kSkip;
                    if (p.name == "x") r = kX;
                    if (p.name == "y") r = kY;
                    if (p.name == "z") r = kZ;
                    if (p.name == "nx") r = kNx;
                    if (p.name == "ny") r = kNy;
                    if (p.name == "nz") r = kNz;
                    if (uv_pair >= 0 && p.name == kUv[uv_pair].first) r = kU;
                    if (uv_pair >= 0 && p.name == kUv[uv_pair].second) r = kV;
                    if (r != kSkip) {
                        if (p.list)
                            fail_line(e.line,
                                      "vertex property \"" + p.name + "\" must not be a list");
                        if (seen[r])
                            fail_line(e.line, "vertex property \"" + p.name + "\" given twice");
                        seen[r] = true;
                    }
                    p.role = r;
                }
                if (!seen[kX] || !seen[kY] || !seen[kZ])
                    fail_line(e.line, "element \"vertex\" needs properties x, y and z");
                const int normals = int(seen[kNx]) + int(seen[kNy]) + int(seen[kNz]);
                if (normals != 0 && normals != 3)
                    fail_line(e.line, "element \"vertex\" needs all of nx, ny, nz or none");
                has_normals_ = normals == 3;
                has_uvs_ = uv_pair >= 0;
            } else if (e.name == "face") {
                bool found = false;
                for (Property& p : e.props) {
                    if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
                    if (!p.list || !is_integer(p.type))
                        fail_line(e.line,
                                  "face property \"" + p.name + "\" must be a list of integers");
                    if (found) fail_line(e.line, "face has two vertex index lists");
                    p.role = kIndices;
                    found = true;
                }
                if (!found && e.count > 0)
                    fail_line(e.line, "element \"face\" needs a list property \"vertex_indices\"");
            }
        }
        if (!have_vertices_) fail_line(line_ - 1, "the header declares no element \"vertex\"");
    }

    // Bounds an element count by what the bytes left can hold, before anything is allocated.
    void check_count(const Element& e) const {
        const size_t left = bytes_.size() - pos_;
        uint64_t min_bytes = 0;
        for (const Property& p : e.props)
            min_bytes +=
                format_ == Format::kAscii ? 1 : uint64_t(size_of(p.list ? p.count_type : p.type));
        if (e.props.empty()) {
            // Nothing to read per item, so no byte count bounds the loop over them: a fuzzed
            // header's "element verte 10^19" took minutes. An element without properties carries
            // no data; one with items is refused rather than looped over.
            if (e.count > 0)
                fail_line(e.line, "element \"" + e.name + "\" declares " +
                                      std::to_string(e.count) + " items but no properties");
            return;
        }
        if (e.count > left / min_bytes)
            fail_line(e.line, "element \"" + e.name + "\" declares " + std::to_string(e.count) +
                                  " items, more than the " + std::to_string(left) +
                                  " bytes after the header can hold");
    }

    void begin_element(const Element& e) {
        check_count(e);
        if (e.name == "vertex") {
            if (e.count > std::numeric_limits<uint32_t>::max())
                fail_line(e.line, "more vertices than 32-bit indices can address");
            mesh_.positions.resize(size_t(e.count));
            if (has_normals_) mesh_.normals.resize(size_t(e.count));
            if (has_uvs_) mesh_.uvs.resize(size_t(e.count));
        }
    }

    void store_vertex(size_t i, int role, double v) {
        switch (role) {
            case kX:
                mesh_.positions[i].x = float(v);
                break;
            case kY:
                mesh_.positions[i].y = float(v);
                break;
            case kZ:
                mesh_.positions[i].z = float(v);
                break;
            case kNx:
                mesh_.normals[i].x = float(v);
                break;
            case kNy:
                mesh_.normals[i].y = float(v);
                break;
            case kNz:
                mesh_.normals[i].z = float(v);
                break;
            case kU:
                mesh_.uvs[i].x = float(v);
                break;
            case kV:
                mesh_.uvs[i].y = float(v);
                break;
            default:
                break;
        }
    }

    // A fan over the polygon's corners, first[0..n).
    void add_face(const uint32_t* corners, size_t n) {
        if (n < 3) {
            ++skipped_faces_;
            return;
        }
        for (size_t k = 1; k + 1 < n; ++k) {
            mesh_.indices.push_back(corners[0]);
            mesh_.indices.push_back(corners[k]);
            mesh_.indices.push_back(corners[k + 1]);
        }
    }

    // ---- binary ----
    template <typename T>
    T load(size_t at) const {
        T v;
        std::memcpy(&v, bytes_.data() + at, sizeof(T));
        if (swap_) {
            unsigned char b[sizeof(T)];
            std::memcpy(b, &v, sizeof(T));
            for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
            std::memcpy(&v, b, sizeof(T));
        }
        return v;
    }

    double scalar(Type t, size_t at) const {
        switch (t) {
            case Type::kInt8:
                return load<int8_t>(at);
            case Type::kUint8:
                return load<uint8_t>(at);
            case Type::kInt16:
                return load<int16_t>(at);
            case Type::kUint16:
                return load<uint16_t>(at);
            case Type::kInt32:
                return load<int32_t>(at);
            case Type::kUint32:
                return load<uint32_t>(at);
            case Type::kFloat32:
                return load<float>(at);
            case Type::kFloat64:
                return load<double>(at);
        }
        return 0;
    }

    int64_t integer(Type t, size_t at) const {
        switch (t) {
            case Type::kInt8:
                return load<int8_t>(at);
            case Type::kUint8:
                return load<uint8_t>(at);
            case Type::kInt16:
                return load<int16_t>(at);
            case Type::kUint16:
                return load<uint16_t>(at);
            case Type::kInt32:
                return load<int32_t>(at);
            case Type::kUint32:
                return load<uint32_t>(at);
            default:
                return 0;
        }
    }

    void need(size_t n, const Element& e, uint64_t item) const {
        if (bytes_.size() - pos_ < n)
            fail_byte(pos_, "truncated: " + e.name + " " + std::to_string(item) + " of " +
                                std::to_string(e.count) + " needs " + std::to_string(n) +
                                " more byte(s), the file has " +
                                std::to_string(bytes_.size() - pos_));
    }

    // The common layout, a face element of one list "uchar int|uint vertex_indices" of
    // triangles, read without the general per-property dispatch: the same checks, faster.
    bool read_triangles_fast(const Element& e) {
        if (e.name != "face" || e.props.size() != 1 || e.props[0].role != kIndices ||
            e.props[0].count_type != Type::kUint8 ||
            (e.props[0].type != Type::kInt32 && e.props[0].type != Type::kUint32))
            return false;
        const bool is_signed = e.props[0].type == Type::kInt32;
        mesh_.indices.reserve(mesh_.indices.size() + size_t(e.count) * 3);
        for (uint64_t i = 0; i < e.count; ++i) {
            need(1, e, i);
            const uint8_t n = uint8_t(bytes_[pos_]);
            if (n != 3) return fail_back(e, i);
            need(13, e, i);
            uint32_t c[3];
            for (int k = 0; k < 3; ++k) {
                const size_t at = pos_ + 1 + 4 * size_t(k);
                const int64_t idx =
                    is_signed ? int64_t(load<int32_t>(at)) : int64_t(load<uint32_t>(at));
                if (idx < 0 || uint64_t(idx) >= vertex_count_)
                    fail_byte(at, "face " + std::to_string(i) + ": vertex index " +
                                      std::to_string(idx) + " is out of range (" +
                                      std::to_string(vertex_count_) + " vertices)");
                c[k] = uint32_t(idx);
            }
            mesh_.indices.insert(mesh_.indices.end(), c, c + 3);
            pos_ += 13;
        }
        return true;
    }
    // A polygon that is not a triangle: finish the element on the general path from face i.
    bool fail_back(const Element& e, uint64_t i) {
        read_binary_items(e, i);
        return true;
    }

    void read_binary(const Element& e) {
        swap_ = (format_ == Format::kLittle) != host_little();
        begin_element(e);
        if (read_triangles_fast(e)) return;
        read_binary_items(e, 0);
    }

    void read_binary_items(const Element& e, uint64_t first) {
        const bool vertex = e.name == "vertex";
        std::vector<uint32_t> corners;
        for (uint64_t i = first; i < e.count; ++i) {
            for (const Property& p : e.props) {
                if (!p.list) {
                    const size_t sz = size_t(size_of(p.type));
                    need(sz, e, i);
                    if (vertex && p.role != kSkip)
                        store_vertex(size_t(i), p.role, scalar(p.type, pos_));
                    pos_ += sz;
                    continue;
                }
                const size_t csz = size_t(size_of(p.count_type));
                need(csz, e, i);
                const int64_t n = integer(p.count_type, pos_);
                if (n < 0) fail_byte(pos_, "negative list count " + std::to_string(n));
                const size_t list_at = pos_;
                pos_ += csz;
                const size_t isz = size_t(size_of(p.type));
                if (uint64_t(n) > (bytes_.size() - pos_) / isz)
                    fail_byte(list_at, "truncated: a list of " + std::to_string(n) + " items of " +
                                           std::to_string(isz) +
                                           " byte(s) runs past the end of the file");
                if (p.role == kIndices) {
                    corners.resize(size_t(n));
                    for (int64_t k = 0; k < n; ++k) {
                        const int64_t idx = integer(p.type, pos_);
                        if (idx < 0 || uint64_t(idx) >= vertex_count_)
                            fail_byte(pos_, "face " + std::to_string(i) + ": vertex index " +
                                                std::to_string(idx) + " is out of range (" +
                                                std::to_string(vertex_count_) + " vertices)");
                        corners[size_t(k)] = uint32_t(idx);
                        pos_ += isz;
                    }
                    add_face(corners.data(), corners.size());
                } else {
                    pos_ += size_t(n) * isz;
                }
            }
        }
    }

    // ---- ASCII ----
    std::string_view token() {
        for (;;) {
            while (pos_ < bytes_.size() && (bytes_[pos_] == ' ' || bytes_[pos_] == '\t' ||
                                            bytes_[pos_] == '\r' || bytes_[pos_] == '\n')) {
                if (bytes_[pos_] == '\n') ++line_;
                ++pos_;
            }
            if (pos_ >= bytes_.size()) return {};
            const size_t b = pos_;
            while (pos_ < bytes_.size() && !(bytes_[pos_] == ' ' || bytes_[pos_] == '\t' ||
                                             bytes_[pos_] == '\r' || bytes_[pos_] == '\n'))
                ++pos_;
            return bytes_.substr(b, pos_ - b);
        }
    }

    std::string_view need_token(const Element& e, uint64_t item) {
        std::string_view t = token();
        if (t.empty())
            fail_line(line_, "unexpected end of file in " + e.name + " " + std::to_string(item) +
                                 " of " + std::to_string(e.count));
        return t;
    }

    int64_t ascii_integer(std::string_view t) {
        if (!t.empty() && t[0] == '+') t.remove_prefix(1);
        int64_t v = 0;
        auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || ptr != t.data() + t.size())
            fail_line(line_, "expected an integer, got \"" + std::string(t) + "\"");
        return v;
    }

    double ascii_number(std::string_view t) {
        if (!t.empty() && t[0] == '+') t.remove_prefix(1);
        double v = 0;
        auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec == std::errc::result_out_of_range) return 0;  // denormals; repaired later if wild
        if (ec != std::errc() || ptr != t.data() + t.size())
            fail_line(line_, "expected a number, got \"" + std::string(t) + "\"");
        return v;
    }

    void read_ascii(const Element& e) {
        begin_element(e);
        const bool vertex = e.name == "vertex";
        std::vector<uint32_t> corners;
        for (uint64_t i = 0; i < e.count; ++i) {
            for (const Property& p : e.props) {
                if (!p.list) {
                    std::string_view t = need_token(e, i);
                    if (is_integer(p.type)) {
                        const int64_t v = ascii_integer(t);
                        if (vertex && p.role != kSkip) store_vertex(size_t(i), p.role, double(v));
                    } else {
                        const double v = ascii_number(t);
                        if (vertex && p.role != kSkip) store_vertex(size_t(i), p.role, v);
                    }
                    continue;
                }
                const int64_t n = ascii_integer(need_token(e, i));
                if (n < 0) fail_line(line_, "negative list count " + std::to_string(n));
                if (uint64_t(n) > bytes_.size() - pos_)
                    fail_line(line_, "a list of " + std::to_string(n) +
                                         " items is longer than the rest of the file");
                corners.clear();
                for (int64_t k = 0; k < n; ++k) {
                    std::string_view t = need_token(e, i);
                    if (p.role == kIndices) {
                        const int64_t idx = ascii_integer(t);
                        if (idx < 0 || uint64_t(idx) >= vertex_count_)
                            fail_line(line_, "face " + std::to_string(i) + ": vertex index " +
                                                 std::to_string(idx) + " is out of range (" +
                                                 std::to_string(vertex_count_) + " vertices)");
                        corners.push_back(uint32_t(idx));
                    } else if (is_integer(p.type)) {
                        ascii_integer(t);
                    } else {
                        ascii_number(t);
                    }
                }
                if (p.role == kIndices) add_face(corners.data(), corners.size());
            }
        }
    }

    std::string_view bytes_;
    const std::string& path_;
    Format format_ = Format::kAscii;
    std::vector<Element> elements_;
    size_t pos_ = 0;
    int line_ = 1;
    bool swap_ = false;
    bool have_vertices_ = false, has_normals_ = false, has_uvs_ = false;
    uint64_t vertex_count_ = 0;
    size_t skipped_faces_ = 0;
    scene::Mesh mesh_;
};

}  // namespace

scene::Mesh parse_ply(std::string_view bytes, const std::string& path) {
    scene::Mesh mesh = Reader(bytes, path).read();
    mesh.name = path;
    return mesh;
}

scene::Mesh read_ply(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, 0, 0, "cannot open the PLY file");
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(0, std::ios::beg);
    if (size < 0) throw Error(path, 0, 0, "cannot read the PLY file");
    std::string bytes(size_t(size), '\0');
    in.read(bytes.data(), size);
    if (in.gcount() != size) throw Error(path, 0, 0, "cannot read the PLY file");
    return parse_ply(bytes, path);
}

int add_ply_mesh(scene::Scene& scene, scene::Mesh mesh, const Mat4& world_from_object,
                 int material) {
    const scene::RepairReport r = scene::repair_mesh(mesh);
    if (r.degenerate_triangles > 0 || r.bad_normals > 0)
        warn(mesh.name + ": removed " + std::to_string(r.degenerate_triangles) +
             " degenerate triangle(s), replaced " + std::to_string(r.bad_normals) +
             " bad normal(s)");
    scene::Shape s;
    s.type = scene::ShapeType::kMesh;
    s.world_from_object = world_from_object;
    s.material = material;
    s.mesh = int(scene.meshes.size());
    scene.meshes.push_back(std::move(mesh));
    scene.shapes.push_back(s);
    return int(scene.shapes.size()) - 1;
}

scene::Scene load_ply(const std::string& path) {
    scene::Scene scene;
    scene.source_path = path;
    scene::Material m;
    m.name = "default";
    scene.materials.push_back(m);
    add_ply_mesh(scene, read_ply(path), Mat4::identity(), 0);
    return scene;
}

}  // namespace candela::io
