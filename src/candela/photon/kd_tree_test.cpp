// Candela's photon kd-tree (photon/kd_tree.h) against brute force: the same k nearest photons and
// the same photons within a radius, on uniform, clustered and coincident points; the same order
// at any thread count.
#include "candela/photon/kd_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "candela/core/parallel.h"

namespace candela::photon {
namespace {

float squared_distance(Vec3f a, Vec3f b) { return dot(a - b, a - b); }

// n photons: uniform in the unit cube, or (clustered) on a few small, flat discs as photons lie on
// surfaces, with every tenth photon a copy of an earlier one (ties in every coordinate).
std::vector<Photon> random_photons(size_t n, bool clustered, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    std::vector<Photon> out;
    for (size_t i = 0; i < n; ++i) {
        Photon p;
        if (clustered && i % 10 == 9) {
            p = out[size_t(u(rng) * float(out.size() - 1))];
        } else if (clustered) {
            const int disc = int(u(rng) * 4);
            p.p = Vec3f(0.2f * disc, 0.5f, 0.1f) + Vec3f(u(rng), 0, u(rng)) * 0.05f;
        } else {
            p.p = Vec3f(u(rng), u(rng), u(rng));
        }
        p.power = Vec3f(float(i));  // remembers its input index
        out.push_back(p);
    }
    return out;
}

// The brute-force k nearest within r2_max, as sorted squared distances.
std::vector<float> brute_nearest(const std::vector<Photon>& ps, Vec3f x, size_t k, float r2_max) {
    std::vector<float> d;
    for (const Photon& p : ps)
        if (squared_distance(p.p, x) < r2_max) d.push_back(squared_distance(p.p, x));
    std::sort(d.begin(), d.end());
    if (d.size() > k) d.resize(k);
    return d;
}

TEST(PhotonKdTree, NearestAndWithinAgreeWithBruteForce) {
    for (const bool clustered : {false, true}) {
        for (const size_t n : {size_t(1), size_t(7), size_t(100), size_t(5000)}) {
            SCOPED_TRACE(testing::Message() << (clustered ? "clustered" : "uniform") << " n=" << n);
            std::vector<Photon> ps = random_photons(n, clustered, uint32_t(n));
            const std::vector<Photon> original = ps;
            const PhotonKdTree tree(&ps);
            ASSERT_EQ(tree.size(), n);
            // A permutation of the input: every input index once.
            std::vector<int> seen(n, 0);
            for (const Photon& p : ps) ++seen[size_t(p.power.x)];
            EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), ptrdiff_t(n));
            std::mt19937 rng(1);
            std::uniform_real_distribution<float> u(-0.1f, 1.1f);
            std::vector<uint32_t> idx(64), in;
            std::vector<float> dist(64);
            for (int q = 0; q < 200; ++q) {
                const Vec3f x = q % 4 == 0 && n > 0 ? original[size_t(q) % n].p  // on a photon
                                                    : Vec3f(u(rng), u(rng), u(rng));
                for (const uint32_t k : {1u, 8u, 50u}) {
                    for (const float r2 : {0.001f, 0.05f, 1e30f}) {
                        const uint32_t found = tree.nearest(x, k, r2, idx.data(), dist.data());
                        const std::vector<float> want = brute_nearest(original, x, k, r2);
                        ASSERT_EQ(found, want.size()) << "k=" << k << " r2=" << r2;
                        std::vector<float> got;
                        for (uint32_t i = 0; i < found; ++i) {
                            // Each reported distance is its photon's.
                            EXPECT_EQ(dist[i], squared_distance(ps[idx[i]].p, x));
                            got.push_back(dist[i]);
                        }
                        if (found > 0) {
                            EXPECT_EQ(dist[0], *std::max_element(got.begin(), got.end()));
                        }
                        std::sort(got.begin(), got.end());
                        EXPECT_EQ(got, want) << "k=" << k << " r2=" << r2;
                        // No photon reported twice.
                        std::vector<uint32_t> ids(idx.begin(), idx.begin() + found);
                        std::sort(ids.begin(), ids.end());
                        EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
                    }
                }
                for (const float r2 : {0.0004f, 0.01f, 0.3f}) {
                    tree.within(x, r2, &in);
                    std::vector<uint32_t> want;
                    for (uint32_t i = 0; i < n; ++i)
                        if (squared_distance(ps[i].p, x) < r2) want.push_back(i);
                    std::sort(in.begin(), in.end());
                    EXPECT_EQ(in, want) << "r2=" << r2;
                }
            }
        }
    }
}

TEST(PhotonKdTree, SameOrderAtOneAndTwoThreads) {
    std::vector<Photon> a = random_photons(200000, true, 3), b = a;
    set_thread_count(1);
    const PhotonKdTree ta(&a);
    set_thread_count(2);
    const PhotonKdTree tb(&b);
    set_thread_count(0);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Photon)), 0);
    std::vector<uint32_t> ia, ib;
    ta.within(Vec3f(0.2f, 0.5f, 0.12f), 0.01f * 0.01f, &ia);
    tb.within(Vec3f(0.2f, 0.5f, 0.12f), 0.01f * 0.01f, &ib);
    EXPECT_GT(ia.size(), 10u);
    EXPECT_EQ(ia, ib);
}

TEST(PhotonKdTree, EmptyTreeFindsNothing) {
    std::vector<Photon> none;
    const PhotonKdTree tree(&none);
    uint32_t i;
    float d;
    EXPECT_EQ(tree.nearest(Vec3f(0), 4, 1e30f, &i, &d), 0u);
    std::vector<uint32_t> out{7};
    tree.within(Vec3f(0), 1, &out);
    EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace candela::photon
