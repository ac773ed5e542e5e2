// A photon map (Jensen, "Realistic Image Synthesis Using Photon Mapping", 2001, ch. 5 and 7): the
// photons stored on surfaces — position, the direction each arrived from, its power — in Candela's
// kd-tree (kd_tree.h: the photons themselves, reordered, plus one byte each; 2.0–3.8× nanoflann's
// k-nearest queries per second at 10^5–10^7 photons, bench/photon_bench.cpp) for the k nearest
// photons of a point, and the radiance estimate over them with Jensen's cone filter (k = 1):
//   L(x, ωo) ≈ Σ_p f(x, ωo, ωp) Φp wp / ((1 − 2/3) π r²),   wp = 1 − dp / r,
// r the distance to the k-th nearest photon (or r_max where fewer than k lie within it).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "candela/core/math.h"
#include "candela/trace/bsdf/bsdf.h"

namespace candela::photon {

struct Photon {
    Vec3f p;      // where it was stored
    Vec3f wi;     // unit, from p towards where it came from
    Vec3f power;  // RGB flux (W, in the scene's radiance units × m²·sr)
};

class PhotonMap {
public:
    PhotonMap();
    // Builds the kd-tree; photons() are then in the tree's order (the same for any thread count).
    explicit PhotonMap(std::vector<Photon> photons);
    PhotonMap(PhotonMap&&) noexcept;
    PhotonMap& operator=(PhotonMap&&) noexcept;
    ~PhotonMap();

    const std::vector<Photon>& photons() const { return photons_; }
    size_t size() const { return photons_.size(); }
    bool empty() const { return photons_.empty(); }

    // The outgoing radiance at x towards bsdf.wo from the k photons nearest x within r_max, each
    // weighted by bsdf.f(ωp) and the cone filter. Thread-safe; allocates nothing once a thread
    // has searched with this k.
    Vec3f radiance(Vec3f x, const trace::SurfaceBsdf& bsdf, int k, float r_max) const;

    // The indices of the photons within distance r of x (|p − x| < r) into *out (cleared), in the
    // tree's traversal order: the same order for the same map and query on any thread.
    // Thread-safe.
    void within(Vec3f x, float r, std::vector<uint32_t>* out) const;

private:
    struct Tree;
    std::vector<Photon> photons_;
    std::unique_ptr<Tree> tree_;
};

}  // namespace candela::photon
