#include "candela/photon/photon_map.h"

#include <algorithm>
#include <cmath>

#include "candela/photon/kd_tree.h"

namespace candela::photon {

struct PhotonMap::Tree {
    PhotonKdTree index;
};

PhotonMap::PhotonMap() = default;
PhotonMap::PhotonMap(PhotonMap&&) noexcept = default;
PhotonMap& PhotonMap::operator=(PhotonMap&&) noexcept = default;
PhotonMap::~PhotonMap() = default;

PhotonMap::PhotonMap(std::vector<Photon> photons) : photons_(std::move(photons)) {
    if (!photons_.empty()) tree_ = std::make_unique<Tree>(Tree{PhotonKdTree(&photons_)});
}

Vec3f PhotonMap::radiance(Vec3f x, const trace::SurfaceBsdf& bsdf, int k, float r_max) const {
    if (!tree_ || k < 1 || !(r_max > 0)) return {};
    // Per-thread scratch, grown once to the largest k a thread has asked for.
    thread_local std::vector<uint32_t> indices;
    thread_local std::vector<float> dists;
    if (indices.size() < size_t(k)) indices.resize(size_t(k)), dists.resize(size_t(k));
    const uint32_t n =
        tree_->index.nearest(x, uint32_t(k), r_max * r_max, indices.data(), dists.data());
    if (n == 0) return {};
    // The disc's radius: the k-th photon's distance (the heap's top), or r_max where fewer were
    // found.
    const float r = n == uint32_t(k) ? std::sqrt(dists[0]) : r_max;
    if (!(r > 0)) return {};
    Vec3f sum;
    for (uint32_t i = 0; i < n; ++i) {
        const Photon& p = photons_[indices[i]];
        const float w = 1 - std::sqrt(dists[i]) / r;  // the cone filter, k = 1
        if (!(w > 0)) continue;
        const Vec3f f = bsdf.f(p.wi);
        sum += f * p.power * w;
    }
    // ∫ cone over the disc = (1 − 2/3) π r².
    return sum / ((1.0f / 3.0f) * kPi * r * r);
}

void PhotonMap::within(Vec3f x, float r, std::vector<uint32_t>* out) const {
    out->clear();
    if (!tree_ || !(r > 0)) return;
    tree_->index.within(x, r * r, out);
}

}  // namespace candela::photon
