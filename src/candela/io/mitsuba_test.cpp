#include "candela/io/mitsuba.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "candela/core/error.h"
#include "candela/scene/conductors.h"
#include "support/file_fixture.h"

namespace candela::io {
namespace {

class MitsubaTest : public candela::testing::FileFixture {
protected:
    scene::Scene load(const std::string& body, bool lenient = false) {
        LoadOptions o;
        o.lenient = lenient;
        return load_mitsuba(write("s.xml", "<scene version=\"3.0.0\">\n" + body + "</scene>\n"),
                            o);
    }
    // Expects an Error at line:col (0: any) whose text holds `needle`. Line 1 is <scene>.
    void expect_error(const std::string& body, int line, int col, const std::string& needle) {
        try {
            load(body);
            ADD_FAILURE() << "no error for:\n" << body;
        } catch (const Error& e) {
            if (line > 0) {
                EXPECT_EQ(e.line(), line) << e.what();
                EXPECT_NE(e.file().find("s.xml"), std::string::npos) << e.what();
            }
            if (col > 0) {
                EXPECT_EQ(e.column(), col) << e.what();
            }
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    }
    static bool has_approximation(const scene::Scene& s, const std::string& needle) {
        for (const std::string& a : s.approximations)
            if (a.find(needle) != std::string::npos) return true;
        return false;
    }
};

const char* kSphere = "<shape type=\"sphere\"/>\n";

void expect_vec(Vec3f a, Vec3f b, float tol = 1e-4f) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], tol) << k;
}

TEST_F(MitsubaTest, DefaultsSubstituteIntoAttributes) {
    const scene::Scene s = load(
        "<default name=\"spp\" value=\"32\"/><default name=\"w\" value=\"40\"/>\n"
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"30\"/>\n"
        "  <sampler type=\"independent\"><integer name=\"sample_count\" value=\"$spp\"/></sampler>\n"
        "  <film type=\"hdrfilm\"><integer name=\"width\" value=\"$w\"/>"
        "<integer name=\"height\" value=\"2$w\"/><rfilter type=\"box\"/></film>\n"
        "</sensor>\n" +
        std::string(kSphere));
    EXPECT_EQ(s.settings.spp, 32);
    EXPECT_EQ(s.settings.width, 40);
    EXPECT_EQ(s.settings.height, 240);
    EXPECT_EQ(s.settings.path.filter, scene::FilterKind::kBox);
    EXPECT_EQ(s.settings.path.sampler, scene::SamplerKind::kIndependent);
    expect_error("<sensor type=\"perspective\"><float name=\"fov\" value=\"$fov\"/></sensor>\n", 2,
                 0, "$fov");
}

// Includes resolve against the including file's folder, then the main scene's; a ref may name
// an object defined later (Mitsuba resolves ids after reading the whole file).
TEST_F(MitsubaTest, IncludesAndForwardRefs) {
    write("parts/materials.xml",
          "<scene version=\"3.0.0\"><bsdf type=\"diffuse\" id=\"red\">"
          "<rgb name=\"reflectance\" value=\"0.8, 0.1, 0.1\"/></bsdf></scene>");
    write("parts/shapes.xml",
          "<scene version=\"3.0.0\"><shape type=\"sphere\"><ref id=\"red\"/>"
          "<ref id=\"lamp\"/></shape></scene>");
    const scene::Scene s = load(
        "<include filename=\"parts/materials.xml\"/>\n<include filename=\"parts/shapes.xml\"/>\n"
        "<emitter type=\"area\" id=\"lamp\"><rgb name=\"radiance\" value=\"5\"/></emitter>\n");
    ASSERT_EQ(s.shapes.size(), 1u);
    const scene::Material& m = s.materials[size_t(s.shapes[0].material)];
    expect_vec(m.kd, Vec3f(0.8f, 0.1f, 0.1f));
    expect_vec(m.ke, Vec3f(5));
    EXPECT_EQ(m.model, scene::BsdfModel::kLambert);
}

// fov spans the axis fov_axis names; Candela's is vertical. A 200 × 100 film, fov 60.
TEST_F(MitsubaTest, FovAxes) {
    const double t = std::tan(30.0 * M_PI / 180);
    const auto fov_y = [&](const std::string& axis) {
        return load("<sensor type=\"perspective\"><float name=\"fov\" value=\"60\"/>"
                    "<string name=\"fov_axis\" value=\"" + axis + "\"/>"
                    "<film type=\"hdrfilm\"><integer name=\"width\" value=\"200\"/>"
                    "<integer name=\"height\" value=\"100\"/></film></sensor>\n" + kSphere)
            .camera.fov_y_deg;
    };
    const double from_x = 2 * std::atan(t / 2) * 180 / M_PI;
    EXPECT_NEAR(fov_y("x"), from_x, 1e-3);
    EXPECT_NEAR(fov_y("larger"), from_x, 1e-3);
    EXPECT_NEAR(fov_y("y"), 60, 1e-3);
    EXPECT_NEAR(fov_y("smaller"), 60, 1e-3);
    EXPECT_NEAR(fov_y("diagonal"), 2 * std::atan(t / std::sqrt(5.0)) * 180 / M_PI, 1e-3);
    expect_error("<sensor type=\"perspective\"><string name=\"fov_axis\" value=\"z\"/></sensor>\n",
                 2, 0, "fov_axis");
}

// Transform operations apply in the order written (each after those above it); <matrix> is row
// by row; <lookat> is Mitsuba's camera frame (x left, y up, z forward), which Candela's camera
// (x right, looking down −z) reproduces without a mirror.
TEST_F(MitsubaTest, SensorToWorld) {
    const auto camera = [&](const std::string& ops) {
        return load("<sensor type=\"perspective\"><transform name=\"to_world\">" + ops +
                    "</transform></sensor>\n" + kSphere)
            .camera;
    };
    scene::Camera c = camera("<lookat origin=\"278, 273, -800\" target=\"278, 273, -799\" "
                             "up=\"0, 1, 0\"/>");
    expect_vec(c.position, Vec3f(278, 273, -800));
    expect_vec(normalize(c.look_at - c.position), Vec3f(0, 0, 1));
    expect_vec(c.up, Vec3f(0, 1, 0));
    // Translate by +x, then rotate 90° about +y: the origin goes to (1, 0, 0), then (0, 0, −1).
    c = camera("<translate x=\"1\"/><rotate y=\"1\" angle=\"90\"/>");
    expect_vec(c.position, Vec3f(0, 0, -1));
    expect_vec(normalize(c.look_at - c.position), Vec3f(1, 0, 0));  // +z turned to +x
    c = camera("<scale value=\"2\"/><matrix value=\"1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1\"/>");
    expect_vec(c.position, Vec3f(5, 6, 7));
    expect_error("<sensor type=\"perspective\"><transform name=\"to_world\">"
                 "<scale x=\"-1\"/></transform></sensor>\n",
                 2, 0, "mirrors");
}

// Mitsuba's max_depth counts vertices after the camera (1: emitters seen directly, 2: direct
// light); Candela's counts bounces (0 and 1). −1 is unbounded.
TEST_F(MitsubaTest, IntegratorDepth) {
    const auto depth = [&](const std::string& d) {
        return load("<integrator type=\"path\"><integer name=\"max_depth\" value=\"" + d +
                    "\"/><integer name=\"rr_depth\" value=\"3\"/></integrator>\n" + kSphere)
            .settings.path;
    };
    EXPECT_EQ(depth("6").max_depth, 5);
    EXPECT_EQ(depth("1").max_depth, 0);
    EXPECT_EQ(depth("-1").max_depth, 1024);
    EXPECT_EQ(depth("2").roulette_depth, 3);
    EXPECT_EQ(load(kSphere).settings.path.max_depth, 1024);  // no integrator: path, −1
    EXPECT_EQ(load("<integrator type=\"direct\"/>" + std::string(kSphere)).settings.path.max_depth,
              1);
    expect_error("<integrator type=\"path\"><integer name=\"max_depth\" value=\"0\"/></integrator>\n",
                 2, 0, "max_depth");
    expect_error("<integrator type=\"path\"><integer name=\"max_depth\" value=\"2.5\"/>"
                 "</integrator>\n",
                 2, 0, "integer");
}

TEST_F(MitsubaTest, FiltersAndSamplers) {
    const auto path = [&](const std::string& film, const std::string& sampler) {
        return load("<sensor type=\"perspective\"><film type=\"hdrfilm\">" + film +
                    "</film><sampler type=\"" + sampler + "\"/></sensor>\n" + kSphere);
    };
    scene::Scene s = path("", "independent");  // hdrfilm's default: gaussian, stddev 0.5
    EXPECT_EQ(s.settings.path.filter, scene::FilterKind::kGaussian);
    EXPECT_FLOAT_EQ(s.settings.path.filter_radius, 1.5f);
    EXPECT_EQ(s.settings.width, 768);
    EXPECT_EQ(s.settings.height, 576);
    EXPECT_EQ(s.settings.spp, 4);
    s = path("<rfilter type=\"tent\"/>", "multijitter");
    EXPECT_EQ(s.settings.path.filter, scene::FilterKind::kGaussian);
    EXPECT_EQ(s.settings.path.sampler, scene::SamplerKind::kSobol);
    EXPECT_TRUE(has_approximation(s, "tent"));
    EXPECT_TRUE(has_approximation(s, "Sobol"));
    s = path("<rfilter type=\"mitchell\"/>", "independent");
    EXPECT_EQ(s.settings.path.filter, scene::FilterKind::kMitchell);
    EXPECT_FLOAT_EQ(s.settings.path.filter_radius, 2);
}

TEST_F(MitsubaTest, AnalyticShapes) {
    const scene::Scene s = load(
        "<shape type=\"sphere\"><point name=\"center\" x=\"1\" y=\"2\" z=\"3\"/>"
        "<float name=\"radius\" value=\"0.5\"/></shape>\n"
        "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate x=\"1\" angle=\"-90\"/>"
        "</transform></shape>\n"
        "<shape type=\"rectangle\"><boolean name=\"flip_normals\" value=\"true\"/></shape>\n"
        "<shape type=\"cube\"/>\n<shape type=\"disk\"/>\n");
    ASSERT_EQ(s.shapes.size(), 5u);
    EXPECT_EQ(s.shapes[0].type, scene::ShapeType::kSphere);
    expect_vec(s.shapes[0].center, Vec3f(1, 2, 3));
    EXPECT_FLOAT_EQ(s.shapes[0].radius, 0.5f);
    // The rectangle faces +z; turned −90° about x it faces +y.
    const scene::Shape& r = s.shapes[1];
    EXPECT_EQ(r.type, scene::ShapeType::kQuad);
    expect_vec(normalize(transform_vector(r.world_from_object, cross(r.u, r.v))), Vec3f(0, 1, 0));
    expect_vec(normalize(cross(s.shapes[2].u, s.shapes[2].v)), Vec3f(0, 0, -1));
    EXPECT_EQ(s.shapes[3].type, scene::ShapeType::kBox);
    expect_vec(s.shapes[3].box_min, Vec3f(-1));
    EXPECT_EQ(s.shapes[4].type, scene::ShapeType::kDisk);
    expect_vec(s.shapes[4].normal, Vec3f(0, 0, 1));
}

TEST_F(MitsubaTest, ObjAndPlyMeshes) {
    write("m/quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                        "f 1/1 2/2 3/3 4/4\n");
    write("m/tri.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                       "property float y\nproperty float z\nelement face 1\n"
                       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 0 1\n"
                       "3 0 1 2\n");
    const scene::Scene s = load(
        "<shape type=\"obj\"><string name=\"filename\" value=\"m/quad.obj\"/>"
        "<transform name=\"to_world\"><translate z=\"2\"/></transform></shape>\n"
        "<shape type=\"obj\"><string name=\"filename\" value=\"m/quad.obj\"/>"
        "<boolean name=\"face_normals\" value=\"true\"/>"
        "<boolean name=\"flip_normals\" value=\"true\"/></shape>\n"
        "<shape type=\"ply\"><string name=\"filename\" value=\"m/tri.ply\"/></shape>\n");
    ASSERT_EQ(s.shapes.size(), 3u);
    const scene::Mesh& a = s.meshes[size_t(s.shapes[0].mesh)];
    EXPECT_EQ(a.triangle_count(), 2u);
    EXPECT_FLOAT_EQ(transform_point(s.shapes[0].world_from_object, a.positions[0]).z, 2);
    ASSERT_EQ(a.uvs.size(), a.positions.size());  // flip_tex_coords (default) keeps OBJ's v
    // face_normals: every triangle's own vertices with its geometric normal; flipped: −z.
    const scene::Mesh& b = s.meshes[size_t(s.shapes[1].mesh)];
    ASSERT_EQ(b.normals.size(), 6u);
    for (const Vec3f& n : b.normals) expect_vec(n, Vec3f(0, 0, -1));
    const uint32_t* ix = &b.indices[0];
    expect_vec(normalize(cross(b.positions[ix[1]] - b.positions[ix[0]],
                               b.positions[ix[2]] - b.positions[ix[0]])),
               Vec3f(0, 0, -1));
    EXPECT_EQ(s.meshes[size_t(s.shapes[2].mesh)].triangle_count(), 1u);
    expect_error("<shape type=\"obj\"><string name=\"filename\" value=\"none.obj\"/></shape>\n", 2,
                 0, "not found");
    expect_error("<shape type=\"ply\"><string name=\"filename\" value=\"none.ply\"/></shape>\n", 2,
                 0, "none.ply");
}

TEST_F(MitsubaTest, Bsdfs) {
    const scene::Scene s = load(
        "<bsdf type=\"conductor\" id=\"au\"><string name=\"material\" value=\"Au\"/></bsdf>\n"
        "<bsdf type=\"roughconductor\" id=\"rc\"><string name=\"distribution\" value=\"ggx\"/>"
        "<float name=\"alpha\" value=\"0.25\"/><rgb name=\"eta\" value=\"0.2, 0.9, 1.1\"/>"
        "<rgb name=\"k\" value=\"3.9, 2.4, 2.1\"/></bsdf>\n"
        "<bsdf type=\"dielectric\" id=\"water\"><string name=\"int_ior\" value=\"water\"/>"
        "<float name=\"ext_ior\" value=\"1\"/></bsdf>\n"
        "<bsdf type=\"roughdielectric\" id=\"rd\"><float name=\"alpha\" value=\"0.04\"/></bsdf>\n"
        "<bsdf type=\"plastic\" id=\"pl\"><rgb name=\"diffuse_reflectance\" value=\"0.2, 0.4, 0.6\"/>"
        "</bsdf>\n"
        "<bsdf type=\"twosided\" id=\"ts\"><bsdf type=\"diffuse\">"
        "<spectrum name=\"reflectance\" value=\"0.25\"/></bsdf></bsdf>\n"
        "<shape type=\"sphere\"><ref id=\"au\"/></shape><shape type=\"sphere\"><ref id=\"rc\"/></shape>"
        "<shape type=\"sphere\"><ref id=\"water\"/></shape><shape type=\"sphere\"><ref id=\"rd\"/>"
        "</shape><shape type=\"sphere\"><ref id=\"pl\"/></shape><shape type=\"sphere\"><ref "
        "id=\"ts\"/></shape>\n");
    ASSERT_EQ(s.shapes.size(), 6u);
    const auto mat = [&](int i) { return s.materials[size_t(s.shapes[size_t(i)].material)]; };
    EXPECT_EQ(mat(0).model, scene::BsdfModel::kConductor);
    EXPECT_EQ(mat(0).eta, scene::conductor_preset("gold")->eta);
    EXPECT_FLOAT_EQ(mat(0).roughness, 0);
    EXPECT_FLOAT_EQ(mat(1).roughness, 0.5f);  // alpha = roughness²
    expect_vec(mat(1).eta, Vec3f(0.2f, 0.9f, 1.1f));
    EXPECT_EQ(mat(2).model, scene::BsdfModel::kDielectric);
    EXPECT_NEAR(mat(2).ior, 1.333f, 1e-4f);
    EXPECT_FLOAT_EQ(mat(3).roughness, 0.2f);
    EXPECT_NEAR(mat(3).ior, 1.5046f / 1.00028f, 1e-5f);  // bk7 in air, Mitsuba's defaults
    EXPECT_EQ(mat(4).model, scene::BsdfModel::kAuto);
    expect_vec(mat(4).kd, Vec3f(0.2f, 0.4f, 0.6f));
    const float f0 = std::pow((1.49f / 1.00028f - 1) / (1.49f / 1.00028f + 1), 2.0f);
    expect_vec(mat(4).kr, Vec3f(f0), 1e-5f);
    expect_vec(mat(5).kd, Vec3f(0.25f));
    EXPECT_TRUE(has_approximation(s, "beckmann"));  // roughdielectric's default distribution
    EXPECT_TRUE(has_approximation(s, "plastic"));
    EXPECT_TRUE(has_approximation(s, "one-sided"));  // the conductors are not in a twosided
}

// Mitsuba's BSDFs are one-sided; Candela's path tracer shades both faces alike. A twosided
// diffuse maps exactly; a bare diffuse is listed as approximate.
TEST_F(MitsubaTest, OneSidedIsListedTwosidedIsExact) {
    const scene::Scene two = load(
        "<sensor type=\"perspective\"><sampler type=\"independent\"/><film type=\"hdrfilm\">"
        "<rfilter type=\"box\"/></film></sensor>\n"
        "<shape type=\"sphere\"><bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf></shape>\n");
    EXPECT_TRUE(two.approximations.empty()) << two.approximations.front();
    const scene::Scene one = load("<shape type=\"sphere\"><bsdf type=\"diffuse\"/></shape>\n");
    EXPECT_TRUE(has_approximation(one, "one-sided"));
}

TEST_F(MitsubaTest, Emitters) {
    const std::string hdr = std::string(CANDELA_SOURCE_DIR) + "/assets/hdri/studio_small_03_1k.hdr";
    const scene::Scene s = load(
        "<emitter type=\"point\"><point name=\"position\" value=\"1, 2, 3\"/>"
        "<rgb name=\"intensity\" value=\"3.14159265\"/></emitter>\n"
        "<emitter type=\"spot\"><transform name=\"to_world\"><lookat origin=\"0, 5, 0\" "
        "target=\"0, 0, 0\" up=\"0, 0, 1\"/></transform><float name=\"cutoff_angle\" value=\"30\"/>"
        "<float name=\"beam_width\" value=\"20\"/></emitter>\n"
        "<emitter type=\"directional\"><vector name=\"direction\" value=\"0, -2, 0\"/>"
        "<rgb name=\"irradiance\" value=\"2\"/></emitter>\n"
        "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.1, 0.2, 0.3\"/></emitter>\n"
        "<emitter type=\"envmap\"><string name=\"filename\" value=\"" + hdr + "\"/>"
        "<float name=\"scale\" value=\"2\"/><transform name=\"to_world\"><rotate y=\"1\" "
        "angle=\"90\"/></transform></emitter>\n"
        "<shape type=\"rectangle\"><emitter type=\"area\"><spectrum name=\"radiance\" "
        "value=\"400:1, 700:1\"/></emitter></shape>\n");
    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(s.lights[0].type, scene::LightType::kPoint);
    expect_vec(s.lights[0].position, Vec3f(1, 2, 3));
    expect_vec(s.lights[0].diffuse, Vec3f(1), 1e-5f);  // radiant intensity π → GL I = 1
    EXPECT_FLOAT_EQ(s.lights[0].kq, 1);
    EXPECT_EQ(s.lights[1].type, scene::LightType::kSpot);
    expect_vec(s.lights[1].position, Vec3f(0, 5, 0));
    expect_vec(s.lights[1].spot_direction, Vec3f(0, -1, 0));
    EXPECT_FLOAT_EQ(s.lights[1].spot_cutoff_deg, 25);
    EXPECT_EQ(s.lights[2].type, scene::LightType::kDirectional);
    expect_vec(s.lights[2].direction, Vec3f(0, -1, 0));
    expect_vec(s.lights[2].diffuse, Vec3f(2 / kPi));
    expect_vec(s.background, Vec3f(0.1f, 0.2f, 0.3f));
    EXPECT_GE(s.environment.texture, 0);
    EXPECT_FLOAT_EQ(s.environment.intensity, 2);
    EXPECT_NEAR(s.environment.rotation_deg, -90, 1e-3);
    // The area light's constant spectrum, unweighted: equal energy, luminance 1 (less the part
    // outside 400–700 nm, about 0.1 %).
    const scene::Material& m = s.materials[size_t(s.shapes[0].material)];
    EXPECT_NEAR(luminance(m.ke), 1, 0.01);
    EXPECT_GT(m.ke.x, m.ke.z);
    EXPECT_TRUE(has_approximation(s, "spot"));
    expect_error("<emitter type=\"area\"/>\n", 2, 0, "inside a <shape>");
}

// Reflectance spectra go to RGB under the scene's one emission spectrum: under an emitter that is
// blue only, a white-in-blue, black-elsewhere reflectance is white.
TEST_F(MitsubaTest, ReflectanceSpectraUnderTheScenesIlluminant) {
    const std::string blue_refl =
        "<shape type=\"sphere\"><bsdf type=\"twosided\"><bsdf type=\"diffuse\"><spectrum "
        "name=\"reflectance\" value=\"400:1, 500:1, 501:0, 700:0\"/></bsdf></bsdf></shape>\n";
    const scene::Scene under_blue =
        load(blue_refl + "<shape type=\"rectangle\"><emitter type=\"area\"><spectrum "
                         "name=\"radiance\" value=\"420:1, 480:1\"/></emitter></shape>\n");
    const Vec3f kd = under_blue.materials[size_t(under_blue.shapes[0].material)].kd;
    EXPECT_NEAR(kd.z, 1, 0.01);
    EXPECT_TRUE(has_approximation(under_blue, "the scene's one emission spectrum"));
    // With an RGB emitter: D65, as Mitsuba's RGB variants; the same spectrum is blue, not white.
    const scene::Scene under_d65 =
        load(blue_refl + "<shape type=\"rectangle\"><emitter type=\"area\"><rgb "
                         "name=\"radiance\" value=\"1\"/></emitter></shape>\n");
    const Vec3f kd65 = under_d65.materials[size_t(under_d65.shapes[0].material)].kd;
    EXPECT_GT(kd65.z, 2 * kd65.x);
    EXPECT_LT(kd65.x, 0.2f);
    EXPECT_TRUE(has_approximation(under_d65, "under D65"));
}

TEST_F(MitsubaTest, CornellBoxListsItsApproximations) {
    const scene::Scene s = load_mitsuba(std::string(CANDELA_SOURCE_DIR) +
                                        "/assets/cornell-box/mitsuba-cbox/cbox.xml");
    EXPECT_EQ(s.shapes.size(), 8u);
    EXPECT_EQ(s.settings.spp, 128);
    EXPECT_EQ(s.settings.width, 256);
    EXPECT_EQ(s.settings.path.max_depth, 5);
    EXPECT_TRUE(has_approximation(s, "reflectance spectra"));
    EXPECT_TRUE(has_approximation(s, "one-sided"));
    EXPECT_TRUE(has_approximation(s, "gaussian"));
    // The split version of the same box: includes, a forward ref to the emitter.
    const scene::Scene split = load_mitsuba(std::string(CANDELA_SOURCE_DIR) +
                                            "/assets/cornell-box/mitsuba-cbox/cbox-spectral.xml");
    ASSERT_EQ(split.shapes.size(), s.shapes.size());
    for (size_t i = 0; i < s.shapes.size(); ++i) {
        const scene::Material& a = s.materials[size_t(s.shapes[i].material)];
        const scene::Material& b = split.materials[size_t(split.shapes[i].material)];
        expect_vec(a.kd, b.kd);
        expect_vec(a.ke, b.ke);
    }
}

// ---- bad input ----

TEST_F(MitsubaTest, UnknownPluginIsAnErrorOrOneWarningWhenLenient) {
    const std::string body = "<shape type=\"sphere\">\n  <bsdf type=\"hair\"/>\n</shape>\n";
    expect_error(body, 3, 3, "bsdf \"hair\"");
    const scene::Scene s = load(body + "<shape type=\"sphere\"><bsdf type=\"hair\"/></shape>\n",
                                true);
    EXPECT_EQ(std::count_if(warnings().begin(), warnings().end(),
                            [](const std::string& w) {
                                return w.find("skipped (--lenient)") != std::string::npos;
                            }),
              1);  // one warning for the kind, not one per shape
    expect_vec(s.materials[size_t(s.shapes[0].material)].kd, Vec3f(0.5f));
    expect_error("<shape type=\"torus\"/>\n", 2, 0, "shape \"torus\"");
    expect_error("<emitter type=\"sunsky\"/>\n" + std::string(kSphere), 2, 0, "emitter");
    expect_error(std::string(kSphere) + "<shape type=\"sphere\"><float name=\"radiuss\" "
                 "value=\"2\"/></shape>\n",
                 3, 0, "\"radiuss\"");
}

TEST_F(MitsubaTest, WrongTypesAndValues) {
    expect_error("<sensor type=\"perspective\">\n<string name=\"fov\" value=\"45\"/></sensor>\n", 3,
                 0, "\"fov\" must be a <float>, got <string>");
    expect_error("<sensor type=\"perspective\"><float name=\"fov\" value=\"wide\"/></sensor>\n", 2,
                 0, "expected a finite number");
    expect_error("<shape type=\"sphere\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" "
                 "value=\"1, 2\"/></bsdf></shape>\n",
                 2, 0, "3 numbers");
    expect_error("<shape type=\"sphere\"><bsdf type=\"diffuse\"><spectrum name=\"reflectance\" "
                 "value=\"500:0.5, 400:0.5\"/></bsdf></shape>\n",
                 2, 0, "increase");
    expect_error("<shape type=\"sphere\"><boolean name=\"flip_normals\" value=\"yes\"/></shape>\n",
                 2, 0, "true or false");
    expect_error("<shape/>\n", 2, 0, "type attribute");
}

TEST_F(MitsubaTest, MissingFilesAndUnknownIds) {
    expect_error("\n<include filename=\"nowhere.xml\"/>\n", 3, 0, "include file");
    expect_error("<shape type=\"sphere\">\n  <ref id=\"nothing\"/>\n</shape>\n", 3, 3,
                 "no object has this id");
    expect_error("<bsdf type=\"diffuse\" id=\"a\"/>\n<bsdf type=\"diffuse\" id=\"a\"/>\n", 3, 0,
                 "already defined");
    write("self.xml", "<scene version=\"3.0.0\"><include filename=\"self.xml\"/></scene>");
    expect_error("<include filename=\"self.xml\"/>\n", 0, 0, "nested deeper");
}

TEST_F(MitsubaTest, MalformedXmlAtLineAndColumn) {
    // The <shape> on line 2 is never closed: pugixml stops at </scene> on line 3.
    try {
        load("<shape type=\"sphere\">\n");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(e.line(), 3) << e.what();
        EXPECT_GT(e.column(), 0) << e.what();
        EXPECT_NE(std::string(e.what()).find("malformed XML"), std::string::npos) << e.what();
    }
    try {
        load_mitsuba(write("bad.xml", "<scene version=\"3.0.0\">\n  <shape type=\"sphere\" x=>\n"));
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(e.line(), 2) << e.what();
        EXPECT_EQ(e.column(), 26) << e.what();
    }
    expect_error("", 0, 0, "nothing to render");
    std::string deep;
    for (int i = 0; i < 100; ++i) deep += "<bsdf type=\"twosided\">";
    for (int i = 0; i < 100; ++i) deep += "</bsdf>";
    expect_error("<shape type=\"sphere\">" + deep + "</shape>\n", 2, 0, "nested deeper");
    try {
        load_mitsuba(write("old.xml", "<scene version=\"0.6.0\"><shape type=\"sphere\"/></scene>"));
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace candela::io
