#include "candela/io/obj.h"

#include <tiny_obj_loader.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "candela/core/error.h"
#include "candela/core/excerpt.h"
#include "candela/io/files.h"
#include "candela/io/image.h"
#include "candela/io/mtl_illum.h"
#include "candela/scene/mesh_ops.h"

namespace candela::io {

namespace fs = std::filesystem;

namespace {

// Never throws (an unreadable or over-long path is simply not a file).
bool is_file(const fs::path& p) { return file_problem(p.string()).empty(); }

constexpr float kMaxShininess = 128;  // GL's limit for GL_SHININESS

struct Token {
    std::string_view text;
    int column;  // 1-based
};

// Splits a line into whitespace-separated tokens, stopping at a comment.
std::vector<Token> tokenize(std::string_view line) {
    std::vector<Token> out;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        if (i >= line.size() || line[i] == '#') break;
        size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r' &&
               line[j] != '#')
            ++j;
        out.push_back({line.substr(i, j - i), static_cast<int>(i) + 1});
        i = j;
    }
    return out;
}

bool parse_real(std::string_view s, double* out) {
    std::string tmp(s);
    char* end = nullptr;
    double v = std::strtod(tmp.c_str(), &end);
    if (tmp.empty() || end != tmp.c_str() + tmp.size() || !std::isfinite(v)) return false;
    *out = v;
    return true;
}

bool parse_int(std::string_view s, long* out) {
    if (s.empty()) return false;
    const char* b = s.data();
    if (*b == '+') ++b;
    auto [p, ec] = std::from_chars(b, s.data() + s.size(), *out);
    return ec == std::errc() && p == s.data() + s.size();
}

std::vector<std::string> read_lines(const std::string& path, bool* ok) {
    std::ifstream in(path, std::ios::binary);
    std::vector<std::string> lines;
    *ok = static_cast<bool>(in);
    std::string line;
    while (std::getline(in, line)) lines.push_back(line);
    return lines;
}

void expect_numbers(const std::string& file, int line, const std::vector<Token>& t, size_t min_n,
                    size_t max_n) {
    size_t n = t.size() - 1;
    if (n < min_n) {
        throw Error(file, line, t[0].column,
                    "\"" + excerpt(t[0].text) + "\" needs " + std::to_string(min_n) + " number" +
                        (min_n == 1 ? "" : "s") + ", got " + std::to_string(n));
    }
    for (size_t i = 1; i < t.size() && i <= max_n; ++i) {
        double v;
        if (!parse_real(t[i].text, &v)) {
            throw Error(file, line, t[i].column,
                        "malformed number \"" + excerpt(t[i].text) + "\" in \"" +
                            excerpt(t[0].text) + "\"");
        }
    }
}

// What the pre-scan learns about an MTL file: where each material was defined, for textures.
struct MtlScan {
    std::map<std::string, std::string> dir_of_material;
    std::set<std::string> with_tf;     // materials that give Tf
    std::set<std::string> with_illum;  // materials that give illum (else 2, as if highlight on)
};

// Validates the numbers of an MTL file, giving the line of the first bad one.
void scan_mtl(const std::string& path, MtlScan* scan) {
    bool ok;
    std::vector<std::string> lines = read_lines(path, &ok);
    std::string dir = fs::path(path).parent_path().string();
    std::string current;
    for (size_t li = 0; li < lines.size(); ++li) {
        std::vector<Token> t = tokenize(lines[li]);
        if (t.empty()) continue;
        int line = static_cast<int>(li) + 1;
        std::string_view k = t[0].text;
        if (k == "newmtl") {
            if (t.size() < 2) throw Error(path, line, t[0].column, "\"newmtl\" needs a name");
            current = std::string(t[1].text);
            scan->dir_of_material[current] = dir;
        } else if (k == "Ka" || k == "Kd" || k == "Ks" || k == "Ke" || k == "Tf") {
            if (t.size() >= 2 && t[1].text == "spectral") continue;  // not supported, ignored
            if (t.size() >= 2 && t[1].text == "xyz") continue;
            expect_numbers(path, line, t, 1, 3);
            if (k == "Tf") scan->with_tf.insert(current);
        } else if (k == "Ns" || k == "Ni" || k == "d" || k == "Tr") {
            expect_numbers(path, line, t, 1, 1);
        } else if (k == "illum") {
            expect_numbers(path, line, t, 1, 1);
            scan->with_illum.insert(current);
            int v = -1;
            const std::string_view x = t[1].text;
            const auto r = std::from_chars(x.data(), x.data() + x.size(), v);
            if (r.ec != std::errc() || r.ptr != x.data() + x.size() || v < 0 || v > 10)
                throw Error(path, line, t[1].column,
                            "illum must be an integer in [0, 10] (an MTL illumination model), "
                            "got \"" + std::string(x) + "\"");
        }
    }
}

struct ObjScan {
    std::vector<std::string> mtl_paths;  // the libraries that exist
};

struct FaceRef {
    long index;
    int line, column;
    char kind;  // 'v', 't', 'n'
};

// Validates every number and index of an OBJ file with its line and column, because
// tinyobjloader maps malformed numbers to 0 and does not report out-of-range indices.
ObjScan scan_obj(const std::string& path, const std::vector<std::string>& lines) {
    ObjScan scan;
    std::string dir = fs::path(path).parent_path().string();
    long counts[3] = {0, 0, 0};    // v, vt, vn so far
    std::vector<FaceRef> forward;  // positive indices, checked against the totals at the end
    auto slot = [](char kind) { return kind == 'v' ? 0 : (kind == 't' ? 1 : 2); };
    auto kind_name = [](char kind) {
        return std::string(kind == 'v' ? "vertex"
                                       : (kind == 't' ? "texture coordinate" : "normal"));
    };
    for (size_t li = 0; li < lines.size(); ++li) {
        std::vector<Token> t = tokenize(lines[li]);
        if (t.empty()) continue;
        int line = static_cast<int>(li) + 1;
        std::string_view k = t[0].text;
        if (k == "v") {
            expect_numbers(path, line, t, 3, 7);
            ++counts[0];
        } else if (k == "vt") {
            expect_numbers(path, line, t, 1, 3);
            ++counts[1];
        } else if (k == "vn") {
            expect_numbers(path, line, t, 3, 3);
            ++counts[2];
        } else if (k == "f") {
            if (t.size() < 4) {
                throw Error(
                    path, line, t[0].column,
                    "a face needs at least 3 vertices, got " + std::to_string(t.size() - 1));
            }
            for (size_t i = 1; i < t.size(); ++i) {
                std::string_view s = t[i].text;
                int col = t[i].column;
                size_t part = 0, start = 0;
                for (size_t p = 0; p <= s.size(); ++p) {
                    if (p < s.size() && s[p] != '/') continue;
                    std::string_view piece = s.substr(start, p - start);
                    int pcol = col + static_cast<int>(start);
                    if (part > 2)
                        throw Error(path, line, col,
                                    "malformed face vertex \"" + excerpt(s) + "\"");
                    char kind = "vtn"[part];
                    if (piece.empty()) {
                        if (part == 0) {
                            throw Error(path, line, col,
                                        "malformed face vertex \"" + excerpt(s) + "\"");
                        }
                    } else {
                        long idx;
                        if (!parse_int(piece, &idx) || idx == 0) {
                            throw Error(path, line, pcol,
                                        "malformed " + kind_name(kind) + " index \"" +
                                            excerpt(piece) + "\"");
                        }
                        long have = counts[slot(kind)];
                        if (idx < 0) {
                            if (have + idx < 0) {
                                throw Error(path, line, pcol,
                                            kind_name(kind) + " index " + std::to_string(idx) +
                                                " is out of range (only " + std::to_string(have) +
                                                " defined before this line)");
                            }
                        } else {
                            forward.push_back({idx, line, pcol, kind});
                        }
                    }
                    ++part;
                    start = p + 1;
                }
            }
        } else if (k == "mtllib") {
            for (size_t i = 1; i < t.size(); ++i) {
                fs::path mp = fs::path(dir) / std::string(t[i].text);
                if (is_file(mp)) {
                    scan.mtl_paths.push_back(mp.string());
                } else {
                    warn(Error::format(path, line, t[i].column,
                                       "material library \"" + excerpt(t[i].text) + "\" " +
                                           file_problem(mp.string()) +
                                           "; its materials fall back to the default"));
                }
            }
        }
    }
    for (const FaceRef& f : forward) {
        long have = counts[slot(f.kind)];
        if (f.index > have) {
            throw Error(path, f.line, f.column,
                        kind_name(f.kind) + " index " + std::to_string(f.index) +
                            " is out of range (the file has " + std::to_string(have) + ")");
        }
    }
    return scan;
}

Vec3f vec3(const tinyobj::real_t* v) {
    return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

struct CornerKey {
    int v, t, n;
    bool operator==(const CornerKey& o) const { return v == o.v && t == o.t && n == o.n; }
};
struct CornerKeyHash {
    size_t operator()(const CornerKey& k) const {
        return (size_t(uint32_t(k.v)) * 73856093u) ^ (size_t(uint32_t(k.t)) * 19349663u) ^
               (size_t(uint32_t(k.n)) * 83492791u);
    }
};

}  // namespace

ObjModel read_obj(const std::string& path) {
    if (std::string p = file_problem(path); !p.empty()) throw Error(path, 0, 0, "OBJ file " + p);
    bool ok;
    std::vector<std::string> lines = read_lines(path, &ok);
    if (!ok) throw Error(path, 0, 0, "cannot open OBJ file");
    ObjScan scan = scan_obj(path, lines);
    MtlScan mtl;
    for (const std::string& m : scan.mtl_paths) scan_mtl(m, &mtl);

    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    config.mtl_search_path = fs::path(path).parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config)) {
        std::string msg = reader.Error();
        while (!msg.empty() && (msg.back() == '\n' || msg.back() == '\r')) msg.pop_back();
        throw Error(path, 0, 0, msg.empty() ? "cannot read OBJ file" : msg);
    }
    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const std::vector<tinyobj::material_t>& mats = reader.GetMaterials();

    ObjModel model;
    model.path = path;
    int clamped = 0;
    for (const tinyobj::material_t& m : mats) {
        scene::Material out;
        out.name = m.name;
        out.ka = vec3(m.ambient);
        out.kd = vec3(m.diffuse);
        out.ks = vec3(m.specular);
        out.ke = vec3(m.emission);
        float ns = static_cast<float>(m.shininess);
        if (ns > kMaxShininess) ++clamped;
        out.shininess = std::clamp(ns, 0.0f, kMaxShininess);
        out.ior = static_cast<float>(m.ior);
        out.alpha = std::clamp(static_cast<float>(m.dissolve), 0.0f, 1.0f);
        // Without an illum line: 2, the model that uses every coefficient the MTL gives.
        apply_mtl_illum(mtl.with_illum.count(m.name) ? m.illum : 2, vec3(m.transmittance),
                        mtl.with_tf.count(m.name) > 0, &out);
        if (!m.diffuse_texname.empty()) {
            auto it = mtl.dir_of_material.find(m.name);
            fs::path dir = it != mtl.dir_of_material.end() ? fs::path(it->second)
                                                           : fs::path(path).parent_path();
            fs::path tex = (dir / m.diffuse_texname).lexically_normal();
            if (is_file(tex)) {
                out.diffuse_texture = static_cast<int>(model.texture_paths.size());
                model.texture_paths.push_back(tex.string());
            } else {
                warn(path + ": texture \"" + excerpt(m.diffuse_texname) + "\" of material \"" +
                     excerpt(m.name) + "\" " + file_problem(tex.string()) + "; ignored");
            }
        }
        model.materials.push_back(out);
    }
    if (clamped > 0) {
        warn(path + ": " + std::to_string(clamped) + " material" + (clamped == 1 ? "" : "s") +
             " with Ns above 128 clamped to 128 (OpenGL's maximum shininess)");
    }

    const int nmat = static_cast<int>(model.materials.size());
    const size_t nv = attrib.vertices.size() / 3;
    const size_t nt = attrib.texcoords.size() / 2;
    const size_t nn = attrib.normals.size() / 3;
    // Buckets by material; nmat is the "default" material.
    std::vector<std::unordered_map<CornerKey, uint32_t, CornerKeyHash>> remap(nmat + 1);
    std::vector<std::vector<CornerKey>> corners(nmat + 1);
    for (const tinyobj::shape_t& sh : reader.GetShapes()) {
        size_t offset = 0;
        for (size_t f = 0; f < sh.mesh.num_face_vertices.size(); ++f) {
            size_t fv = sh.mesh.num_face_vertices[f];
            int mat = f < sh.mesh.material_ids.size() ? sh.mesh.material_ids[f] : -1;
            if (mat < 0 || mat >= nmat) mat = nmat;
            if (fv != 3) {
                offset += fv;
                continue;  // lines/points or an untriangulated polygon: nothing to draw
            }
            for (size_t k = 0; k < 3; ++k) {
                const tinyobj::index_t& ix = sh.mesh.indices[offset + k];
                // The pre-scan proved these in range; check again rather than trust the parser.
                if (ix.vertex_index < 0 || size_t(ix.vertex_index) >= nv ||
                    (ix.texcoord_index >= 0 && size_t(ix.texcoord_index) >= nt) ||
                    (ix.normal_index >= 0 && size_t(ix.normal_index) >= nn)) {
                    throw Error(path, 0, 0,
                                "face index out of range in object \"" + sh.name + "\"");
                }
                corners[mat].push_back({ix.vertex_index, ix.texcoord_index, ix.normal_index});
            }
            offset += 3;
        }
    }
    std::string stem = fs::path(path).stem().string();
    for (int m = 0; m <= nmat; ++m) {
        if (corners[m].empty()) continue;
        bool want_n = false, want_t = false;
        for (const CornerKey& c : corners[m]) {
            want_n |= c.n >= 0;
            want_t |= c.t >= 0;
        }
        scene::Mesh mesh;
        mesh.name = stem + "/" + (m < nmat ? model.materials[m].name : std::string("default"));
        for (const CornerKey& c : corners[m]) {
            auto [it, inserted] = remap[m].emplace(c, static_cast<uint32_t>(mesh.positions.size()));
            if (inserted) {
                mesh.positions.push_back(vec3(&attrib.vertices[3 * c.v]));
                // A corner without a normal gets a zero one, which repair_mesh replaces (and
                // counts).
                if (want_n)
                    mesh.normals.push_back(c.n >= 0 ? vec3(&attrib.normals[3 * c.n]) : Vec3f{});
                if (want_t) {
                    mesh.uvs.push_back(
                        c.t >= 0 ? Vec2f{static_cast<float>(attrib.texcoords[2 * c.t]),
                                         static_cast<float>(attrib.texcoords[2 * c.t + 1])}
                                 : Vec2f{});
                }
            }
            mesh.indices.push_back(it->second);
        }
        scene::RepairReport r = scene::repair_mesh(mesh);
        if (r.degenerate_triangles > 0 || r.bad_normals > 0) {
            warn(path + ": mesh \"" + mesh.name + "\": removed " +
                 std::to_string(r.degenerate_triangles) + " degenerate triangle(s), replaced " +
                 std::to_string(r.bad_normals) + " bad normal(s)");
        }
        if (mesh.indices.empty()) continue;  // every triangle degenerate
        if (m == nmat) {
            scene::Material def;
            def.name = "default";
            model.materials.push_back(def);
        }
        model.meshes.push_back(std::move(mesh));
        model.mesh_material.push_back(m);
    }
    if (model.meshes.empty())
        throw Error(path, 0, 0,
                    "no faces: expected \"f\" lines of three or more vertices (\"v\" lines) that "
                    "are not all degenerate; is this an OBJ file?");
    return model;
}

int add_texture(scene::Scene& scene, const std::string& path) {
    std::string norm = fs::path(path).lexically_normal().string();
    for (size_t i = 0; i < scene.textures.size(); ++i)
        if (scene.textures[i].path == norm) return static_cast<int>(i);
    if (std::string p = file_problem(norm); !p.empty())
        throw Error(norm, 0, 0, "texture file " + p);
    scene::Texture t = read_texture(norm);
    t.path = norm;
    scene.textures.push_back(std::move(t));
    return static_cast<int>(scene.textures.size()) - 1;
}

std::vector<int> add_obj(scene::Scene& scene, const ObjModel& model, const Mat4& world_from_object,
                         int material_override) {
    std::vector<int> material_index(model.materials.size(), material_override);
    if (material_override < 0) {
        for (size_t i = 0; i < model.materials.size(); ++i) {
            scene::Material m = model.materials[i];
            if (m.diffuse_texture >= 0) {
                const std::string& tp = model.texture_paths[m.diffuse_texture];
                try {
                    m.diffuse_texture = add_texture(scene, tp);
                } catch (const std::exception& e) {
                    warn(model.path + ": material \"" + m.name + "\": " + e.what() + "; ignored");
                    m.diffuse_texture = -1;
                }
            }
            material_index[i] = static_cast<int>(scene.materials.size());
            scene.materials.push_back(std::move(m));
        }
    }
    std::vector<int> shapes;
    for (size_t i = 0; i < model.meshes.size(); ++i) {
        scene::Shape s;
        s.type = scene::ShapeType::kMesh;
        s.world_from_object = world_from_object;
        s.mesh = static_cast<int>(scene.meshes.size());
        s.material = material_index[model.mesh_material[i]];
        scene.meshes.push_back(model.meshes[i]);
        shapes.push_back(static_cast<int>(scene.shapes.size()));
        scene.shapes.push_back(s);
    }
    return shapes;
}

scene::Scene load_obj(const std::string& path) {
    scene::Scene scene;
    scene.source_path = path;
    add_obj(scene, read_obj(path));
    return scene;
}

}  // namespace candela::io
