#include "candela/photon/photon_map.h"

#include <algorithm>
#include <cmath>

#include <nanoflann.hpp>

namespace candela::photon {

namespace {

// nanoflann's view of the photons: their array, which moves with the vector that owns it.
struct Cloud {
    const Photon* photons;
    size_t count;
    size_t kdtree_get_point_count() const { return count; }
    float kdtree_get_pt(size_t i, size_t d) const {
        const Vec3f& p = photons[i].p;
        return d == 0 ? p.x : d == 1 ? p.y : p.z;
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};

// The k nearest within a squared radius: nanoflann's KNNResultSet with its initial worst
// distance r_max² instead of +∞, so the search prunes beyond r_max from the start.
class BoundedKnn {
public:
    using DistanceType = float;
    using IndexType = uint32_t;
    BoundedKnn(uint32_t* indices, float* dists, size_t capacity, float r2_max)
        : indices_(indices), dists_(dists), capacity_(capacity), r2_max_(r2_max) {}
    size_t size() const { return count_; }
    bool full() const { return count_ == capacity_; }
    float worstDist() const { return full() ? dists_[capacity_ - 1] : r2_max_; }
    bool addPoint(float dist, uint32_t index) {
        if (!(dist < worstDist())) return true;
        size_t i = count_ < capacity_ ? count_ : capacity_ - 1;
        for (; i > 0 && dists_[i - 1] > dist; --i) {
            dists_[i] = dists_[i - 1];
            indices_[i] = indices_[i - 1];
        }
        dists_[i] = dist;
        indices_[i] = index;
        if (count_ < capacity_) ++count_;
        return true;
    }

private:
    uint32_t* indices_;
    float* dists_;
    size_t capacity_, count_ = 0;
    float r2_max_;
};

// Every photon within a squared radius, in the order the search visits them.
class WithinRadius {
public:
    using DistanceType = float;
    using IndexType = uint32_t;
    WithinRadius(std::vector<uint32_t>* out, float r2) : out_(out), r2_(r2) {}
    size_t size() const { return out_->size(); }
    bool full() const { return true; }
    float worstDist() const { return r2_; }
    bool addPoint(float dist, uint32_t index) {
        if (dist < r2_) out_->push_back(index);
        return true;
    }

private:
    std::vector<uint32_t>* out_;
    float r2_;
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>,
                                                   Cloud, 3, uint32_t>;

}  // namespace

struct PhotonMap::Tree {
    Cloud cloud;
    KdTree index;
    explicit Tree(const std::vector<Photon>& photons)
        : cloud{photons.data(), photons.size()}, index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}
};

PhotonMap::PhotonMap() = default;
PhotonMap::PhotonMap(PhotonMap&&) noexcept = default;
PhotonMap& PhotonMap::operator=(PhotonMap&&) noexcept = default;
PhotonMap::~PhotonMap() = default;

PhotonMap::PhotonMap(std::vector<Photon> photons) : photons_(std::move(photons)) {
    if (!photons_.empty()) tree_ = std::make_unique<Tree>(photons_);
}

Vec3f PhotonMap::radiance(Vec3f x, const trace::SurfaceBsdf& bsdf, int k, float r_max) const {
    if (!tree_ || k < 1 || !(r_max > 0)) return {};
    // Per-thread scratch, grown once to the largest k a thread has asked for.
    thread_local std::vector<uint32_t> indices;
    thread_local std::vector<float> dists;
    if (indices.size() < size_t(k)) indices.resize(size_t(k)), dists.resize(size_t(k));
    BoundedKnn found(indices.data(), dists.data(), size_t(k), r_max * r_max);
    const float q[3] = {x.x, x.y, x.z};
    tree_->index.findNeighbors(found, q, nanoflann::SearchParams());
    const size_t n = found.size();
    if (n == 0) return {};
    // The disc's radius: the k-th photon's distance, or r_max where fewer were found.
    const float r = found.full() ? std::sqrt(dists[n - 1]) : r_max;
    if (!(r > 0)) return {};
    Vec3f sum;
    for (size_t i = 0; i < n; ++i) {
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
    WithinRadius found(out, r * r);
    const float q[3] = {x.x, x.y, x.z};
    tree_->index.findNeighbors(found, q, nanoflann::SearchParams());
}

}  // namespace candela::photon
