#include "candela/io/lightmap_files.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/image.h"

namespace candela::io {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kFloat = 5126, kUint32 = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

void rename_into_place(const fs::path& tmp, const fs::path& out) {
    std::error_code ec;
    fs::rename(tmp, out, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw Error(out.string() + ": cannot write: " + ec.message());
    }
}

// The default FileWriter: NAME.partial + NAME's extension, renamed over NAME.
void write_by_rename(const fs::path& path, const std::function<void(const std::string&)>& write) {
    fs::path tmp = path;
    tmp += ".partial";
    tmp += path.extension();
    write(tmp.string());
    rename_into_place(tmp, path);
}

void write_bytes(const fs::path& path, const std::string& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) throw Error(path.string() + ": cannot write");
}

// Appends raw data to the binary blob, 4-byte aligned; returns its offset.
size_t append(std::string* blob, const void* data, size_t bytes) {
    while (blob->size() % 4) blob->push_back('\0');
    size_t at = blob->size();
    blob->append(static_cast<const char*>(data), bytes);
    return at;
}

}  // namespace

void write_lightmap_gltf(const std::string& gltf_path, const std::string& bin_name,
                         const std::string& image_name, const radiosity::Lightmap& map,
                         const FileWriter& writer) {
    std::string blob;
    json views = json::array(), accessors = json::array(), primitives = json::array();
    auto view = [&](size_t offset, size_t bytes, int target) {
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}, {"target", target}});
        return views.size() - 1;
    };
    for (const radiosity::Chart& c : map.charts) {
        const size_t n = c.positions.size();
        if (n == 0) continue;
        // Corners are unshared (3 per triangle), so the per-triangle normal is per corner.
        std::vector<Vec3f> normals(n);
        for (size_t i = 0; i < n; ++i) normals[i] = c.normals[i / 3];
        std::vector<uint32_t> indices(n);
        for (size_t i = 0; i < n; ++i) indices[i] = static_cast<uint32_t>(i);
        Vec3f lo(INFINITY), hi(-INFINITY);
        for (const Vec3f& p : c.positions) lo = min(lo, p), hi = max(hi, p);
        float ulo[2] = {INFINITY, INFINITY}, uhi[2] = {-INFINITY, -INFINITY};
        for (const Vec2f& uv : c.uvs)
            for (int k = 0; k < 2; ++k) ulo[k] = std::min(ulo[k], uv[k]), uhi[k] = std::max(uhi[k], uv[k]);
        size_t vp = view(append(&blob, c.positions.data(), n * 12), n * 12, kArrayBuffer);
        size_t vn = view(append(&blob, normals.data(), n * 12), n * 12, kArrayBuffer);
        size_t vt = view(append(&blob, c.uvs.data(), n * 8), n * 8, kArrayBuffer);
        size_t vi = view(append(&blob, indices.data(), n * 4), n * 4, kElementArrayBuffer);
        size_t a = accessors.size();
        accessors.push_back({{"bufferView", vp}, {"componentType", kFloat}, {"count", n}, {"type", "VEC3"},
                             {"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}});
        accessors.push_back({{"bufferView", vn}, {"componentType", kFloat}, {"count", n}, {"type", "VEC3"}});
        accessors.push_back({{"bufferView", vt}, {"componentType", kFloat}, {"count", n}, {"type", "VEC2"},
                             {"min", {ulo[0], ulo[1]}}, {"max", {uhi[0], uhi[1]}}});
        accessors.push_back({{"bufferView", vi}, {"componentType", kUint32}, {"count", n}, {"type", "SCALAR"}});
        primitives.push_back({{"attributes",
                               {{"POSITION", a}, {"NORMAL", a + 1}, {"TEXCOORD_0", a + 2}, {"TEXCOORD_1", a + 2}}},
                              {"indices", a + 3},
                              {"material", 0},
                              {"mode", 4}});
    }
    while (blob.size() % 4) blob.push_back('\0');
    json doc = {
        {"asset", {{"version", "2.0"}, {"generator", "candela bake --lightmap"}}},
        {"extensionsUsed", {"KHR_materials_unlit"}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0}}}}},
        {"nodes", {{{"mesh", 0}, {"name", "radiosity"}}}},
        {"meshes", {{{"name", "radiosity light map"}, {"primitives", primitives}}}},
        {"materials",
         {{{"name", "lightmap"},
           {"pbrMetallicRoughness",
            {{"baseColorTexture", {{"index", 0}, {"texCoord", 0}}},
             {"baseColorFactor", {1, 1, 1, 1}},
             {"metallicFactor", 0},
             {"roughnessFactor", 1}}},
           {"extensions", {{"KHR_materials_unlit", json::object()}}}}}},
        {"textures", {{{"source", 0}, {"sampler", 0}}}},
        {"images", {{{"uri", image_name}}}},
        // Bilinear, clamped: the dilated gutter is what the filter reads at chart edges.
        {"samplers", {{{"magFilter", 9729}, {"minFilter", 9729}, {"wrapS", 33071}, {"wrapT", 33071}}}},
        {"buffers", {{{"uri", bin_name}, {"byteLength", blob.size()}}}},
        {"bufferViews", views},
        {"accessors", accessors},
    };
    if (primitives.empty()) doc.erase("meshes"), doc["nodes"] = json::array({json{{"name", "empty"}}});
    fs::path gltf(gltf_path);
    fs::path bin = gltf.parent_path() / bin_name;
    const FileWriter& write = writer ? writer : FileWriter(write_by_rename);
    write(bin, [&](const std::string& tmp) { write_bytes(tmp, blob); });
    const std::string text = doc.dump(1) + "\n";
    write(gltf, [&](const std::string& tmp) { write_bytes(tmp, text); });
}

void write_lightmap(const std::string& dir, const radiosity::Lightmap& map,
                    const FileWriter& writer) {
    fs::path d(dir);
    if (!fs::is_directory(d)) throw Error(dir + ": the light-map folder does not exist");
    const FileWriter& write = writer ? writer : FileWriter(write_by_rename);
    for (const char* name : {"lightmap.exr", "lightmap.png"})
        write(d / name, [&](const std::string& tmp) { write_image(tmp, map.image); });
    write_lightmap_gltf((d / "scene.gltf").string(), "scene.bin", "lightmap.png", map, write);
}

}  // namespace candela::io
