#include "candela/raster/clip.h"

#include <gtest/gtest.h>

#include <cstring>

namespace candela::raster {
namespace {

Vertex make(float x, float y, float z, float w) {
    Vertex v;
    v.clip = {x, y, z, w};
    // An attribute that is a linear function of the clip position must stay so after clipping.
    v.color[0] = {x, y, z, w};
    v.fog = 2 * x - y + 3 * z;
    return v;
}

TEST(ClipTest, Outcodes) {
    GuardBand g;
    EXPECT_EQ(outcode({0, 0, 0, 1}, g), 0u);
    EXPECT_EQ(outcode({0, 0, -2, 1}, g), kClipNear);
    EXPECT_EQ(outcode({0, 0, 2, 1}, g), kClipFar);
    EXPECT_EQ(outcode({-2, 3, 0, 1}, g), kClipLeft | kClipTop);
    EXPECT_NE(outcode({0, 0, 0, -1}, g) & kClipNear, 0u);
    EXPECT_EQ(outcode({NAN, 0, 0, 1}, g), kClipAll);
    GuardBand wide{4, 4};
    EXPECT_EQ(outcode({-2, 3, 0, 1}, wide), 0u);
}

TEST(ClipTest, InsideIsUnchanged) {
    Vertex in[3] = {make(0, 0, 0, 1), make(0.5f, 0, 0, 1), make(0, 0.5f, 0, 1)};
    Vertex out[kMaxClipVertices];
    ASSERT_EQ(clip_polygon(in, 3, kClipAll, GuardBand{}, out), 3);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(std::memcmp(&in[i].clip, &out[i].clip, sizeof(Vec4f)), 0);
}

TEST(ClipTest, OutsideIsRemoved) {
    Vertex in[3] = {make(0, 0, -3, 1), make(0.5f, 0, -2, 1), make(0, 0.5f, -5, 1)};
    Vertex out[kMaxClipVertices];
    EXPECT_EQ(clip_polygon(in, 3, kClipNear, GuardBand{}, out), 0);
}

TEST(ClipTest, NearPlaneCutsOneVertexIntoQuad) {
    // Vertex 2 is behind the near plane (z < -w); the result is a quad on the plane z = -w.
    Vertex in[3] = {make(-0.5f, 0, 0, 1), make(0.5f, 0, 0, 1), make(0, 0.5f, -3, 1)};
    Vertex out[kMaxClipVertices];
    int n = clip_polygon(in, 3, kClipNear, GuardBand{}, out);
    ASSERT_EQ(n, 4);
    int on_plane = 0;
    for (int i = 0; i < n; ++i) {
        const Vec4f& p = out[i].clip;
        EXPECT_GE(p.z + p.w, -1e-6f);
        if (std::fabs(p.z + p.w) < 1e-6f) ++on_plane;
        EXPECT_NEAR(out[i].color[0].x, p.x, 1e-6f);
        EXPECT_NEAR(out[i].color[0].z, p.z, 1e-6f);
        EXPECT_NEAR(out[i].fog, 2 * p.x - p.y + 3 * p.z, 1e-5f);
    }
    EXPECT_EQ(on_plane, 2);
    // The edge 1→2 is cut at t = 1/3 (z: 0 → −3, z + w = 1 − 3t): y = 0.5/3.
    bool found = false;
    for (int i = 0; i < n; ++i)
        if (std::fabs(out[i].clip.x - (0.5f - 0.5f / 3)) < 1e-6f &&
            std::fabs(out[i].clip.y - 0.5f / 3) < 1e-6f)
            found = true;
    EXPECT_TRUE(found);
}

TEST(ClipTest, TwoVerticesOutsideGiveTriangle) {
    Vertex in[3] = {make(0, 0, 0, 1), make(0.5f, 0, -4, 1), make(0, 0.5f, -4, 1)};
    Vertex out[kMaxClipVertices];
    EXPECT_EQ(clip_polygon(in, 3, kClipNear, GuardBand{}, out), 3);
}

TEST(ClipTest, SharedEdgeGivesIdenticalVertices) {
    // Two triangles share the edge a-b, which crosses the near plane; they list it in opposite
    // directions, and must still create the bit-identical vertex on it.
    Vertex a = make(0.1f, 0.2f, 0.3f, 1), b = make(-0.3f, 0.7f, -4.1f, 1.3f);
    Vertex c = make(0.9f, -0.2f, 0.1f, 1), d = make(-0.8f, -0.4f, 0.2f, 1);
    Vertex t1[3] = {a, b, c}, t2[3] = {b, a, d};
    Vertex o1[kMaxClipVertices], o2[kMaxClipVertices];
    int n1 = clip_polygon(t1, 3, kClipNear, GuardBand{}, o1);
    int n2 = clip_polygon(t2, 3, kClipNear, GuardBand{}, o2);
    int matches = 0;
    for (int i = 0; i < n1; ++i)
        for (int j = 0; j < n2; ++j)
            if (std::fabs(o1[i].clip.z + o1[i].clip.w) < 1e-5f &&
                std::memcmp(&o1[i].clip, &o2[j].clip, sizeof(Vec4f)) == 0)
                ++matches;
    EXPECT_EQ(matches, 1);
}

TEST(ClipTest, AllSixPlanes) {
    Vertex in[3] = {make(-10, -10, 0, 1), make(10, -10, 0.5f, 1), make(0, 20, -0.5f, 1)};
    Vertex out[kMaxClipVertices];
    int n = clip_polygon(in, 3, kClipAll, GuardBand{}, out);
    ASSERT_GE(n, 3);
    for (int i = 0; i < n; ++i) {
        const Vec4f& p = out[i].clip;
        EXPECT_LE(std::fabs(p.x), p.w + 1e-5f);
        EXPECT_LE(std::fabs(p.y), p.w + 1e-5f);
        EXPECT_LE(std::fabs(p.z), p.w + 1e-5f);
        EXPECT_NEAR(out[i].color[0].x, p.x, 1e-5f);
    }
}

}  // namespace
}  // namespace candela::raster
