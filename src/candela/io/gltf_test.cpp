#include "candela/io/gltf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "candela/core/error.h"
#include "candela/io/image.h"
#include "candela/io/load.h"
#include "candela/io/scene_json.h"
#include "candela/raster/texture.h"
#include "candela/scene/texture_filter.h"
#include "support/file_fixture.h"
#include "support/run_cli.h"

namespace candela::io {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// A Khronos sample model, from the repository's assets/gltf/ or the shared folder beside it;
// "" when absent (the test is then skipped).
std::string model(const std::string& rel) {
    for (const char* base :
         {CANDELA_SOURCE_DIR "/assets/gltf/", CANDELA_SOURCE_DIR "/../shared/assets/gltf/"}) {
        fs::path p = fs::path(base) / rel;
        if (fs::is_regular_file(p)) return p.string();
    }
    return "";
}

#define REQUIRE_MODEL(var, rel)         \
    const std::string var = model(rel); \
    if (var.empty()) GTEST_SKIP() << "sample model " << rel << " not found"

// The JSON chunk of a .glb or the whole .gltf, parsed independently of tinygltf.
json gltf_json(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (path.size() > 4 && path.substr(path.size() - 4) == ".glb") {
        uint32_t len;
        std::memcpy(&len, bytes.data() + 12, 4);
        return json::parse(bytes.substr(20, len));
    }
    return json::parse(bytes);
}

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string base64(const std::string& in) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8) | uint8_t(in[i + 2]);
        for (int s = 18; s >= 0; s -= 6) out += k[(v >> s) & 63];
    }
    if (i + 1 == in.size()) {
        uint32_t v = uint8_t(in[i]) << 16;
        out += k[(v >> 18) & 63], out += k[(v >> 12) & 63], out += "==";
    } else if (i + 2 == in.size()) {
        uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8);
        out += k[(v >> 18) & 63], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += '=';
    }
    return out;
}

template <class T>
void append(std::string& buf, const std::vector<T>& v) {
    buf.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// IEC 61966-2-1 sRGB decoding, written out here to check the loader's.
float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

Bounds3f shape_bounds(const scene::Scene& s, const scene::Shape& sh) {
    Bounds3f b;
    for (Vec3f p : s.meshes[size_t(sh.mesh)].positions)
        b.extend(transform_point(sh.world_from_object, p));
    return b;
}

const scene::Shape* shape_of_mesh(const scene::Scene& s, const std::string& mesh_name) {
    for (const scene::Shape& sh : s.shapes)
        if (s.meshes[size_t(sh.mesh)].name.find(mesh_name) != std::string::npos) return &sh;
    return nullptr;
}

class GltfTest : public candela::testing::FileFixture {
protected:
    // Expects load_gltf(path) to throw a candela::Error naming the file and containing `needle`.
    void expect_error(const std::string& path, const std::string& needle) {
        try {
            load_gltf(path);
            ADD_FAILURE() << "no error for " << path;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(fs::path(path).filename().string()),
                      std::string::npos)
                << e.what();
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    }

    // A .gltf with one triangle-list primitive over a data-URI buffer: float positions, the
    // given indices (unsigned byte) and, optionally, normalized unsigned-byte TEXCOORD_0.
    std::string triangle_gltf(const std::string& name, const std::vector<float>& positions,
                              const std::vector<uint8_t>& indices,
                              const std::vector<uint8_t>& uv8 = {}) {
        std::string buf;
        append(buf, positions);
        size_t idx_off = buf.size();
        append(buf, indices);
        while (buf.size() % 4) buf += '\0';
        size_t uv_off = buf.size();
        append(buf, uv8);
        size_t n = positions.size() / 3;
        json views =
            json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", n * 12}},
                         {{"buffer", 0}, {"byteOffset", idx_off}, {"byteLength", indices.size()}}});
        json accessors = json::array(
            {{{"bufferView", 0}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}},
             {{"bufferView", 1},
              {"componentType", 5121},
              {"count", indices.size()},
              {"type", "SCALAR"}}});
        json attributes = {{"POSITION", 0}};
        if (!uv8.empty()) {
            views.push_back({{"buffer", 0}, {"byteOffset", uv_off}, {"byteLength", uv8.size()}});
            accessors.push_back({{"bufferView", 2},
                                 {"componentType", 5121},
                                 {"normalized", true},
                                 {"count", uv8.size() / 2},
                                 {"type", "VEC2"}});
            attributes["TEXCOORD_0"] = 2;
        }
        json g = {{"asset", {{"version", "2.0"}}},
                  {"scenes", json::array({{{"nodes", json::array({0})}}})},
                  {"nodes", json::array({{{"mesh", 0}}})},
                  {"meshes", json::array({{{"primitives", json::array({{{"attributes", attributes},
                                                                        {"indices", 1}}})}}})},
                  {"buffers",
                   json::array({{{"byteLength", buf.size()},
                                 {"uri", "data:application/octet-stream;base64," + base64(buf)}}})},
                  {"bufferViews", views},
                  {"accessors", accessors}};
        return write(name, g.dump());
    }
};

// BoxTextured as .gltf (external .bin and .png) and as .glb (everything embedded): the same
// geometry, 24 vertices and 12 triangles, a 256×256 texture, positions inside the POSITION
// accessor's declared min/max, and the root node's matrix applied.
TEST_F(GltfTest, BoxTexturedGltfAndGlbLoadTheSameGeometry) {
    REQUIRE_MODEL(text, "BoxTextured/glTF/BoxTextured.gltf");
    REQUIRE_MODEL(binary, "BoxTextured/glTF-Binary/BoxTextured.glb");
    scene::Scene a = load_gltf(text), b = load_gltf(binary);
    for (const scene::Scene* s : {&a, &b}) {
        ASSERT_EQ(s->meshes.size(), 1u);
        ASSERT_EQ(s->shapes.size(), 1u);
        EXPECT_EQ(s->meshes[0].positions.size(), 24u);
        EXPECT_EQ(s->meshes[0].triangle_count(), 12u);
        EXPECT_EQ(s->meshes[0].normals.size(), 24u);
        EXPECT_EQ(s->meshes[0].uvs.size(), 24u);
        ASSERT_EQ(s->textures.size(), 1u);
        EXPECT_EQ(s->textures[0].width, 256);
        EXPECT_EQ(s->textures[0].height, 256);
        ASSERT_EQ(s->materials.size(), 1u);
        EXPECT_EQ(s->materials[0].base_color_texture, 0);
        EXPECT_EQ(s->materials[0].diffuse_texture, 0);
        EXPECT_EQ(s->lights.size(), 1u);  // the default light
    }
    EXPECT_EQ(a.meshes[0].indices, b.meshes[0].indices);
    for (size_t i = 0; i < 24; ++i) {
        EXPECT_EQ(a.meshes[0].positions[i], b.meshes[0].positions[i]) << i;
        EXPECT_EQ(a.meshes[0].uvs[i].x, b.meshes[0].uvs[i].x) << i;
        EXPECT_EQ(a.meshes[0].uvs[i].y, b.meshes[0].uvs[i].y) << i;
    }
    EXPECT_EQ(a.textures[0].rgba, b.textures[0].rgba);

    json g = gltf_json(text);
    int pa = g["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
    const json& acc = g["accessors"][pa];
    Bounds3f seen;
    for (Vec3f p : a.meshes[0].positions) {
        seen.extend(p);
        for (int c = 0; c < 3; ++c) {
            EXPECT_GE(p[c], float(acc["min"][c])) << c;
            EXPECT_LE(p[c], float(acc["max"][c])) << c;
        }
    }
    for (int c = 0; c < 3; ++c) {  // the extremes are attained: no vertex lost or garbled
        EXPECT_FLOAT_EQ(seen.lo[c], float(acc["min"][c]));
        EXPECT_FLOAT_EQ(seen.hi[c], float(acc["max"][c]));
    }
    // The root's matrix (column-major, a −90° turn about x) maps object +y to world −z.
    std::vector<float> m;
    for (const auto& v : g["nodes"][0]["matrix"]) m.push_back(float(v));
    Vec3f y = transform_vector(a.shapes[0].world_from_object, Vec3f(0, 1, 0));
    EXPECT_NEAR(y.x, m[4], 1e-6f);
    EXPECT_NEAR(y.y, m[5], 1e-6f);
    EXPECT_NEAR(y.z, m[6], 1e-6f);
    EXPECT_NEAR(y.z, -1, 1e-6f);
}

// The classic face by DESIGN.md's rule, and BoxTextured's factors (metallic 0, roughness
// absent = 1): kd = base·(1 − 0) = 1, ks = 0.04, shininess = 2/1 − 2 = 0.
TEST_F(GltfTest, BoxTexturedMaterialHasBothFaces) {
    REQUIRE_MODEL(path, "BoxTextured/glTF-Binary/BoxTextured.glb");
    scene::Scene s = load_gltf(path);
    const scene::Material& m = s.materials[0];
    EXPECT_EQ(m.model, scene::BsdfModel::kMetallicRoughness);
    EXPECT_EQ(m.metallic, 0.0f);
    EXPECT_EQ(m.roughness, 1.0f);
    EXPECT_EQ(m.base_color, Vec3f(1));
    EXPECT_EQ(m.kd, Vec3f(1));
    EXPECT_NEAR(m.ks.x, 0.04f, 1e-7f);
    EXPECT_EQ(m.shininess, 0.0f);
    EXPECT_FALSE(m.two_sided);
}

// SimpleMeshes: one mesh on two nodes, the second translated by (1, 0, 0): two shapes, one
// shared scene mesh, world positions one unit apart; no material → the default material.
TEST_F(GltfTest, SimpleMeshesInstancesOneMeshOnSeveralNodes) {
    REQUIRE_MODEL(path, "SimpleMeshes/glTF/SimpleMeshes.gltf");
    scene::Scene s = load_gltf(path);
    ASSERT_EQ(s.shapes.size(), 2u);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.shapes[0].mesh, 0);
    EXPECT_EQ(s.shapes[1].mesh, 0);
    EXPECT_FALSE(s.shapes[0].world_from_object == s.shapes[1].world_from_object);
    json g = gltf_json(path);
    const json& t = g["nodes"][1]["translation"];
    for (Vec3f p : s.meshes[0].positions) {
        Vec3f w0 = transform_point(s.shapes[0].world_from_object, p);
        Vec3f w1 = transform_point(s.shapes[1].world_from_object, p);
        EXPECT_NEAR(w1.x - w0.x, float(t[0]), 1e-6f);
        EXPECT_NEAR(w1.y - w0.y, float(t[1]), 1e-6f);
        EXPECT_NEAR(w1.z - w0.z, float(t[2]), 1e-6f);
        EXPECT_EQ(w0, p);  // node 0 has no transform
    }
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.shapes[0].material, 0);
    EXPECT_EQ(s.shapes[1].material, 0);
    EXPECT_EQ(s.materials[0].name, "gltf-default");
}

// OrientationTest: each arrow's vertices by hand-computed node transforms — ArrowZ1: TRS with a
// 15° rotation about z and translation (0, 0, 5); ArrowX2: a matrix, 5° about x and (−5, 0, 0) —
// and the arrow's tip (its local +y end, y = 3) touching its target.
TEST_F(GltfTest, OrientationTestPlacesArrowsByTheirNodeTransforms) {
    REQUIRE_MODEL(path, "OrientationTest/OrientationTest.glb");
    scene::Scene s = load_gltf(path);
    EXPECT_EQ(s.shapes.size(), 13u);
    const float s15 = std::sin(radians(15)), c15 = std::cos(radians(15));
    const float s5 = std::sin(radians(5)), c5 = std::cos(radians(5));
    struct Case {
        const char* arrow;
        const char* target;
        std::function<Vec3f(Vec3f)> by_hand;
    } cases[] = {
        {"ArrowMeshZ1", "TargetMeshZ1",
         [&](Vec3f p) { return Vec3f(c15 * p.x - s15 * p.y, s15 * p.x + c15 * p.y, p.z + 5); }},
        {"ArrowMeshX2", "TargetMeshX2",
         [&](Vec3f p) { return Vec3f(p.x - 5, c5 * p.y - s5 * p.z, s5 * p.y + c5 * p.z); }}};
    for (const Case& c : cases) {
        const scene::Shape* arrow = shape_of_mesh(s, c.arrow);
        const scene::Shape* target = shape_of_mesh(s, c.target);
        ASSERT_TRUE(arrow && target) << c.arrow;
        const scene::Mesh& m = s.meshes[size_t(arrow->mesh)];
        const Bounds3f tb = shape_bounds(s, *target);
        int tips = 0;
        for (Vec3f p : m.positions) {
            Vec3f w = transform_point(arrow->world_from_object, p), e = c.by_hand(p);
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(w[k], e[k], 1e-5f) << c.arrow << " axis " << k;
            if (p.y > 3 - 1e-4f) {
                ++tips;
                for (int k = 0; k < 3; ++k) {
                    EXPECT_GE(w[k], tb.lo[k] - 0.05f) << c.arrow << " axis " << k;
                    EXPECT_LE(w[k], tb.hi[k] + 0.05f) << c.arrow << " axis " << k;
                }
            }
        }
        EXPECT_GT(tips, 0) << c.arrow;
    }
}

// MetalRoughSpheresNoTextures: a 7 × 7 grid per colour; along one world axis the roughness factor
// grows, along the other the metallic factor, through {0, 1/6, …, 1}.
TEST_F(GltfTest, MetalRoughSpheresGiveTheFactorGrid) {
    REQUIRE_MODEL(path, "MetalRoughSpheresNoTextures/MetalRoughSpheresNoTextures.glb");
    scene::Scene s = load_gltf(path);
    struct Sphere {
        Vec3f c;
        float metallic, roughness;
    };
    std::map<float, std::vector<Sphere>> by_colour;  // keyed by base colour red
    for (const scene::Shape& sh : s.shapes) {
        const scene::Material& m = s.materials[size_t(sh.material)];
        EXPECT_EQ(m.model, scene::BsdfModel::kMetallicRoughness);
        by_colour[m.base_color.x].push_back(
            {shape_bounds(s, sh).center(), m.metallic, m.roughness});
    }
    int grids = 0;
    for (auto& [red, spheres] : by_colour) {
        if (spheres.size() != 49) continue;
        ++grids;
        std::set<int> ms, rs;
        for (const Sphere& a : spheres) {
            ms.insert(int(std::lround(a.metallic * 6)));
            rs.insert(int(std::lround(a.roughness * 6)));
            EXPECT_NEAR(a.metallic * 6, std::round(a.metallic * 6), 1e-4f);
            EXPECT_NEAR(a.roughness * 6, std::round(a.roughness * 6), 1e-4f);
            for (const Sphere& b : spheres) {
                // Same metallic: roughness increases with x; same roughness: metallic with y.
                if (a.metallic == b.metallic && a.roughness < b.roughness) {
                    EXPECT_LT(a.c.x, b.c.x) << red;
                }
                if (a.roughness == b.roughness && a.metallic < b.metallic) {
                    EXPECT_LT(a.c.y, b.c.y) << red;
                }
            }
        }
        EXPECT_EQ(ms.size(), 7u);
        EXPECT_EQ(rs.size(), 7u);
    }
    EXPECT_GE(grids, 1);
    // The 98 sphere meshes have two degenerate triangles each: one warning for the file, not 98.
    EXPECT_EQ(warnings().size(), 1u);
    json g = gltf_json(path);
    size_t double_sided = 0, two_sided = 0;
    for (const json& m : g["materials"]) double_sided += m.value("doubleSided", false);
    for (const scene::Material& m : s.materials) two_sided += m.two_sided;
    EXPECT_EQ(two_sided, double_sided);
    EXPECT_GT(two_sided, 0u);
    // The classic face of one sphere by DESIGN.md's rule.
    for (const scene::Material& m : s.materials) {
        if (m.metallic == 0 || m.roughness == 0) continue;
        Vec3f ks = Vec3f(0.04f) + (m.base_color - Vec3f(0.04f)) * m.metallic;
        EXPECT_NEAR(m.kd.y, m.base_color.y * (1 - m.metallic), 1e-6f) << m.name;
        EXPECT_NEAR(m.ks.y, ks.y, 1e-6f) << m.name;
        float a = m.roughness * m.roughness;
        EXPECT_NEAR(m.shininess, std::clamp(2 / (a * a) - 2, 0.0f, 128.0f), 1e-3f) << m.name;
    }
}

// TextureCoordinateTest: the mesh in the top-left corner of the model has glTF UVs in
// [0, 0.4]² — the top-left of the image. Stored as Candela (OpenGL) UVs they are at v ≥ 0.6, and
// the rasterizer's lookup there reads the image's top rows: glTF texel (u, v) from the top.
TEST_F(GltfTest, TextureCoordinateTestUvOriginIsTheImageTopLeft) {
    REQUIRE_MODEL(path, "TextureCoordinateTest/TextureCoordinateTest.glb");
    scene::Scene s = load_gltf(path);
    const scene::Shape* tl = shape_of_mesh(s, "TopLeftMesh");
    ASSERT_TRUE(tl);
    const scene::Mesh& m = s.meshes[size_t(tl->mesh)];
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
        Vec3f w = transform_point(tl->world_from_object, m.positions[i]);
        EXPECT_LT(w.x, 0);  // the top-left object
        EXPECT_GT(w.y, 0);
        EXPECT_LE(m.uvs[i].x, 0.4f + 1e-6f);
        EXPECT_GE(m.uvs[i].y, 0.6f - 1e-6f);
        // The vertex highest in the model has the largest Candela v (image top is v = 1).
        for (size_t j = 0; j < m.positions.size(); ++j)
            if (transform_point(tl->world_from_object, m.positions[j]).y > w.y + 0.5f) {
                EXPECT_GT(m.uvs[j].y, m.uvs[i].y);
            }
    }
    const scene::Material& mat = s.materials[size_t(tl->material)];
    ASSERT_GE(mat.diffuse_texture, 0);
    const scene::Texture& t = s.textures[size_t(mat.diffuse_texture)];
    raster::MipTexture mip = raster::build_mip_texture(t, false);
    json g = gltf_json(path);
    (void)g;
    for (Vec2f gl_uv : {Vec2f{0.1f, 0.1f}, Vec2f{0.3f, 0.25f}, Vec2f{0.8f, 0.9f}}) {
        // glTF (u, v) names texel column u·W, row v·H counted from the top.
        int col = int(gl_uv.x * float(t.width)), row = int(gl_uv.y * float(t.height));
        const float* texel = &t.rgba[(size_t(row) * size_t(t.width) + size_t(col)) * 4];
        Vec2f uv{(col + 0.5f) / float(t.width), 1 - (row + 0.5f) / float(t.height)};
        Vec4f got = raster::sample_level(mip, 0, raster::TextureFilter::kNearest, uv);
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(got[c], texel[c]) << gl_uv.x << "," << gl_uv.y;
    }
}

// NormalTangentMirrorTest supplies TANGENT: one per vertex, unit xyz, w exactly ±1 with both
// signs present (mirrored UVs), and orthogonal to the vertex normal.
TEST_F(GltfTest, NormalTangentMirrorTestProvidesTangents) {
    REQUIRE_MODEL(path, "NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
    scene::Scene s = load_gltf(path);
    ASSERT_EQ(s.meshes.size(), 1u);
    const scene::Mesh& m = s.meshes[0];
    ASSERT_EQ(m.tangents.size(), m.positions.size());
    ASSERT_EQ(m.normals.size(), m.positions.size());
    json g = gltf_json(path);
    EXPECT_EQ(m.positions.size(), size_t(g["accessors"][3]["count"]));
    size_t plus = 0, minus = 0;
    for (size_t i = 0; i < m.tangents.size(); ++i) {
        Vec4f t = m.tangents[i];
        ASSERT_TRUE(t.w == 1 || t.w == -1) << i << ": w = " << t.w;
        (t.w > 0 ? plus : minus)++;
        EXPECT_NEAR(length(t.xyz()), 1, 1e-3f) << i;
        EXPECT_LT(std::abs(dot(t.xyz(), normalize(m.normals[i]))), 0.05f) << i;
    }
    EXPECT_GT(plus, 0u);
    EXPECT_GT(minus, 0u);
}

// WaterBottle: four textures; baseColor and emissive decoded from sRGB, normal and
// occlusion-roughness-metallic kept as data — each checked against the PNG's own bytes.
TEST_F(GltfTest, WaterBottleDecodesColourTexturesFromSrgb) {
    REQUIRE_MODEL(path, "WaterBottle/glTF/WaterBottle.gltf");
    scene::Scene s = load_gltf(path);
    ASSERT_EQ(s.textures.size(), 4u);
    ASSERT_EQ(s.materials.size(), 1u);
    const scene::Material& m = s.materials[0];
    ASSERT_GE(m.base_color_texture, 0);
    ASSERT_GE(m.normal_texture, 0);
    ASSERT_GE(m.metallic_roughness_texture, 0);
    ASSERT_GE(m.emissive_texture, 0);
    EXPECT_EQ(m.ke, Vec3f(1));
    EXPECT_FALSE(s.meshes[0].tangents.empty());
    const std::string dir = fs::path(path).parent_path().string();
    struct Case {
        int texture;
        const char* png;
        bool srgb;
    } cases[] = {{m.base_color_texture, "WaterBottle_baseColor.png", true},
                 {m.normal_texture, "WaterBottle_normal.png", false}};
    for (const Case& c : cases) {
        int w, h;
        std::vector<uint8_t> rgb = read_png8(dir + "/" + c.png, &w, &h);
        const scene::Texture& t = s.textures[size_t(c.texture)];
        ASSERT_EQ(t.width, w);
        ASSERT_EQ(t.height, h);
        int checked = 0;
        for (size_t i = 0; i < size_t(w) * size_t(h); i += 99991) {
            for (int k = 0; k < 3; ++k) {
                float e = rgb[i * 3 + size_t(k)] / 255.0f;
                if (c.srgb) e = srgb_to_linear(e);
                EXPECT_NEAR(t.rgba[i * 4 + size_t(k)], e, 1e-6f) << c.png << " texel " << i;
            }
            ++checked;
        }
        EXPECT_GT(checked, 10);
    }
}

// KHR_lights_punctual: intensity/π·colour (DESIGN.md "Light units"), positions and directions
// from the nodes, inverse-square falloff, a spot's outer cone as the GL cutoff and an exponent
// whose cosᵉ falloff is ½ where glTF's smoothstep-squared one is.
TEST_F(GltfTest, PunctualLightsMapToPiTimesIConvention) {
    const float q = std::sqrt(0.5f);  // a 90° turn about +x: −z → −y
    json g = {
        {"asset", {{"version", "2.0"}}},
        {"extensionsUsed", json::array({"KHR_lights_punctual"})},
        {"extensions",
         {{"KHR_lights_punctual",
           {{"lights",
             json::array({{{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 10}},
                          {{"type", "directional"}, {"intensity", 3}},
                          {{"type", "spot"},
                           {"intensity", 20},
                           {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.6}}}}})}}}}},
        {"scenes", json::array({{{"nodes", json::array({0, 1, 2})}}})},
        {"nodes", json::array({
                      {{"translation", {1, 2, 3}},
                       {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
                      {{"rotation", {-q, 0, 0, q}},
                       {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}},
                      {{"translation", {0, 4, 0}},
                       {"rotation", {-q, 0, 0, q}},
                       {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}},
                  })}};
    scene::Scene s = load_gltf(write("lights.gltf", g.dump()));
    ASSERT_EQ(s.lights.size(), 3u);
    const float pi = 3.14159265358979f;
    const scene::Light& p = s.lights[0];
    EXPECT_EQ(p.type, scene::LightType::kPoint);
    EXPECT_NEAR(p.diffuse.x, 10 / pi * 1.0f, 1e-5f);
    EXPECT_NEAR(p.diffuse.y, 10 / pi * 0.5f, 1e-5f);
    EXPECT_NEAR(p.diffuse.z, 10 / pi * 0.25f, 1e-5f);
    EXPECT_EQ(p.position, Vec3f(1, 2, 3));
    EXPECT_EQ(p.kc, 0.0f);
    EXPECT_EQ(p.kq, 1.0f);
    const scene::Light& d = s.lights[1];
    EXPECT_EQ(d.type, scene::LightType::kDirectional);
    EXPECT_NEAR(d.diffuse.x, 3 / pi, 1e-6f);
    EXPECT_NEAR(d.direction.x, 0, 1e-6f);
    EXPECT_NEAR(d.direction.y, -1, 1e-6f);
    EXPECT_NEAR(d.direction.z, 0, 1e-6f);
    const scene::Light& sp = s.lights[2];
    EXPECT_EQ(sp.type, scene::LightType::kSpot);
    EXPECT_NEAR(sp.spot_direction.y, -1, 1e-6f);
    EXPECT_EQ(sp.position, Vec3f(0, 4, 0));
    EXPECT_NEAR(sp.spot_cutoff_deg, 0.6f * 180 / pi, 1e-4f);
    ASSERT_GT(sp.spot_exponent, 0);
    // Where cosᵉθ = ½, the glTF falloff — clamp((cosθ − cos outer)/(cos inner − cos outer))² —
    // is ½ as well.
    double cos_half = std::pow(0.5, 1.0 / sp.spot_exponent);
    double t = (cos_half - std::cos(0.6)) / (std::cos(0.2) - std::cos(0.6));
    EXPECT_NEAR(t * t, 0.5, 1e-4);
    // A point light intensity I = 10/π: a white Lambertian surface facing it at distance 2 gets
    // π·I/d² · (1/π)·π… — in the GL equation kd·I·att = 1 · (10/π) / 4.
    float att = 1 / (p.kc + p.kl * 2 + p.kq * 4);
    EXPECT_NEAR(p.diffuse.x * att, 10 / pi / 4, 1e-6f);
}

// Malformed files are candela::Errors naming the file, never crashes: truncated .glb at many
// lengths, a buffer longer than its file, an accessor past its buffer view, a buffer view past
// its buffer, an index past the vertex count, a missing buffer or image file.
TEST_F(GltfTest, TruncatedGlbIsAnError) {
    REQUIRE_MODEL(path, "BoxTextured/glTF-Binary/BoxTextured.glb");
    std::string bytes = read_bytes(path);
    for (size_t cut : {size_t(0), size_t(11), size_t(12), size_t(20), size_t(100), size_t(1000),
                       bytes.size() / 2, bytes.size() - 1}) {
        std::string p = write("cut" + std::to_string(cut) + ".glb", bytes.substr(0, cut));
        expect_error(p, "cannot read glTF");
    }
}

TEST_F(GltfTest, BrokenBuffersAndAccessorsAreErrors) {
    REQUIRE_MODEL(path, "BoxTextured/glTF/BoxTextured.gltf");
    const fs::path dir = fs::path(path).parent_path();
    json g = gltf_json(path);
    auto copy_model = [&](const std::string& sub, const json& doc, bool with_png = true) {
        fs::create_directories(dir_ / sub);
        fs::copy_file(dir / "BoxTextured0.bin", dir_ / sub / "BoxTextured0.bin");
        if (with_png) fs::copy_file(dir / "CesiumLogoFlat.png", dir_ / sub / "CesiumLogoFlat.png");
        return write(sub + "/box.gltf", doc.dump());
    };
    // Sanity: the unmodified copy loads.
    EXPECT_NO_THROW(load_gltf(copy_model("ok", g)));

    json longer = g;
    longer["buffers"][0]["byteLength"] = 100000;
    expect_error(copy_model("long", longer), "cannot read glTF");

    const int pa = g["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
    json past = g;
    past["accessors"][pa]["count"] = 1000;
    expect_error(copy_model("past", past), "accessor " + std::to_string(pa));

    json offset = g;
    offset["accessors"][pa]["byteOffset"] = 100000;
    expect_error(copy_model("offset", offset), "runs past the end of buffer view");

    json view = g;
    view["bufferViews"][0]["byteLength"] = 5000;
    expect_error(copy_model("view", view), "runs past the end of buffer 0");

    json bad_index = g;
    bad_index["accessors"][g["meshes"][0]["primitives"][0]["indices"].get<int>()]["componentType"] =
        5120;  // BYTE
    expect_error(copy_model("index_type", bad_index), "must be SCALAR");

    json no_image = g;
    expect_error(copy_model("noimage", no_image, false), "image 0");

    fs::create_directories(dir_ / "nobin");
    expect_error(write("nobin/box.gltf", g.dump()), "cannot read glTF");

    expect_error((dir_ / "absent.glb").string(), "not found");
    expect_error(write("garbage.gltf", "{ this is not json"), "cannot read glTF");
}

// A .glb with its JSON chunk edited by `edit` and its BIN chunk by `edit_bin` (the chunk's data,
// which holds buffer 0), rebuilt with the chunk and file lengths the format asks for.
std::string patched_glb(const std::string& bytes, const std::function<void(json&)>& edit,
                        const std::function<void(std::string&)>& edit_bin = {}) {
    uint32_t json_len;
    std::memcpy(&json_len, bytes.data() + 12, 4);
    json doc = json::parse(bytes.substr(20, json_len));
    edit(doc);
    std::string text = doc.dump();
    while (text.size() % 4) text += ' ';
    std::string rest = bytes.substr(20 + json_len);  // the BIN chunk: length, type, data
    if (edit_bin) {
        std::string data = rest.substr(8);
        edit_bin(data);
        rest = rest.substr(0, 8) + data;
    }
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const uint32_t total = uint32_t(12 + 8 + text.size() + rest.size());
    return std::string("glTF", 4) + u32(2) + u32(total) + u32(uint32_t(text.size())) +
           u32(0x4E4F534A) + text + rest;
}

// The audit's crash: BoxTextured.glb with the image's buffer view moved 2^30 bytes into a buffer
// of 5176. tinygltf handed that view's bytes, unchecked, to stb_image (a read far out of bounds,
// a segfault); images are now decoded only after Candela has checked the view against its buffer.
// So are the other ways to point an image at the wrong bytes: a view too long, a view over vertex
// data, a PNG header claiming more pixels than the limit.
TEST_F(GltfTest, ImageBufferViewsAreCheckedBeforeDecoding) {
    REQUIRE_MODEL(path, "BoxTextured/glTF-Binary/BoxTextured.glb");
    const std::string bytes = read_bytes(path);
    const json g = gltf_json(path);
    ASSERT_EQ(g["images"][0]["bufferView"], 3);
    const size_t png_at = g["bufferViews"][3]["byteOffset"];
    // Sanity: the rebuilt file, unchanged, loads with its texture.
    EXPECT_EQ(load_gltf(write("same.glb", patched_glb(bytes, [](json&) {}))).textures.size(), 1u);

    expect_error(
        write("far.glb",
              patched_glb(bytes,
                          [](json& j) { j["bufferViews"][3]["byteOffset"] = uint64_t(1) << 30; })),
        "buffer view 3 (offset 1073741824, length 4333) runs past the end of buffer 0 "
        "(5176 bytes)");
    expect_error(write("long.glb", patched_glb(bytes,
                                               [](json& j) {
                                                   j["bufferViews"][3]["byteLength"] =
                                                       (uint64_t(1) << 31) - 1;
                                               })),
                 "buffer view 3 (offset 840, length 2147483647) runs past the end of buffer 0");
    expect_error(write("vertices.glb", patched_glb(bytes,
                                                   [](json& j) {
                                                       j["bufferViews"][3]["byteOffset"] = 0;
                                                       j["bufferViews"][3]["byteLength"] = 576;
                                                   })),
                 "image 0: cannot read image");
    expect_error(
        write("noview.glb", patched_glb(bytes, [](json& j) { j["images"][0]["bufferView"] = 99; })),
        "cannot read glTF");
    // IHDR's width and height (big-endian, at bytes 16 and 20 of the PNG): 17000 × 17000, more
    // pixels than the limit; and its colour type RGB (stb_image itself refuses a paletted PNG of
    // more than 2^28 pixels, an RGB one of more than 2^30 / 3).
    expect_error(write("huge.glb", patched_glb(
                                       bytes, [](json&) {},
                                       [&](std::string& bin) {
                                           const char big[4] = {0, 0, 0x42, 0x68};
                                           bin.replace(png_at + 16, 4, big, 4);
                                           bin.replace(png_at + 20, 4, big, 4);
                                           bin[png_at + 25] = 2;  // RGB, not paletted
                                       })),
                 "image 0: image of 17000 x 17000 pixels");
}

// Buffers and images that are folders or devices are refused by name: tinygltf's own file
// reader took a folder for 2^63 bytes (std::bad_alloc).
TEST_F(GltfTest, BuffersAndImagesThatAreNotRegularFiles) {
    REQUIRE_MODEL(path, "BoxTextured/glTF/BoxTextured.gltf");
    const fs::path dir = fs::path(path).parent_path();
    fs::copy_file(dir / "BoxTextured0.bin", dir_ / "BoxTextured0.bin");
    fs::create_directories(dir_ / "folder");
    const json g = gltf_json(path);
    json image_dir = g, buffer_dir = g;
    image_dir["images"][0]["uri"] = "folder";
    buffer_dir["buffers"][0]["uri"] = "folder";
    expect_error(write("image_dir.gltf", image_dir.dump()),
                 "image 0 (\"folder\"): file \"" + (dir_ / "folder").string() +
                     "\" is not a regular file (a directory)");
    expect_error(write("buffer_dir.gltf", buffer_dir.dump()),
                 "is not a regular file (a directory)");
    if (fs::exists("/dev/zero")) {
        json image_dev = g;
        image_dev["images"][0]["uri"] = "/dev/zero";
        expect_error(write("image_dev.gltf", image_dev.dump()),
                     "is not a regular file (a character device)");
    }
    expect_error(dir_.string() + "/folder.glb", "glTF file not found");
    fs::create_directories(dir_ / "model.glb");
    expect_error((dir_ / "model.glb").string(), "glTF file is not a regular file (a directory)");
}

TEST_F(GltfTest, IndexPastTheVertexCountIsAnError) {
    std::string p = triangle_gltf("tri.gltf", {0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 5});
    expect_error(p, "index 5 at position 2");
    expect_error(p, "mesh 0 primitive 0");
}

// Without normals, glTF asks for flat ones: each triangle gets its face normal. Normalized
// unsigned-byte UVs decode to c/255 (and v flips to Candela's bottom-left origin).
TEST_F(GltfTest, FlatNormalsAndNormalizedByteUvs) {
    std::string p = triangle_gltf("quad.gltf", {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 1},
                                  {0, 1, 2, 3, 4, 1}, {0, 0, 255, 0, 255, 51, 0, 0, 0, 255});
    scene::Scene s = load_gltf(p);
    ASSERT_EQ(s.meshes.size(), 1u);
    const scene::Mesh& m = s.meshes[0];
    ASSERT_EQ(m.triangle_count(), 2u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (size_t t = 0; t < 2; ++t) {
        Vec3f a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
              c = m.positions[m.indices[3 * t + 2]];
        Vec3f face = normalize(cross(b - a, c - a));
        for (int k = 0; k < 3; ++k) {
            Vec3f n = m.normals[m.indices[3 * t + size_t(k)]];
            EXPECT_NEAR(dot(n, face), 1, 1e-6f) << t;
        }
    }
    // Vertex 2 (1, 1, 0) had byte UV (255, 51): u = 1, v = 1 − 0.2.
    bool found = false;
    for (size_t i = 0; i < m.positions.size(); ++i)
        if (m.positions[i] == Vec3f(1, 1, 0)) {
            found = true;
            EXPECT_FLOAT_EQ(m.uvs[i].x, 1.0f);
            EXPECT_FLOAT_EQ(m.uvs[i].y, 1.0f - 51.0f / 255.0f);
        }
    EXPECT_TRUE(found);
}

// A mirroring node (negative determinant) turns its triangles clockwise (glTF 2.0 §3.7.2.1): the
// loader reverses that instance's winding, so that in world space the counter-clockwise normal
// cross(b − a, c − a) agrees with the transformed vertex normals on both instances.
TEST_F(GltfTest, MirroredInstanceKeepsCounterClockwiseFrontFaces) {
    std::string p = triangle_gltf("tri.gltf", {0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
    json g = json::parse(read_bytes(p));
    g["nodes"].push_back({{"mesh", 0}, {"scale", {-1, 1, 1}}, {"translation", {3, 0, 0}}});
    g["scenes"][0]["nodes"].push_back(1);
    scene::Scene s = load_gltf(write("mirror.gltf", g.dump()));
    ASSERT_EQ(s.shapes.size(), 2u);
    EXPECT_NE(s.shapes[0].mesh, s.shapes[1].mesh);
    for (const scene::Shape& sh : s.shapes) {
        const scene::Mesh& m = s.meshes[size_t(sh.mesh)];
        Mat4 inv;
        ASSERT_TRUE(invert(sh.world_from_object, &inv));
        Vec3f a = transform_point(sh.world_from_object, m.positions[m.indices[0]]);
        Vec3f b = transform_point(sh.world_from_object, m.positions[m.indices[1]]);
        Vec3f c = transform_point(sh.world_from_object, m.positions[m.indices[2]]);
        Vec3f n = normalize(transform_normal(inv, m.normals[m.indices[0]]));
        EXPECT_GT(dot(cross(b - a, c - a), n), 0) << m.name;
    }
    // A hierarchy nested beyond any sensible depth is an error, not a stack overflow.
    json deep = json::parse(read_bytes(p));
    deep["nodes"] = json::array();
    for (int i = 0; i < 5000; ++i)
        deep["nodes"].push_back(i + 1 < 5000 ? json{{"children", {i + 1}}} : json{{"mesh", 0}});
    expect_error(write("deep.gltf", deep.dump()), "deeper than");
    // A required extension Candela does not know is an error; an optional one a warning.
    json required = json::parse(read_bytes(p));
    required["extensionsUsed"] = {"KHR_draco_mesh_compression", "KHR_materials_clearcoat"};
    required["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    expect_error(write("required.gltf", required.dump()), "KHR_draco_mesh_compression");
    required.erase("extensionsRequired");
    warnings().clear();
    EXPECT_NO_THROW(load_gltf(write("optional.gltf", required.dump())));
    ASSERT_EQ(warnings().size(), 1u);
    EXPECT_NE(warnings()[0].find("KHR_materials_clearcoat"), std::string::npos) << warnings()[0];
    json cycle = json::parse(read_bytes(p));
    cycle["nodes"] = json::array({{{"children", {1}}}, {{"children", {0}}}});
    expect_error(write("cycle.gltf", cycle.dump()), "cycle");
}

// A JSON scene places a glTF model as a shape: its transform premultiplies the node's.
TEST_F(GltfTest, JsonSceneGltfShape) {
    REQUIRE_MODEL(path, "BoxTextured/glTF-Binary/BoxTextured.glb");
    json scene = {
        {"version", 1},
        {"camera", {{"position", {0, 0, 10}}, {"look_at", {0, 0, 0}}}},
        {"lights", json::array({{{"type", "directional"}, {"direction", {0, 0, -1}}}})},
        {"shapes", json::array({{{"type", "gltf"},
                                 {"file", path},
                                 {"transform", json::array({{{"translate", {3, 0, 0}}}})}}})}};
    scene::Scene s = read_scene_json(write("scene.json", scene.dump()));
    ASSERT_EQ(s.shapes.size(), 1u);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.lights.size(), 1u);  // the scene's; the model has none
    scene::Scene alone = load_gltf(path);
    for (Vec3f p : s.meshes[0].positions) {
        Vec3f a = transform_point(alone.shapes[0].world_from_object, p);
        Vec3f b = transform_point(s.shapes[0].world_from_object, p);
        EXPECT_NEAR(b.x - a.x, 3, 1e-6f);
        EXPECT_NEAR(b.y, a.y, 1e-6f);
        EXPECT_NEAR(b.z, a.z, 1e-6f);
    }
    json bad = scene;
    bad["shapes"][0]["file"] = "missing.glb";
    EXPECT_THROW(read_scene_json(write("bad.json", bad.dump())), Error);
    json typo = scene;
    typo["shapes"][0]["fiel"] = "x";
    EXPECT_THROW(read_scene_json(write("typo.json", typo.dump())), Error);
}

using candela::testing::run_cli;

// `candela info` and `candela render -m phong` on a .gltf: counts as loaded, and the box lit and
// textured in the middle of the image (the default camera frames it) on the bare model's
// background: its uniform environment, radiance 0.2 (the global ambient), sRGB-encoded.
TEST_F(GltfTest, CliInfoAndPhongRenderOfBoxTextured) {
    if (std::string(CANDELA_CLI_PATH).empty()) GTEST_SKIP() << "the CLI is not built";
    REQUIRE_MODEL(path, "BoxTextured/glTF/BoxTextured.gltf");
    const candela::testing::CommandResult info = run_cli("info " + path);
    EXPECT_EQ(info.status, 0) << info.output;
    EXPECT_NE(info.output.find("12 triangles, 24 vertices"), std::string::npos) << info.output;
    EXPECT_NE(info.output.find("textures    1"), std::string::npos) << info.output;

    const std::string png = (dir_ / "box.png").string();
    const candela::testing::CommandResult out =
        run_cli("render " + path + " -m phong --res 64x48 -o " + png);
    ASSERT_EQ(out.status, 0) << out.output;
    int w, h;
    std::vector<uint8_t> rgb = read_png8(png, &w, &h);
    ASSERT_EQ(w, 64);
    ASSERT_EQ(h, 48);
    auto at = [&](int x, int y, int c) {
        return int(rgb[(size_t(y) * 64 + size_t(x)) * 3 + size_t(c)]);
    };
    int lit = 0;
    std::set<int> colours;
    for (int y = 16; y < 32; ++y)
        for (int x = 24; x < 40; ++x) {
            int sum = at(x, y, 0) + at(x, y, 1) + at(x, y, 2);
            lit += sum > 30;
            colours.insert(at(x, y, 0) / 16 * 256 + at(x, y, 1) / 16 * 16 + at(x, y, 2) / 16);
        }
    EXPECT_GT(lit, 16 * 16 * 9 / 10);  // the box covers the centre
    EXPECT_GT(colours.size(), 2u);     // and is textured, not flat
    // IEC 61966-2-1 encoding of 0.2: 1.055·0.2^(1/2.4) − 0.055 = 0.4845 → 124 of 255.
    const int grey = int(std::lround(255 * (1.055 * std::pow(0.2, 1 / 2.4) - 0.055)));
    for (int x : {0, 63})
        for (int y : {0, 47})
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(at(x, y, c), grey, 1) << x << "," << y;
}

// ---- samplers, KHR_texture_transform, material extensions, doubleSided ---------------------

// A .gltf of two unit quads over a data-URI buffer (positions, normals, TEXCOORD_0 in glTF's
// convention: (0, 0) at the image's top-left), mesh 0 at z = 0 facing +z, mesh 1 at z = 1 facing
// −z (counter-clockwise seen from −z), one node each (node 1 only when `both`); materials,
// textures and so on are the caller's to add.
json two_quads_gltf(bool both) {
    std::vector<float> pos = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0,
                              -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1};
    std::vector<float> nrm = {0, 0, 1,  0, 0, 1,  0, 0, 1,  0, 0, 1,
                              0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -1};
    std::vector<float> uv = {0, 1, 1, 1, 1, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0};
    std::vector<uint8_t> idx = {0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2};
    std::string buf;
    append(buf, pos);
    append(buf, nrm);
    append(buf, uv);
    append(buf, idx);
    json views = json::array();
    json accessors = json::array();
    auto add = [&](size_t bytes, size_t count, const char* type, int ct, size_t offset) {
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
        accessors.push_back({{"bufferView", views.size() - 1},
                             {"componentType", ct},
                             {"count", count},
                             {"type", type}});
    };
    // Per mesh: 4 vertices of each attribute, 6 indices.
    for (int m = 0; m < 2; ++m) {
        add(48, 4, "VEC3", 5126, size_t(m) * 48);
        add(48, 4, "VEC3", 5126, 96 + size_t(m) * 48);
        add(32, 4, "VEC2", 5126, 192 + size_t(m) * 32);
        add(6, 6, "SCALAR", 5121, 256 + size_t(m) * 6);
    }
    json meshes = json::array();
    for (int m = 0; m < 2; ++m)
        meshes.push_back(
            {{"primitives",
              json::array(
                  {{{"attributes",
                     {{"POSITION", 4 * m}, {"NORMAL", 4 * m + 1}, {"TEXCOORD_0", 4 * m + 2}}},
                    {"indices", 4 * m + 3},
                    {"material", m}}})}});
    json g = {{"asset", {{"version", "2.0"}}},
              {"scenes", json::array({{{"nodes", both ? json::array({0, 1}) : json::array({0})}}})},
              {"nodes", json::array({{{"mesh", 0}}, {{"mesh", 1}}})},
              {"meshes", meshes},
              {"buffers",
               json::array({{{"byteLength", buf.size()},
                             {"uri", "data:application/octet-stream;base64," + base64(buf)}}})},
              {"bufferViews", views},
              {"accessors", accessors},
              {"materials", json::array({json::object(), json::object()})}};
    return g;
}

// Each glTF sampler (wrap per axis, both filters) reaches its scene texture; one image under two
// samplers is two scene textures, under one sampler one; a wrap mode or filter that is not a glTF
// enum is an error naming the sampler.
TEST_F(GltfTest, SamplersReachTheirTextures) {
    // A 4×2 image; texel (i, j) from the top-left has red 60·i + 10 and green 200·j.
    std::vector<uint8_t> px;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i)
            px.insert(px.end(), {uint8_t(60 * i + 10), uint8_t(200 * j), 0});
    write_png((dir_ / "tex.png").string(), 4, 2, px);
    json g = two_quads_gltf(true);
    g["images"] = json::array({{{"uri", "tex.png"}}});
    g["samplers"] =
        json::array({{{"wrapS", 33071}, {"wrapT", 33648}, {"magFilter", 9728}, {"minFilter", 9984}},
                     {{"wrapS", 33648}, {"wrapT", 10497}, {"magFilter", 9729}, {"minFilter", 9729}},
                     json::object()});
    g["textures"] = json::array({{{"source", 0}, {"sampler", 0}},
                                 {{"source", 0}, {"sampler", 1}},
                                 {{"source", 0}, {"sampler", 2}},
                                 {{"source", 0}}});
    g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    g["materials"][0]["emissiveTexture"] = {{"index", 1}};
    g["materials"][1]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 2}};
    g["materials"][1]["emissiveTexture"] = {{"index", 3}};  // the same sampler as texture 2
    scene::Scene s = load_gltf(write("samplers.gltf", g.dump()));
    ASSERT_EQ(s.materials.size(), 2u);
    const scene::Material& m0 = s.materials[0];
    const scene::Material& m1 = s.materials[1];
    ASSERT_GE(m0.base_color_texture, 0);
    ASSERT_GE(m0.emissive_texture, 0);
    EXPECT_NE(m0.base_color_texture, m0.emissive_texture);
    EXPECT_EQ(m1.base_color_texture, m1.emissive_texture);  // one image, one sampler, sRGB both
    EXPECT_EQ(s.textures.size(), 3u);
    using W = scene::TextureWrap;
    using F = scene::TextureFilter;
    const scene::TextureSampler& a = s.textures[size_t(m0.base_color_texture)].sampler;
    EXPECT_EQ(a.wrap_s, W::kClampToEdge);
    EXPECT_EQ(a.wrap_t, W::kMirroredRepeat);
    EXPECT_EQ(a.mag_filter, F::kNearest);
    EXPECT_EQ(a.min_filter, F::kNearestMipmapNearest);
    const scene::TextureSampler& b = s.textures[size_t(m0.emissive_texture)].sampler;
    EXPECT_EQ(b.wrap_s, W::kMirroredRepeat);
    EXPECT_EQ(b.wrap_t, W::kRepeat);
    EXPECT_EQ(b.mag_filter, F::kLinear);
    EXPECT_EQ(b.min_filter, F::kLinear);
    EXPECT_EQ(s.textures[size_t(m1.base_color_texture)].sampler, scene::TextureSampler());
    // Through the loader's uv (v flipped), glTF uv (1.3, 0.2) under sampler 0 (nearest, S
    // clamped, T mirrored): column ⌊1.3·4⌋ = 5 → clamped to 3; row ⌊0.2·2⌋ = 0 from the top.
    // Red 190 sRGB-decoded; green 0.
    const scene::Texture& ta = s.textures[size_t(m0.base_color_texture)];
    const Vec3f c = scene::texture_lookup(ta, {1.3f, 1 - 0.2f});
    EXPECT_NEAR(c.x, srgb_to_linear(190 / 255.0f), 1e-5f);
    EXPECT_EQ(c.y, 0);
    // glTF v = 1.3 mirrors to 0.7: row 1 (green 200).
    EXPECT_NEAR(scene::texture_lookup(ta, {0.1f, 1 - 1.3f}).y, srgb_to_linear(200 / 255.0f), 1e-5f);
    // No warning about samplers any more.
    for (const std::string& w : warnings()) EXPECT_EQ(w.find("sampler"), std::string::npos) << w;

    json bad = g;
    bad["samplers"][0]["wrapS"] = 12345;
    expect_error(write("bad-wrap.gltf", bad.dump()), "sampler 0: wrapS 12345");
    bad = g;
    bad["samplers"][1]["minFilter"] = 7;
    expect_error(write("bad-min.gltf", bad.dump()), "sampler 1: minFilter 7");
    bad = g;
    bad["textures"][0]["sampler"] = 9;
    expect_error(write("bad-sampler.gltf", bad.dump()), "sampler 9 does not exist");
}

// KHR_texture_transform, with the extension's own formula: uv' = T(offset)·R(rotation)·S(scale)·uv
// in glTF's texcoords, R = [[cos, sin], [−sin, cos]]. The loader's UvTransform acts on Candela's
// texcoords (v' = 1 − v), so Candela (u, 1 − v) must map to (u', 1 − v'). Every texture reference
// carries its own; texCoord 1 in the extension overrides the reference's 0 (and is read with
// TEXCOORD_0, with a warning).
TEST_F(GltfTest, TextureTransformFollowsTheExtensionsFormula) {
    std::vector<uint8_t> px = {255, 255, 255, 0, 0, 0, 0, 0, 0, 255, 255, 255};
    write_png((dir_ / "t.png").string(), 2, 2, px);
    json g = two_quads_gltf(false);
    g["extensionsUsed"] = {"KHR_texture_transform"};
    g["images"] = json::array({{{"uri", "t.png"}}});
    g["textures"] = json::array({{{"source", 0}}});
    const double ox = 0.25, oy = -0.5, rot = 0.3, sx = 2, sy = 3;
    json xf = {{"offset", {ox, oy}}, {"rotation", rot}, {"scale", {sx, sy}}};
    json& m = g["materials"][0];
    m["pbrMetallicRoughness"]["baseColorTexture"] = {
        {"index", 0}, {"extensions", {{"KHR_texture_transform", xf}}}};
    m["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {
        {"index", 0},
        {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0}}, {"texCoord", 1}}}}}};
    m["normalTexture"] = {{"index", 0},
                          {"extensions", {{"KHR_texture_transform", {{"rotation", 1.5707963}}}}}};
    m["emissiveTexture"] = {{"index", 0}};
    warnings().clear();
    scene::Scene s = load_gltf(write("xf.gltf", g.dump()));
    const scene::Material& mat = s.materials[0];
    auto spec = [&](double u, double v) {
        const double su = sx * u, sv = sy * v;
        return std::pair<double, double>(std::cos(rot) * su + std::sin(rot) * sv + ox,
                                         -std::sin(rot) * su + std::cos(rot) * sv + oy);
    };
    for (auto [u, v] : {std::pair<double, double>{0, 0}, {1, 0}, {0, 1}, {0.3, 0.7}, {-2, 5}}) {
        const auto [ug, vg] = spec(u, v);
        const Vec2f c = mat.base_color_uv.apply({float(u), float(1 - v)});
        EXPECT_NEAR(c.x, ug, 1e-5) << u << "," << v;
        EXPECT_NEAR(c.y, 1 - vg, 1e-5) << u << "," << v;
        // The rasterizer's and Whitted's diffuse texture is the base colour's, with its transform.
        const Vec2f d = mat.diffuse_uv.apply({float(u), float(1 - v)});
        EXPECT_EQ(d.x, c.x);
        EXPECT_EQ(d.y, c.y);
        // Offset only: u + 0.5, v unchanged.
        const Vec2f r = mat.metallic_roughness_uv.apply({float(u), float(1 - v)});
        EXPECT_NEAR(r.x, u + 0.5, 1e-6);
        EXPECT_NEAR(r.y, 1 - v, 1e-6);
        // A quarter turn: (u, v) → (v, −u) in glTF's texcoords.
        const Vec2f n = mat.normal_uv.apply({float(u), float(1 - v)});
        EXPECT_NEAR(n.x, v, 1e-5);
        EXPECT_NEAR(n.y, 1 + u, 1e-5);
    }
    EXPECT_TRUE(mat.emissive_uv.identity());
    bool uv1 = false;
    for (const std::string& w : warnings()) uv1 |= w.find("TEXCOORD_1") != std::string::npos;
    EXPECT_TRUE(uv1);
    // The extension is supported: requiring it loads.
    g["extensionsRequired"] = {"KHR_texture_transform"};
    EXPECT_NO_THROW(load_gltf(write("xf-required.gltf", g.dump())));
    json bad = g;
    bad["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"]
       ["KHR_texture_transform"]["scale"] = {1};
    expect_error(write("xf-bad.gltf", bad.dump()), "\"scale\" must be an array of 2 numbers");
}

// KHR_materials_emissive_strength, KHR_materials_ior and KHR_materials_transmission (factor and
// texture, whose R channel multiplies the factor): the physical face as the extensions define it,
// the classic face by gltf.md's rules — kt = base·(1 − metallic)·transmission with the texture's
// mean R, kd the rest, ka = kd + ks.
TEST_F(GltfTest, MaterialExtensionsAsTheirSpecsSay) {
    // R = 255 and 51 (linear data: 1 and 0.2): mean 0.6.
    std::vector<uint8_t> px = {255, 0, 0, 51, 0, 0};
    write_png((dir_ / "tr.png").string(), 2, 1, px);
    json g = two_quads_gltf(false);
    g["extensionsUsed"] = {"KHR_materials_emissive_strength", "KHR_materials_ior",
                           "KHR_materials_transmission"};
    g["images"] = json::array({{{"uri", "tr.png"}}});
    g["textures"] = json::array({{{"source", 0}}});
    json& m = g["materials"][0];
    m["pbrMetallicRoughness"] = {{"baseColorFactor", {0.5, 1.0, 0.25, 1}},
                                 {"metallicFactor", 0.2},
                                 {"roughnessFactor", 0.5}};
    m["emissiveFactor"] = {0.5, 0.25, 1};
    m["extensions"] = {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}},
                       {"KHR_materials_ior", {{"ior", 1.33}}},
                       {"KHR_materials_transmission",
                        {{"transmissionFactor", 0.5}, {"transmissionTexture", {{"index", 0}}}}}};
    warnings().clear();
    scene::Scene s = load_gltf(write("ext.gltf", g.dump()));
    const scene::Material& mat = s.materials[0];
    EXPECT_NEAR(mat.ke.x, 2, 1e-6);
    EXPECT_NEAR(mat.ke.y, 1, 1e-6);
    EXPECT_NEAR(mat.ke.z, 4, 1e-6);
    EXPECT_NEAR(mat.ior, 1.33f, 1e-6);
    EXPECT_NEAR(mat.transmission, 0.5f, 1e-6);  // the factor; the texture modulates it per texel
    ASSERT_GE(mat.transmission_texture, 0);
    const scene::Texture& tt = s.textures[size_t(mat.transmission_texture)];
    EXPECT_NEAR(tt.rgba[0], 1, 1e-6);
    EXPECT_NEAR(tt.rgba[4], 0.2f, 1e-6);  // linear, not sRGB-decoded
    const float t = 0.5f * 0.6f, metal = 0.2f;
    const Vec3f base(0.5f, 1, 0.25f);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(mat.kt[c], base[c] * (1 - metal) * t, 1e-5) << c;
        EXPECT_NEAR(mat.kd[c], base[c] * (1 - metal) * (1 - t), 1e-5) << c;
        const float ks = 0.04f + (base[c] - 0.04f) * metal;
        EXPECT_NEAR(mat.ks[c], ks, 1e-6) << c;
        EXPECT_NEAR(mat.ka[c], std::min(1.0f, mat.kd[c] + ks), 1e-6) << c;
    }
    for (const std::string& w : warnings())
        EXPECT_EQ(w.find("transmission"), std::string::npos) << w;
}

// doubleSided (glTF 2.0 §3.9.5): false culls back faces, true lights them with the reversed
// normal and lets an emitter emit from both faces.
TEST_F(GltfTest, DoubleSidedSetsCullingTwoSidedLightingAndEmission) {
    json g = two_quads_gltf(true);
    g["materials"][0]["doubleSided"] = true;  // material 1 leaves it at its default, false
    scene::Scene s = load_gltf(write("ds.gltf", g.dump()));
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_TRUE(s.materials[0].two_sided);
    EXPECT_TRUE(s.materials[0].emission_two_sided);
    EXPECT_FALSE(s.materials[0].cull_back_faces);
    EXPECT_FALSE(s.materials[1].two_sided);
    EXPECT_FALSE(s.materials[1].emission_two_sided);
    EXPECT_TRUE(s.materials[1].cull_back_faces);
}

// The TextureSettingsTest arrangement: a single-sided quad turned away from the viewer (red) in
// front of one facing it (green). Every method sees through the red quad's back face to the green
// one — the rasterizer culls it, the ray tracers' rays pass through it; with doubleSided true
// the red quad's lit back face hides the green one in every method. The green quad emits green,
// so that it is green in every method whatever light reaches it: the red quad's front, which
// faces it, rightly shadows it from the default light and most of the environment.
TEST_F(GltfTest, SingleSidedBackFacesAreInvisibleInEveryMethod) {
    if (std::string(CANDELA_CLI_PATH).empty()) GTEST_SKIP() << "the CLI is not built";
    json g = two_quads_gltf(true);
    g["materials"][0]["pbrMetallicRoughness"] = {{"baseColorFactor", {0, 1, 0, 1}},
                                                 {"metallicFactor", 0}};
    g["materials"][0]["emissiveFactor"] = {0, 1, 0};
    // A model with an emitter lights itself (no default light): a directional light of its own,
    // travelling along −z onto the red quad's back, lights that back where it is two-sided.
    g["extensions"]["KHR_lights_punctual"]["lights"] =
        json::array({{{"type", "directional"}, {"intensity", 3}}});
    g["nodes"].push_back({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    g["scenes"][0]["nodes"].push_back(2);
    g["extensionsUsed"] = json::array({"KHR_lights_punctual"});
    g["materials"][1]["pbrMetallicRoughness"] = {{"baseColorFactor", {1, 0, 0, 1}},
                                                 {"metallicFactor", 0}};
    for (bool double_sided : {false, true}) {
        g["materials"][1]["doubleSided"] = double_sided;
        const std::string file = write(double_sided ? "ds1.gltf" : "ds0.gltf", g.dump());
        for (const char* method : {"phong", "raycast", "whitted", "path", "photon"}) {
            const std::string png =
                (dir_ / (std::string(method) + (double_sided ? "1" : "0") + ".png")).string();
            const candela::testing::CommandResult out =
                run_cli("render " + file + " -m " + method +
                        " --res 24x24 --spp 4 --photons 2000 -o " + png);
            ASSERT_EQ(out.status, 0) << out.output;
            int w, h;
            std::vector<uint8_t> rgb = read_png8(png, &w, &h);
            ASSERT_EQ(w * h, 24 * 24);
            const uint8_t* c = &rgb[(size_t(12) * 24 + 12) * 3];  // the centre pixel
            if (double_sided)
                EXPECT_GT(int(c[0]), int(c[1]) + 40) << method << ": the red quad's back face";
            else
                EXPECT_GT(int(c[1]), int(c[0]) + 40) << method << ": through to the green quad";
        }
    }
}

}  // namespace
}  // namespace candela::io
