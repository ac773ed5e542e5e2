#include "candela/io/scene_json.h"

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "candela/app/methods.h"
#include "candela/core/error.h"
#include "candela/io/image.h"
#include "candela/io/load.h"
#include "support/file_fixture.h"

namespace candela::io {
namespace {

namespace fs = std::filesystem;

class SceneJson : public candela::testing::FileFixture {
protected:
    // `marked` is a scene with one '@' where the error must point; the '@' is removed, the scene
    // written to scene.json and loaded, and the Error checked for file:line:col and `needle`.
    void expect_error(const std::string& marked, const std::string& needle,
                      const std::vector<std::string>& methods = app::method_names()) {
        size_t at = marked.find('@');
        ASSERT_NE(at, std::string::npos);
        int line = 1, col = 1;
        for (size_t i = 0; i < at; ++i) {
            if (marked[i] == '\n') {
                ++line;
                col = 1;
            } else if ((static_cast<unsigned char>(marked[i]) & 0xC0) != 0x80) {
                ++col;  // columns count UTF-8 characters
            }
        }
        std::string text = marked.substr(0, at) + marked.substr(at + 1);
        std::string path = write("scene.json", text);
        try {
            read_scene_json(path, methods);
            ADD_FAILURE() << "no error for:\n" << text;
        } catch (const Error& e) {
            std::string want =
                "scene.json:" + std::to_string(line) + ":" + std::to_string(col) + ": ";
            std::string what = e.what();
            EXPECT_NE(what.find(want), std::string::npos) << "want " << want << ", got " << what;
            EXPECT_EQ(e.line(), line) << what;
            EXPECT_EQ(e.column(), col) << what;
            EXPECT_NE(what.find(needle), std::string::npos)
                << "want \"" << needle << "\" in " << what;
        }
    }
};

// ---- syntax and top level ----

TEST_F(SceneJson, SyntaxErrorHasLineAndColumn) {
    expect_error("{\"version\": 1,\n  \"camera\": {\"fov\": 45,@, }}", "JSON syntax error");
}

TEST_F(SceneJson, SyntaxErrorUnterminated) {
    expect_error("{\"version\": 1,\n  \"camera\": {\"fov\": 4@x}}", "JSON syntax error");
}

TEST_F(SceneJson, MissingVersion) {
    expect_error("\n  @{\"camera\": {}}", "missing the required key \"version\"");
}

TEST_F(SceneJson, UnsupportedVersion) {
    expect_error("{\"version\": @2}", "unsupported scene version 2");
}

TEST_F(SceneJson, UnknownTopLevelKeySuggests) {
    expect_error("{\"version\": 1,\n @\"shape\": []}",
                 "unknown key \"shape\" in the top level (did you mean \"shapes\"?)");
}

TEST_F(SceneJson, DuplicateKey) {
    expect_error("{\"version\": 1, \"camera\": {\"fov\": 30,\n    @\"fov\": 40}}",
                 "duplicate key \"fov\" in camera");
}

TEST_F(SceneJson, MissingFile) {
    try {
        read_scene_json((dir_ / "nothere.json").string());
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("nothere.json"), std::string::npos);
    }
}

// ---- camera ----

TEST_F(SceneJson, FovWrongType) {
    expect_error("{\"version\": 1,\n \"camera\": {\"fov\": @\"wide\"}}",
                 "camera.fov must be a number, got \"wide\"");
}

TEST_F(SceneJson, FovOutOfRange) {
    expect_error("{\"version\": 1,\n \"camera\": {\n   \"fov\": @200}}",
                 "camera.fov must be a number in (0, 180), got 200");
    expect_error("{\"version\": 1, \"camera\": {\"fov\": @0}}",
                 "camera.fov must be a number in (0, 180)");
}

TEST_F(SceneJson, NumberOverflowingToInfinity) {
    expect_error("{\"version\": 1,\n \"camera\": {\"position\": [0, @1e999, 0]}}",
                 "camera.position[1] must be a finite number, got 1e999");
}

TEST_F(SceneJson, OrthographicKeysAreTypeSpecific) {
    expect_error("{\"version\": 1, \"camera\": {\"type\": \"orthographic\", @\"fov\": 30}}",
                 "unknown key \"fov\" in camera");
    expect_error("{\"version\": 1, \"camera\": {@\"height\": 3}}",
                 "unknown key \"height\" in camera");
}

TEST_F(SceneJson, CameraUpParallelToView) {
    expect_error(
        "{\"version\": 1, \"camera\": {\"position\": [0, 5, 0], \"look_at\": [0, 0, 0],\n"
        "  \"up\": @[0, 1, 0]}}",
        "camera.up must not be parallel");
}

TEST_F(SceneJson, CameraFarBeforeNear) {
    expect_error("{\"version\": 1, \"camera\": {\"near\": 5, \"far\": @2}}",
                 "camera.far must be greater");
}

// ---- render ----

TEST_F(SceneJson, ResolutionMustBeInteger) {
    expect_error("{\"version\": 1, \"render\": {\"width\": @640.5}}",
                 "render.width must be an integer in [1, 32768], got 640.5");
}

TEST_F(SceneJson, ResolutionOutOfRange) {
    expect_error("{\"version\": 1, \"render\": {\"height\": @40000}}",
                 "render.height must be an integer in [1, 32768]");
    expect_error("{\"version\": 1, \"render\": {\"width\": @0}}",
                 "render.width must be an integer");
    expect_error("{\"version\": 1, \"render\": {\"width\": @-3}}",
                 "render.width must be an integer");
}

TEST_F(SceneJson, UnknownMethodSuggests) {
    expect_error("{\"version\": 1, \"render\": {\"method\": @\"phomg\"}}",
                 "render.method must be one of flat, gouraud, phong, raycast, whitted, path, "
                 "photon, sppm, radiosity, got \"phomg\" (did you mean \"phong\"?)");
}

TEST_F(SceneJson, MethodListComesFromCaller) {
    expect_error("{\"version\": 1, \"render\": {\"method\": @\"phong\"}}",
                 "render.method must be one of flat, gouraud", {"flat", "gouraud"});
}

TEST_F(SceneJson, BadEnumValue) {
    expect_error("{\"version\": 1, \"render\": {\"normals\": @\"smooth\"}}",
                 "render.normals must be one of file, face, average, area, angle");
}

TEST_F(SceneJson, BadBoolean) {
    expect_error("{\"version\": 1, \"render\": {\"mipmaps\": @1}}",
                 "render.mipmaps must be true or false");
}

// ---- materials ----

TEST_F(SceneJson, UnknownMaterialKeySuggests) {
    expect_error("{\"version\": 1, \"materials\": [\n  {\"name\": \"a\", @\"kdd\": 0.5}]}",
                 "unknown key \"kdd\" in materials[0] (did you mean \"kd\"?)");
}

TEST_F(SceneJson, UnknownKeySuggestsThroughSynonyms) {
    expect_error(
        "{\"version\": 1, \"materials\": [\n  {\"name\": \"a\", @\"difuse\": 0.5}]}",
        "unknown key \"difuse\" in materials[0] (did you mean \"diffuse\"? that is \"kd\" here)");
}

TEST_F(SceneJson, NegativeColourCoefficient) {
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"kd\": [0.5, @-1, 0]}]}",
                 "materials[0].kd[1] must be >= 0");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"ks\": @-0.5}]}",
                 "materials[0].ks must be a colour");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"ka\": @[1, 2]}]}",
                 "materials[0].ka must be a colour");
    // An array is quoted as written, and no more of the text after it.
    try {
        parse_scene_json(
            "{\"version\": 1, \"materials\": [{\"name\": \"a\", \"ka\": [1, \"]\", [2], 3]}]}",
            "s.json");
        ADD_FAILURE();
    } catch (const Error& e) {
        const std::string m = e.what(), tail = "got [1, \"]\", [2], 3]";
        EXPECT_EQ(m.substr(m.size() - std::min(m.size(), tail.size())), tail) << m;
    }
}

TEST_F(SceneJson, ShininessOutOfRange) {
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"shininess\": @200}]}",
                 "materials[0].shininess must be a number in [0, 128], got 200");
}

TEST_F(SceneJson, MaterialNeedsName) {
    expect_error("{\"version\": 1, \"materials\": [@{\"kd\": 1}]}",
                 "materials[0] is missing the required key \"name\"");
}

TEST_F(SceneJson, DuplicateMaterialName) {
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\"}, {\"name\": @\"a\"}]}",
                 "already defined");
}

TEST_F(SceneJson, MissingBackMaterialSuggests) {
    expect_error(
        "{\"version\": 1, \"materials\": [{\"name\": \"front\", \"back\": @\"bak\"},\n"
        "  {\"name\": \"back\"}]}",
        "materials[0].back: no material named \"bak\" (did you mean \"back\"?)");
}

TEST_F(SceneJson, MissingTextureNamesSceneLineAndTexture) {
    expect_error(
        "{\"version\": 1, \"materials\": [\n {\"name\": \"a\", \"diffuse_texture\": "
        "@\"img/nope.png\"}]}",
        "img/nope.png\" not found");
}

// ---- shapes ----

TEST_F(SceneJson, MissingMaterialReferenceSuggests) {
    expect_error(
        "{\"version\": 1, \"materials\": [{\"name\": \"white\"}],\n"
        " \"shapes\": [{\"type\": \"sphere\", \"material\": @\"whte\"}]}",
        "shapes[0].material: no material named \"whte\" (did you mean \"white\"?)");
}

TEST_F(SceneJson, UnknownShapeTypeSuggests) {
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": @\"spher\"}]}",
                 "shapes[0].type must be one of mesh, sphere, quad, plane, box, cylinder, cone, "
                 "paraboloid, hyperboloid, ellipsoid, disk, polygon, bezier, teapot, gltf, "
                 "got \"spher\" (did you mean \"sphere\"?)");
}

TEST_F(SceneJson, ShapeKeysAreTypeSpecific) {
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"sphere\", @\"u\": [1, 0, 0]}]}",
                 "unknown key \"u\" in shapes[0]");
}

TEST_F(SceneJson, InlineIndexOutOfRange) {
    expect_error(
        "{\"version\": 1, \"shapes\": [{\"type\": \"mesh\",\n"
        "  \"positions\": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],\n"
        "  \"indices\": [0, 1, @3]}]}",
        "shapes[0].indices[2] must be an integer in [0, 2], got 3");
}

TEST_F(SceneJson, InlineNormalsCountMismatch) {
    expect_error(
        "{\"version\": 1, \"shapes\": [{\"type\": \"mesh\", \"positions\": [[0, 0, 0]],\n"
        "  \"indices\": [], \"normals\": @[]}]}",
        "shapes[0].normals must have one normal per position");
}

TEST_F(SceneJson, MeshNeedsFileOrPositions) {
    expect_error("{\"version\": 1, \"shapes\": [@{\"type\": \"mesh\"}]}",
                 "either \"file\" or \"positions\"");
}

TEST_F(SceneJson, MissingMeshFile) {
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"mesh\", \"file\": @\"gone.obj\"}]}",
                 "gone.obj\" not found");
}

TEST_F(SceneJson, ObjErrorsNameTheObj) {
    write("bad.obj", "v 0 0 0\nf 1 2 3\n");
    try {
        read_scene_json(
            write("scene.json",
                  "{\"version\": 1, \"shapes\": [{\"type\": \"mesh\", \"file\": \"bad.obj\"}]}"));
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.obj:2:5"), std::string::npos) << e.what();
    }
}

TEST_F(SceneJson, BoxMinAboveMax) {
    expect_error(
        "{\"version\": 1, \"shapes\": [{\"type\": \"box\", \"min\": [0, 0, 0], \"max\": @[1, -1, "
        "1]}]}",
        "shapes[0].max must be greater than min");
}

TEST_F(SceneJson, SphereRadiusPositive) {
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"sphere\", \"radius\": @0}]}",
                 "shapes[0].radius must be a number > 0");
}

TEST_F(SceneJson, SingularTransform) {
    expect_error(
        "{\"version\": 1, \"shapes\": [{\"type\": \"sphere\",\n"
        "  \"transform\": [{\"translate\": [1, 2, 3]}, {\"scale\": @[1, 0, 1]}]}]}",
        "shapes[0].transform[1].scale must not be zero");
}

TEST_F(SceneJson, UnknownTransformOpSuggests) {
    expect_error(
        "{\"version\": 1, \"shapes\": [{\"type\": \"sphere\",\n"
        "  \"transform\": [{@\"rotat\": {\"angle\": 3, \"axis\": [0, 1, 0]}}]}]}",
        "unknown key \"rotat\" in shapes[0].transform[0] (did you mean \"rotate\"?)");
}

TEST_F(SceneJson, RotateAxisZero) {
    expect_error(
        "{\"version\": 1, \"shapes\": [{\"type\": \"sphere\",\n"
        "  \"transform\": [{\"rotate\": {\"angle\": 3, \"axis\": @[0, 0, 0]}}]}]}",
        "shapes[0].transform[0].rotate.axis must be a non-zero vector");
}

TEST_F(SceneJson, MatrixNeeds16Numbers) {
    expect_error(
        "{\"version\": 1, \"shapes\": [{\"type\": \"sphere\",\n"
        "  \"transform\": [{\"matrix\": @[1, 0, 0]}]}]}",
        "shapes[0].transform[0].matrix must be an array of 16 numbers");
}

// ---- lights ----

TEST_F(SceneJson, SpotCutoffOutOfRange) {
    expect_error("{\"version\": 1, \"lights\": [{\"type\": \"spot\", \"cutoff\": @120}]}",
                 "lights[0].cutoff must be a number in [0, 90] or exactly 180, got 120");
}

TEST_F(SceneJson, SpotExponentOutOfRange) {
    expect_error("{\"version\": 1, \"lights\": [{\"type\": \"spot\", \"exponent\": @200}]}",
                 "lights[0].exponent must be a number in [0, 128]");
}

TEST_F(SceneJson, LightKeysAreTypeSpecific) {
    expect_error("{\"version\": 1, \"lights\": [{\"type\": \"point\", @\"cutof\": 30}]}",
                 "unknown key \"cutof\" in lights[0]");
    expect_error(
        "{\"version\": 1, \"lights\": [{\"type\": \"directional\", @\"position\": [0, 1, 0]}]}",
        "unknown key \"position\" in lights[0]");
}

TEST_F(SceneJson, ColorConflictsWithDiffuse) {
    expect_error(
        "{\"version\": 1, \"lights\": [{\"type\": \"point\", \"color\": 1, @\"diffuse\": 1}]}",
        "lights[0].diffuse: give either color/intensity or diffuse/specular");
}

TEST_F(SceneJson, NegativeIntensity) {
    expect_error("{\"version\": 1, \"lights\": [{\"type\": \"point\", \"intensity\": @-2}]}",
                 "lights[0].intensity must be a number >= 0");
}

TEST_F(SceneJson, AttenuationAllZero) {
    expect_error(
        "{\"version\": 1, \"lights\": [{\"type\": \"point\",\n"
        " \"attenuation\": @{\"constant\": 0}}]}",
        "lights[0].attenuation must not be all zero");
}

TEST_F(SceneJson, AreaLightNeedsEmission) {
    expect_error("{\"version\": 1, \"lights\": [@{\"type\": \"area\"}]}",
                 "lights[0] is missing the required key \"emission\"");
}

TEST_F(SceneJson, LightNeedsType) {
    expect_error("{\"version\": 1, \"lights\": [@{\"position\": [0, 1, 0]}]}",
                 "lights[0] is missing the required key \"type\"");
}

// ---- fog ----

TEST_F(SceneJson, FogModeUnknown) {
    expect_error("{\"version\": 1, \"fog\": {\"mode\": @\"exp3\"}}",
                 "fog.mode must be one of none, linear, exp, exp2");
}

TEST_F(SceneJson, FogNegativeDensity) {
    expect_error("{\"version\": 1, \"fog\": {\"mode\": \"exp\", \"density\": @-1}}",
                 "fog.density must be a number >= 0");
}

// ---- every feature, read back ----

// The physical face of materials (trace/bsdf/): every key read back, presets, defaults.
TEST_F(SceneJson, RoundTripOfPhysicalMaterials) {
    // A MERL table of zeros, 90 × 90 × 180 × 3 doubles after its three dimensions.
    std::string merl(12 + size_t(90 * 90 * 180) * 3 * sizeof(double), '\0');
    const int32_t dims[3] = {90, 90, 180};
    std::memcpy(merl.data(), dims, sizeof dims);
    write("brdf/alum.binary", merl);
    std::string path = write("scene.json", R"({
  "version": 1,
  "materials": [
    {"name": "mr", "model": "metallic-roughness", "base_color": [0.9, 0.5, 0.1],
     "metallic": 0.25, "roughness": 0.75, "transmission": 0.5, "ior": 1.4},
    {"name": "metal", "model": "conductor", "eta": [0.2, 0.9, 1.1], "k": [3.9, 2.4, 2.1],
     "roughness": 0},
    {"name": "copper", "conductor": "copper", "roughness": 0.3},
    {"name": "glass", "model": "dielectric", "ior": 1.5, "roughness": 0.2},
    {"name": "merl", "measured": "brdf/alum.binary"},
    {"name": "classic", "kd": 0.5, "model": "blinn-phong"},
    {"name": "plain", "kd": 0.5},
    {"name": "grey-metal", "model": "conductor", "eta": 1.7, "k": 2}
  ]
})");
    scene::Scene s = read_scene_json(path);
    ASSERT_EQ(s.materials.size(), 8u);
    const scene::Material& mr = s.materials[0];
    EXPECT_EQ(mr.model, scene::BsdfModel::kMetallicRoughness);
    EXPECT_EQ(mr.base_color, (Vec3f{0.9f, 0.5f, 0.1f}));
    EXPECT_EQ(mr.metallic, 0.25f);
    EXPECT_EQ(mr.roughness, 0.75f);
    EXPECT_EQ(mr.transmission, 0.5f);
    EXPECT_EQ(mr.ior, 1.4f);
    EXPECT_EQ(s.materials[1].model, scene::BsdfModel::kConductor);
    EXPECT_EQ(s.materials[1].eta, (Vec3f{0.2f, 0.9f, 1.1f}));
    EXPECT_EQ(s.materials[1].k, (Vec3f{3.9f, 2.4f, 2.1f}));
    EXPECT_EQ(s.materials[1].roughness, 0);
    // A preset fills eta and k (and the model, when none is given).
    EXPECT_EQ(s.materials[2].model, scene::BsdfModel::kConductor);
    EXPECT_NEAR(s.materials[2].eta.x, 0.2004f, 1e-3f);
    EXPECT_NEAR(s.materials[2].k.x, 3.913f, 1e-3f);
    EXPECT_EQ(s.materials[3].model, scene::BsdfModel::kDielectric);
    EXPECT_EQ(s.materials[3].roughness, 0.2f);
    EXPECT_EQ(s.materials[3].ior, 1.5f);
    EXPECT_EQ(s.materials[4].model, scene::BsdfModel::kMeasured);
    EXPECT_EQ(s.materials[4].measured, (dir_ / "brdf/alum.binary").string());
    // The loader read the table into the scene (no renderer opens files).
    ASSERT_EQ(s.measured_brdfs.size(), 1u);
    EXPECT_EQ(s.materials[4].measured_brdf, 0);
    EXPECT_EQ(s.measured_brdfs[0].raw.size(), size_t(90 * 90 * 180) * 3);
    EXPECT_EQ(s.materials[5].model, scene::BsdfModel::kBlinnPhong);
    EXPECT_EQ(s.materials[6].model, scene::BsdfModel::kAuto);
    EXPECT_EQ(s.materials[6].roughness, 0.5f);  // scene.h's defaults
    EXPECT_EQ(s.materials[7].eta, Vec3f(1.7f));
    EXPECT_EQ(s.materials[7].k, Vec3f(2));
}

TEST_F(SceneJson, PhysicalMaterialErrors) {
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"model\": @\"ggx\"}]}",
                 "materials[0].model must be one of auto, lambert, phong");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"roughness\": @1.5}]}",
                 "materials[0].roughness must be a number in [0, 1]");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"metallic\": @-0.1}]}",
                 "materials[0].metallic must be a number in [0, 1]");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"eta\": @0}]}",
                 "materials[0].eta must be a number > 0");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"conductor\": @\"gld\"}]}",
                 "did you mean \"gold\"");
    expect_error(
        "{\"version\": 1,\n \"materials\": [{\"name\": \"a\", \"measured\": @\"nope.binary\"}]}",
        "measured BRDF file");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", @\"model\": \"measured\"}]}",
                 "needs a \"measured\" file");
}

TEST_F(SceneJson, RoundTripOfEveryFeature) {
    write_png((dir_ / "tex.png").string(), 2, 1, {255, 255, 255, 0, 0, 0});
    write("m.mtl", "newmtl objmat\nKd 0.1 0.2 0.3\nmap_Kd tex.png\n");
    write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl objmat\nf 1 2 3\n");
    std::string path = write("scene.json", R"({
  "version": 1,
  "camera": {"type": "perspective", "position": [0, 1, 5], "look_at": [0, 1, 0],
             "up": [0, 1, 0], "fov": 40, "aspect": 1.5, "near": 0.5, "far": 50},
  "global_ambient": 0.1,
  "background": [0.1, 0.2, 0.3],
  "materials": [
    {"name": "white", "ka": 0.1, "kd": [0.8, 0.7, 0.6], "ks": [0.5, 0.5, 0.5], "ke": 0,
     "shininess": 32, "alpha": 0.9, "kr": 0.2, "kt": [0.1, 0.2, 0.3], "ior": 1.5, "illum": 3,
     "two_sided": true, "back": "red", "diffuse_texture": "tex.png"},
    {"name": "red", "kd": [0.8, 0.1, 0.1], "diffuse_texture": "./tex.png"}
  ],
  "lights": [
    {"type": "point", "position": [0, 4, 0], "ambient": 0.05, "diffuse": [1, 0.9, 0.8],
     "specular": 0.5, "attenuation": {"constant": 1, "linear": 0.1, "quadratic": 0.01}},
    {"type": "directional", "direction": [0, -2, 0], "color": [1, 0.5, 0.25], "intensity": 2},
    {"type": "spot", "position": [1, 3, 1], "direction": [0, -1, 0], "cutoff": 30,
     "exponent": 8, "color": 1},
    {"type": "area", "position": [0, 3.9, 0], "u": [0.5, 0, 0], "v": [0, 0, 0.5],
     "emission": [10, 10, 10], "intensity": 3}
  ],
  "shapes": [
    {"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "white",
     "transform": [{"translate": [1, 0, 0]}, {"rotate": {"angle": 90, "axis": [0, 1, 0]}},
                   {"scale": 2}]},
    {"type": "quad", "center": [0, 0, 1], "u": [1, 0, 0], "v": [0, 0, -1], "material": "red"},
    {"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "size": [4, 2]},
    {"type": "box", "min": [-1, -1, -1], "max": [1, 2, 3],
     "transform": [{"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1]}]},
    {"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "indices": [0, 1, 2],
     "normals": [[0, 0, 1], [0, 0, 1], [0, 0, 1]], "uvs": [[0, 0], [1, 0], [0, 1]],
     "material": "red"},
    {"type": "mesh", "file": "m.obj", "transform": [{"scale": [1, 2, 3]}]},
    {"type": "mesh", "file": "m.obj", "material": "white"}
  ],
  "fog": {"mode": "linear", "color": 0.5, "density": 0.3, "start": 1, "end": 10},
  "render": {"method": "gouraud", "width": 320, "height": 200, "spp": 4, "seed": 7,
             "highlight": "phong", "local_viewer": true, "two_sided_lighting": true,
             "flat_color_at": "centroid", "normals": "area", "crease_angle": 60,
             "fog_per_vertex": true, "cull_back_faces": true, "mipmaps": false,
             "exposure": 2, "tonemap": "aces"}
})");
    scene::Scene s = read_scene_json(path);
    EXPECT_TRUE(warnings().empty()) << warnings()[0];
    EXPECT_EQ(s.version, 1);
    EXPECT_EQ(s.source_path, path);
    // camera
    EXPECT_EQ(s.camera.projection, scene::Camera::Projection::kPerspective);
    EXPECT_EQ(s.camera.position, (Vec3f{0, 1, 5}));
    EXPECT_EQ(s.camera.look_at, (Vec3f{0, 1, 0}));
    EXPECT_EQ(s.camera.up, (Vec3f{0, 1, 0}));
    EXPECT_EQ(s.camera.fov_y_deg, 40);
    EXPECT_EQ(s.camera.aspect, 1.5f);
    EXPECT_EQ(s.camera.z_near, 0.5f);
    EXPECT_EQ(s.camera.z_far, 50);
    EXPECT_EQ(s.global_ambient, Vec3f(0.1f));
    EXPECT_EQ(s.background, (Vec3f{0.1f, 0.2f, 0.3f}));
    // materials: white, red, default (plane, box), objmat (first m.obj), area_light_3
    ASSERT_EQ(s.materials.size(), 5u);
    const scene::Material& w = s.materials[0];
    EXPECT_EQ(w.name, "white");
    EXPECT_EQ(w.ka, Vec3f(0.1f));
    EXPECT_EQ(w.kd, (Vec3f{0.8f, 0.7f, 0.6f}));
    EXPECT_EQ(w.ks, Vec3f(0.5f));
    EXPECT_EQ(w.ke, Vec3f(0));
    EXPECT_EQ(w.shininess, 32);
    EXPECT_EQ(w.alpha, 0.9f);
    EXPECT_EQ(w.kr, Vec3f(0.2f));
    EXPECT_EQ(w.kt, (Vec3f{0.1f, 0.2f, 0.3f}));
    EXPECT_EQ(w.ior, 1.5f);
    EXPECT_EQ(w.illum, 3);
    EXPECT_TRUE(w.two_sided);
    EXPECT_EQ(w.back, 1);
    EXPECT_EQ(w.diffuse_texture, 0);
    EXPECT_EQ(s.materials[1].name, "red");
    EXPECT_EQ(s.materials[1].back, -1);
    EXPECT_EQ(s.materials[1].diffuse_texture, 0);  // same file, one texture
    EXPECT_EQ(s.materials[2].name, "default");
    EXPECT_EQ(s.materials[3].name, "objmat");
    EXPECT_EQ(s.materials[3].diffuse_texture, 0);  // the OBJ's texture is the same file too
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].width, 2);
    EXPECT_EQ(s.textures[0].height, 1);
    // lights
    ASSERT_EQ(s.lights.size(), 4u);
    const scene::Light& p = s.lights[0];
    EXPECT_EQ(p.type, scene::LightType::kPoint);
    EXPECT_EQ(p.position, (Vec3f{0, 4, 0}));
    EXPECT_EQ(p.ambient, Vec3f(0.05f));
    EXPECT_EQ(p.diffuse, (Vec3f{1, 0.9f, 0.8f}));
    EXPECT_EQ(p.specular, Vec3f(0.5f));
    EXPECT_EQ(p.kc, 1);
    EXPECT_EQ(p.kl, 0.1f);
    EXPECT_EQ(p.kq, 0.01f);
    const scene::Light& d = s.lights[1];
    EXPECT_EQ(d.type, scene::LightType::kDirectional);
    EXPECT_EQ(d.direction, (Vec3f{0, -1, 0}));
    EXPECT_EQ(d.diffuse, (Vec3f{2, 1, 0.5f}));
    EXPECT_EQ(d.specular, (Vec3f{2, 1, 0.5f}));
    const scene::Light& sp = s.lights[2];
    EXPECT_EQ(sp.type, scene::LightType::kSpot);
    EXPECT_EQ(sp.spot_direction, (Vec3f{0, -1, 0}));
    EXPECT_EQ(sp.spot_cutoff_deg, 30);
    EXPECT_EQ(sp.spot_exponent, 8);
    EXPECT_EQ(sp.diffuse, Vec3f(1));
    const scene::Light& a = s.lights[3];
    EXPECT_EQ(a.type, scene::LightType::kArea);
    EXPECT_EQ(a.position, (Vec3f{0, 3.9f, 0}));
    EXPECT_EQ(a.u, (Vec3f{0.5f, 0, 0}));
    EXPECT_EQ(a.v, (Vec3f{0, 0, 0.5f}));
    EXPECT_EQ(a.emission, Vec3f(10));
    EXPECT_EQ(a.diffuse, Vec3f(3));
    // shapes
    ASSERT_EQ(s.shapes.size(), 8u);
    const scene::Shape& sph = s.shapes[0];
    EXPECT_EQ(sph.type, scene::ShapeType::kSphere);
    EXPECT_EQ(sph.center, (Vec3f{0, 1, 0}));
    EXPECT_EQ(sph.radius, 0.5f);
    EXPECT_EQ(sph.material, 0);
    // GL call order: translate · rotate · scale, so (1,0,0) → (2,0,0) → (0,0,−2) → (1,0,−2).
    Vec3f moved = transform_point(sph.world_from_object, Vec3f{1, 0, 0});
    EXPECT_NEAR(moved.x, 1, 1e-5);
    EXPECT_NEAR(moved.y, 0, 1e-5);
    EXPECT_NEAR(moved.z, -2, 1e-5);
    const scene::Shape& quad = s.shapes[1];
    EXPECT_EQ(quad.type, scene::ShapeType::kQuad);
    EXPECT_EQ(quad.center, (Vec3f{0, 0, 1}));
    EXPECT_EQ(quad.u, (Vec3f{1, 0, 0}));
    EXPECT_EQ(quad.v, (Vec3f{0, 0, -1}));
    EXPECT_EQ(quad.material, 1);
    const scene::Shape& plane = s.shapes[2];
    EXPECT_EQ(plane.type, scene::ShapeType::kQuad);
    EXPECT_EQ(plane.center, (Vec3f{0, -1, 0}));
    EXPECT_NEAR(length(plane.u), 4, 1e-6);
    EXPECT_NEAR(length(plane.v), 2, 1e-6);
    EXPECT_NEAR(dot(normalize(cross(plane.u, plane.v)), Vec3f(0, 1, 0)), 1, 1e-6);
    EXPECT_EQ(plane.material, 2);
    const scene::Shape& box = s.shapes[3];
    EXPECT_EQ(box.type, scene::ShapeType::kBox);
    EXPECT_EQ(box.box_min, Vec3f(-1));
    EXPECT_EQ(box.box_max, (Vec3f{1, 2, 3}));
    EXPECT_EQ(transform_point(box.world_from_object, Vec3f(0)), (Vec3f{5, 6, 7}));
    const scene::Shape& inl = s.shapes[4];
    EXPECT_EQ(inl.type, scene::ShapeType::kMesh);
    EXPECT_EQ(inl.material, 1);
    ASSERT_EQ(s.meshes.size(), 3u);
    const scene::Mesh& im = s.meshes[inl.mesh];
    EXPECT_EQ(im.positions.size(), 3u);
    EXPECT_EQ(im.indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(im.normals.size(), 3u);
    EXPECT_EQ(im.uvs[1].x, 1);
    EXPECT_EQ(s.shapes[5].material, 3);
    EXPECT_EQ(transform_point(s.shapes[5].world_from_object, Vec3f(1)), (Vec3f{1, 2, 3}));
    EXPECT_EQ(s.shapes[6].material, 0);  // the shape's material overrides the OBJ's
    const scene::Shape& aq = s.shapes[7];
    EXPECT_EQ(aq.type, scene::ShapeType::kQuad);
    EXPECT_EQ(a.shape, 7);
    EXPECT_EQ(aq.center, a.position);
    EXPECT_EQ(s.materials[aq.material].ke, Vec3f(10));
    EXPECT_EQ(s.materials[aq.material].kd, Vec3f(0));
    // fog
    EXPECT_EQ(s.fog.mode, scene::Fog::Mode::kLinear);
    EXPECT_EQ(s.fog.color, Vec3f(0.5f));
    EXPECT_EQ(s.fog.density, 0.3f);
    EXPECT_EQ(s.fog.start, 1);
    EXPECT_EQ(s.fog.end, 10);
    // render
    const scene::RenderSettings& r = s.settings;
    EXPECT_EQ(r.method, "gouraud");
    EXPECT_EQ(r.width, 320);
    EXPECT_EQ(r.height, 200);
    EXPECT_EQ(r.spp, 4);
    EXPECT_EQ(r.seed, 7u);
    EXPECT_EQ(r.highlight, scene::Highlight::kPhong);
    EXPECT_TRUE(r.local_viewer);
    EXPECT_TRUE(r.two_sided_lighting);
    EXPECT_EQ(r.flat_color_at, scene::FlatColorAt::kCentroid);
    EXPECT_EQ(r.normals, scene::NormalMode::kAreaWeighted);
    EXPECT_EQ(r.crease_angle_deg, 60);
    EXPECT_TRUE(r.fog_per_vertex);
    EXPECT_TRUE(r.cull_back_faces);
    EXPECT_FALSE(r.textures_mipmapped);
    EXPECT_EQ(r.exposure, 2);
    EXPECT_EQ(r.tonemap, "aces");
}

TEST_F(SceneJson, OrthographicCameraAndDefaults) {
    std::string path = write("o.json", R"({"version": 1,
      "camera": {"type": "orthographic", "height": 3, "position": [0, 0, 2], "near": -1},
      "shapes": [{"type": "sphere"}],
      "fog": {"mode": "exp2", "density": 0.5}})");
    scene::Scene s = read_scene_json(path);
    EXPECT_EQ(s.camera.projection, scene::Camera::Projection::kOrthographic);
    EXPECT_EQ(s.camera.ortho_height, 3);
    EXPECT_EQ(s.camera.z_near, -1);
    EXPECT_EQ(s.fog.mode, scene::Fog::Mode::kExp2);
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].name, "default");
    EXPECT_EQ(s.materials[0].kd, Vec3f(0.8f));
    EXPECT_EQ(s.settings.method, "phong");
    EXPECT_EQ(s.settings.normals, scene::NormalMode::kFromFile);
}

TEST_F(SceneJson, NoCameraFramesTheScene) {
    std::string path =
        write("f.json",
              R"({"version": 1, "shapes": [{"type": "box", "min": [0, 0, 0], "max": [2, 2, 2]}]})");
    scene::Scene s = load_scene(path);
    EXPECT_EQ(s.camera.look_at, (Vec3f{1, 1, 1}));
}

TEST_F(SceneJson, SpotCutoff180AndDefaultMaterialByName) {
    std::string path = write("s.json", R"({"version": 1,
      "materials": [{"name": "x"}, {"name": "default", "kd": 0.5}],
      "lights": [{"type": "spot", "cutoff": 180}],
      "shapes": [{"type": "sphere"}]})");
    scene::Scene s = read_scene_json(path);
    EXPECT_EQ(s.lights[0].spot_cutoff_deg, 180);
    EXPECT_EQ(s.shapes[0].material, 1);  // the user's "default"
    EXPECT_EQ(s.materials.size(), 2u);
}

TEST_F(SceneJson, InlineMeshRepairWarnsOnce) {
    std::string path = write("r.json", R"({"version": 1, "shapes": [
      {"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]],
       "indices": [0, 1, 2, 0, 0, 1, 0, 1, 3]}]})");
    scene::Scene s = read_scene_json(path);
    EXPECT_EQ(s.meshes[0].triangle_count(), 1u);
    ASSERT_EQ(warnings().size(), 1u);
    EXPECT_NE(warnings()[0].find("r.json:2:7"), std::string::npos) << warnings()[0];
    EXPECT_NE(warnings()[0].find("removed 2 degenerate"), std::string::npos) << warnings()[0];
}

TEST_F(SceneJson, DeepNestingIsAnErrorNotACrash) {
    std::string deep =
        "{\"version\": 1, \"camera\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
    try {
        read_scene_json(write("deep.json", deep));
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("deep.json:1:"), std::string::npos) << e.what();
    }
}

TEST_F(SceneJson, EditDistance) {
    EXPECT_EQ(edit_distance("difuse", "diffuse"), 1u);
    EXPECT_EQ(edit_distance("", "abc"), 3u);
    EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

TEST_F(SceneJson, ColumnsCountCharactersNotBytes) {
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"\xc3\xa9\", @\"kdd\": 1}]}",
                 "unknown key");
}

// ---- Whitted settings, new shapes, checkerboards ----

TEST_F(SceneJson, WhittedSettingsAreRead) {
    std::string path = write("w.json", R"({"version": 1, "render": {"max_depth": 7,
        "min_contribution": 0.01, "shadows": false, "transmissive_shadows": false,
        "fresnel": "exact", "adaptive": true, "adaptive_threshold": 0.2, "adaptive_depth": 3,
        "area_light_samples": 4, "glossy": false, "aperture": 0.1, "focus_distance": 5}})");
    scene::Scene s = read_scene_json(path);
    const scene::WhittedSettings& w = s.settings.whitted;
    EXPECT_EQ(w.max_depth, 7);
    EXPECT_FLOAT_EQ(w.min_contribution, 0.01f);
    EXPECT_FALSE(w.shadows);
    EXPECT_FALSE(w.transmissive_shadows);
    EXPECT_EQ(w.fresnel, scene::Fresnel::kExact);
    EXPECT_TRUE(w.adaptive);
    EXPECT_FLOAT_EQ(w.adaptive_threshold, 0.2f);
    EXPECT_EQ(w.adaptive_depth, 3);
    EXPECT_EQ(w.area_light_samples, 4);
    EXPECT_FALSE(w.glossy);
    EXPECT_FLOAT_EQ(w.aperture, 0.1f);
    EXPECT_FLOAT_EQ(w.focus_distance, 5.0f);
}

TEST_F(SceneJson, WhittedSettingsAreChecked) {
    expect_error("{\"version\": 1, \"render\": {\"max_depth\": @65}}",
                 "render.max_depth must be an integer in [0, 64]");
    expect_error("{\"version\": 1, \"render\": {\"min_contribution\": @2}}",
                 "render.min_contribution must be a number in [0, 1]");
    expect_error("{\"version\": 1, \"render\": {\"fresnel\": @\"schlik\"}}",
                 "did you mean \"schlick\"?");
    expect_error("{\"version\": 1, \"render\": {\"shadows\": @1}}",
                 "render.shadows must be true or false");
    expect_error("{\"version\": 1, \"render\": {\"adaptive_depth\": @0}}", "[1, 4]");
    expect_error("{\"version\": 1, \"render\": {\"area_light_samples\": @0}}", "[1, 32]");
    expect_error("{\"version\": 1, \"render\": {\"aperture\": @-1}}", "must be a number >= 0");
    expect_error("{\"version\": 1, \"render\": {\"focus_distance\": @0}}", "must be a number > 0");
    expect_error("{\"version\": 1, \"render\": {@\"max_dpth\": 3}}",
                 "unknown key \"max_dpth\" in render (did you mean \"max_depth\"?)");
}

TEST_F(SceneJson, PathSettingsAreRead) {
    std::string path = write("p.json", R"({"version": 1, "render": {"seed": 12, "max_depth": 3,
        "path": {"max_depth": 20, "roulette_depth": 5, "sampler": "independent",
                 "filter": "mitchell", "filter_radius": 2, "time_limit": 1.5}}})");
    scene::Scene s = read_scene_json(path);
    const scene::PathSettings& p = s.settings.path;
    EXPECT_EQ(s.settings.seed, 12u);
    EXPECT_EQ(s.settings.whitted.max_depth, 3);  // Whitted's own, apart from the path tracer's
    EXPECT_EQ(p.max_depth, 20);
    EXPECT_EQ(p.roulette_depth, 5);
    EXPECT_EQ(p.sampler, scene::SamplerKind::kIndependent);
    EXPECT_EQ(p.filter, scene::FilterKind::kMitchell);
    EXPECT_FLOAT_EQ(p.filter_radius, 2.0f);
    EXPECT_FLOAT_EQ(p.time_limit_s, 1.5f);
    s = read_scene_json(write("q.json", R"({"version": 1, "render": {"path": {
        "sampler": "sobol", "filter": "gaussian"}}})"));
    EXPECT_EQ(s.settings.path.sampler, scene::SamplerKind::kSobol);
    EXPECT_EQ(s.settings.path.filter, scene::FilterKind::kGaussian);
}

TEST_F(SceneJson, PathSettingsAreChecked) {
    expect_error("{\"version\": 1, \"render\": {\"path\": {\"max_depth\": @-1}}}",
                 "render.path.max_depth must be an integer in [0, 1024]");
    expect_error("{\"version\": 1, \"render\": {\"path\": {\"sampler\": @\"sobl\"}}}",
                 "did you mean \"sobol\"?");
    expect_error("{\"version\": 1, \"render\": {\"path\": {\"filter\": @\"tent\"}}}",
                 "render.path.filter must be one of");
    expect_error("{\"version\": 1, \"render\": {\"path\": {\"filter_radius\": @0}}}",
                 "render.path.filter_radius must be a number in (0, 8]");
    expect_error("{\"version\": 1, \"render\": {\"path\": {\"time_limit\": @-2}}}",
                 "must be a number >= 0");
    expect_error("{\"version\": 1, \"render\": {\"path\": {@\"max_dept\": 3}}}",
                 "unknown key \"max_dept\" in render.path (did you mean \"max_depth\"?)");
    expect_error("{\"version\": 1, \"render\": {\"path\": @3}}", "render.path must be an object");
}

TEST_F(SceneJson, PhotonSettingsAreReadAndChecked) {
    scene::Scene s = read_scene_json(write("ph.json", R"({"version": 1, "render": {"photon": {
        "photons": 1000, "caustic_photons": 0, "k": 20, "gather_rays": 4, "max_depth": 5}}})"));
    const scene::PhotonSettings& p = s.settings.photon;
    EXPECT_EQ(p.photons, 1000);
    EXPECT_EQ(p.caustic_photons, 0);
    EXPECT_EQ(p.k, 20);
    EXPECT_EQ(p.gather_rays, 4);
    EXPECT_EQ(p.max_depth, 5);
    expect_error("{\"version\": 1, \"render\": {\"photon\": {\"k\": @0}}}",
                 "render.photon.k must be an integer in [1, 4096]");
    expect_error("{\"version\": 1, \"render\": {\"photon\": {@\"gather_ray\": 3}}}",
                 "unknown key \"gather_ray\" in render.photon (did you mean \"gather_rays\"?)");
    expect_error("{\"version\": 1, \"render\": {\"photon\": @3}}",
                 "render.photon must be an object");
}

// "render.sppm": photons per pass, the initial radius, α and the depth (docs/scene-format.md).
TEST_F(SceneJson, SppmSettings) {
    scene::Scene s = read_scene_json(write("sppm.json", R"({"version": 1, "render": {"sppm": {
        "photons": 5000, "radius": 0.02, "alpha": 0.5, "max_depth": 6}}})"));
    const scene::SppmSettings& p = s.settings.sppm;
    EXPECT_EQ(p.photons, 5000);
    EXPECT_FLOAT_EQ(p.radius, 0.02f);
    EXPECT_FLOAT_EQ(p.alpha, 0.5f);
    EXPECT_EQ(p.max_depth, 6);
    const scene::SppmSettings defaults;
    EXPECT_FLOAT_EQ(defaults.alpha, 2.0f / 3.0f);
    expect_error("{\"version\": 1, \"render\": {\"sppm\": {\"alpha\": @1}}}",
                 "render.sppm.alpha must be a number in (0, 1), got 1");
    expect_error("{\"version\": 1, \"render\": {\"sppm\": {\"photons\": @0}}}",
                 "render.sppm.photons must be an integer in [1, 268435456]");
    expect_error("{\"version\": 1, \"render\": {\"sppm\": {@\"radious\": 1}}}",
                 "unknown key \"radious\" in render.sppm (did you mean \"radius\"?)");
}

TEST_F(SceneJson, EnvironmentMapIsReadLinear) {
    // A 4 × 2 Radiance .hdr written by stb, read back as linear floats.
    std::vector<float> rgb(4 * 2 * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.25f * float(i % 7) + 0.5f;
    fs::create_directories(dir_ / "sky");
    const std::string hdr = (dir_ / "sky" / "env.hdr").string();
    ASSERT_TRUE(stbi_write_hdr(hdr.c_str(), 4, 2, 3, rgb.data()));
    std::string path = write("e.json", R"({"version": 1,
        "environment": {"map": "sky/env.hdr", "intensity": 2.5, "rotation": -90}})");
    scene::Scene s = read_scene_json(path);
    ASSERT_GE(s.environment.texture, 0);
    const scene::Texture& t = s.textures[size_t(s.environment.texture)];
    EXPECT_EQ(t.width, 4);
    EXPECT_EQ(t.height, 2);
    for (size_t i = 0; i < 8; ++i)
        for (int c = 0; c < 3; ++c)  // RGBE keeps 8 bits of mantissa
            EXPECT_NEAR(t.rgba[i * 4 + c], rgb[i * 3 + c], 0.01f * rgb[i * 3 + c]);
    EXPECT_FLOAT_EQ(s.environment.intensity, 2.5f);
    EXPECT_FLOAT_EQ(s.environment.rotation_deg, -90.0f);
}

TEST_F(SceneJson, EnvironmentErrors) {
    expect_error("{\"version\": 1, \"environment\": {\"map\": @\"none.hdr\"}}",
                 "none.hdr\" not found");
    write("bad.hdr", "#?RADIANCE\nthis is not a picture\n");
    expect_error("{\"version\": 1, \"environment\": {\"map\": @\"bad.hdr\"}}",
                 "cannot read environment map");
    write("bad.exr", "not an exr");
    expect_error("{\"version\": 1, \"environment\": {\"map\": @\"bad.exr\"}}",
                 "cannot read EXR");
    expect_error("{\"version\": 1, \"environment\": {\"intensity\": @-1}}",
                 "environment.intensity must be a number >= 0");
    expect_error("{\"version\": 1, \"environment\": {@\"rotate\": 1}}",
                 "did you mean \"rotation\"?");
}

TEST_F(SceneJson, QuadricsDisksPolygonsAndPatches) {
    std::string path = write("q.json", R"({"version": 1, "shapes": [
        {"type": "cylinder", "radius": 0.5, "height": 2},
        {"type": "cone", "radius": 1, "height": 1.5},
        {"type": "paraboloid", "radius": 1, "height": 1},
        {"type": "hyperboloid", "radius": 1, "waist": 0.4, "height": 2},
        {"type": "ellipsoid", "radii": [1, 2, 0.5]},
        {"type": "disk", "center": [0, 1, 0], "normal": [0, 0, 1], "radius": 2, "inner_radius": 1},
        {"type": "polygon", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0.5, 0.4, 0], [0, 1, 0]]},
        {"type": "bezier", "patches": [[[0,0,0],[1,0,0],[2,0,0],[3,0,0],[0,1,0],[1,1,1],[2,1,1],
            [3,1,0],[0,2,0],[1,2,1],[2,2,1],[3,2,0],[0,3,0],[1,3,0],[2,3,0],[3,3,0]]]},
        {"type": "teapot"}]})");
    scene::Scene s = read_scene_json(path);
    ASSERT_EQ(s.shapes.size(), 9u);
    EXPECT_EQ(s.shapes[0].type, scene::ShapeType::kQuadric);
    EXPECT_EQ(s.shapes[0].quadric, scene::QuadricType::kCylinder);
    EXPECT_EQ(s.shapes[3].quadric, scene::QuadricType::kHyperboloid);
    EXPECT_FLOAT_EQ(s.shapes[3].waist, 0.4f);
    EXPECT_EQ(s.shapes[4].radii, Vec3f(1, 2, 0.5f));
    EXPECT_EQ(s.shapes[5].type, scene::ShapeType::kDisk);
    EXPECT_FLOAT_EQ(s.shapes[5].inner_radius, 1.0f);
    EXPECT_EQ(s.shapes[6].points.size(), 5u);
    EXPECT_EQ(s.shapes[7].points.size(), 16u);
    EXPECT_EQ(s.shapes[8].points.size(), 32u * 16u);
    // Bounds cover the quadric frames (axis +y, base at y = 0).
    Bounds3f b = s.world_bounds();
    EXPECT_LE(b.lo.y, -2.0f);  // the ellipsoid's ry
    EXPECT_GE(b.hi.y, 2.0f);
}

TEST_F(SceneJson, NewellPatchFile) {
    write("two.bpt", "1\n1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16\n16\n"
                     "0,0,0\n1,0,0\n2,0,0\n3,0,0\n0,1,0\n1,1,1\n2,1,1\n3,1,0\n"
                     "0,2,0\n1,2,1\n2,2,1\n3,2,0\n0,3,0\n1,3,0\n2,3,0\n3,3,0\n");
    std::string path = write("b.json", R"({"version": 1, "shapes": [
        {"type": "bezier", "file": "two.bpt"}]})");
    scene::Scene s = read_scene_json(path);
    ASSERT_EQ(s.shapes[0].points.size(), 16u);
    EXPECT_EQ(s.shapes[0].points[5], Vec3f(1, 1, 1));
    // The teapot file shipped in assets/ reads as Newell's 32 patches.
    scene::Scene t = load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/teapot.json");
    bool found = false;
    for (const scene::Shape& sh : t.shapes)
        found |= sh.type == scene::ShapeType::kBezier && sh.points.size() == 32u * 16u;
    EXPECT_TRUE(found);
    write("bad.bpt", "1\n1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,99\n16\n0,0,0\n");
    std::string bad = write("bad.json", R"({"version": 1, "shapes": [
        {"type": "bezier", "file": "bad.bpt"}]})");
    try {
        read_scene_json(bad);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.bpt:"), std::string::npos) << e.what();
    }
}

TEST_F(SceneJson, NewShapesAreChecked) {
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"cylinder\", \"radius\": @0}]}",
                 "shapes[0].radius must be a number > 0");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"hyperboloid\", \"radius\": 1, "
                 "\"waist\": @2}]}",
                 "shapes[0].waist must be less than radius");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"cone\", @\"radii\": 1}]}",
                 "unknown key \"radii\" in shapes[0]");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"ellipsoid\", \"radii\": [1, @0, 1]}]}",
                 "shapes[0].radii[1] must be a number > 0");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"disk\", \"radius\": 1, "
                 "\"inner_radius\": @1}]}",
                 "inner_radius must be less than radius");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"polygon\", \"vertices\": "
                 "@[[0, 0, 0], [1, 0, 0]]}]}",
                 "at least 3 vertices");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"polygon\", \"vertices\": "
                 "[[0, 0, 0], [2, 0, 0], [2, 2, 0], @[1, 3, 0.5], [0, 2, 0]]}]}",
                 "shapes[0].vertices[3] is not in the plane of the polygon");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"bezier\", \"patches\": "
                 "[@[[0, 0, 0]]]}]}",
                 "must hold 16 control points");
    expect_error("{\"version\": 1, \"shapes\": [@{\"type\": \"bezier\"}]}",
                 "needs either \"file\" or \"patches\"");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"bezier\", \"file\": @\"none.bpt\"}]}",
                 "patch file");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": @\"cylindre\"}]}",
                 "did you mean \"cylinder\"?");
}

TEST_F(SceneJson, CheckerMaterial) {
    std::string path = write("c.json", R"({"version": 1, "materials": [
        {"name": "floor", "gloss": 50,
         "checker": {"colors": [[1, 0, 0], [0, 0, 1]], "scale": [4, 2]}}]})");
    scene::Scene s = read_scene_json(path);
    const scene::Material& m = s.materials[0];
    EXPECT_TRUE(m.has_checker);
    EXPECT_FLOAT_EQ(m.gloss, 50.0f);
    EXPECT_EQ(m.checker.scale.x, 4.0f);
    EXPECT_EQ(scene::checker_color(m.checker, {0.1f, 0.1f}), Vec3f(1, 0, 0));
    EXPECT_EQ(scene::checker_color(m.checker, {0.3f, 0.1f}), Vec3f(0, 0, 1));
    // Baked for the rasterizer: a texture whose bottom-left texel is colour a.
    ASSERT_GE(m.diffuse_texture, 0);
    const scene::Texture& t = s.textures[size_t(m.diffuse_texture)];
    const float* bl = &t.rgba[(size_t(t.height - 1) * t.width) * 4];
    EXPECT_EQ(bl[0], 1.0f);
    EXPECT_EQ(bl[2], 0.0f);
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"checker\": "
                 "{\"colors\": @[1, 2, 3]}}]}",
                 "materials[0].checker.colors must be an array of 2 colours");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"checker\": "
                 "{@\"size\": 2}}]}",
                 "unknown key \"size\" in materials[0].checker");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"a\", \"gloss\": @-1}]}",
                 "materials[0].gloss must be a number in [0, 1e6]");
}

// ---- hostile input (the audit of issue 21) ----

// Every JSON error is a candela::Error at the real line and column. {"a":1e400,} made nlohmann
// throw an out_of_range; the reader then re-scanned the invalid text for the number's position,
// and that threw a parse_error past every catch: std::terminate for a library caller.
TEST_F(SceneJson, NumberOverflowInInvalidJsonIsAnErrorWithItsPosition) {
    expect_error("{\"a\":@1e400,}", "a must be a finite number, got 1e400 (it overflows)");
    expect_error("{\"version\": 1, \"camera\": {\"fov\": @1e400", "camera.fov must be a finite");
    expect_error("[0, @-1e400]", "[1] must be a finite number, got -1e400");
    expect_error("{\"a\": [[1], {\"b\": [2, @1e999]}]", "a[1].b[1] must be a finite number");
    expect_error("{\"version\": 1,\n  \"a\": 1,@}", "JSON syntax error");
    expect_error("{\"version\": 1, \"b\": \"unterminated@\n", "JSON syntax error");
}

TEST_F(SceneJson, NothingButCandelaErrorEscapes) {
    const std::vector<std::string> hostile = {"{\"a\":1e400,}",
                                              "{\"a\":1e400",
                                              "[1e400,",
                                              "{\"a\":-1e400}}",
                                              "1e400",
                                              "[",
                                              "{",
                                              "{\"a\"",
                                              "{\"a\":",
                                              "\"\\ud800\"",
                                              "{\"a\":\"\\uDC00\"}",
                                              std::string("\"\xff\""),
                                              std::string("{\"\xc3\":1}"),
                                              "{\"version\":1}garbage",
                                              "",
                                              " ",
                                              "nul",
                                              "[1,]",
                                              "{,}",
                                              std::string(300, '[') + std::string(300, ']'),
                                              "{\"a\":1, \"a\":2}",
                                              "{\"version\":1e400, \"version\":2,}",
                                              std::string("{\"a\":\"\0\"}", 9)};
    for (const std::string& text : hostile) {
        try {
            parse_scene_json(text, "hostile.json");
            ADD_FAILURE() << "no error for " << text.substr(0, 60);
        } catch (const Error& e) {
            EXPECT_EQ(e.file(), "hostile.json") << e.what();
            EXPECT_LT(std::string(e.what()).size(), 400u) << text.substr(0, 60);
        }
        // Anything else (nlohmann's exceptions, std::terminate) fails the test by itself.
    }
}

// Numbers are range-checked as the float they are stored in, with the key path: a light of
// intensity 1e308 rendered 2,013 of 4,096 pixels +Inf; a camera at z = 1e308 was refused as
// "camera.up must not be parallel".
TEST_F(SceneJson, NumbersMustFitAFloat) {
    const std::string msg = " must be a number of magnitude at most 3.4e38 (a 32-bit float), got ";
    expect_error("{\"version\": 1, \"lights\": [{\"type\": \"point\", \"intensity\": @1e308}]}",
                 "lights[0].intensity" + msg + "1e308");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"sphere\", \"radius\": @1e308}]}",
                 "shapes[0].radius" + msg + "1e308");
    expect_error("{\"version\": 1, \"camera\": {\"position\": [0, 0, @1e308]}}",
                 "camera.position[2]" + msg + "1e308");
    expect_error("{\"version\": 1, \"camera\": {\"position\": [0, 0, @-3.5e38]}}",
                 "camera.position[2]" + msg + "-3.5e38");
    expect_error("{\"version\": 1, \"materials\": [{\"name\": \"m\", \"kd\": [0, @4e38, 0]}]}",
                 "materials[0].kd[1]" + msg);
    // Each factor a float, their product not.
    expect_error(
        "{\"version\": 1, \"lights\": [{\"type\": \"point\", \"color\": [3e38, 1, 1],\n"
        "  \"intensity\": @10}]}",
        "lights[0]: color x intensity overflows a 32-bit float");
    expect_error(
        "{\"version\": 1, \"shapes\": [{\"type\": \"sphere\",\n"
        "  \"transform\": @[{\"scale\": 1e30}, {\"scale\": 1e30}]}]}",
        "shapes[0].transform overflows a 32-bit float");
    // The largest float itself is a number like any other.
    EXPECT_NO_THROW(parse_scene_json(
        "{\"version\": 1, \"lights\": [{\"type\": \"point\", \"intensity\": 3.4e38}]}", "ok.json"));
}

// A message quotes at most about 80 characters of a value: the audit's 200 MB value was echoed
// in full (here 4 MB: what matters is the message's size, not the parse's).
TEST_F(SceneJson, MessagesQuoteAtMostAbout80CharactersOfAValue) {
    const std::string big(4 << 20, 'x');
    const std::vector<std::string> cases = {
        "{\"version\": 1, \"render\": {\"method\": \"" + big + "\"}}",
        "{\"version\": 1, \"" + big + "\": 1}",
        "{\"version\": 1, \"camera\": {\"fov\": \"" + big + "\"}}",
        "{\"version\": 1, \"camera\": {\"fov\": [" + std::string(1 << 20, '1') + "]}}",
        "{\"version\": 1, \"camera\": {\"fov\": 1" + std::string(1 << 20, '0') + "}}",
        "{\"version\": 1, \"shapes\": [{\"type\": \"sphere\", \"material\": \"" + big + "\"}]}",
        "{\"version\": 1, \"materials\": [{\"name\": \"" + big + "\"}, {\"name\": \"" + big +
            "\"}]}",
        "{\"version\": 1, \"materials\": [{\"name\": \"a\", \"diffuse_texture\": \"" + big +
            "\"}]}",
        "{\"version\": 1, \"camera\": \"" + big,  // unterminated: nlohmann's "last read" token
        "{\"version\": 1, \"" + big + "\": 1, \"" + big + "\": 2}",  // duplicate key
    };
    for (const std::string& text : cases) {
        const auto start = std::chrono::steady_clock::now();
        try {
            parse_scene_json(text, "big.json", app::method_names());
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            const std::string m = e.what();
            EXPECT_LT(m.size(), 500u) << m.substr(0, 200);
            EXPECT_NE(m.find("big.json:1:"), std::string::npos) << m.substr(0, 200);
        }
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                  5.0)
            << text.substr(0, 60);
    }
}

// A texture (or environment map, or model) that is a folder or a device is "not a regular file"
// — it was "not found" — and is never read.
TEST_F(SceneJson, FoldersAndDevicesAreNotRegularFiles) {
    fs::create_directories(dir_ / "folder.png");
    expect_error(
        "{\"version\": 1, \"materials\": [{\"name\": \"a\", \"diffuse_texture\": "
        "@\"folder.png\"}]}",
        "folder.png\" is not a regular file (a directory)");
    expect_error("{\"version\": 1, \"environment\": {\"map\": @\"folder.png\"}}",
                 "folder.png\" is not a regular file (a directory)");
    expect_error("{\"version\": 1, \"shapes\": [{\"type\": \"mesh\", \"file\": @\"folder.png\"}]}",
                 "OBJ file \"" + (dir_ / "folder.png").string() + "\" is not a regular file");
    if (fs::exists("/dev/zero")) {
        expect_error(
            "{\"version\": 1, \"materials\": [{\"name\": \"a\", \"diffuse_texture\": "
            "@\"/dev/zero\"}]}",
            "texture file \"/dev/zero\" is not a regular file (a character device)");
        expect_error("{\"version\": 1, \"environment\": {\"map\": @\"/dev/zero\"}}",
                     "\"/dev/zero\" is not a regular file");
    }
    try {
        read_scene_json(dir_.string());
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("scene file is not a regular file"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace candela::io
