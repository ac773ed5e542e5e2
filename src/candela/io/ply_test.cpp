#include "candela/io/ply.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/load.h"
#include "support/file_fixture.h"

namespace candela::io {
namespace {

class PlyTest : public candela::testing::FileFixture {
protected:
    // Expects read_ply to throw an Error whose text holds `needle` (and the file's name).
    void expect_error(const std::string& path, const std::string& needle, int line = -1) {
        try {
            read_ply(path);
            ADD_FAILURE() << "no error for " << path;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("m.ply"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
            if (line >= 0) {
                EXPECT_EQ(e.line(), line) << e.what();
            }
        }
    }
};

// Little helpers that write binary values in either byte order.
struct Bytes {
    std::string s;
    bool big = false;
    template <typename T>
    Bytes& put(T v) {
        char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        if (big)
            for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        s.append(b, sizeof(T));
        return *this;
    }
};

const char* kAsciiQuad =
    "ply\n"
    "format ascii 1.0\n"
    "comment a unit quad, one polygon\n"
    "element vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property float nx\nproperty float ny\nproperty float nz\n"
    "property float s\nproperty float t\n"
    "element face 1\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0 0 0 1 0 0\n"
    "1 0 0 0 0 1 1 0\n"
    "1 1 0 0 0 1 1 1\n"
    "0 1 0 0 0 1 0 1\n"
    "4 0 1 2 3\n";

TEST_F(PlyTest, AsciiPolygonIsAFanWithNormalsAndUvs) {
    scene::Mesh m = read_ply(write("m.ply", kAsciiQuad));
    ASSERT_EQ(m.positions.size(), 4u);
    ASSERT_EQ(m.normals.size(), 4u);
    ASSERT_EQ(m.uvs.size(), 4u);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_EQ(m.positions[2], Vec3f(1, 1, 0));
    EXPECT_EQ(m.normals[3], Vec3f(0, 0, 1));
    EXPECT_FLOAT_EQ(m.uvs[1].x, 1);
    EXPECT_FLOAT_EQ(m.uvs[3].y, 1);
}

// A pentagon, texture_u/texture_v names, an extra vertex property and an extra element skipped.
TEST_F(PlyTest, AsciiPentagonOtherUvNamesAndSkippedProperties) {
    const std::string text =
        "ply\r\nformat ascii 1.0\r\n"
        "element vertex 5\r\n"
        "property double x\r\nproperty double y\r\nproperty double z\r\n"
        "property uchar red\r\nproperty float texture_u\r\nproperty float texture_v\r\n"
        "element face 1\r\nproperty int flags\r\nproperty list uchar uint vertex_index\r\n"
        "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
        "end_header\r\n"
        "0 0 0 255 0 0\r\n1 0 0 0 1 0\r\n1.5 1 0 0 1 1\r\n0.5 2 0 0 .5 1\r\n-0.5 1 0 0 0 1\r\n"
        "7 5 0 1 2 3 4\r\n"
        "0 1\r\n";
    scene::Mesh m = read_ply(write("m.ply", text));
    EXPECT_EQ(m.positions.size(), 5u);
    EXPECT_TRUE(m.normals.empty());
    ASSERT_EQ(m.uvs.size(), 5u);
    EXPECT_FLOAT_EQ(m.uvs[3].x, 0.5f);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

std::string binary_ply(bool big, bool truncate = false, int32_t bad_index = -1) {
    Bytes b;
    b.big = big;
    b.s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
          " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
          "property float u\nproperty float v\n"
          "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
    const float v[3][5] = {{0, 0, 0, 0, 0}, {1, 0, 0, 1, 0}, {0, 1, 0, 0, 1}};
    for (const auto& row : v)
        for (float x : row) b.put(x);
    b.put(uint8_t(3)).put(int32_t(0)).put(int32_t(1)).put(int32_t(2));
    b.put(uint8_t(3)).put(int32_t(2)).put(int32_t(1)).put(bad_index >= 0 ? bad_index : 0);
    if (truncate) b.s.resize(b.s.size() - 3);
    return b.s;
}

TEST_F(PlyTest, BinaryLittleAndBigEndianReadTheSame) {
    for (bool big : {false, true}) {
        scene::Mesh m = read_ply(write("m.ply", binary_ply(big)));
        ASSERT_EQ(m.positions.size(), 3u) << big;
        EXPECT_EQ(m.positions[1], Vec3f(1, 0, 0)) << big;
        EXPECT_EQ(m.positions[2], Vec3f(0, 1, 0)) << big;
        ASSERT_EQ(m.uvs.size(), 3u);
        EXPECT_FLOAT_EQ(m.uvs[2].y, 1) << big;
        EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 0})) << big;
    }
}

// Triangles first (the reader's fast path), then a quad: the rest goes the general way.
TEST_F(PlyTest, BinaryTrianglesThenAPolygon) {
    Bytes b;
    b.s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
        "property float y\nproperty float z\nelement face 2\n"
        "property list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 12; ++i) b.put(float(i));
    b.put(uint8_t(3)).put(int32_t(0)).put(int32_t(1)).put(int32_t(2));
    b.put(uint8_t(4)).put(int32_t(0)).put(int32_t(1)).put(int32_t(2)).put(int32_t(3));
    scene::Mesh m = read_ply(write("m.ply", b.s));
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 1, 2, 0, 2, 3}));
}

TEST_F(PlyTest, TruncatedBinaryNamesTheByteOffset) {
    const std::string bytes = binary_ply(false, true);
    expect_error(write("m.ply", bytes), "truncated");
    expect_error(write("m.ply", bytes), "byte offset");
}

TEST_F(PlyTest, OutOfRangeIndexIsAnError) {
    expect_error(write("m.ply", binary_ply(true, false, 3)), "vertex index 3 is out of range");
    std::string text = kAsciiQuad;
    text.replace(text.find("4 0 1 2 3"), 9, "4 0 1 2 9");
    expect_error(write("m.ply", text), "vertex index 9 is out of range", 20);
    text = kAsciiQuad;
    text.replace(text.find("4 0 1 2 3"), 9, "4 0 1 -2 3");
    expect_error(write("m.ply", text), "vertex index -2 is out of range", 20);
}

TEST_F(PlyTest, BadHeadersAreErrorsWithTheLine) {
    expect_error(write("m.ply", "plx\nformat ascii 1.0\nend_header\n"), "not a PLY file", 1);
    expect_error(write("m.ply", "ply\nformat ascii 2.0\nend_header\n"), "format", 2);
    expect_error(write("m.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\n"),
                 "unknown property type \"flot\"", 4);
    expect_error(write("m.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"),
                 "no \"end_header\"");
    expect_error(write("m.ply",
                       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                       "end_header\n0\n"),
                 "needs properties x, y and z", 3);
    expect_error(write("m.ply", "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n"),
                 "not a non-negative integer", 3);
    // A count the file cannot hold is refused before anything is allocated.
    expect_error(write("m.ply",
                       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                       "property float x\nproperty float y\nproperty float z\n"
                       "end_header\n0123456789ab"),
                 "more than the 12 bytes", 3);
    expect_error(write("m.ply",
                       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                       "property float y\nproperty float z\nend_header\n0 0 zero\n"),
                 "expected a number, got \"zero\"", 8);
}

TEST_F(PlyTest, HugeListCountInBinaryIsRefused) {
    Bytes b;
    b.s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\n"
        "property list uint int vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i) b.put(float(i));
    b.put(uint32_t(0xfffffff0u)).put(int32_t(0));
    expect_error(write("m.ply", b.s), "runs past the end of the file");
}

// Fuzzing found an element with no properties and a count of 10^19: no byte bounded the loop over
// its (empty) items. It is refused at its header line, at once, in both formats.
TEST_F(PlyTest, ElementWithItemsButNoPropertiesIsRefused) {
    for (const bool ascii : {false, true}) {
        const std::string text = std::string("ply\nformat ") +
                                 (ascii ? "ascii" : "binary_little_endian") +
                                 " 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                 "property float z\nelement junk 18000000000000000000\n"
                                 "end_header\n" +
                                 (ascii ? "0 0 0\n1 0 0\n0 1 0\n"
                                        : "0123456789ab0123456789ab0123456789ab");
        expect_error(write("m.ply", text), "declares 18000000000000000000 items but no properties",
                     7);
    }
}

// `candela render model.ply` and {"type": "mesh", "file": "x.ply"} both read it.
TEST_F(PlyTest, BareModelAndJsonMesh) {
    const std::string ply = write("m.ply", kAsciiQuad);
    scene::Scene bare = load_scene(ply);
    ASSERT_EQ(bare.shapes.size(), 1u);
    EXPECT_EQ(bare.meshes[0].triangle_count(), 2u);
    EXPECT_FALSE(bare.lights.empty());  // add_model_lights: the default light
    const Vec3f to_camera = bare.camera.position - bare.camera.look_at;
    EXPECT_GT(length(to_camera), 0.5f);
    const std::string json =
        write("s.json", R"({"version": 1, "materials": [{"name": "red", "kd": [1, 0, 0]}],
                      "shapes": [{"type": "mesh", "file": "m.ply", "material": "red"}]})");
    scene::Scene s = load_scene(json);
    ASSERT_EQ(s.shapes.size(), 1u);
    EXPECT_EQ(s.materials[size_t(s.shapes[0].material)].name, "red");
    EXPECT_EQ(s.meshes[size_t(s.shapes[0].mesh)].triangle_count(), 2u);
}

}  // namespace
}  // namespace candela::io
