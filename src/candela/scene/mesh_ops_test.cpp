#include "candela/scene/mesh_ops.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <set>
#include <tuple>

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

// Repairing a repaired mesh changes nothing, bit for bit (a PLY written by `candela convert`
// reads back as the mesh it was), although float normalize is not idempotent.
TEST(MeshOps, RepairIsIdempotent) {
    Mesh m;
    for (int i = 0; i < 200; ++i) {
        const float a = 0.1f * float(i), b = 0.37f * float(i);
        m.positions.push_back({std::cos(a), std::sin(a), b});
        m.normals.push_back(Vec3f(std::cos(b), 0.3f * std::sin(a), std::sin(b)) * (0.5f + i % 7));
    }
    for (uint32_t i = 0; i + 2 < 200; i += 3) m.indices.insert(m.indices.end(), {i, i + 1, i + 2});
    repair_mesh(m);
    const Mesh once = m;
    repair_mesh(m);
    ASSERT_EQ(m.normals.size(), once.normals.size());
    for (size_t i = 0; i < m.normals.size(); ++i) {
        EXPECT_EQ(std::memcmp(&m.normals[i], &once.normals[i], sizeof(Vec3f)), 0) << i;
        EXPECT_NEAR(length(once.normals[i]), 1, 1e-6);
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

// ---- many faces at one vertex (issue 21: the normals took quadratic time) ----

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A fan of n triangles around an apex at height `h` above a unit circle (h = 0: a flat disk).
Mesh fan(size_t n, float h) {
    Mesh m;
    m.positions.push_back({0, 0, h});
    for (size_t i = 0; i < n; ++i) {
        const float a = 2 * kPi * float(i) / float(n);
        m.positions.push_back({std::cos(a), std::sin(a), 0});
    }
    for (size_t i = 0; i < n; ++i)
        m.indices.insert(m.indices.end(), {0, uint32_t(1 + i), uint32_t(1 + (i + 1) % n)});
    return m;
}

// The audit's file: 40,000 copies of one triangle took 72 s (every pair of the 120,000 corners at
// its three positions compared). It takes milliseconds now, shared vertices or not.
TEST(MeshOps, FortyThousandIdenticalFacesAreFast) {
    for (bool shared : {true, false}) {
        Mesh m;
        for (uint32_t t = 0; t < 40000; ++t) {
            if (!shared || t == 0) {
                m.positions.insert(m.positions.end(), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
            }
            const uint32_t b = shared ? 0 : 3 * t;
            m.indices.insert(m.indices.end(), {b, b + 1, b + 2});
        }
        const auto t0 = std::chrono::steady_clock::now();
        compute_vertex_normals(m, NormalMode::kAngleWeighted, 60);
        EXPECT_LT(seconds_since(t0), 5.0);  // ~0.01 s; loose for a loaded machine
        EXPECT_EQ(m.triangle_count(), 40000u);
        float worst = 0;
        for (const Vec3f& n : m.normals) worst = std::max(worst, length(n - Vec3f{0, 0, 1}));
        EXPECT_LT(worst, 1e-6f);
        if (shared) {
            EXPECT_EQ(m.positions.size(), 3u);  // one smoothing group a position
        }
    }
}

// A fan of 40,000 triangles: a flat disk, and a cone whose neighbouring faces differ by a
// fraction of a degree — one smooth fan at the apex, whose normal is then the cone's axis.
TEST(MeshOps, FortyThousandFaceFansAreFastAndSmooth) {
    for (float h : {0.0f, 1.0f}) {
        Mesh m = fan(40000, h);
        const auto t0 = std::chrono::steady_clock::now();
        compute_vertex_normals(m, NormalMode::kAngleWeighted, 60);
        EXPECT_LT(seconds_since(t0), 5.0);
        EXPECT_EQ(m.positions.size(), 40001u) << "h = " << h;  // nothing split
        EXPECT_NEAR(m.normals[0].z, 1, 1e-5) << "h = " << h;
        // The rim: each vertex between two faces, leaning outwards on the cone.
        EXPECT_NEAR(length(m.normals[1]), 1, 1e-5);
        if (h > 0) {
            EXPECT_NEAR(m.normals[1].x, std::sqrt(0.5f), 1e-3);
        }
    }
}

// Creases still split a fan: folded along a line through its apex, the two halves meet at 90°
// and each keeps its own normal at the apex below 90°, one shared normal above.
TEST(MeshOps, CreaseSplitsAFoldedFanAtItsApex) {
    Mesh m = fan(64, 0);  // rim points 0 and 32 lie on the x axis, the fold line
    for (Vec3f& p : m.positions)
        if (p.y < -1e-6f) p = {p.x, 0, -p.y};  // the lower half turned up into the plane y = 0
    Mesh sharp = m, soft = m;
    compute_vertex_normals(sharp, NormalMode::kAngleWeighted, 60);
    compute_vertex_normals(soft, NormalMode::kAngleWeighted, 100);
    auto normals_at_apex = [](const Mesh& mm) {
        std::set<std::tuple<float, float, float>> out;
        for (size_t i = 0; i < mm.positions.size(); ++i)
            if (length(mm.positions[i]) == 0)
                out.insert({mm.normals[i].x, mm.normals[i].y, mm.normals[i].z});
        return out;
    };
    EXPECT_EQ(normals_at_apex(sharp).size(), 2u);
    EXPECT_EQ(normals_at_apex(soft).size(), 1u);
}

// Faces sharing an edge by position only (more than two: a non-manifold "book") join where their
// normals are within the crease angle of a neighbour in order about the edge; and a sheet with
// both windings (a face and its reverse) keeps the two sides apart.
TEST(MeshOps, NonManifoldEdgesAndBothWindings) {
    Mesh book;
    book.positions = {{0, 0, 0}, {0, 0, 1}};
    for (float deg : {0.0f, 40.0f, 180.0f}) {
        const float a = radians(deg);
        book.positions.push_back({std::cos(a), std::sin(a), 0.5f});
        book.indices.insert(book.indices.end(), {0, 1, uint32_t(book.positions.size() - 1)});
    }
    compute_vertex_normals(book, NormalMode::kAverage, 60);
    std::set<std::tuple<float, float, float>> at_origin;
    for (size_t c = 0; c < book.indices.size(); ++c)
        if (length(book.positions[book.indices[c]]) == 0) {
            const Vec3f n = book.normals[book.indices[c]];
            at_origin.insert({n.x, n.y, n.z});
        }
    EXPECT_EQ(at_origin.size(), 2u);  // pages 0° and 40° together, the 180° page alone

    Mesh sheet;
    sheet.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    sheet.indices = {0, 1, 2, 0, 2, 1};
    compute_vertex_normals(sheet, NormalMode::kAngleWeighted, 60);
    EXPECT_EQ(sheet.positions.size(), 6u);
    EXPECT_NEAR(sheet.normals[sheet.indices[0]].z, 1, 1e-6);
    EXPECT_NEAR(sheet.normals[sheet.indices[3]].z, -1, 1e-6);
}

// The same mesh gives the same bits, and a vertex shared by a smooth fan gets one normal: every
// corner of a group sums the same faces in the same order.
TEST(MeshOps, NormalsAreDeterministic) {
    Mesh a = fan(1000, 0.3f), b = fan(1000, 0.3f);
    compute_vertex_normals(a, NormalMode::kAngleWeighted, 30);
    compute_vertex_normals(b, NormalMode::kAngleWeighted, 30);
    ASSERT_EQ(a.normals.size(), b.normals.size());
    EXPECT_EQ(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3f)), 0);
    EXPECT_EQ(a.indices, b.indices);
}

}  // namespace
}  // namespace candela::scene
