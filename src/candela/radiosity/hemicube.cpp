#include "candela/radiosity/hemicube.h"

#include <cmath>
#include <cstring>
#include <unordered_map>

#include "candela/core/parallel.h"
#include "candela/raster/framebuffer.h"
#include "candela/raster/rasterizer.h"

namespace candela::radiosity {

namespace {

Vec4f encode_id(uint32_t id) {
    return {float(id & 255u) / 255.0f, float((id >> 8) & 255u) / 255.0f,
            float((id >> 16) & 255u) / 255.0f, 1.0f};
}

uint32_t decode_id(const Vec4f& c) {
    auto byte = [](float v) { return static_cast<uint32_t>(v * 255.0f + 0.5f) & 255u; };
    return byte(c.x) | (byte(c.y) << 8) | (byte(c.z) << 16);
}

void basis(Vec3f n, Vec3f* t, Vec3f* b) {
    Vec3f a = std::fabs(n.x) > 0.9f ? Vec3f{0, 1, 0} : Vec3f{1, 0, 0};
    *t = normalize(cross(a, n));
    *b = cross(n, *t);
}

}  // namespace

struct Hemicube::Scratch {
    std::vector<raster::Vertex> verts;
    raster::Framebuffer fb;
    raster::DrawScratch draw;
};

std::unique_ptr<Hemicube::Scratch> Hemicube::take(int height) const {
    std::unique_ptr<Scratch> s;
    {
        std::lock_guard<std::mutex> lock(pool_mutex_);
        for (size_t i = 0; i < pool_.size(); ++i)
            if (pool_[i]->fb.height == height) {
                s = std::move(pool_[i]);
                pool_.erase(pool_.begin() + i);
                break;
            }
    }
    if (!s) {
        s = std::make_unique<Scratch>();
        s->verts.resize(positions_.size());
        s->fb = raster::Framebuffer(res_, height, 1, Vec4f{0, 0, 0, 0});
    } else {
        s->fb.clear(Vec4f{0, 0, 0, 0});
    }
    return s;
}

void Hemicube::give(std::unique_ptr<Scratch> s) const {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    pool_.push_back(std::move(s));
}

Hemicube::~Hemicube() = default;

Hemicube::Hemicube(const Mesh& mesh, int resolution) {
    res_ = std::max(2, resolution + (resolution & 1));
    near_ = 1e-4f * mesh.scale;
    far_ = 4.0f * mesh.scale;
    // Corners shared by neighbouring elements (bit-identical, as subdivide() computes them) are
    // one vertex: the ids are per triangle, so sharing costs nothing and the vertex stage, run
    // five times per hemicube, shrinks about fourfold.
    struct Bits {
        uint32_t x, y, z;
        bool operator==(const Bits&) const = default;
    };
    struct Hash {
        size_t operator()(const Bits& b) const {
            return (uint64_t(b.x) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(b.y) * 0xC2B2AE3D27D4EB4Full) ^
                   (uint64_t(b.z) * 0x165667B19E3779F9ull);
        }
    };
    std::unordered_map<Bits, uint32_t, Hash> index;
    index.reserve(mesh.elements.size() * 2);
    auto vertex = [&](Vec3f p) {
        Bits k;
        std::memcpy(&k.x, &p.x, 4), std::memcpy(&k.y, &p.y, 4), std::memcpy(&k.z, &p.z, 4);
        auto [it, added] = index.try_emplace(k, static_cast<uint32_t>(positions_.size()));
        if (added) positions_.push_back(p);
        return it->second;
    };
    for (size_t e = 0; e < mesh.elements.size(); ++e) {
        const Polygon& poly = mesh.elements[e].poly;
        uint32_t v[4];
        for (int k = 0; k < poly.n; ++k) v[k] = vertex(poly.p[k]);
        for (int k = 1; k + 1 < poly.n; ++k) {
            indices_.insert(indices_.end(), {v[0], v[k], v[k + 1]});
            front_.push_back(encode_id(static_cast<uint32_t>(e) + 1));
            back_.push_back(encode_id(0));
        }
    }
    // Delta form factors (Cohen & Greenberg 1985, eqs. 6–7), normalized to sum to 1.
    const float da = (2.0f / res_) * (2.0f / res_);
    top_delta_.resize(size_t(res_) * res_);
    side_delta_.resize(size_t(res_) * (res_ / 2));
    double sum = 0;
    for (int y = 0; y < res_; ++y)
        for (int x = 0; x < res_; ++x) {
            float u = -1 + (x + 0.5f) * 2 / res_, v = -1 + (y + 0.5f) * 2 / res_;
            float d = u * u + v * v + 1;
            sum += top_delta_[size_t(y) * res_ + x] = da / (kPi * d * d);
        }
    for (int y = 0; y < res_ / 2; ++y)
        for (int x = 0; x < res_; ++x) {
            float u = -1 + (x + 0.5f) * 2 / res_, v = (y + 0.5f) * 2 / res_;
            float d = u * u + v * v + 1;
            sum += 4.0 * (side_delta_[size_t(y) * res_ + x] = v * da / (kPi * d * d));
        }
    const float norm = static_cast<float>(1.0 / sum);
    for (float& f : top_delta_) f *= norm;
    for (float& f : side_delta_) f *= norm;
}

void Hemicube::accumulate(Vec3f x, Vec3f n, float weight, std::span<float> out) const {
    Vec3f t, b;
    basis(n, &t, &b);
    // Lift the eye a hair off the surface so that coplanar neighbours fall below the horizon.
    const Vec3f eye = x + n * near_;
    const Vec3f dirs[5] = {n, t, -t, b, -b};
    std::vector<std::vector<std::pair<uint32_t, float>>> hits(5);
    parallel_for(5, [&](int64_t f) {
        const bool top = f == 0;
        const int h = top ? res_ : res_ / 2;
        const Mat4 eye_from_world = look_at(eye, eye + dirs[f], top ? b : n);
        const Mat4 clip_from_eye = top ? frustum(-near_, near_, -near_, near_, near_, far_)
                                       : frustum(-near_, near_, 0, near_, near_, far_);
        const Mat4 clip_from_world = clip_from_eye * eye_from_world;
        std::unique_ptr<Scratch> scratch = take(h);
        // Only clip positions matter for an item buffer: the transform inlined (the out-of-line
        // Mat4 × Vec4 was a third of the form-factor time).
        const auto& m = clip_from_world.m;
        std::vector<raster::Vertex>& verts = scratch->verts;
        for (size_t i = 0; i < positions_.size(); ++i) {
            const Vec3f p = positions_[i];
            verts[i].clip = {m[0][0] * p.x + m[1][0] * p.y + m[2][0] * p.z + m[3][0],
                             m[0][1] * p.x + m[1][1] * p.y + m[2][1] * p.z + m[3][1],
                             m[0][2] * p.x + m[1][2] * p.y + m[2][2] * p.z + m[3][2],
                             m[0][3] * p.x + m[1][3] * p.y + m[2][3] * p.z + m[3][3]};
        }
        raster::Framebuffer& fb = scratch->fb;
        raster::DrawCall draw;
        draw.vertices = verts;
        draw.indices = indices_;
        draw.face_color[0] = front_;
        draw.face_color[1] = back_;
        raster::RasterState state;
        state.shade_model = raster::ShadeModel::kFlat;
        state.two_sided = true;
        raster::draw_triangles(raster::render_target(fb), draw, state, scratch->draw);
        const std::vector<float>& delta = top ? top_delta_ : side_delta_;
        auto& list = hits[f];
        for (size_t i = 0; i < delta.size(); ++i) {
            uint32_t id = decode_id(fb.color[i]);
            if (id != 0) list.emplace_back(id - 1, delta[i]);
        }
        give(std::move(scratch));
    });
    for (const auto& list : hits)
        for (const auto& [id, df] : list)
            if (id < out.size()) out[id] += weight * df;
}

}  // namespace candela::radiosity
