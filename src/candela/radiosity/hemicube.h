// The hemicube (Cohen & Greenberg 1985): a unit half-cube over a point of a surface, its five
// faces drawn by Candela's rasterizer (raster/rasterizer.h) as an item buffer — every element's
// triangles in flat colour, the colour encoding the element id (24 bits over r, g, b), back faces
// drawn as anonymous occluders — so that each pixel names the element seen through it. Summing
// the pixels' delta form factors per element gives F_{dA→e} (occlusion by the depth buffer).
//
// Frames: the top face looks along the surface normal n at distance 1, pixel centres (u, v) in
// [−1, 1]², ΔF = ΔA / (π (u² + v² + 1)²); the four side faces look along ±t, ±b and only their
// upper halves (height v ∈ [0, 1] above the surface) are drawn, ΔF = v ΔA / (π (u² + v² + 1)²),
// ΔA = (2/res)². The tables are normalized to sum to exactly 1.
#pragma once

#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "candela/radiosity/mesh.h"

namespace candela::radiosity {

class Hemicube {
public:
    // resolution: pixels across the top face, rounded up to even, at least 2.
    Hemicube(const Mesh& mesh, int resolution);
    ~Hemicube();

    // out[e] += weight · F_{dA(x, n) → e} for every element e. Thread-safe; the faces are drawn
    // in parallel.
    void accumulate(Vec3f x, Vec3f n, float weight, std::span<float> out) const;
    int resolution() const { return res_; }

private:
    // Per-face working memory (vertices, framebuffer, the rasterizer's scratch), kept between
    // calls so that a row of form factors allocates and page-faults nothing once warm. Taken
    // from and returned to a pool under a mutex: tasks nest under TBB, so thread-local storage
    // could be reentered by another face on the same thread.
    struct Scratch;
    std::unique_ptr<Scratch> take(int height) const;
    void give(std::unique_ptr<Scratch> s) const;
    mutable std::mutex pool_mutex_;
    mutable std::vector<std::unique_ptr<Scratch>> pool_;

    std::vector<Vec3f> positions_;
    std::vector<uint32_t> indices_;
    std::vector<Vec4f> front_, back_;  // per triangle: encoded element id / occluder
    std::vector<float> top_delta_, side_delta_;
    int res_ = 0;
    float near_ = 0, far_ = 0;
};

}  // namespace candela::radiosity
