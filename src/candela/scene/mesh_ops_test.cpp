#include "candela/scene/mesh_ops.h"

#include <gtest/gtest.h>

#include <cmath>

namespace candela::scene {
namespace {

// The unit cube [0,1]³: 8 shared vertices (index = x | y<<1 | z<<2), 12 outward CCW triangles,
// each quad split along its a–c diagonal.
Mesh unit_cube() {
    Mesh m;
    for (int i = 0; i < 8; ++i)
        m.positions.push_back(Vec3f(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)));
    const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                             {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
    Vec3f center(0.5f);
    for (const auto& q : quads) {
        uint32_t a = q[0], b = q[1], c = q[2], d = q[3];
        Vec3f n = cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
        if (dot(n, m.positions[a] - center) < 0) std::swap(b, d);  // make it face outwards
        m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
    return m;
}

Vec3f outward_diagonal(Vec3f p) { return normalize(p - Vec3f(0.5f)); }

TEST(MeshOps, CubeIsOutward) {
    Mesh m = unit_cube();
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec3f a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
              c = m.positions[m.indices[3 * t + 2]];
        EXPECT_GT(dot(cross(b - a, c - a), (a + b + c) / 3.0f - Vec3f(0.5f)), 0);
    }
}

TEST(MeshOps, RepairRemovesDegenerateTriangles) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {NAN, 0, 0}};
    m.indices = {0, 1, 2,   // good
                 0, 0, 2,   // repeated index
                 0, 1, 3,   // collinear: zero area
                 0, 1, 4,   // non-finite position
                 0, 1, 9};  // index out of range
    RepairReport r = repair_mesh(m);
    EXPECT_EQ(r.degenerate_triangles, 4u);
    EXPECT_EQ(r.bad_normals, 0u);
    ASSERT_EQ(m.indices.size(), 3u);
    EXPECT_EQ(m.indices[0], 0u);
}

TEST(MeshOps, RepairReplacesBadNormals) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 2};
    m.normals = {{0, 0, 0}, {NAN, 1, 0}, {0, 0, 3}};
    RepairReport r = repair_mesh(m);
    EXPECT_EQ(r.degenerate_triangles, 0u);
    EXPECT_EQ(r.bad_normals, 2u);
    for (Vec3f n : m.normals) {
        EXPECT_NEAR(n.z, 1, 1e-6);
        EXPECT_NEAR(length(n), 1, 1e-6);
    }
}

TEST(MeshOps, RepairLeavesGoodMeshAlone) {
    Mesh m = unit_cube();
    RepairReport r = repair_mesh(m);
    EXPECT_EQ(r.degenerate_triangles, 0u);
    EXPECT_EQ(m.triangle_count(), 12u);
}

TEST(MeshOps, AngleWeightedCubeCornerIsDiagonal) {
    Mesh m = unit_cube();
    compute_vertex_normals(m, NormalMode::kAngleWeighted, 180);
    ASSERT_EQ(m.positions.size(), 8u);
    for (size_t i = 0; i < 8; ++i) {
        Vec3f want = outward_diagonal(m.positions[i]);
        EXPECT_NEAR(m.normals[i].x, want.x, 1e-5) << i;
        EXPECT_NEAR(m.normals[i].y, want.y, 1e-5) << i;
        EXPECT_NEAR(m.normals[i].z, want.z, 1e-5) << i;
    }
}

TEST(MeshOps, AreaWeightingDiffersFromAngleWeighting) {
    // At a cube corner where one face contributes two triangles and another one, area weighting
    // counts the first face twice; angle weighting gives each face its 90° and stays diagonal.
    Mesh area = unit_cube(), angle = unit_cube();
    compute_vertex_normals(area, NormalMode::kAreaWeighted, 180);
    compute_vertex_normals(angle, NormalMode::kAngleWeighted, 180);
    float max_diff = 0;
    for (size_t i = 0; i < 8; ++i)
        max_diff = std::max(max_diff, length(area.normals[i] - angle.normals[i]));
    EXPECT_GT(max_diff, 0.05f);

    // A known case in closed form: a vertex shared by a big and a small triangle in planes
    // x = 0 and y = 0. Area weighting leans to the big one; angle weighting sees 90° vs 45°.
    Mesh m;
    m.positions = {{0, 0, 0}, {0, 0, 1}, {0, 10, 0}, {1, 0, 1}};
    m.indices = {0, 1, 2,   // in x = 0, normal (-1,0,0)·sign, area 5
                 0, 3, 1};  // in y = 0, area 0.5
    Mesh ma = m, mg = m;
    compute_vertex_normals(ma, NormalMode::kAreaWeighted, 180);
    compute_vertex_normals(mg, NormalMode::kAngleWeighted, 180);
    Vec3f n0 = normalize(cross(m.positions[1] - m.positions[0], m.positions[2] - m.positions[0]));
    Vec3f n1 = normalize(cross(m.positions[3] - m.positions[0], m.positions[1] - m.positions[0]));
    Vec3f want_area = normalize(n0 * 5.0f + n1 * 0.5f);
    Vec3f want_angle = normalize(n0 * (kPi / 2) + n1 * (kPi / 4));
    EXPECT_NEAR(length(ma.normals[0] - want_area), 0, 1e-5);
    EXPECT_NEAR(length(mg.normals[0] - want_angle), 0, 1e-5);
    EXPECT_GT(length(ma.normals[0] - mg.normals[0]), 0.1f);
}

TEST(MeshOps, AverageWeighting) {
    Mesh m = unit_cube();
    compute_vertex_normals(m, NormalMode::kAverage, 180);
    for (size_t i = 0; i < m.positions.size(); ++i) EXPECT_NEAR(length(m.normals[i]), 1, 1e-5);
}

TEST(MeshOps, CreaseAngleSplitsCubeInto24Vertices) {
    Mesh m = unit_cube();
    compute_vertex_normals(m, NormalMode::kAngleWeighted, 60);
    EXPECT_EQ(m.positions.size(), 24u);
    EXPECT_EQ(m.normals.size(), 24u);
    EXPECT_EQ(m.triangle_count(), 12u);
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec3f a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
              c = m.positions[m.indices[3 * t + 2]];
        Vec3f fn = normalize(cross(b - a, c - a));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(dot(m.normals[m.indices[3 * t + k]], fn), 1, 1e-5);
    }
    // Just above 90° every face of the cube joins its neighbours again.
    Mesh smooth = unit_cube();
    compute_vertex_normals(smooth, NormalMode::kAngleWeighted, 91);
    EXPECT_EQ(smooth.positions.size(), 8u);
}

TEST(MeshOps, FaceModeGivesEachTriangleItsOwnVertices) {
    Mesh m = unit_cube();
    compute_vertex_normals(m, NormalMode::kFace, 180);
    EXPECT_EQ(m.positions.size(), 36u);
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec3f a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
              c = m.positions[m.indices[3 * t + 2]];
        Vec3f fn = normalize(cross(b - a, c - a));
        for (int k = 0; k < 3; ++k) EXPECT_EQ(m.normals[m.indices[3 * t + k]], fn);
    }
}

// Splitting vertices (face normals, creases) carries every per-vertex attribute along: the second
// UV set and the tangents stay one per position and belong to the same corner as before.
TEST(MeshOps, SplittingKeepsUvs1AndTangentsWithTheirVertices) {
    for (NormalMode mode : {NormalMode::kFace, NormalMode::kAngleWeighted}) {
        Mesh m = unit_cube();
        for (size_t i = 0; i < m.positions.size(); ++i) {
            Vec3f p = m.positions[i];
            m.uvs.push_back({p.x, p.y});
            m.uvs1.push_back({p.y, p.z});
            m.tangents.push_back(Vec4f(p, i % 2 ? 1.0f : -1.0f));
        }
        const Mesh before = m;
        compute_vertex_normals(m, mode, 60);  // the cube's 90° edges split: 24 or 36 vertices
        EXPECT_GT(m.positions.size(), before.positions.size());
        ASSERT_EQ(m.uvs1.size(), m.positions.size());
        ASSERT_EQ(m.tangents.size(), m.positions.size());
        for (size_t c = 0; c < m.indices.size(); ++c) {
            uint32_t now = m.indices[c], was = before.indices[c];
            EXPECT_EQ(m.positions[now], before.positions[was]);
            EXPECT_EQ(m.uvs1[now].x, before.uvs1[was].x);
            EXPECT_EQ(m.uvs1[now].y, before.uvs1[was].y);
            EXPECT_EQ(m.tangents[now].xyz(), before.tangents[was].xyz());
            EXPECT_EQ(m.tangents[now].w, before.tangents[was].w);
        }
    }
}

TEST(MeshOps, FromFileKeepsNormalsOrFallsBackToAngleWeighted) {
    Mesh m = unit_cube();
    m.normals.assign(8, Vec3f{0, 1, 0});
    compute_vertex_normals(m, NormalMode::kFromFile, 180);
    EXPECT_EQ(m.normals[3], (Vec3f{0, 1, 0}));
    Mesh bare = unit_cube();
    compute_vertex_normals(bare, NormalMode::kFromFile, 180);
    EXPECT_NEAR(length(bare.normals[7] - outward_diagonal(bare.positions[7])), 0, 1e-5);
}

TEST(MeshOps, SmoothingWeldsSeamsByPosition) {
    // Two triangles of a folded strip that share an edge by position only (as a uv seam does).
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}};
    m.indices = {0, 1, 2, 3, 5, 4};
    compute_vertex_normals(m, NormalMode::kAverage, 180);
    EXPECT_NEAR(length(m.normals[1] - m.normals[3]), 0, 1e-6);
    EXPECT_GT(length(m.normals[0] - m.normals[1]), 1e-3f);
}

}  // namespace
}  // namespace candela::scene
