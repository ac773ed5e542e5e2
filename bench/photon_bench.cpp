// photon_bench: the photon maps' kd-trees and the photon tracer (issue "Photon mapping").
//  * build_<tree>/N: building the tree over N photons (uniform points on the six faces of a unit
//    cube, as photons lie on a box's walls);
//  * knn_<tree>/N: the k = 50 nearest within r_max = 0.1 (the global map's estimate,
//    photon_map.h) at 2^16 random photon positions, queries per second;
//  * trace_photons/N: N photons emitted and traced through scenes/cornell-box.json (depth 8,
//    Russian roulette), every diffuse hit stored: photons per second, the photons stored, and the
//    bytes a stored photon takes with Candela's tree;
//  * caustic_map/N: the glass-sphere Cornell box's caustic map from N emitted photons (below).
// <tree> is `nanoflann` (libnanoflann-dev, leaves of 10, the search the photon maps used) or
// `candela` (photon/kd_tree.h). N = 10^5, 10^6, 10^7. Google Benchmark, one thread, CPU time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <nanoflann.hpp>
#include <random>
#include <vector>

#include "candela/accel/geometry.h"
#include "candela/accel/intersector.h"
#include "candela/core/parallel.h"
#include "candela/io/load.h"
#include "candela/photon/kd_tree.h"
#include "candela/photon/photon.h"
#include "candela/photon/photon_tracer.h"

using namespace candela;
using photon::Photon;

namespace {

constexpr uint32_t kK = 50;
constexpr float kRMax = 0.1f;
constexpr size_t kQueries = 1 << 16;

// Every benchmark reports the same counters (Google Benchmark's CSV output needs them in every
// row): the photon count, queries/s and photons/s (rates, 0 where not measured), and for tracing
// the photons stored and the bytes a stored photon takes with Candela's tree.
void report(benchmark::State& state, double photons, double queries, double traced,
            double stored = 0, double bytes = 0) {
    state.counters["photons"] = photons;
    state.counters["queries/s"] = benchmark::Counter(queries, benchmark::Counter::kIsRate);
    state.counters["photons/s"] = benchmark::Counter(traced, benchmark::Counter::kIsRate);
    state.counters["stored"] = stored;
    state.counters["bytes/photon"] = bytes;
}

std::vector<Photon> box_photons(size_t n) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0, 1);
    std::vector<Photon> out(n);
    for (Photon& p : out) {
        const int face = int(u(rng) * 6) % 6;
        const float a = u(rng), b = u(rng), side = float(face & 1);
        p.p = face < 2 ? Vec3f(side, a, b) : face < 4 ? Vec3f(a, side, b) : Vec3f(a, b, side);
        p.wi = Vec3f(0, 1, 0);
        p.power = Vec3f(1e-6f);
    }
    return out;
}

// The photons of each size, made once.
const std::vector<Photon>& photons_of(size_t n) {
    static std::vector<std::pair<size_t, std::vector<Photon>>> cache;
    for (auto& [m, v] : cache)
        if (m == n) return v;
    cache.emplace_back(n, box_photons(n));
    return cache.back().second;
}

std::vector<Vec3f> queries(const std::vector<Photon>& ps) {
    std::mt19937 rng(11);
    std::vector<Vec3f> q(kQueries);
    for (Vec3f& x : q) x = ps[rng() % ps.size()].p;
    return q;
}

// nanoflann over the photons, as photon_map.cpp used it.
struct Cloud {
    const Photon* photons;
    size_t count;
    size_t kdtree_get_point_count() const { return count; }
    float kdtree_get_pt(size_t i, size_t d) const { return photons[i].p[int(d)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};

// The k nearest within r_max: nanoflann's KNNResultSet with its initial worst distance r_max²
// (photon_map.cpp's search when it used nanoflann), kept sorted by insertion.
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

using Nanoflann = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>,
                                                      Cloud, 3, uint32_t>;

void build_nanoflann(benchmark::State& state) {
    const std::vector<Photon>& ps = photons_of(size_t(state.range(0)));
    const Cloud cloud{ps.data(), ps.size()};
    for (auto _ : state) {
        Nanoflann tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
        benchmark::DoNotOptimize(&tree);
    }
    report(state, double(ps.size()), 0, 0);
}

void build_candela(benchmark::State& state) {
    const std::vector<Photon>& ps = photons_of(size_t(state.range(0)));
    std::vector<Photon> copy;
    for (auto _ : state) {
        state.PauseTiming();
        copy = ps;
        state.ResumeTiming();
        photon::PhotonKdTree tree(&copy);
        benchmark::DoNotOptimize(&tree);
    }
    report(state, double(ps.size()), 0, 0);
}

void knn_nanoflann(benchmark::State& state) {
    const std::vector<Photon>& ps = photons_of(size_t(state.range(0)));
    const Cloud cloud{ps.data(), ps.size()};
    const Nanoflann tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    const std::vector<Vec3f> q = queries(ps);
    double done = 0;
    for (auto _ : state) {
        uint32_t idx[kK];
        float d2[kK];
        for (const Vec3f& x : q) {
            BoundedKnn found(idx, d2, kK, kRMax * kRMax);
            const float p[3] = {x.x, x.y, x.z};
            tree.findNeighbors(found, p, nanoflann::SearchParams());
            benchmark::DoNotOptimize(d2[0]);
        }
        done += double(q.size());
    }
    report(state, double(ps.size()), done, 0);
}

void knn_candela(benchmark::State& state) {
    std::vector<Photon> ps = photons_of(size_t(state.range(0)));
    const photon::PhotonKdTree tree(&ps);
    const std::vector<Vec3f> q = queries(photons_of(size_t(state.range(0))));
    double done = 0;
    for (auto _ : state) {
        uint32_t idx[kK];
        float d2[kK];
        for (const Vec3f& x : q) {
            tree.nearest(x, kK, kRMax * kRMax, idx, d2);
            benchmark::DoNotOptimize(d2[0]);
        }
        done += double(q.size());
    }
    report(state, double(ps.size()), done, 0);
}

// Photons emitted and traced through the Cornell box, stored at every diffuse hit (the global
// map's photons), in the photon methods' fixed ranges of 4096.
void trace_photons(benchmark::State& state) {
    static const scene::Scene scene = io::load_scene(CANDELA_SOURCE_DIR "/scenes/cornell-box.json");
    static const auto accel =
        accel::make_intersector(accel::Kind::kBvh, accel::build_geometry(scene));
    const photon::PhotonEmitters emitters(scene);
    const photon::PhotonTracer tracer(scene, *accel, 8);
    const int64_t n = state.range(0), per_range = 4096, ranges = (n + per_range - 1) / per_range;
    size_t stored = 0;
    for (auto _ : state) {
        auto out = std::vector<std::vector<Photon>>(size_t(ranges));
        parallel_for(ranges, [&](int64_t r) {
            for (int64_t i = r * per_range; i < std::min(n, (r + 1) * per_range); ++i) {
                const trace::PixelSampler rng(1, uint64_t(i), 0, scene::SamplerKind::kIndependent);
                const photon::EmittedPhoton ph = emitters.emit(1, uint64_t(i), uint64_t(n));
                if (ph.valid) tracer.trace(ph, rng, false, &out[size_t(r)]);
            }
        });
        stored = 0;
        for (const auto& v : out) stored += v.size();
    }
    report(state, double(n), 0, double(n) * double(state.iterations()), double(stored),
           double(sizeof(Photon) + 1));  // + the tree's axis byte
}

// The caustic map of the glass-sphere Cornell box (scenes/cornell-glass-sphere.json): N photons
// emitted from the lamp, those through the sphere stored where they first reach a diffuse surface,
// and the map's tree — Candela's "time to a caustic" of a given photon count, beside POV-Ray's
// photon pass (bench/photon_vs_povray.sh), which shoots photons at the sphere only.
void caustic_map(benchmark::State& state) {
    static const scene::Scene scene = [] {
        scene::Scene s = io::load_scene(CANDELA_SOURCE_DIR "/scenes/cornell-glass-sphere.json");
        s.settings.photon.photons = 0;
        return s;
    }();
    static const auto accel =
        accel::make_intersector(accel::Kind::kBvh, accel::build_geometry(scene));
    scene::RenderSettings settings = scene.settings;
    settings.photon.caustic_photons = int(state.range(0));
    size_t stored = 0;
    for (auto _ : state) {
        const photon::PhotonMaps maps = photon::build_photon_maps(scene, *accel, settings);
        stored = maps.caustic.size();
    }
    report(state, double(state.range(0)), 0, double(state.range(0)) * double(state.iterations()),
           double(stored), double(sizeof(Photon) + 1));
}

}  // namespace

BENCHMARK(build_nanoflann)->Arg(100000)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(build_candela)->Arg(100000)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(knn_nanoflann)->Arg(100000)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(knn_candela)->Arg(100000)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(trace_photons)->Arg(100000)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(caustic_map)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);

// One thread: on a shared machine CPU time per thread is the figure that other work disturbs
// least (Candela's tree builds its subtrees in parallel; nanoflann's build is serial).
int main(int argc, char** argv) {
    set_thread_count(1);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
