#include "candela/scene/mesh_ops.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>

namespace candela::scene {

namespace {

// A triangle is degenerate when its doubled area is below this fraction of its longest squared
// edge: float rounding leaves collinear points with |e1×e2| ≈ 1e-7·|e|², so exact zero is too
// strict, while a genuine sliver this thin (aspect ratio above 10⁷) carries no visible area.
constexpr float kDegenerateRelativeArea = 1e-7f;

Vec3f face_cross(const Mesh& m, size_t t) {
    Vec3f a = m.positions[m.indices[3 * t]];
    Vec3f b = m.positions[m.indices[3 * t + 1]];
    Vec3f c = m.positions[m.indices[3 * t + 2]];
    return cross(b - a, c - a);
}

// Interior angle of triangle t at its corner k (radians).
float corner_angle(const Mesh& m, size_t t, int k) {
    Vec3f p = m.positions[m.indices[3 * t + k]];
    Vec3f a = normalize(m.positions[m.indices[3 * t + (k + 1) % 3]] - p);
    Vec3f b = normalize(m.positions[m.indices[3 * t + (k + 2) % 3]] - p);
    float d = std::clamp(dot(a, b), -1.0f, 1.0f);
    return std::acos(d);
}

struct Vec3fHash {
    size_t operator()(const Vec3f& v) const {
        uint32_t b[3];
        // +0.0f normalises -0 so that equal positions hash equally.
        float f[3] = {v.x + 0.0f, v.y + 0.0f, v.z + 0.0f};
        std::memcpy(b, f, sizeof b);
        uint64_t h = 1469598103934665603ull;
        for (uint32_t x : b) h = (h ^ x) * 1099511628211ull;
        return static_cast<size_t>(h);
    }
};

bool is_unit_normal_ok(Vec3f n) { return is_finite(n) && dot(n, n) > 0; }

}  // namespace

RepairReport repair_mesh(Mesh& mesh) {
    RepairReport report;
    const size_t nv = mesh.positions.size();
    std::vector<uint32_t> kept;
    kept.reserve(mesh.indices.size());
    const size_t nt = mesh.indices.size() / 3;
    report.degenerate_triangles += (mesh.indices.size() % 3 != 0) ? 1 : 0;  // a dangling corner
    for (size_t t = 0; t < nt; ++t) {
        uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                 i2 = mesh.indices[3 * t + 2];
        bool bad = i0 >= nv || i1 >= nv || i2 >= nv || i0 == i1 || i1 == i2 || i0 == i2;
        if (!bad) {
            Vec3f a = mesh.positions[i0], b = mesh.positions[i1], c = mesh.positions[i2];
            if (!is_finite(a) || !is_finite(b) || !is_finite(c)) {
                bad = true;
            } else {
                Vec3f e1 = b - a, e2 = c - a, e3 = c - b;
                float longest = std::max(dot(e1, e1), std::max(dot(e2, e2), dot(e3, e3)));
                float area2 = length(cross(e1, e2));
                bad = !(area2 > kDegenerateRelativeArea * longest) || !std::isfinite(area2);
            }
        }
        if (bad) {
            ++report.degenerate_triangles;
        } else {
            kept.insert(kept.end(), {i0, i1, i2});
        }
    }
    mesh.indices = std::move(kept);

    if (!mesh.normals.empty()) {
        if (mesh.normals.size() != nv) {
            // A normal array that does not match the positions cannot be trusted at all.
            report.bad_normals += nv;
            mesh.normals.clear();
            compute_vertex_normals(mesh, NormalMode::kAngleWeighted, 180);
        } else {
            std::vector<size_t> bad;
            for (size_t i = 0; i < nv; ++i) {
                Vec3f n = mesh.normals[i];
                if (!is_unit_normal_ok(n)) {
                    bad.push_back(i);
                } else if (std::fabs(dot(n, n) - 1) > 2e-6f) {
                    // Normals already unit to float precision are kept as they are: normalize
                    // is not idempotent in float, and repairing a repaired mesh (a PLY that
                    // `candela convert` wrote) must change nothing.
                    mesh.normals[i] = normalize(n);
                }
            }
            if (!bad.empty()) {
                report.bad_normals += bad.size();
                Mesh smooth;
                smooth.positions = mesh.positions;
                smooth.indices = mesh.indices;
                compute_vertex_normals(smooth, NormalMode::kAngleWeighted, 180);
                // Smoothing never splits at crease 180, so vertex i of `smooth` is vertex i here.
                for (size_t i : bad) {
                    Vec3f n = i < smooth.normals.size() ? smooth.normals[i] : Vec3f{};
                    mesh.normals[i] = is_unit_normal_ok(n) ? n : Vec3f{0, 0, 1};
                }
            }
        }
    }
    return report;
}

void compute_vertex_normals(Mesh& mesh, NormalMode mode, float crease_angle_deg) {
    const size_t nt = mesh.indices.size() / 3;
    const bool has_uvs = mesh.uvs.size() == mesh.positions.size() && !mesh.uvs.empty();
    const bool has_uvs1 = mesh.uvs1.size() == mesh.positions.size() && !mesh.uvs1.empty();
    const bool has_tangents =
        mesh.tangents.size() == mesh.positions.size() && !mesh.tangents.empty();
    if (mode == NormalMode::kFromFile) {
        if (!mesh.normals.empty() && mesh.normals.size() == mesh.positions.size()) return;
        mode = NormalMode::kAngleWeighted;
    }

    if (mode == NormalMode::kFace) {
        Mesh out;
        out.name = mesh.name;
        out.positions.reserve(nt * 3);
        out.normals.reserve(nt * 3);
        out.indices.reserve(nt * 3);
        for (size_t t = 0; t < nt; ++t) {
            Vec3f n = normalize(face_cross(mesh, t));
            if (dot(n, n) == 0) n = Vec3f{0, 0, 1};
            for (int k = 0; k < 3; ++k) {
                uint32_t i = mesh.indices[3 * t + k];
                out.indices.push_back(static_cast<uint32_t>(out.positions.size()));
                out.positions.push_back(mesh.positions[i]);
                out.normals.push_back(n);
                if (has_uvs) out.uvs.push_back(mesh.uvs[i]);
                if (has_uvs1) out.uvs1.push_back(mesh.uvs1[i]);
                if (has_tangents) out.tangents.push_back(mesh.tangents[i]);
            }
        }
        mesh = std::move(out);
        return;
    }

    // Smoothing groups. Corners are grouped by position value, not by index, so that seams in
    // uvs or file normals do not break the smoothing. Below a crease angle of 180° the corners at
    // a position form one group per fan of faces around it that are joined by smooth edges: two
    // faces sharing an edge (by position) are joined at both of its ends when their normals
    // differ by at most the crease angle. At 180° every corner at a position is in one group.
    // Each group's normal is the weighted sum of its faces' normals, summed in corner order: the
    // same bits whatever else the mesh holds, so that the corners of a group share one vertex.
    // Work and memory are O(n log n) in the number of corners (one sort of the edges), however
    // many faces meet at a vertex — a cone's tip, a fan, 40,000 copies of one triangle.
    const size_t nc = nt * 3;
    std::vector<Vec3f> face_n(nt);
    std::vector<float> face_area2(nt);
    for (size_t t = 0; t < nt; ++t) {
        Vec3f c = face_cross(mesh, t);
        face_area2[t] = length(c);
        face_n[t] = normalize(c);
    }
    // One id per distinct position value, in order of first appearance: a hash table with linear
    // probing over the vertices (no allocation per entry); a non-finite position equals none.
    std::vector<uint32_t> pid(mesh.positions.size());
    uint32_t npid = 0;
    {
        size_t cap = 16;
        while (cap < 2 * mesh.positions.size()) cap <<= 1;
        std::vector<uint32_t> slot(cap, UINT32_MAX);  // the first vertex at a position
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            const Vec3f p = mesh.positions[v];
            if (!is_finite(p)) {
                pid[v] = npid++;
                continue;
            }
            size_t h = Vec3fHash{}(p) & (cap - 1);
            while (slot[h] != UINT32_MAX && !(mesh.positions[slot[h]] == p))
                h = (h + 1) & (cap - 1);
            if (slot[h] == UINT32_MAX) {
                slot[h] = uint32_t(v);
                pid[v] = npid++;
            } else {
                pid[v] = pid[slot[h]];
            }
        }
    }
    auto corner_pid = [&](size_t c) { return pid[mesh.indices[c]]; };

    // Union-find over corners; the root of a group is its first corner.
    std::vector<uint32_t> parent(nc);
    for (size_t c = 0; c < nc; ++c) parent[c] = uint32_t(c);
    auto find = [&](uint32_t c) {
        while (parent[c] != c) c = parent[c] = parent[parent[c]];
        return c;
    };
    auto unite = [&](uint32_t a, uint32_t b) {
        a = find(a), b = find(b);
        if (a < b) parent[b] = a;
        if (b < a) parent[a] = b;
    };
    auto has_normal = [&](size_t f) { return dot(face_n[f], face_n[f]) > 0; };
    if (crease_angle_deg >= 180) {
        std::vector<uint32_t> first(mesh.positions.size(), UINT32_MAX);
        for (size_t c = 0; c < nc; ++c) {
            uint32_t& f = first[corner_pid(c)];
            if (f == UINT32_MAX) f = uint32_t(c);
            unite(f, uint32_t(c));
        }
    } else {
        const float cos_crease = std::cos(radians(std::max(0.0f, crease_angle_deg)));
        // 1e-6 keeps coplanar faces together despite rounding in their normals.
        auto smooth = [&](size_t f, size_t g) {
            return has_normal(f) && has_normal(g) &&
                   dot(face_n[f], face_n[g]) >= cos_crease - 1e-6f;
        };
        // Each edge of each face, by its ends' position ids (low, high), with the face's corners
        // at those ends; bucketed by the low end (a counting sort) and each bucket sorted, the
        // faces of one edge are adjacent.
        struct EdgeUse {
            uint32_t lo, hi;        // position ids, lo < hi
            uint32_t at_lo, at_hi;  // the face's corners at the low and high end
        };
        auto edge_use = [&](size_t t, int k, EdgeUse* e) {
            const uint32_t c0 = uint32_t(3 * t + k), c1 = uint32_t(3 * t + (k + 1) % 3);
            const uint32_t a = corner_pid(c0), b = corner_pid(c1);
            if (a == b) return false;  // a degenerate face's collapsed edge
            *e = a < b ? EdgeUse{a, b, c0, c1} : EdgeUse{b, a, c1, c0};
            return true;
        };
        std::vector<uint32_t> bucket(size_t(npid) + 1, 0);
        EdgeUse e;
        for (size_t t = 0; t < nt; ++t)
            for (int k = 0; k < 3; ++k)
                if (edge_use(t, k, &e)) ++bucket[e.lo + 1];
        for (size_t i = 0; i < npid; ++i) bucket[i + 1] += bucket[i];
        std::vector<EdgeUse> edges(bucket[npid]);
        {
            std::vector<uint32_t> fill(bucket.begin(), bucket.end() - 1);
            for (size_t t = 0; t < nt; ++t)
                for (int k = 0; k < 3; ++k)
                    if (edge_use(t, k, &e)) edges[fill[e.lo]++] = e;
        }
        for (size_t i = 0; i < npid; ++i)
            if (bucket[i + 1] - bucket[i] > 1)
                std::sort(edges.begin() + bucket[i], edges.begin() + bucket[i + 1],
                          [](const EdgeUse& x, const EdgeUse& y) {
                              return x.hi != y.hi ? x.hi < y.hi : x.at_lo < y.at_lo;
                          });
        auto join = [&](const EdgeUse& x, const EdgeUse& y) {
            if (!smooth(x.at_lo / 3, y.at_lo / 3)) return;
            unite(x.at_lo, y.at_lo);
            unite(x.at_hi, y.at_hi);
        };
        std::vector<std::pair<float, size_t>> around;  // (angle about the edge, edge use)
        for (size_t i = 0; i < edges.size();) {
            size_t j = i + 1;
            while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi)
                ++j;
            if (j - i == 2) {
                join(edges[i], edges[i + 1]);  // a manifold edge
            } else if (j - i > 2) {
                // A non-manifold edge. Its faces all within the crease angle of the first (copies
                // of one face, a crack's two sides) are one fan: joined to the first.
                bool all_near_first = true;
                for (size_t e = i + 1; e < j && all_near_first; ++e)
                    all_near_first = smooth(edges[i].at_lo / 3, edges[e].at_lo / 3);
                if (all_near_first) {
                    for (size_t e = i + 1; e < j; ++e) join(edges[i], edges[e]);
                    i = j;
                    continue;
                }
                // Otherwise its faces' normals, all perpendicular to it, in order of their angle
                // about it; neighbours in that order within the crease angle are joined, which
                // joins every pair a chain of such steps connects.
                const Vec3f lo = mesh.positions[mesh.indices[edges[i].at_lo]];
                const Vec3f axis = normalize(mesh.positions[mesh.indices[edges[i].at_hi]] - lo);
                const Vec3f u = normalize(std::fabs(axis.x) < 0.9f ? cross(axis, Vec3f(1, 0, 0))
                                                                   : cross(axis, Vec3f(0, 1, 0)));
                const Vec3f v = cross(axis, u);
                around.clear();
                for (size_t e = i; e < j; ++e) {
                    const Vec3f n = face_n[edges[e].at_lo / 3];
                    around.emplace_back(std::atan2(dot(n, v), dot(n, u)), e);
                }
                std::sort(around.begin(), around.end());
                for (size_t e = 0; e + 1 < around.size(); ++e)
                    join(edges[around[e].second], edges[around[e + 1].second]);
                join(edges[around.back().second], edges[around.front().second]);
            }
            i = j;
        }
    }

    // Each group's weighted normal, summed in corner order.
    std::vector<Vec3f> group_sum(nc);
    for (size_t c = 0; c < nc; ++c) {
        const size_t f = c / 3;
        if (!has_normal(f)) continue;
        float w = 1;
        if (mode == NormalMode::kAreaWeighted) w = face_area2[f];
        if (mode == NormalMode::kAngleWeighted) w = corner_angle(mesh, f, int(c % 3));
        group_sum[find(uint32_t(c))] += face_n[f] * w;
    }
    // A corner's normal: its group's, or where that sum vanishes its face's (or any unit vector).
    auto corner_normal = [&](size_t c) {
        const Vec3f nf = face_n[c / 3];
        Vec3f n = normalize(group_sum[find(uint32_t(c))]);
        if (dot(n, n) == 0) n = dot(nf, nf) > 0 ? nf : Vec3f{0, 0, 1};
        return n;
    };

    // One output vertex per (input vertex, normal): vertices split only where creases demand.
    struct Key {
        uint32_t vertex;
        Vec3f n;
        bool operator==(const Key& o) const { return vertex == o.vertex && n == o.n; }
    };
    struct KeyHash {
        size_t operator()(const Key& k) const {
            return Vec3fHash{}(k.n) ^ (size_t(k.vertex) * 0x9e3779b97f4a7c15ull);
        }
    };
    std::unordered_map<Key, uint32_t, KeyHash> remap;
    std::vector<Vec3f> positions, normals;
    std::vector<Vec2f> uvs, uvs1;
    std::vector<Vec4f> tangents;
    std::vector<uint32_t> indices(nt * 3);
    // Keep unreferenced vertices where they are so that indices stay stable when nothing splits.
    positions = mesh.positions;
    normals.assign(mesh.positions.size(), Vec3f{});
    if (has_uvs) uvs = mesh.uvs;
    if (has_uvs1) uvs1 = mesh.uvs1;
    if (has_tangents) tangents = mesh.tangents;
    std::vector<bool> claimed(mesh.positions.size(), false);
    for (size_t c = 0; c < nt * 3; ++c) {
        const uint32_t v = mesh.indices[c];
        const Vec3f n = corner_normal(c);
        if (!claimed[v]) {  // the vertex keeps its index, with its first corner's normal
            claimed[v] = true;
            normals[v] = n;
            indices[c] = v;
            continue;
        }
        if (normals[v] == n) {
            indices[c] = v;
            continue;
        }
        // A split (a crease, or a seam's other side): one new vertex per other normal.
        auto [it, inserted] = remap.try_emplace(Key{v, n}, uint32_t(positions.size()));
        if (inserted) {
            positions.push_back(mesh.positions[v]);
            normals.push_back(n);
            if (has_uvs) uvs.push_back(mesh.uvs[v]);
            if (has_uvs1) uvs1.push_back(mesh.uvs1[v]);
            if (has_tangents) tangents.push_back(mesh.tangents[v]);
        }
        indices[c] = it->second;
    }
    for (size_t v = 0; v < claimed.size(); ++v)
        if (!claimed[v]) normals[v] = Vec3f{0, 0, 1};  // unreferenced: any unit vector will do
    mesh.positions = std::move(positions);
    mesh.normals = std::move(normals);
    if (has_uvs) mesh.uvs = std::move(uvs);
    if (has_uvs1) mesh.uvs1 = std::move(uvs1);
    if (has_tangents) mesh.tangents = std::move(tangents);
    mesh.indices = std::move(indices);
}

}  // namespace candela::scene
