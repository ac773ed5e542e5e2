// Candela's own kd-tree over photons: an implicit, balanced tree on the photon array itself.
// Building reorders the photons so that every subtree is a contiguous range [lo, hi) whose median
// photon — at mid = lo + (hi − lo)/2, split along the widest axis of the range's cell — divides it
// into [lo, mid) (coordinate ≤ the median's) and [mid + 1, hi) (≥); ranges of up to kLeafSize
// photons are leaves, scanned in full. The tree adds one byte per photon (the split axis at each
// median) and no pointers, and a search reads the photons it visits, nothing else (Jensen 2001,
// ch. 6, stores the photons as a balanced tree the same way, heap-ordered instead).
// Distances are Euclidean and squared in the interface; the order of the photons after building
// depends only on their input order and positions, so it is the same for any thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "candela/core/math.h"
#include "candela/photon/photon_map.h"  // Photon

namespace candela::photon {

class PhotonKdTree {
public:
    static constexpr uint32_t kLeafSize = 8;

    PhotonKdTree() = default;
    // Reorders *photons into the tree's order and builds the tree over them; the tree refers to
    // the vector's array, which must outlive it and not change (moving the vector keeps it).
    explicit PhotonKdTree(std::vector<Photon>* photons);

    // The k nearest photons to x with squared distance < r2_max, as a max-heap on the squared
    // distance (dists[0] is the largest found, the k-th nearest where `found == k`), into
    // indices[0..found) and dists[0..found) (both of room k). Returns found. Thread-safe.
    uint32_t nearest(Vec3f x, uint32_t k, float r2_max, uint32_t* indices, float* dists) const;

    // The indices of the photons with squared distance < r2 from x into *out (cleared), in the
    // search's order (the same for the same tree and query). Thread-safe.
    void within(Vec3f x, float r2, std::vector<uint32_t>* out) const;

    size_t size() const { return count_; }
    // Bytes the tree adds to the photons.
    size_t bytes() const { return axes_.capacity(); }

private:
    const Photon* photons_ = nullptr;
    uint32_t count_ = 0;
    std::vector<uint8_t> axes_;  // the split axis of the median at each index (leaves: unused)
};

}  // namespace candela::photon
