// Every row of the MTL illumination-model table (io/mtl_illum.h), read from MTL text through the
// OBJ loader, checked against what the MTL specification says each model turns on.
#include "candela/io/mtl_illum.h"

#include <gtest/gtest.h>

#include <string>

#include "candela/core/error.h"
#include "candela/io/obj.h"
#include "support/file_fixture.h"

namespace candela::io {
namespace {

class MtlIllumTest : public candela::testing::FileFixture {
protected:
    // One triangle with one material of the given illum and extra MTL lines.
    scene::Material load(int illum, const std::string& extra = "Tf 0.8 0.7 0.6\n") {
        write("m.mtl", "newmtl m\nKa 0.1 0.1 0.1\nKd 0.5 0.4 0.3\nKs 0.9 0.64 0.25\nNs 20\n"
                       "Ni 1.5\n" + extra + "illum " + std::to_string(illum) + "\n");
        const std::string p =
            write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
        const ObjModel model = read_obj(p);
        EXPECT_EQ(model.materials.size(), 1u);
        return model.materials.empty() ? scene::Material{} : model.materials[0];
    }
};

const Vec3f kKs{0.9f, 0.64f, 0.25f}, kTf{0.8f, 0.7f, 0.6f};

TEST_F(MtlIllumTest, EveryModelTurnsOnWhatTheSpecificationSays) {
    for (int illum = 0; illum <= 10; ++illum) {
        SCOPED_TRACE("illum " + std::to_string(illum));
        const scene::Material m = load(illum);
        EXPECT_EQ(m.illum, illum);
        EXPECT_EQ(m.kd, (Vec3f{0.5f, 0.4f, 0.3f}));  // colour is on in every model
        // Ambient: off only in 0. Highlight: off in 0 and 1.
        EXPECT_EQ(m.ka, illum == 0 ? Vec3f(0) : Vec3f(0.1f));
        EXPECT_EQ(m.ks, illum <= 1 ? Vec3f(0) : kKs);
        // Transparency (glass, refraction): 4, 6, 7, 9, filtered by Tf.
        const bool transparent = illum == 4 || illum == 6 || illum == 7 || illum == 9;
        EXPECT_EQ(m.kt, transparent ? kTf : Vec3f(0));
        // A constant mirror term Ks: 3, 4, 5, 6, 8. With Fresnel on (7) the reflection is the
        // Fresnel term of the dielectric alone; 9's reflection is not ray traced.
        const bool mirror = illum == 3 || illum == 4 || illum == 5 || illum == 6 || illum == 8;
        EXPECT_EQ(m.kr, mirror ? kKs : Vec3f(0));
        EXPECT_EQ(m.fresnel, illum == 5 || illum == 7);
        EXPECT_EQ(m.model, illum == 5 ? scene::BsdfModel::kConductor : scene::BsdfModel::kAuto);
        EXPECT_FLOAT_EQ(m.ior, 1.5f);  // Ni is read for every model
    }
}

// illum 5's physical conductor: a smooth boundary of real index η (k = 0) whose reflectance at
// normal incidence, ((η − 1)/(η + 1))², is Ks in each channel.
TEST_F(MtlIllumTest, FresnelMirrorReflectsKsAtNormalIncidence) {
    const scene::Material m = load(5);
    EXPECT_EQ(m.roughness, 0.0f);
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(m.k[c], 0.0f);
        const float r = (m.eta[c] - 1) / (m.eta[c] + 1);
        EXPECT_NEAR(r * r, kKs[c], 1e-5f) << c;
    }
}

// A material without an illum line reads as illum 2 (tinyobjloader's own default is 0, which
// would switch ambient and highlight off).
TEST_F(MtlIllumTest, NoIllumLineIsModelTwo) {
    write("m.mtl", "newmtl m\nKa 0.1 0.1 0.1\nKd 0.5 0.4 0.3\nKs 0.9 0.64 0.25\n");
    const std::string p =
        write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
    const scene::Material m = read_obj(p).materials.at(0);
    EXPECT_EQ(m.illum, 2);
    EXPECT_EQ(m.ka, Vec3f(0.1f));
    EXPECT_EQ(m.ks, kKs);
}

// A transparent model without Tf is clear glass (Tf = 1), not opaque.
TEST_F(MtlIllumTest, GlassWithoutTfIsClear) {
    for (int illum : {4, 6, 7, 9}) {
        SCOPED_TRACE("illum " + std::to_string(illum));
        EXPECT_EQ(load(illum, "").kt, Vec3f(1));
    }
    EXPECT_EQ(load(2, "").kt, Vec3f(0));
}

TEST_F(MtlIllumTest, ModelOutOfRangeIsAnErrorWithItsLine) {
    for (const char* bad : {"11", "-1", "2.5"}) {
        SCOPED_TRACE(bad);
        write("m.mtl", std::string("newmtl m\nKd 1 1 1\nillum ") + bad + "\n");
        const std::string p =
            write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
        try {
            read_obj(p);
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_EQ(e.line(), 3) << e.what();
            EXPECT_EQ(e.column(), 7) << e.what();
            EXPECT_NE(std::string(e.what()).find("m.mtl"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("[0, 10]"), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace candela::io
