#include "candela/io/obj.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "candela/core/error.h"
#include "candela/io/image.h"
#include "candela/io/load.h"
#include "support/file_fixture.h"

namespace candela::io {
namespace {

namespace fs = std::filesystem;

class ObjTest : public candela::testing::FileFixture {
protected:
    // Loads and expects an Error at line:col whose message contains `needle`.
    void expect_error(const std::string& path, int line, int col, const std::string& needle) {
        try {
            read_obj(path);
            ADD_FAILURE() << "no error for " << path;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(fs::path(path).filename().string()),
                      std::string::npos)
                << e.what();
            EXPECT_EQ(e.line(), line) << e.what();
            EXPECT_EQ(e.column(), col) << e.what();
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    }
};

// The asset, from the repository's assets/ or the shared folder beside it; "" when absent.
std::string asset(const std::string& rel) {
    for (const char* base :
         {CANDELA_SOURCE_DIR "/assets/", CANDELA_SOURCE_DIR "/../shared/assets/"}) {
        fs::path p = fs::path(base) / rel;
        if (fs::is_regular_file(p)) return p.string();
    }
    return "";
}

struct ObjCounts {
    size_t triangles = 0;
    std::set<std::string> used_materials;
};

// Counts triangles (an n-gon makes n − 2) and the materials that faces use, straight from the
// text, independently of the loader.
ObjCounts count_obj(const std::string& path) {
    ObjCounts c;
    std::ifstream in(path);
    std::string line, current;
    while (std::getline(in, line)) {
        std::istringstream ss(line);
        std::string k;
        ss >> k;
        if (k == "f") {
            size_t n = 0;
            std::string tok;
            while (ss >> tok) ++n;
            c.triangles += n - 2;
            c.used_materials.insert(current);
        } else if (k == "usemtl") {
            ss >> current;
        }
    }
    return c;
}

size_t count_newmtl(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    size_t n = 0;
    while (std::getline(in, line)) {
        std::istringstream ss(line);
        std::string k;
        ss >> k;
        n += k == "newmtl";
    }
    return n;
}

void check_cornell(const std::string& obj, const std::string& mtl) {
    ObjCounts want = count_obj(obj);
    ObjModel m = read_obj(obj);
    EXPECT_EQ(m.materials.size(), count_newmtl(mtl));
    EXPECT_EQ(m.meshes.size(), want.used_materials.size());
    size_t tris = 0;
    for (const scene::Mesh& mesh : m.meshes) tris += mesh.triangle_count();
    EXPECT_EQ(tris, want.triangles);
    for (size_t i = 0; i < m.meshes.size(); ++i)
        EXPECT_TRUE(want.used_materials.count(m.materials[m.mesh_material[i]].name));
}

TEST_F(ObjTest, CornellBoxTinyobjloader) {
    std::string obj = asset("cornell-box/tinyobjloader/cornell_box.obj");
    if (obj.empty()) GTEST_SKIP() << "asset missing";
    check_cornell(obj, asset("cornell-box/tinyobjloader/cornell_box.mtl"));
    ObjModel m = read_obj(obj);
    for (const scene::Material& mat : m.materials) {
        if (mat.name == "light") {
            EXPECT_EQ(mat.ka, Vec3f(20));
        }
    }
}

TEST_F(ObjTest, CornellBoxMcGuire) {
    std::string obj = asset("cornell-box/mcguire/CornellBox-Original.obj");
    if (obj.empty()) GTEST_SKIP() << "asset missing";
    check_cornell(obj, asset("cornell-box/mcguire/CornellBox-Original.mtl"));
    ObjModel m = read_obj(obj);
    bool found = false;
    for (const scene::Material& mat : m.materials) {
        if (mat.name != "leftWall") continue;
        found = true;
        EXPECT_NEAR(mat.kd.x, 0.63f, 1e-6);
        EXPECT_NEAR(mat.shininess, 10, 1e-6);
        EXPECT_NEAR(mat.ior, 1.5f, 1e-6);
        EXPECT_EQ(mat.illum, 2);
    }
    EXPECT_TRUE(found);
}

TEST_F(ObjTest, TriangulatesAndSplitsByMaterial) {
    write("m.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\n");
    std::string p = write("m.obj",
                          "mtllib m.mtl\n"
                          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
                          "usemtl a\nf 1 2 3 4\n"
                          "usemtl b\nf 1 2 5\n"
                          "usemtl a\nf 2 3 5\n");
    ObjModel m = read_obj(p);
    ASSERT_EQ(m.meshes.size(), 2u);
    EXPECT_EQ(m.materials[m.mesh_material[0]].name, "a");
    EXPECT_EQ(m.meshes[0].triangle_count(), 3u);
    EXPECT_EQ(m.meshes[1].triangle_count(), 1u);
    EXPECT_TRUE(warnings().empty());
}

TEST_F(ObjTest, NegativeIndicesAndStreams) {
    std::string p = write("n.obj",
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                          "f -3/-3/-1 -2/-2/-1 -1/-1/-1\n");
    ObjModel m = read_obj(p);
    ASSERT_EQ(m.meshes.size(), 1u);
    const scene::Mesh& mesh = m.meshes[0];
    ASSERT_EQ(mesh.uvs.size(), 3u);
    ASSERT_EQ(mesh.normals.size(), 3u);
    EXPECT_EQ(mesh.normals[0], (Vec3f{0, 0, 1}));
    EXPECT_EQ(m.materials[m.mesh_material[0]].name, "default");
}

TEST_F(ObjTest, OutOfRangeIndex) {
    std::string p = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n");
    expect_error(p, 5, 7, "vertex index 9 is out of range");
}

TEST_F(ObjTest, OutOfRangeNegativeIndex) {
    std::string p = write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 -3\nv 0 1 0\n");
    expect_error(p, 3, 7, "vertex index -3 is out of range");
}

TEST_F(ObjTest, OutOfRangeNormalIndex) {
    std::string p = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n");
    expect_error(p, 5, 16, "normal index 2 is out of range");
}

TEST_F(ObjTest, ZeroIndex) {
    std::string p = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    expect_error(p, 4, 3, "malformed vertex index \"0\"");
}

TEST_F(ObjTest, MalformedNumber) {
    std::string p = write("bad.obj", "v 0 0 0\nv 1 0.5x 0\n");
    expect_error(p, 2, 5, "malformed number \"0.5x\"");
}

TEST_F(ObjTest, OverflowingNumber) {
    std::string p = write("bad.obj", "v 0 0 1e999\n");
    expect_error(p, 1, 7, "malformed number \"1e999\"");
}

TEST_F(ObjTest, ShortVertexAndFace) {
    expect_error(write("a.obj", "v 0 0\n"), 1, 1, "\"v\" needs 3 numbers");
    expect_error(write("b.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"), 3, 1, "at least 3 vertices");
}

TEST_F(ObjTest, MalformedMtlNumber) {
    write("m.mtl", "newmtl a\n  Kd 1 zero 0\n");
    std::string p = write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    try {
        read_obj(p);
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("m.mtl:2:8"), std::string::npos) << e.what();
    }
}

TEST_F(ObjTest, MissingFile) {
    try {
        read_obj((dir_ / "nope.obj").string());
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("nope.obj"), std::string::npos);
    }
}

TEST_F(ObjTest, MissingMtlWarns) {
    std::string p =
        write("m.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    ObjModel m = read_obj(p);
    ASSERT_EQ(m.meshes.size(), 1u);
    EXPECT_EQ(m.materials[m.mesh_material[0]].name, "default");
    ASSERT_GE(warnings().size(), 1u);
    EXPECT_NE(warnings()[0].find("m.obj:1:8"), std::string::npos) << warnings()[0];
    EXPECT_NE(warnings()[0].find("gone.mtl"), std::string::npos);
}

TEST_F(ObjTest, DegenerateTrianglesRepairedWithOneWarning) {
    std::string p = write("d.obj",
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                          "f 1 2 3\nf 1 1 2\nf 1 2 4\nf 3 2 1\n");
    ObjModel m = read_obj(p);
    ASSERT_EQ(m.meshes.size(), 1u);
    EXPECT_EQ(m.meshes[0].triangle_count(), 2u);
    ASSERT_EQ(warnings().size(), 1u);
    EXPECT_NE(warnings()[0].find("removed 2 degenerate"), std::string::npos) << warnings()[0];
}

TEST_F(ObjTest, MissingNormalsAreRepaired) {
    std::string p = write("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3\n");
    ObjModel m = read_obj(p);
    ASSERT_EQ(warnings().size(), 1u);
    EXPECT_NE(warnings()[0].find("replaced 1 bad normal"), std::string::npos) << warnings()[0];
    for (Vec3f n : m.meshes[0].normals) EXPECT_NEAR(n.z, 1, 1e-6);
}

TEST_F(ObjTest, MtlMappingRules) {
    write("sub/m.mtl",
          "newmtl shiny\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6\nKs 1 1 1\nKe 0 0 2\nNs 500\nNi 1.33\n"
          "Tr 0.25\nillum 3\nmap_Kd tex/t.png\n"
          "newmtl glass\nTf 0.9 0.8 0.7\nd 0.5\nillum 7\nNs 1000\n");
    fs::create_directories(dir_ / "sub/tex");
    write_png((dir_ / "sub/tex/t.png").string(), 1, 1, {255, 0, 0});
    std::string p = write("m.obj",
                          "mtllib sub/m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                          "usemtl shiny\nf 1 2 3\nusemtl glass\nf 1 2 3\n");
    ObjModel m = read_obj(p);
    ASSERT_EQ(m.materials.size(), 2u);
    const scene::Material& s = m.materials[0];
    EXPECT_EQ(s.ka, (Vec3f{0.1f, 0.2f, 0.3f}));
    EXPECT_EQ(s.kd, (Vec3f{0.4f, 0.5f, 0.6f}));
    EXPECT_EQ(s.ke, (Vec3f{0, 0, 2}));
    EXPECT_EQ(s.shininess, 128);
    EXPECT_NEAR(s.ior, 1.33f, 1e-6);
    EXPECT_NEAR(s.alpha, 0.75f, 1e-6);
    EXPECT_EQ(s.illum, 3);
    EXPECT_EQ(s.kr, (Vec3f{1, 1, 1}));
    ASSERT_EQ(s.diffuse_texture, 0);
    EXPECT_EQ(fs::path(m.texture_paths[0]), (dir_ / "sub/tex/t.png").lexically_normal());
    const scene::Material& g = m.materials[1];
    EXPECT_NEAR(g.alpha, 0.5f, 1e-6);
    EXPECT_NEAR(g.kt.y, 0.8f, 1e-6);
    // One warning for the two clamped shininesses.
    size_t clamp_warnings = 0;
    for (const std::string& w : warnings())
        clamp_warnings += w.find("clamped to 128") != std::string::npos;
    EXPECT_EQ(clamp_warnings, 1u);
    EXPECT_NE(warnings()[0].find("2 materials"), std::string::npos) << warnings()[0];

    // Textures are shared when two models use the same file.
    scene::Scene scene;
    add_obj(scene, m);
    add_obj(scene, m);
    EXPECT_EQ(scene.textures.size(), 1u);
    EXPECT_EQ(scene.materials.size(), 4u);
    EXPECT_EQ(scene.shapes.size(), 4u);
    EXPECT_EQ(scene.materials[2].diffuse_texture, 0);
}

TEST_F(ObjTest, LoadSceneGivesBareObjACameraAndLight) {
    std::string p = write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    scene::Scene s = load_scene(p);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.lights[0].type, scene::LightType::kDirectional);
    EXPECT_EQ(s.lights[0].diffuse, Vec3f(1));
    EXPECT_LT(s.lights[0].direction.z, 0);  // travels away from the viewer, into the scene
    EXPECT_LT(s.lights[0].direction.y, 0);  // from above
    EXPECT_EQ(s.global_ambient, Vec3f(0.2f));
    EXPECT_EQ(s.shapes.size(), 1u);
    scene::Camera want = scene::frame_bounds(s.world_bounds());
    EXPECT_EQ(s.camera.position, want.position);
    EXPECT_EQ(s.camera.look_at, want.look_at);
}

// A bare model with an emitter lights itself: no default light; one stand-in for the local
// methods at the emitter's centroid, facing its front (counter-clockwise) side, with the GL
// intensity of a small Lambertian emitter, ke·A/π, and inverse-square falloff.
TEST_F(ObjTest, BareObjWithAnEmitterGetsAStandInInsteadOfTheDefaultLight) {
    write("m.mtl", "newmtl lamp\nKd 0 0 0\nKe 2 4 8\nnewmtl wall\nKd 0.5 0.5 0.5\n");
    // A 0.5 × 0.25 lamp at y = 1 wound clockwise seen from above: its front faces down.
    const std::string p = write(
        "m.obj",
        "mtllib m.mtl\nv 0 1 0\nv 0 1 0.25\nv 0.5 1 0.25\nv 0.5 1 0\n"
        "v -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\n"
        "usemtl lamp\nf 1 4 3 2\nusemtl wall\nf 5 6 7 8\n");
    const scene::Scene s = load_scene(p);
    ASSERT_EQ(s.lights.size(), 1u);
    const scene::Light& l = s.lights[0];
    EXPECT_EQ(l.type, scene::LightType::kArea);
    EXPECT_TRUE(l.stand_in);
    ASSERT_GE(l.shape, 0);
    EXPECT_EQ(s.materials[size_t(s.shapes[size_t(l.shape)].material)].name, "lamp");
    EXPECT_NEAR(l.position.x, 0.25f, 1e-6f);
    EXPECT_NEAR(l.position.y, 1.0f, 1e-6f);
    EXPECT_NEAR(l.position.z, 0.125f, 1e-6f);
    const Vec3f n = cross(l.u, l.v);
    EXPECT_NEAR(length(n), 0.125f, 1e-6f);  // the emitter's area
    EXPECT_NEAR(n.y / length(n), -1.0f, 1e-6f);
    EXPECT_FALSE(l.two_sided);
    const float kPi = 3.14159265f;
    EXPECT_NEAR(l.diffuse.z, 8 * 0.125f / kPi, 1e-6f);
    EXPECT_EQ(l.specular, l.diffuse);
    EXPECT_EQ(l.kc, 0.0f);
    EXPECT_EQ(l.kq, 1.0f);
}

// A file with no faces — random bytes named .obj, or vertices alone — is an error naming it.
TEST_F(ObjTest, NoFacesIsAnError) {
    std::string bytes;
    uint32_t x = 12345;
    for (int i = 0; i < 4096; ++i) {
        x = x * 1664525u + 1013904223u;
        bytes.push_back(char(x >> 24));
    }
    for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
             {"random.obj", bytes},
             {"points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
             {"flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"}}) {
        SCOPED_TRACE(name);
        const std::string p = write(name, text);
        try {
            load_scene(p);
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
        }
    }
}

TEST_F(ObjTest, LoadSceneRejectsUnknownExtension) {
    std::string p = write("scene.xml", "<scene/>");
    try {
        load_scene(p);
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("scene.xml"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find(".xml"), std::string::npos);
    }
}

}  // namespace
}  // namespace candela::io
