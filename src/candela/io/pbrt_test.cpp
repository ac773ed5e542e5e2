#include "candela/io/pbrt.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "candela/core/error.h"
#include "candela/scene/conductors.h"
#include "support/file_fixture.h"

namespace candela::io {
namespace {

class PbrtTest : public candela::testing::FileFixture {
protected:
    scene::Scene load(const std::string& text, bool lenient = false) {
        LoadOptions o;
        o.lenient = lenient;
        return load_pbrt(write("s.pbrt", text), o);
    }
    // Expects an Error at line:col (col 0: any) whose text holds `needle`.
    void expect_error(const std::string& text, int line, int col, const std::string& needle) {
        try {
            load(text);
            ADD_FAILURE() << "no error for:\n" << text;
        } catch (const Error& e) {
            EXPECT_EQ(e.line(), line) << e.what();
            if (col > 0) {
                EXPECT_EQ(e.column(), col) << e.what();
            }
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    }
};

const char* kTriangle =
    "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2]\n";

TEST_F(PbrtTest, TokenizerCommentsStringsBracketsAndInclude) {
    write("sub/mesh.pbrt",
          "# an included file\nShape \"trianglemesh\" \"point3 P\" [ 0 0 0  1 0 0  0 1 0 ]\n"
          "  \"normal N\" [0 0 1 0 0 1 0 0 1] \"point2 uv\" [0 0 1 0 0 1]\n");
    scene::Scene s = load(
        "# comment [ \"not a string\n"
        "Film \"rgb\" \"integer xresolution\" 64 \"integer yresolution\" [ 32 ] # tail\n"
        "WorldBegin\nInclude \"sub/mesh.pbrt\"\n"
        "Shape \"sphere\" \"float radius\" .5\n");
    EXPECT_EQ(s.settings.width, 64);
    EXPECT_EQ(s.settings.height, 32);
    ASSERT_EQ(s.shapes.size(), 2u);
    const scene::Mesh& m = s.meshes[size_t(s.shapes[0].mesh)];
    EXPECT_EQ(m.positions.size(), 3u);
    EXPECT_EQ(m.normals.size(), 3u);
    ASSERT_EQ(m.uvs.size(), 3u);
    EXPECT_FLOAT_EQ(m.uvs[1].x, 1);
    EXPECT_EQ(s.shapes[1].type, scene::ShapeType::kSphere);
    EXPECT_FLOAT_EQ(s.shapes[1].radius, 0.5f);
}

// Without a handedness flip in the camera transform pbrt's image is the mirror image of a
// right-handed camera's: the loader mirrors the world about x = 0, so world +x lands on the
// image's left, as in pbrt. With `Scale -1 1 1` first, nothing is mirrored.
TEST_F(PbrtTest, HandednessMatchesPbrtsImage) {
    const std::string world =
        "WorldBegin\nTranslate 1 0 0\nShape \"sphere\" \"float radius\" 0.1\n";
    for (bool flip : {false, true}) {
        scene::Scene s =
            load(std::string(flip ? "Scale -1 1 1\n" : "") +
                 "LookAt 0 0 5  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 30\n" + world);
        const Vec3f p = transform_point(s.shapes[0].world_from_object, Vec3f(0));
        const Vec3f eye = transform_point(s.camera.eye_from_world(), p);
        EXPECT_LT(eye.z, 0) << flip;  // in front
        if (flip)
            EXPECT_GT(eye.x, 0.9f);  // right of the image, as a right-handed camera sees it
        else
            EXPECT_LT(eye.x, -0.9f);  // left: pbrt's camera x is cross(up, dir) = −x here
    }
}

TEST_F(PbrtTest, TransformsAndAttributeBlocks) {
    scene::Scene s = load(
        "Scale -1 1 1\nCamera \"perspective\"\nWorldBegin\n"
        "AttributeBegin\nTranslate 1 2 3\nShape \"sphere\"\nAttributeEnd\n"
        "AttributeBegin\nTransform [1 0 0 0  0 1 0 0  0 0 1 0  5 6 7 1]\nShape \"sphere\"\n"
        "ConcatTransform [2 0 0 0  0 2 0 0  0 0 2 0  0 0 0 1]\nShape \"sphere\"\nAttributeEnd\n"
        "Rotate 90 0 0 1\nScale 1 3 1\nShape \"sphere\"\n");
    ASSERT_EQ(s.shapes.size(), 4u);
    auto at = [&](int i, Vec3f p) {
        return transform_point(s.shapes[size_t(i)].world_from_object, p);
    };
    EXPECT_EQ(at(0, Vec3f(0)), Vec3f(1, 2, 3));
    EXPECT_EQ(at(1, Vec3f(0)), Vec3f(5, 6, 7));
    EXPECT_EQ(at(2, Vec3f(1, 0, 0)), Vec3f(7, 6, 7));
    const Vec3f r = at(3, Vec3f(0, 1, 0));  // scaled to (0, 3, 0), turned 90° about z
    EXPECT_NEAR(r.x, -3, 1e-5f);
    EXPECT_NEAR(r.y, 0, 1e-5f);
}

TEST_F(PbrtTest, CameraFilmSamplerIntegrator) {
    scene::Scene s = load(
        "LookAt 1 2 3  1 2 0  0 1 0\nCamera \"perspective\" \"float fov\" [ 50 ]\n"
        "Film \"rgb\" \"integer xresolution\" 100 \"integer yresolution\" 200\n"
        "Sampler \"independent\" \"integer pixelsamples\" 7\n"
        "Integrator \"path\" \"integer maxdepth\" [ 3 ]\nWorldBegin\n" +
        std::string(kTriangle));
    EXPECT_EQ(s.settings.spp, 7);
    EXPECT_EQ(s.settings.path.max_depth, 3);
    EXPECT_EQ(s.settings.path.sampler, scene::SamplerKind::kIndependent);
    EXPECT_EQ(s.settings.method, "path");
    // Portrait: pbrt's 50° spans the shorter, horizontal axis.
    EXPECT_NEAR(std::tan(radians(s.camera.fov_y_deg) / 2), std::tan(radians(50.0f) / 2) * 2, 1e-4f);
    EXPECT_NEAR(s.camera.position.x, -1, 1e-5f);  // mirrored world: x → −x
    EXPECT_NEAR(s.camera.position.y, 2, 1e-5f);
    EXPECT_NEAR(s.camera.position.z, 3, 1e-5f);
    EXPECT_NEAR(s.camera.look_at.z, 2, 1e-5f);
}

TEST_F(PbrtTest, MaterialsDiffuseConductorDielectricNamed) {
    scene::Scene s = load(
        "WorldBegin\n"
        "MakeNamedMaterial \"gold\" \"string type\" \"conductor\" \"spectrum eta\" "
        "\"metal-Au-eta\"\n"
        "    \"spectrum k\" \"metal-Au-k\" \"float roughness\" 0.0625\n"
        "Material \"diffuse\" \"rgb reflectance\" [0.1 0.2 0.3]\n" +
        std::string(kTriangle) + "NamedMaterial \"gold\"\n" + kTriangle +
        "Material \"dielectric\" \"float eta\" 1.33\n" + kTriangle +
        "Material \"conductor\" \"rgb eta\" [1 2 3] \"rgb k\" [4 5 6] \"bool remaproughness\" "
        "false \"float roughness\" 0.25\n" +
        kTriangle);
    ASSERT_EQ(s.shapes.size(), 4u);
    auto mat = [&](int i) { return s.materials[size_t(s.shapes[size_t(i)].material)]; };
    EXPECT_EQ(mat(0).model, scene::BsdfModel::kLambert);
    EXPECT_EQ(mat(0).kd, Vec3f(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(mat(1).model, scene::BsdfModel::kConductor);
    EXPECT_EQ(mat(1).eta, scene::conductor_preset("gold")->eta);
    EXPECT_NEAR(mat(1).roughness, 0.5f, 1e-6f);  // alpha = √0.0625 = 0.25 = roughness²
    EXPECT_EQ(mat(2).model, scene::BsdfModel::kDielectric);
    EXPECT_FLOAT_EQ(mat(2).ior, 1.33f);
    EXPECT_EQ(mat(3).k, Vec3f(4, 5, 6));
    EXPECT_NEAR(mat(3).roughness, 0.5f, 1e-6f);  // alpha = 0.25 as given
}

TEST_F(PbrtTest, LightsAndTheirUnits) {
    scene::Scene s = load(
        "Scale -1 1 1\nCamera \"perspective\"\nWorldBegin\n"
        "LightSource \"point\" \"rgb I\" [3.14159265 0 0] \"point3 from\" [1 2 3]\n"
        "LightSource \"spot\" \"rgb I\" [1 1 1] \"float scale\" 2 \"float coneangle\" 40 \"float "
        "conedeltaangle\" 10\n"
        "LightSource \"distant\" \"rgb L\" [3.14159265 3.14159265 3.14159265] \"point3 from\" [0 1 "
        "0] \"point3 to\" [0 0 0]\n"
        "LightSource \"infinite\" \"rgb L\" [0.5 0.25 1]\n"
        "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [2 3 4] \"float scale\" 0.5 \"bool "
        "twosided\" true\n" +
        std::string(kTriangle) + "AttributeEnd\n" + kTriangle);
    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(s.lights[0].type, scene::LightType::kPoint);
    EXPECT_NEAR(s.lights[0].diffuse.x, 1, 1e-6f);  // radiant intensity π·I_gl = pbrt's I
    EXPECT_EQ(s.lights[0].position, Vec3f(1, 2, 3));
    EXPECT_FLOAT_EQ(s.lights[0].kq, 1);
    EXPECT_EQ(s.lights[1].type, scene::LightType::kSpot);
    EXPECT_NEAR(s.lights[1].diffuse.x, 2 / kPi, 1e-6f);
    EXPECT_FLOAT_EQ(s.lights[1].spot_cutoff_deg, 35);
    EXPECT_EQ(s.lights[2].direction, Vec3f(0, -1, 0));
    EXPECT_NEAR(s.lights[2].diffuse.y, 1, 1e-6f);
    EXPECT_EQ(s.background, Vec3f(0.5f, 0.25f, 1));
    const scene::Material& lit = s.materials[size_t(s.shapes[0].material)];
    EXPECT_EQ(lit.ke, Vec3f(1, 1.5f, 2));
    EXPECT_TRUE(lit.emission_two_sided);
    EXPECT_EQ(s.materials[size_t(s.shapes[1].material)].ke, Vec3f(0));  // the block ended
}

// Winding: kept under a camera that needs no mirror (`Scale -1 1 1`), reversed by
// ReverseOrientation; a bilinear patch is two triangles facing ∂p/∂u × ∂p/∂v; disks and PLY meshes.
TEST_F(PbrtTest, ShapesAndOrientation) {
    write("q.ply",
          "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
          "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
          "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    scene::Scene s =
        load("Scale -1 1 1\nCamera \"perspective\"\nWorldBegin\n" + std::string(kTriangle) +
             "AttributeBegin\nReverseOrientation\n" + kTriangle +
             "AttributeEnd\n"
             "Shape \"bilinearmesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0 1 1 0]\n"
             "Shape \"disk\" \"float radius\" 2 \"float height\" 1\n"
             "Shape \"plymesh\" \"string filename\" \"q.ply\"\n");
    ASSERT_EQ(s.shapes.size(), 5u);
    auto normal = [&](int i) {
        const scene::Mesh& m = s.meshes[size_t(s.shapes[size_t(i)].mesh)];
        return normalize(cross(m.positions[m.indices[1]] - m.positions[m.indices[0]],
                               m.positions[m.indices[2]] - m.positions[m.indices[0]]));
    };
    EXPECT_EQ(normal(0), Vec3f(0, 0, 1));
    EXPECT_EQ(normal(1), Vec3f(0, 0, -1));
    EXPECT_EQ(normal(2), Vec3f(0, 0, 1));
    EXPECT_EQ(s.meshes[size_t(s.shapes[2].mesh)].triangle_count(), 2u);
    EXPECT_EQ(s.shapes[3].type, scene::ShapeType::kDisk);
    EXPECT_EQ(s.shapes[3].center, Vec3f(0, 0, 1));
    EXPECT_EQ(s.shapes[3].normal, Vec3f(0, 0, 1));
    EXPECT_EQ(s.meshes[size_t(s.shapes[4].mesh)].triangle_count(), 2u);
    EXPECT_EQ(normal(4), Vec3f(0, 0, 1));
    // The mirrored world (plain LookAt) keeps the physical side: the normal mirrors with it.
    scene::Scene m = load("WorldBegin\n" + std::string(kTriangle));
    const scene::Mesh& mm = m.meshes[0];
    const Vec3f n = cross(mm.positions[mm.indices[1]] - mm.positions[mm.indices[0]],
                          mm.positions[mm.indices[2]] - mm.positions[mm.indices[0]]);
    EXPECT_GT(n.z, 0);
}

TEST_F(PbrtTest, ErrorsNameFileLineAndColumn) {
    expect_error("WorldBegin\n  Frobnicate 1 2\n", 2, 3,
                 "unknown or unsupported directive \"Frobnicate\"");
    expect_error("Camera \"perspective\" \"integer fov\" [ 45 ]\n", 1, 22,
                 "parameter \"fov\" must be of type float");
    expect_error("Film \"rgb\" \"integer xresolution\" [ 1.5 ]\n", 1, 36, "must hold integers");
    expect_error("Camera \"perspective\" \"float fov\" [ \"wide\" ]\n", 1, 36,
                 "is not of type float");
    expect_error("WorldBegin\nInclude \"missing.pbrt\"\n", 2, 1, "missing.pbrt\" not found");
    expect_error("WorldBegin\nShape \"plymesh\" \"string filename\" \"nope.ply\"\n", 2, 17,
                 "not found");
    expect_error("WorldBegin\nAttributeBegin\nAttributeEnd\nAttributeEnd\n", 4, 1,
                 "AttributeEnd without a matching AttributeBegin");
    expect_error("WorldBegin\nAttributeBegin\n" + std::string(kTriangle), 2, 1,
                 "AttributeBegin without a matching AttributeEnd");
    expect_error("Camera \"perspective\" \"float lensradius\" 0.1\n", 1, 1, "thin lens");
    expect_error("Camera \"perspective\" \"float fov\" 45 \"float screenwindow\" [-1 1 -1 1]\n", 1,
                 37, "\"screenwindow\" of a perspective camera");
    expect_error("Camera \"perspective\" \"float fov\" 45 \"float frameaspectratio\" 1\n", 1, 37,
                 "\"float frameaspectratio\" of Camera \"perspective\" is not read");
    expect_error(
        "WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" "
        "[0 1 3]\n",
        2, 53, "index 3 is out of range");
    // An index far beyond any integer type is named as written, without a cast to one (F12).
    expect_error(
        "WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" "
        "[0 1 5.5e104]\n",
        2, 53, "index 5.5e+104 is out of range (3 vertices)");
    expect_error(
        "WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" "
        "[0 1 -7]\n",
        2, 53, "index -7 is out of range");
    expect_error("WorldBegin\nShape \"sphere\" \"float radius\" [ 1\n", 2, 0, "expected ]");
    expect_error("WorldBegin\nNamedMaterial \"none\"\n", 2, 1, "no named material");
    expect_error("WorldBegin\nMaterial \"hair\"\n", 2, 1, "material type \"hair\"");
}

// A folder or a device named by Include or plymesh is "not a regular file" (io/files.h), not
// "not found" — and never read: an Include of a folder used to include nothing, silently.
TEST_F(PbrtTest, IncludeAndPlyThatAreNotRegularFiles) {
    std::filesystem::create_directories(dir_ / "folder.pbrt");
    std::filesystem::create_directories(dir_ / "folder.ply");
    expect_error("WorldBegin\nInclude \"folder.pbrt\"\n", 2, 1,
                 "included file \"" + (dir_ / "folder.pbrt").string() +
                     "\" is not a regular file (a directory)");
    expect_error("WorldBegin\nShape \"plymesh\" \"string filename\" \"folder.ply\"\n", 2, 17,
                 "PLY file \"" + (dir_ / "folder.ply").string() +
                     "\" is not a regular file (a directory)");
    if (std::filesystem::exists("/dev/zero")) {
        expect_error("WorldBegin\nInclude \"/dev/zero\"\n", 2, 1,
                     "included file \"/dev/zero\" is not a regular file (a character device)");
        expect_error("WorldBegin\nShape \"plymesh\" \"string filename\" \"/dev/zero\"\n", 2,
                     17, "PLY file \"/dev/zero\" is not a regular file (a character device)");
    }
    try {
        load_pbrt((dir_ / "folder.pbrt").string());
        ADD_FAILURE() << "loaded a folder";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("pbrt scene file is not a regular file (a directory)"),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(PbrtTest, LenientWarnsOncePerKindAndSkips) {
    scene::Scene s = load(
        "Option \"bool wavefront\" true\nWorldBegin\nFrobnicate 1 [2 3] \"x\"\n"
        "Frobnicate 4\nShape \"curve\" \"float width\" 1\n"
        "Shape \"sphere\" \"float zmin\" -1 \"float radius\" 1 \"float bogus\" 2\n",
        true);
    EXPECT_EQ(s.shapes.size(), 1u);
    size_t frob = 0;
    for (const std::string& w : warnings()) frob += w.find("Frobnicate") != std::string::npos;
    EXPECT_EQ(frob, 1u);
    EXPECT_EQ(warnings().size(), 4u);  // Option, Frobnicate, curve, bogus
}

}  // namespace
}  // namespace candela::io
