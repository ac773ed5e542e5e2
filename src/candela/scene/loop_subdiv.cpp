#include "candela/scene/loop_subdiv.h"

#include <algorithm>
#include <atomic>
#include <string>
#include <unordered_map>

#include "candela/core/error.h"

namespace candela::scene {

namespace {

uint64_t edge_key(uint32_t a, uint32_t b) {
    if (a > b) std::swap(a, b);
    return (uint64_t(a) << 32) | b;
}

// Per edge: the vertices opposite it in its (at most two) triangles.
struct EdgeInfo {
    uint32_t opposite[2] = {0, 0};
    int faces = 0;
    uint32_t mid = 0;  // the odd vertex made for it
};

struct Topology {
    std::unordered_map<uint64_t, EdgeInfo> edges;
    std::vector<Vec3f> ring_sum;           // per vertex: Σ of its neighbours
    std::vector<int> valence;              // per vertex: number of neighbours
    std::vector<Vec3f> boundary_sum;       // per vertex: Σ of its boundary neighbours
    std::vector<int> boundary_count;       // per vertex: number of boundary edges at it
};

Topology topology(const std::vector<Vec3f>& p, const std::vector<uint32_t>& ix) {
    Topology t;
    t.edges.reserve(ix.size() * 2);
    for (size_t f = 0; f + 2 < ix.size(); f += 3)
        for (int e = 0; e < 3; ++e) {
            const uint32_t a = ix[f + size_t(e)], b = ix[f + size_t((e + 1) % 3)],
                           c = ix[f + size_t((e + 2) % 3)];
            EdgeInfo& info = t.edges[edge_key(a, b)];
            if (info.faces == 2)
                throw Error("loop subdivision: an edge is shared by more than two triangles "
                            "(a non-manifold mesh)");
            info.opposite[info.faces++] = c;
        }
    const size_t n = p.size();
    t.ring_sum.assign(n, Vec3f(0));
    t.valence.assign(n, 0);
    t.boundary_sum.assign(n, Vec3f(0));
    t.boundary_count.assign(n, 0);
    for (const auto& [key, info] : t.edges) {
        const uint32_t a = uint32_t(key >> 32), b = uint32_t(key);
        t.ring_sum[a] = t.ring_sum[a] + p[b];
        t.ring_sum[b] = t.ring_sum[b] + p[a];
        ++t.valence[a];
        ++t.valence[b];
        if (info.faces == 1) {
            t.boundary_sum[a] = t.boundary_sum[a] + p[b];
            t.boundary_sum[b] = t.boundary_sum[b] + p[a];
            ++t.boundary_count[a];
            ++t.boundary_count[b];
        }
    }
    return t;
}

float beta(int n) { return n == 3 ? 3.0f / 16.0f : 3.0f / (8.0f * float(n)); }

// The new position of an even vertex (or, with `limit`, its limit position).
Vec3f even_position(const Topology& t, const std::vector<Vec3f>& p, size_t v, bool limit) {
    if (t.boundary_count[v] == 2) {
        return limit ? p[v] * (2.0f / 3.0f) + t.boundary_sum[v] * (1.0f / 6.0f)
                     : p[v] * 0.75f + t.boundary_sum[v] * 0.125f;
    }
    if (t.boundary_count[v] > 0 || t.valence[v] == 0) return p[v];  // a corner of fans: kept
    const int n = t.valence[v];
    const float b = beta(n);
    const float w = limit ? 1.0f / (float(n) + 3.0f / (8.0f * b)) : b;
    return p[v] * (1 - float(n) * w) + t.ring_sum[v] * w;
}

}  // namespace

std::vector<Vec3f> loop_limit_positions(const Mesh& mesh) {
    const Topology t = topology(mesh.positions, mesh.indices);
    std::vector<Vec3f> out(mesh.positions.size());
    for (size_t v = 0; v < out.size(); ++v) out[v] = even_position(t, mesh.positions, v, true);
    return out;
}

namespace {
std::atomic<size_t> g_max_loop_triangles{kMaxLoopTriangles};
}  // namespace

size_t max_loop_triangles() { return g_max_loop_triangles.load(std::memory_order_relaxed); }

void set_max_loop_triangles(size_t n) { g_max_loop_triangles.store(n, std::memory_order_relaxed); }

Mesh loop_subdivide(const Mesh& mesh, int levels) {
    Mesh m;
    m.name = mesh.name;
    m.positions = mesh.positions;
    m.indices = mesh.indices;
    const size_t result = (mesh.indices.size() / 3) << (2 * std::clamp(levels, 0, 16));
    const size_t limit = max_loop_triangles();
    if (levels > 16 || result > limit)
        throw Error("loop subdivision: " + std::to_string(mesh.indices.size() / 3) +
                    " triangles at " + std::to_string(levels) + " levels would make " +
                    (levels > 16 ? std::string("too many") : std::to_string(result)) +
                    " triangles; the limit is " + std::to_string(limit));
    for (int level = 0; level < levels; ++level) {
        Topology t = topology(m.positions, m.indices);
        std::vector<Vec3f> p(m.positions.size());
        for (size_t v = 0; v < p.size(); ++v) p[v] = even_position(t, m.positions, v, false);
        p.reserve(p.size() + t.edges.size());
        for (auto& [key, info] : t.edges) {
            const Vec3f a = m.positions[key >> 32], b = m.positions[uint32_t(key)];
            info.mid = uint32_t(p.size());
            if (info.faces == 1)
                p.push_back((a + b) * 0.5f);
            else
                p.push_back((a + b) * 0.375f +
                            (m.positions[info.opposite[0]] + m.positions[info.opposite[1]]) * 0.125f);
        }
        std::vector<uint32_t> ix;
        ix.reserve(m.indices.size() * 4);
        for (size_t f = 0; f + 2 < m.indices.size(); f += 3) {
            const uint32_t v0 = m.indices[f], v1 = m.indices[f + 1], v2 = m.indices[f + 2];
            const uint32_t e01 = t.edges[edge_key(v0, v1)].mid, e12 = t.edges[edge_key(v1, v2)].mid,
                           e20 = t.edges[edge_key(v2, v0)].mid;
            for (uint32_t k : {v0, e01, e20, v1, e12, e01, v2, e20, e12, e01, e12, e20})
                ix.push_back(k);
        }
        m.positions = std::move(p);
        m.indices = std::move(ix);
    }
    m.positions = loop_limit_positions(m);
    return m;
}

}  // namespace candela::scene
