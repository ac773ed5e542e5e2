#include "candela/photon/kd_tree.h"

#include <algorithm>
#include <cmath>

#include "candela/core/parallel.h"

namespace candela::photon {

namespace {

// A subtree: its range of photons and its cell (the box its splits above bound it to).
struct Range {
    uint32_t lo, hi;
    Vec3f min, max;
};

uint32_t median_of(uint32_t lo, uint32_t hi) { return lo + (hi - lo) / 2; }

float squared_distance(Vec3f a, Vec3f b) {
    const Vec3f d = a - b;
    return dot(d, d);
}

// Splits r at its median along the cell's widest axis: the median photon at mid, the photons
// at or below it on that axis before it, those at or above after it. Returns the two halves.
std::pair<Range, Range> split(Photon* photons, uint8_t* axes, const Range& r) {
    const Vec3f extent = r.max - r.min;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    const uint32_t mid = median_of(r.lo, r.hi);
    std::nth_element(photons + r.lo, photons + mid, photons + r.hi,
                     [axis](const Photon& a, const Photon& b) { return a.p[axis] < b.p[axis]; });
    axes[mid] = uint8_t(axis);
    Range left = r, right = r;
    left.hi = mid;
    right.lo = mid + 1;
    left.max[axis] = right.min[axis] = photons[mid].p[axis];
    return {left, right};
}

void build(Photon* photons, uint8_t* axes, const Range& r) {
    if (r.hi - r.lo <= PhotonKdTree::kLeafSize) return;
    const auto [left, right] = split(photons, axes, r);
    build(photons, axes, left);
    build(photons, axes, right);
}

}  // namespace

PhotonKdTree::PhotonKdTree(std::vector<Photon>* photons)
    : photons_(photons->data()), count_(uint32_t(photons->size())), axes_(photons->size(), 0) {
    if (count_ == 0) return;
    Range all{0, count_, photons_->p, photons_->p};
    for (const Photon& p : *photons) all.min = min(all.min, p.p), all.max = max(all.max, p.p);
    Photon* data = photons->data();
    // The top levels one range at a time, then their subtrees in parallel: each subtree is a
    // disjoint range, and nth_element is deterministic, so the order is the thread count's
    // business in no way.
    std::vector<Range> ranges{all};
    while (ranges.size() < 64 && ranges.front().hi - ranges.front().lo > 4 * kLeafSize) {
        std::vector<Range> next;
        for (const Range& r : ranges) {
            const auto [left, right] = split(data, axes_.data(), r);
            next.push_back(left);
            next.push_back(right);
        }
        ranges = std::move(next);
    }
    parallel_for(int64_t(ranges.size()),
                 [&](int64_t i) { build(data, axes_.data(), ranges[size_t(i)]); });
}

uint32_t PhotonKdTree::nearest(Vec3f x, uint32_t k, float r2_max, uint32_t* indices,
                               float* dists) const {
    if (count_ == 0 || k == 0) return 0;
    uint32_t found = 0;
    float worst = r2_max;  // the bound a photon must beat: r2_max, then the heap's top
    auto consider = [&](uint32_t i) {
        const float d2 = squared_distance(x, photons_[i].p);
        if (!(d2 < worst)) return;
        // A max-heap on d2 in (dists, indices): sift the new photon up, or replace the top and
        // sift it down.
        uint32_t at;
        if (found < k) {
            at = found++;
            while (at > 0) {
                const uint32_t parent = (at - 1) / 2;
                if (!(dists[parent] < d2)) break;
                dists[at] = dists[parent];
                indices[at] = indices[parent];
                at = parent;
            }
        } else {
            at = 0;
            for (;;) {
                uint32_t child = 2 * at + 1;
                if (child >= k) break;
                if (child + 1 < k && dists[child + 1] > dists[child]) ++child;
                if (!(dists[child] > d2)) break;
                dists[at] = dists[child];
                indices[at] = indices[child];
                at = child;
            }
        }
        dists[at] = d2;
        indices[at] = i;
        if (found == k) worst = dists[0];
    };
    struct Pending {
        uint32_t lo, hi;
        float d2;  // the squared distance from x to the splitting plane that bounds it
    };
    Pending stack[64];  // one pending far side per level at most: depth < 32 for 2^32 photons
    int top = 0;
    stack[top++] = {0, count_, 0};
    while (top > 0) {
        const Pending r = stack[--top];
        if (!(r.d2 < worst)) continue;
        uint32_t lo = r.lo, hi = r.hi;
        while (hi - lo > kLeafSize) {
            const uint32_t mid = median_of(lo, hi);
            const int axis = axes_[mid];
            const float d = x[axis] - photons_[mid].p[axis];
            consider(mid);
            // The near side now, the far side later if the plane is nearer than the worst.
            if (d < 0) {
                if (d * d < worst) stack[top++] = {mid + 1, hi, d * d};
                hi = mid;
            } else {
                if (d * d < worst) stack[top++] = {lo, mid, d * d};
                lo = mid + 1;
            }
        }
        for (uint32_t i = lo; i < hi; ++i) consider(i);
    }
    return found;
}

void PhotonKdTree::within(Vec3f x, float r2, std::vector<uint32_t>* out) const {
    out->clear();
    if (count_ == 0 || !(r2 > 0)) return;
    struct Pending {
        uint32_t lo, hi;
    };
    Pending stack[64];
    int top = 0;
    stack[top++] = {0, count_};
    while (top > 0) {
        const Pending r = stack[--top];
        uint32_t lo = r.lo, hi = r.hi;
        while (hi - lo > kLeafSize) {
            const uint32_t mid = median_of(lo, hi);
            const int axis = axes_[mid];
            const float d = x[axis] - photons_[mid].p[axis];
            if (squared_distance(x, photons_[mid].p) < r2) out->push_back(mid);
            if (d < 0) {
                if (d * d < r2) stack[top++] = {mid + 1, hi};
                hi = mid;
            } else {
                if (d * d < r2) stack[top++] = {lo, mid};
                lo = mid + 1;
            }
        }
        for (uint32_t i = lo; i < hi; ++i)
            if (squared_distance(x, photons_[i].p) < r2) out->push_back(i);
    }
}

}  // namespace candela::photon
