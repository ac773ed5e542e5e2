// pbrt-v4 directives beyond the core (issue 23's second part): the orthographic camera,
// coordinate systems, object instances, loopsubdiv, textures, spectra, the layered and mixed
// materials and image infinite lights. Each is checked against an expectation computed
// independently of the loader: an analytic pixel count, the same scene written without the
// directive, published colorimetry, pbrt's own formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "candela/app/methods.h"
#include "candela/core/error.h"
#include "candela/film/film.h"
#include "candela/io/image.h"
#include "candela/io/pbrt.h"
#include "candela/io/pbrt_envmap.h"
#include "candela/io/pbrt_spectra.h"
#include "candela/scene/tessellate.h"
#include "candela/trace/environment.h"
#include "support/file_fixture.h"

namespace candela::io {
namespace {

class PbrtMore : public candela::testing::FileFixture {
protected:
    scene::Scene load(const std::string& text, bool lenient = false) {
        LoadOptions o;
        o.lenient = lenient;
        return load_pbrt(write("s.pbrt", text), o);
    }
    void expect_error(const std::string& text, const std::string& needle) {
        try {
            load(text);
            ADD_FAILURE() << "no error for:\n" << text;
        } catch (const Error& e) {
            EXPECT_GT(e.line(), 0) << e.what();
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    }
    bool has_approximation(const scene::Scene& s, const std::string& needle) {
        for (const std::string& a : s.approximations)
            if (a.find(needle) != std::string::npos) return true;
        return false;
    }
};

const char* kTriangle =
    "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2]\n";
const char* kCamera = "Scale -1 1 1\nLookAt 0 0 5  0 0 0  0 1 0\n";

// An emitting sphere of radius 0.5 seen by an orthographic camera covers π·0.5² of the screen
// window's area, whatever its distance: 64×32 pixels over [-2, 2]×[-1, 1] → π·0.25/0.0625² ≈ 201.
TEST_F(PbrtMore, OrthographicCameraSeesTrueSizes) {
    const std::string world =
        "WorldBegin\nAttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [1 1 1]\n"
        "Translate 0.3 0 -3\nShape \"sphere\" \"float radius\" 0.5\nAttributeEnd\n";
    for (const std::string window : {"", "\"float screenwindow\" [-2 2 -1 1]"}) {
        scene::Scene s = load(std::string(kCamera) + "Camera \"orthographic\" " + window +
                              "\nFilm \"rgb\" \"integer xresolution\" 64 \"integer yresolution\" "
                              "32\nSampler \"independent\" \"integer pixelsamples\" 4\n" + world);
        ASSERT_EQ(s.camera.projection, scene::Camera::Projection::kOrthographic);
        EXPECT_FLOAT_EQ(s.camera.ortho_height, 2);  // default: [-1, 1] on the shorter axis
        render::Settings ro;
        const film::Film f = app::make_method("path")->render(s, ro);
        int lit = 0;
        double cx = 0;
        for (int y = 0; y < f.height; ++y)
            for (int x = 0; x < f.width; ++x)
                if (f.at(x, y).x > 0.5f) {
                    ++lit;
                    cx += x + 0.5;
                }
        EXPECT_NEAR(lit, kPi * 0.25 / (0.0625 * 0.0625), 12);
        // Centre at x = 0.3 → pixel 32 + 0.3/0.0625 = 36.8 (no mirror under Scale -1 1 1).
        EXPECT_NEAR(cx / lit, 36.8, 0.5);
    }
    scene::Scene s = load(std::string(kCamera) +
                          "Camera \"orthographic\" \"float screenwindow\" [-0.5 0.5 -1 1]\n"
                          "Film \"rgb\" \"integer xresolution\" 32 \"integer yresolution\" 64\n" +
                          world);
    EXPECT_FLOAT_EQ(s.camera.ortho_height, 2);
    expect_error(std::string(kCamera) +
                     "Camera \"orthographic\" \"float screenwindow\" [0 2 -1 1]\n" + world,
                 "screenwindow");
}

// CoordinateSystem stores the current transform; CoordSysTransform restores it; "camera" is the
// camera's frame: a sphere 2 units along pbrt's camera +z is 2 units in front of Candela's eye.
TEST_F(PbrtMore, CoordinateSystemsAndTheCameraFrame) {
    for (const char* prefix : {"", "Scale -1 1 1\n"}) {
        scene::Scene s = load(std::string(prefix) +
                              "LookAt 1 2 5  1 2 0  0 1 0\nCamera \"perspective\"\nWorldBegin\n"
                              "Translate 1 2 3\nCoordinateSystem \"here\"\nIdentity\n"
                              "CoordSysTransform \"here\"\nShape \"sphere\"\n"
                              "CoordSysTransform \"camera\"\nTranslate 0.5 0 2\nShape \"sphere\"\n");
        ASSERT_EQ(s.shapes.size(), 2u);
        const Vec3f a = transform_point(s.shapes[0].world_from_object, Vec3f(0));
        EXPECT_NEAR(std::fabs(a.x), 1, 1e-5f);  // mirrored or not
        EXPECT_NEAR(a.y, 2, 1e-5f);
        EXPECT_NEAR(a.z, 3, 1e-5f);
        const Vec3f e = transform_point(
            s.camera.eye_from_world(), transform_point(s.shapes[1].world_from_object, Vec3f(0)));
        EXPECT_NEAR(e.z, -2, 1e-4f);
        EXPECT_NEAR(e.y, 0, 1e-4f);
        // pbrt's camera +x is on the image's right in pbrt's image, which the loader keeps.
        EXPECT_NEAR(e.x, 0.5f, 1e-4f);
    }
    expect_error("WorldBegin\nCoordSysTransform \"nowhere\"\n", "no coordinate system");
}

TEST_F(PbrtMore, ImportReadsLikeInclude) {
    write("part.pbrt", kTriangle);
    scene::Scene s = load("WorldBegin\nImport \"part.pbrt\"\nShape \"sphere\"\n");
    ASSERT_EQ(s.shapes.size(), 2u);
    EXPECT_EQ(s.shapes[0].type, scene::ShapeType::kMesh);
}

// Instances are the object's shapes placed by the instance's transform: the same world geometry
// (tessellated, with windings) as the scene written out by hand; the definition itself is not
// rendered; a mirroring instance keeps pbrt's facing (its windings reversed, as a mirroring
// transform does to a shape written in place).
TEST_F(PbrtMore, ObjectInstancesEqualTheShapesWrittenInPlace) {
    const std::string object =
        "AttributeBegin\nTranslate 0 1 0\n" + std::string(kTriangle) +
        "Shape \"disk\" \"float radius\" 0.5\nAttributeEnd\n";
    const std::string placements[] = {"Translate 2 0 0\n", "Rotate 30 0 1 0\nScale 1 2 1\n",
                                      "Scale -1 1 1\n"};
    std::string inst = "WorldBegin\nObjectBegin \"thing\"\n" + object + "ObjectEnd\n";
    std::string flat = "WorldBegin\n";
    for (const std::string& p : placements) {
        inst += "AttributeBegin\n" + p + "ObjectInstance \"thing\"\nAttributeEnd\n";
        flat += "AttributeBegin\n" + p + object + "AttributeEnd\n";
    }
    for (const char* camera : {"", kCamera}) {
        const scene::Scene a = load(camera + inst), b = load(camera + flat);
        ASSERT_EQ(a.shapes.size(), 6u);
        ASSERT_EQ(b.shapes.size(), 6u);
        for (size_t i = 0; i < 6; ++i) {
            const scene::Mesh ma = scene::tessellate(a, a.shapes[i]),
                              mb = scene::tessellate(b, b.shapes[i]);
            ASSERT_EQ(ma.indices, mb.indices) << i;
            ASSERT_EQ(ma.positions.size(), mb.positions.size());
            for (size_t v = 0; v < ma.positions.size(); ++v)
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(ma.positions[v][c], mb.positions[v][c], 1e-5f) << i << " " << v;
            // Facing: the triangle's geometric normal against the tessellated normal.
            if (!ma.normals.empty()) {
                const Vec3f g = cross(ma.positions[ma.indices[1]] - ma.positions[ma.indices[0]],
                                      ma.positions[ma.indices[2]] - ma.positions[ma.indices[0]]);
                const Vec3f h = cross(mb.positions[mb.indices[1]] - mb.positions[mb.indices[0]],
                                      mb.positions[mb.indices[2]] - mb.positions[mb.indices[0]]);
                EXPECT_GT(dot(g, h), 0) << i;
            }
        }
    }
    // The mesh data is shared by every instance, the mirroring one too.
    const scene::Scene a = load(inst);
    EXPECT_EQ(a.shapes[0].mesh, a.shapes[2].mesh);
    EXPECT_EQ(a.shapes[0].mesh, a.shapes[4].mesh);
    EXPECT_EQ(a.meshes.size(), 1u);
    expect_error("WorldBegin\nObjectInstance \"none\"\n", "no object named");
    expect_error("WorldBegin\nObjectBegin \"x\"\n" + std::string(kTriangle), "ObjectEnd");
    expect_error("WorldBegin\nObjectEnd\n", "ObjectEnd without");
}

TEST_F(PbrtMore, LoopSubdivShape) {
    scene::Scene s = load(
        "WorldBegin\nShape \"loopsubdiv\" \"integer levels\" 2 \"point3 P\" "
        "[1 1 1  -1 -1 1  -1 1 -1  1 -1 -1] \"integer indices\" [0 1 2  0 3 1  0 2 3  1 3 2]\n");
    ASSERT_EQ(s.shapes.size(), 1u);
    const scene::Mesh& m = s.meshes[size_t(s.shapes[0].mesh)];
    EXPECT_EQ(m.triangle_count(), 4u * 16);
    // Tetrahedron vertices have valence 3 (β = 3/16, γ = 1/(3 + 2) = 1/5): the limit of a
    // vertex v with ring sum −v is (1 − 3/5)·v − v/5 = v/5, at every level.
    Vec3f p0 = m.positions[0];
    EXPECT_NEAR(length(p0), std::sqrt(3.0f) / 5, 1e-4f);
    expect_error("WorldBegin\nShape \"loopsubdiv\" \"integer levels\" 11 \"point3 P\" [0 0 0 1 0 "
                 "0 0 1 0]\n",
                 "levels");
}

// pbrt-v4's checkerboard: (⌊su·u + du⌋ + ⌊sv·v + dv⌋) even → tex1, else tex2.
TEST_F(PbrtMore, CheckerboardTextureOnDiffuseReflectance) {
    scene::Scene s = load(
        "WorldBegin\nTexture \"ch\" \"spectrum\" \"checkerboard\" \"float uscale\" 4 \"float "
        "vscale\" 3\n  \"float udelta\" 0.25 \"float vdelta\" 0.5 \"rgb tex1\" [1 0 0] \"float "
        "tex2\" 0.25\nMaterial \"diffuse\" \"texture reflectance\" \"ch\"\n" +
        std::string(kTriangle));
    const scene::Material& m = s.materials[size_t(s.shapes[0].material)];
    ASSERT_TRUE(m.has_checker);
    ASSERT_GE(m.diffuse_texture, 0);
    for (int i = 0; i < 200; ++i) {
        const Vec2f uv(float(i % 17) / 17.0f + 0.013f, float(i / 17) / 12.0f + 0.007f);
        const long k = long(std::floor(4 * uv.x + 0.25f)) + long(std::floor(3 * uv.y + 0.5f));
        const Vec3f want = k % 2 == 0 ? Vec3f(1, 0, 0) : Vec3f(0.25f);
        const Vec3f got = scene::checker_color(m.checker, m.diffuse_uv.apply(uv));
        EXPECT_EQ(got, want) << uv.x << " " << uv.y;
    }
}

TEST_F(PbrtMore, ImagemapTextureScaleInvertEncoding) {
    film::Film img(2, 1);
    img.at(0, 0) = Vec3f(0.2f, 0.4f, 0.6f);
    img.at(1, 0) = Vec3f(1, 0.5f, 0);
    const std::string exr = (dir_ / "t.exr").string();
    write_exr(exr, img);
    // 8 bits: sRGB-decoded by default; linear or a gamma on request.
    write_png((dir_ / "t.png").string(), 1, 1, {128, 64, 255});
    scene::Scene s = load(
        "WorldBegin\nTexture \"a\" \"spectrum\" \"imagemap\" \"string filename\" \"t.exr\" \"float "
        "scale\" 0.5 \"bool invert\" true \"string filter\" \"point\" \"string wrap\" \"clamp\"\n"
        "Texture \"b\" \"spectrum\" \"imagemap\" \"string filename\" \"t.png\" \"string "
        "encoding\" \"gamma 2\"\nTexture \"c\" \"spectrum\" \"imagemap\" \"string filename\" "
        "\"t.png\"\nMaterial \"diffuse\" \"texture reflectance\" \"a\"\n" +
        std::string(kTriangle) + "Material \"diffuse\" \"texture reflectance\" \"b\"\n" +
        kTriangle + "Material \"diffuse\" \"texture reflectance\" \"c\"\n" + kTriangle);
    auto tex = [&](int shape) -> const scene::Texture& {
        const scene::Material& m = s.materials[size_t(s.shapes[size_t(shape)].material)];
        EXPECT_EQ(m.kd, Vec3f(1));
        return s.textures[size_t(m.diffuse_texture)];
    };
    const scene::Texture& a = tex(0);
    EXPECT_NEAR(a.rgba[0], 1 - 0.1f, 1e-3f);  // 1 − 0.5·0.2
    EXPECT_NEAR(a.rgba[4], 0.5f, 1e-3f);       // 1 − 0.5·1
    EXPECT_NEAR(a.rgba[6], 1, 1e-3f);
    EXPECT_EQ(a.sampler.mag_filter, scene::TextureFilter::kNearest);
    EXPECT_EQ(a.sampler.wrap_s, scene::TextureWrap::kClampToEdge);
    EXPECT_NEAR(tex(1).rgba[0], std::pow(128 / 255.0f, 2.0f), 1e-3f);
    EXPECT_NEAR(tex(1).rgba[2], 1, 1e-3f);
    // sRGB's decoding of 128: ((128/255 + 0.055)/1.055)^2.4.
    EXPECT_NEAR(tex(2).rgba[0], std::pow((128 / 255.0f + 0.055f) / 1.055f, 2.4f), 1e-3f);
    expect_error("WorldBegin\nMaterial \"diffuse\" \"texture reflectance\" \"nope\"\n",
                 "no texture named");
    expect_error("WorldBegin\nTexture \"a\" \"spectrum\" \"imagemap\" \"string filename\" "
                 "\"missing.png\"\n",
                 "missing.png");
}

// Against the CIE 1931 Planckian locus by Kim et al.'s cubic splines (US patent 7,024,034; the
// usual approximation, within 0.001 of the exact locus), independent of the integration here.
Vec2f planckian_xy(double t) {
    double x = t <= 4000 ? -0.2661239e9 / (t * t * t) - 0.2343589e6 / (t * t) + 0.8776956e3 / t + 0.179910
                         : -3.0258469e9 / (t * t * t) + 2.1070379e6 / (t * t) + 0.2226347e3 / t + 0.240390;
    double y = t <= 2222   ? -1.1063814 * x * x * x - 1.34811020 * x * x + 2.18555832 * x - 0.20219683
               : t <= 4000 ? -0.9549476 * x * x * x - 1.37418593 * x * x + 2.09137015 * x - 0.16748867
                           : 3.0817580 * x * x * x - 5.87338670 * x * x + 3.75112997 * x - 0.37001483;
    return Vec2f(float(x), float(y));
}

TEST(PbrtSpectra, BlackbodyFollowsThePlanckianLocusAtLuminanceOne) {
    for (float t : {2500.0f, 3000.0f, 4000.0f, 5000.0f, 6500.0f, 9000.0f, 15000.0f}) {
        const Vec3f c = blackbody_rgb(t);
        // Rec.709 → XYZ (the inverse of sRGB's matrix).
        const float X = 0.4124564f * c.x + 0.3575761f * c.y + 0.1804375f * c.z;
        const float Y = 0.2126729f * c.x + 0.7151522f * c.y + 0.0721750f * c.z;
        const float Z = 0.0193339f * c.x + 0.1191920f * c.y + 0.9503041f * c.z;
        EXPECT_NEAR(Y, 1, 2e-3f) << t;
        const Vec2f want = planckian_xy(t);
        EXPECT_NEAR(X / (X + Y + Z), want.x, 4e-3f) << t;
        EXPECT_NEAR(Y / (X + Y + Z), want.y, 4e-3f) << t;
    }
    // D65 is Rec.709's white.
    const Vec3f d65 = named_spectrum("stdillum-D65")->rgb;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(d65[c], 1, 2e-3f);
    EXPECT_FALSE(named_spectrum("canon_eos_100d_r").has_value());
}

TEST_F(PbrtMore, SpectraInTheLoaderAreRgbWithANote) {
    scene::Scene s = load(
        "WorldBegin\nLightSource \"point\" \"blackbody I\" [3000] \"float scale\" 2\n"
        "LightSource \"distant\" \"spectrum L\" \"stdillum-D65\"\n"
        "Material \"dielectric\" \"spectrum eta\" \"glass-BK7\"\n" + std::string(kTriangle) +
        "AttributeBegin\nAreaLightSource \"diffuse\" \"blackbody L\" [6500]\n" + kTriangle +
        "AttributeEnd\n");
    const Vec3f bb = blackbody_rgb(3000);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.lights[0].diffuse[c], 2 * bb[c] / kPi, 1e-6f);
    EXPECT_NEAR(s.lights[1].diffuse.y, 1 / kPi, 1e-3f);
    EXPECT_FLOAT_EQ(s.materials[size_t(s.shapes[0].material)].ior, 1.5168f);
    EXPECT_EQ(s.materials[size_t(s.shapes[1].material)].ke, blackbody_rgb(6500));
    EXPECT_TRUE(has_approximation(s, "blackbody 3000 K"));
    EXPECT_TRUE(has_approximation(s, "stdillum-D65"));
    EXPECT_TRUE(has_approximation(s, "glass-BK7"));
    expect_error("WorldBegin\nMaterial \"diffuse\" \"blackbody reflectance\" [3000]\n" +
                     std::string(kTriangle),
                 "emitters only");
    expect_error("WorldBegin\nLightSource \"point\" \"spectrum I\" \"metal-XY-eta\"\n",
                 "known: stdillum-D65");
}

TEST_F(PbrtMore, ThinDielectricCoatedDiffuseAndMix) {
    scene::Scene s = load(
        "WorldBegin\nMaterial \"thindielectric\" \"float eta\" 1.5\n" + std::string(kTriangle) +
        "Material \"coateddiffuse\" \"rgb reflectance\" [0.2 0.4 0.6] \"float roughness\" 0.0625\n" +
        kTriangle +
        "MakeNamedMaterial \"red\" \"string type\" \"diffuse\" \"rgb reflectance\" [1 0 0]\n"
        "MakeNamedMaterial \"blue\" \"string type\" \"diffuse\" \"rgb reflectance\" [0 0 1]\n"
        "MakeNamedMaterial \"metal\" \"string type\" \"conductor\"\n"
        "Material \"mix\" \"string materials\" [\"red\" \"blue\"] \"float amount\" 0.25\n" +
        kTriangle + "Material \"mix\" \"string materials\" [\"red\" \"metal\"] \"float amount\" 0.7\n" +
        kTriangle);
    auto mat = [&](int i) { return s.materials[size_t(s.shapes[size_t(i)].material)]; };
    // A sheet of index 1.5: R = 0.04 per face, R' = R + T²R/(1 − R²) = 2R/(1 + R) = 0.0769.
    EXPECT_EQ(mat(0).model, scene::BsdfModel::kDielectric);
    EXPECT_FLOAT_EQ(mat(0).ior, 1);
    EXPECT_NEAR(mat(0).kt.x, 1 - 0.08f / 1.04f, 1e-5f);
    EXPECT_EQ(mat(1).model, scene::BsdfModel::kMetallicRoughness);
    EXPECT_EQ(mat(1).base_color, Vec3f(0.2f, 0.4f, 0.6f));
    EXPECT_FLOAT_EQ(mat(1).metallic, 0);
    EXPECT_NEAR(mat(1).roughness, 0.5f, 1e-6f);
    // Two Lambertians mix into the Lambertian of the mixed albedo (pbrt's choice per hit has that
    // mean): materials[1] with probability `amount`.
    EXPECT_EQ(mat(2).model, scene::BsdfModel::kLambert);
    EXPECT_NEAR(mat(2).kd.x, 0.75f, 1e-6f);
    EXPECT_NEAR(mat(2).kd.z, 0.25f, 1e-6f);
    EXPECT_EQ(mat(3).model, scene::BsdfModel::kConductor);
    EXPECT_TRUE(has_approximation(s, "thindielectric"));
    EXPECT_TRUE(has_approximation(s, "coateddiffuse"));
    EXPECT_TRUE(has_approximation(s, "mix"));
    expect_error("WorldBegin\nMaterial \"mix\" \"string materials\" [\"a\" \"b\"]\n", "no named");
}

TEST(PbrtEnvmap, EqualAreaMapIsItsOwnInverseAndEqualArea) {
    // Uniform points of the square map to uniformly distributed z (Archimedes: equal area).
    int below[4] = {0, 0, 0, 0};
    const int n = 200;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Vec2f p((i + 0.5f) / n, (j + 0.5f) / n);
            const Vec3f d = equal_area_square_to_sphere(p);
            ASSERT_NEAR(length(d), 1, 1e-4f);
            const Vec2f q = equal_area_sphere_to_square(d);
            ASSERT_NEAR(q.x, p.x, 1e-4f);
            ASSERT_NEAR(q.y, p.y, 1e-4f);
            for (int k = 0; k < 4; ++k) below[k] += d.z < -0.5f + 0.5f * k;
        }
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(below[k] / double(n * n), 0.25 * (k + 1), 0.01) << k;
    EXPECT_NEAR(equal_area_square_to_sphere(Vec2f(0.5f, 0.5f)).z, 1, 1e-6f);
}

// An image infinite light: a square equal-area map whose texels hold (their direction + 1) comes
// out, through the renderer's own lat-long lookup (trace/environment.h), as the direction of
// Candela's world each texel sees, turned by the light's transform.
TEST_F(PbrtMore, InfiniteLightWithAnEqualAreaMap) {
    const int n = 64;
    film::Film img(n, n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
            img.at(x, y) = equal_area_square_to_sphere(Vec2f((x + 0.5f) / n, (y + 0.5f) / n)) + Vec3f(1);
    write_exr((dir_ / "sky.exr").string(), img);
    for (bool turned : {false, true}) {
        scene::Scene s = load(std::string(kCamera) + "Camera \"perspective\"\nWorldBegin\n" +
                              (turned ? "Rotate -90 1 0 0\n" : "") +
                              "LightSource \"infinite\" \"string filename\" \"sky.exr\" \"float "
                              "scale\" 2\n" + kTriangle);
        ASSERT_GE(s.environment.texture, 0);
        EXPECT_FLOAT_EQ(s.environment.intensity, 2);
        const scene::Texture& t = s.textures[size_t(s.environment.texture)];
        EXPECT_EQ(t.width, 2 * n);
        EXPECT_EQ(t.height, n);
        float worst = 0;
        for (Vec3f d : {Vec3f(0, 1, 0), Vec3f(1, 0, 0), Vec3f(0, 0, -1), Vec3f(0.6f, 0.48f, 0.64f),
                        Vec3f(-0.36f, -0.48f, 0.8f)}) {
            const Vec3f got = trace::environment_radiance(s, d) / 2 - Vec3f(1);
            // Rotate −90° about x puts the light's +z at world +y: light = R_x(90°)·d = (x, −z, y).
            const Vec3f want = turned ? Vec3f(d.x, -d.z, d.y) : d;
            worst = std::max(worst, length(got - want));
        }
        EXPECT_LT(worst, 0.06f) << turned;
        EXPECT_TRUE(has_approximation(s, "equal-area"));
    }
    expect_error("WorldBegin\nLightSource \"goniometric\"\n", "no goniometric light");
    expect_error("WorldBegin\nLightSource \"projection\"\n", "no projection light");
}

}  // namespace
}  // namespace candela::io
