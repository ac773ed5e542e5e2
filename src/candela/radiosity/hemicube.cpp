#include "candela/radiosity/hemicube.h"

#include <cmath>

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
    auto byte = [](float v) { return static_cast<uint32_t>(std::lround(v * 255.0f)) & 255u; };
    return byte(c.x) | (byte(c.y) << 8) | (byte(c.z) << 16);
}

void basis(Vec3f n, Vec3f* t, Vec3f* b) {
    Vec3f a = std::fabs(n.x) > 0.9f ? Vec3f{0, 1, 0} : Vec3f{1, 0, 0};
    *t = normalize(cross(a, n));
    *b = cross(n, *t);
}

}  // namespace

Hemicube::Hemicube(const Mesh& mesh, int resolution) {
    res_ = std::max(2, resolution + (resolution & 1));
    near_ = 1e-4f * mesh.scale;
    far_ = 4.0f * mesh.scale;
    for (size_t e = 0; e < mesh.elements.size(); ++e) {
        const Polygon& poly = mesh.elements[e].poly;
        uint32_t base = static_cast<uint32_t>(positions_.size());
        for (int k = 0; k < poly.n; ++k) positions_.push_back(poly.p[k]);
        for (int k = 1; k + 1 < poly.n; ++k) {
            indices_.insert(indices_.end(), {base, base + k, base + k + 1});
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
        std::vector<raster::Vertex> verts(positions_.size());
        for (size_t i = 0; i < positions_.size(); ++i)
            verts[i].clip = clip_from_world * Vec4f(positions_[i], 1.0f);
        raster::Framebuffer fb(res_, h, 1, Vec4f{0, 0, 0, 0});
        raster::DrawCall draw;
        draw.vertices = verts;
        draw.indices = indices_;
        draw.face_color[0] = front_;
        draw.face_color[1] = back_;
        raster::RasterState state;
        state.shade_model = raster::ShadeModel::kFlat;
        state.two_sided = true;
        raster::draw_triangles(fb, draw, state);
        const std::vector<float>& delta = top ? top_delta_ : side_delta_;
        auto& list = hits[f];
        for (size_t i = 0; i < delta.size(); ++i) {
            uint32_t id = decode_id(fb.color[i]);
            if (id != 0) list.emplace_back(id - 1, delta[i]);
        }
    });
    for (const auto& list : hits)
        for (const auto& [id, df] : list)
            if (id < out.size()) out[id] += weight * df;
}

}  // namespace candela::radiosity
