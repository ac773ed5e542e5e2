// Candela's acceleration structures against Embree 3 (when installed): the same meshes, the same
// rays, one run. Cases: primary camera rays at 1024², incoherent rays (origins on the bounding
// sphere towards random points inside), shadow rays (from the primary hits to a point light), at
// 1 and 2 threads; build times; memory per triangle. Prints Mrays/s (median of --repeat runs),
// the ratio to Embree, and a hit checksum (hit count, mean t) that shows both found the same hits.
//
//   accel_bench [--bunny PATH] [--big-side N] [--repeat N] [--structures bvh,grid,octree]
//               [--primary-side N] [--incoherent N] [--min-rays N] [--threads 1,2]
//               [--json FILE] [--cases primary,incoherent,shadow] [--meshes bunny,procedural]
//               [--no-embree] [--full-record]
//
// Timing: the repeats are interleaved — each repeat times Embree and every structure once,
// Embree first in even repeats and last in odd ones — so that the machine's drift over a case's
// seconds falls on both sides alike; and a timed run traces a case's rays as many times over as
// make about --min-rays rays (default 2²⁰: the bunny's 208 703 shadow rays five times), so that
// thread start-up does not weigh on the short cases.
//
// --cases, --meshes and --no-embree restrict a run to what is being profiled; --cases build
// (no ray case) only builds.
//
// The Candela rows also give the mean traversal cost per ray (inner nodes visited, primitives
// tested: the --aov cost counters), measured in an untimed pass.
//
// What each side computes per ray, printed with the results: Embree rtcIntersect1 (t, u, v,
// primID, geomID, the unnormalised Ng) and rtcOccluded1; the BVH PrimitiveQuery::intersect
// (bvh_query.h: the same fields — t, barycentrics, primitive, mesh, unnormalised geometric
// normal — and its cost counters) and Intersector::occluded. --full-record times the BVH through
// Intersector::intersect instead, which completes the whole hit record (position, unit normals,
// uv, ∂p/∂u, ∂p/∂v: more work than Embree's). The grid and octree always go through intersect.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "candela/accel/bvh_query.h"
#include "candela/accel/intersector.h"

#ifdef CANDELA_BENCH_EMBREE
#include <embree3/rtcore.h>
#endif

using namespace candela;
using namespace candela::accel;

namespace {

struct Options {
    std::string bunny = CANDELA_SOURCE_DIR "/assets/stanford-bunny/stanford-bunny.obj";
    int big_side = 710;  // 2·710² ≈ 1.0M triangles
    int repeat = 3;
    std::vector<std::string> structures = {"bvh", "grid", "octree"};
    std::string json;
    int primary_side = 1024;
    int incoherent = 1 << 19;
    size_t min_rays = 1 << 20;  // traced per timed run: a case's rays as many times over
    std::vector<int> threads = {1, 2};
    std::vector<std::string> cases = {"primary", "incoherent", "shadow"};
    std::vector<std::string> meshes = {"bunny", "procedural"};
    bool peer = true;  // --no-embree: Candela only (for profiling)
    bool full_record = false;  // --full-record: the BVH through Intersector::intersect
};

bool contains(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
}

std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> out;
    size_t p = 0;
    while (p <= s.size()) {
        size_t q = s.find(',', p);
        if (q == std::string::npos) q = s.size();
        if (q > p) out.push_back(s.substr(p, q - p));
        p = q + 1;
    }
    return out;
}

TriangleMesh load_obj(const std::string& path) {
    tinyobj::ObjReader reader;
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    TriangleMesh m;
    if (!reader.ParseFromFile(path, cfg)) {
        std::fprintf(stderr, "accel_bench: cannot read %s: %s\n", path.c_str(), reader.Error().c_str());
        return m;
    }
    const auto& v = reader.GetAttrib().vertices;
    for (size_t i = 0; i + 2 < v.size(); i += 3) m.positions.push_back({v[i], v[i + 1], v[i + 2]});
    for (const auto& s : reader.GetShapes())
        for (const auto& idx : s.mesh.indices) m.indices.push_back(uint32_t(idx.vertex_index));
    return m;
}

// A rippled, folded height field: 2·n² triangles with varied sizes and orientations.
TriangleMesh procedural_mesh(int n) {
    TriangleMesh m;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            float x = float(i) / n * 2 - 1, z = float(j) / n * 2 - 1;
            float y = 0.15f * std::sin(9 * x) * std::cos(7 * z) + 0.05f * std::sin(40 * x * z) +
                      0.3f * std::exp(-8 * (x * x + z * z));
            m.positions.push_back({x, y, z});
        }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            uint32_t a = i * (n + 1) + j, b = a + 1, c = a + n + 2, d = a + n + 1;
            m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
        }
    return m;
}

struct Case {
    std::string name;
    std::vector<Ray> rays;
    bool shadow = false;
    std::vector<float> t_max;  // shadow rays
};

std::vector<Ray> primary_rays(const Bounds3f& b, int side) {
    Vec3f c = b.center();
    float r = 0.5f * length(b.diagonal());
    Vec3f eye = c + normalize(Vec3f{0.3f, 0.4f, 1}) * (r * 2.5f);
    Vec3f fwd = normalize(c - eye), right = normalize(cross(fwd, {0, 1, 0})), up = cross(right, fwd);
    float half = std::tan(radians(25));
    std::vector<Ray> rays;
    rays.reserve(size_t(side) * side);
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            float u = (2 * (x + 0.5f) / side - 1) * half, v = (1 - 2 * (y + 0.5f) / side) * half;
            rays.push_back(Ray(eye, fwd + right * u + up * v));
        }
    return rays;
}

std::vector<Ray> incoherent_rays(const Bounds3f& b, int count) {
    std::mt19937 rng(42);
    std::normal_distribution<float> n;
    std::uniform_real_distribution<float> u(0, 1);
    Vec3f c = b.center();
    float r = 0.5f * length(b.diagonal());
    std::vector<Ray> rays;
    rays.reserve(count);
    for (int i = 0; i < count; ++i) {
        Vec3f s = normalize(Vec3f{n(rng), n(rng), n(rng)});
        Vec3f o = c + s * r;
        Vec3f t = b.lo + Vec3f{u(rng), u(rng), u(rng)} * b.diagonal();
        rays.push_back(Ray(o, t - o));
    }
    return rays;
}

double cpu_now() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Result {
    double seconds = 0;
    double cpu_seconds = 0;  // CPU time of the whole process over the run (all threads)
    uint64_t hits = 0;
    double sum_t = 0;
};

// One timed run: every ray traced `passes` times over (seconds per pass reported), so that a
// run is long enough for the threads' start and the clock's resolution not to matter.
template <typename Trace>
Result run(const std::vector<Ray>& rays, int threads, int passes, Trace trace) {
    tbb::task_arena arena(threads);
    const size_t n = rays.size();
    std::vector<uint8_t> hit(n);
    std::vector<float> ts(n);
    const double cpu_start = cpu_now();
    auto start = std::chrono::steady_clock::now();
    arena.execute([&] {
        for (int pass = 0; pass < passes; ++pass)
            tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024),
                              [&](const tbb::blocked_range<size_t>& r) {
                                  for (size_t i = r.begin(); i != r.end(); ++i) {
                                      float t;
                                      hit[i] = trace(i, &t);
                                      ts[i] = hit[i] ? t : 0;
                                  }
                              });
    });
    Result res;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                  passes;
    res.cpu_seconds = (cpu_now() - cpu_start) / passes;
    for (size_t i = 0; i < n; ++i)
        if (hit[i]) {
            ++res.hits;
            res.sum_t += ts[i];
        }
    return res;
}

// Medians of wall and of CPU time, each over the runs.
Result median(std::vector<Result> rs) {
    std::vector<double> cpu;
    for (const Result& r : rs) cpu.push_back(r.cpu_seconds);
    std::sort(rs.begin(), rs.end(), [](const Result& a, const Result& b) { return a.seconds < b.seconds; });
    std::sort(cpu.begin(), cpu.end());
    Result m = rs[rs.size() / 2];
    m.cpu_seconds = cpu[cpu.size() / 2];
    return m;
}

struct Record {
    std::string mesh, structure, case_name;
    int threads;
    size_t rays;
    double mrays, build_ms, mean_t, ratio;
    uint64_t hits;
    double bytes_per_tri;
    double nodes_per_ray, prims_per_ray;  // Candela only (intersect's cost counters)
    double cpu_mrays, cpu_ratio;          // per CPU second of the process (all its threads)
    const char* query = "";               // what was timed (see the header comment)
};

#ifdef CANDELA_BENCH_EMBREE
struct EmbreeScene {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    double build_ms = 0;
    explicit EmbreeScene(const TriangleMesh& m) {
        device = rtcNewDevice(nullptr);
        auto start = std::chrono::steady_clock::now();
        scene = rtcNewScene(device);
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                              RTC_FORMAT_FLOAT3, 12, m.positions.size()));
        std::memcpy(v, m.positions.data(), m.positions.size() * 12);
        auto* ix = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0,
                                                                  RTC_FORMAT_UINT3, 12, m.triangle_count()));
        std::memcpy(ix, m.indices.data(), m.indices.size() * 4);
        rtcCommitGeometry(g);
        rtcAttachGeometry(scene, g);
        rtcReleaseGeometry(g);
        rtcCommitScene(scene);
        build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    ~EmbreeScene() {
        rtcReleaseScene(scene);
        rtcReleaseDevice(device);
    }
};
#endif

void bench_mesh(const std::string& name, TriangleMesh mesh, const Options& opt,
                std::vector<Record>* records) {
    mesh.shape = 0;
    Geometry g;
    g.meshes.push_back(mesh);
    const Bounds3f b = g.bounds();
    std::printf("\n%s: %zu triangles\n", name.c_str(), mesh.triangle_count());

    struct Built {
        std::string name;
        std::unique_ptr<Intersector> s;
        std::vector<double> build_ms;      // per entry of opt.threads
        std::vector<double> build_cpu_ms;  // CPU time of make_intersector (with its geometry copy)
    };
    std::vector<Built> built;
    for (const std::string& s : opt.structures) {
        Built bt{s, nullptr, {}, {}};
        for (int threads : opt.threads) {
            tbb::task_arena arena(threads);
            std::vector<double> ms, cpu;
            for (int r = 0; r < opt.repeat; ++r) {
                bt.s.reset();
                const double c0 = cpu_now();
                arena.execute([&] { bt.s = make_intersector(parse_kind(s), g); });
                cpu.push_back(1e3 * (cpu_now() - c0));
                ms.push_back(bt.s->stats().build_ms);
            }
            std::sort(cpu.begin(), cpu.end());
            bt.build_cpu_ms.push_back(cpu[cpu.size() / 2]);
            std::sort(ms.begin(), ms.end());
            bt.build_ms.push_back(ms[ms.size() / 2]);
        }
        built.push_back(std::move(bt));
    }

    std::string threads_label;
    for (int t : opt.threads) threads_label += (threads_label.empty() ? "" : "/") + std::to_string(t);

    // Only the rays of the cases asked for (the shadow rays start at the primary hits), so that
    // a build-only run (--cases build) traces nothing.
    std::vector<Case> cases(3);
    cases[0].name = "primary";
    if (contains(opt.cases, "primary") || contains(opt.cases, "shadow"))
        cases[0].rays = primary_rays(b, opt.primary_side);
    cases[1].name = "incoherent";
    if (contains(opt.cases, "incoherent")) cases[1].rays = incoherent_rays(b, opt.incoherent);
    cases[2].name = "shadow";
    cases[2].shadow = true;
    if (contains(opt.cases, "shadow")) {
        // From the primary hits (found by brute-force-checked BVH) towards a light above.
        auto bvh = make_intersector(Kind::kBvh, g);
        Vec3f light = b.center() + Vec3f{0.3f, 1.5f, 0.2f} * length(b.diagonal());
        for (const Ray& r : cases[0].rays) {
            Hit h;
            if (!bvh->intersect(r, &h)) continue;
            Ray s = spawn_ray_to(h.p, h.ng, light);
            cases[2].rays.push_back(s);
            cases[2].t_max.push_back(s.t_max);
        }
    }

#ifdef CANDELA_BENCH_EMBREE
    std::unique_ptr<EmbreeScene> es;
    std::vector<double> embree_build, embree_build_cpu;
    if (opt.peer) es = std::make_unique<EmbreeScene>(mesh);
    for (int threads : opt.threads) {
        if (!opt.peer) break;
        tbb::task_arena arena(threads);
        std::vector<double> ms, cpu;
        for (int r = 0; r < opt.repeat; ++r)
            arena.execute([&] {
                const double c0 = cpu_now();
                EmbreeScene tmp(mesh);
                cpu.push_back(1e3 * (cpu_now() - c0));
                ms.push_back(tmp.build_ms);
            });
        std::sort(ms.begin(), ms.end());
        std::sort(cpu.begin(), cpu.end());
        embree_build.push_back(ms[ms.size() / 2]);
        embree_build_cpu.push_back(cpu[cpu.size() / 2]);
    }
    if (opt.peer) {
        std::printf("  build ms at %s threads: %-6s", threads_label.c_str(), "embree");
        for (double ms : embree_build) std::printf(" %8.1f", ms);
        std::printf("   cpu ms");
        for (double ms : embree_build_cpu) std::printf(" %8.1f", ms);
        std::printf("\n");
    }
#endif
    for (const Built& bt : built) {
        std::printf("  build ms at %s threads: %-6s", threads_label.c_str(), bt.name.c_str());
        for (double ms : bt.build_ms) std::printf(" %8.1f", ms);
        std::printf("   cpu ms");
        for (double ms : bt.build_cpu_ms) std::printf(" %8.1f", ms);
        std::printf("   %.1f bytes/triangle\n",
                    double(bt.s->stats().memory_bytes) / double(mesh.triangle_count()));
    }

    std::printf("  %-10s %-7s %3s %9s %10s %8s %10s %8s %10s %10s %7s %7s\n", "case", "struct",
                "thr", "rays", "Mrays/s", "vs embree", "cpu Mr/s", "vs embree", "hits", "mean t",
                "nodes", "prims");
    for (const Case& c : cases) {
        if (!contains(opt.cases, c.name)) continue;
        for (size_t ti = 0; ti < opt.threads.size(); ++ti) {
            const int threads = opt.threads[ti];
            double embree_mrays = 0, embree_cpu = 0;
            // Each side's trace of ray i: Embree's, and each Candela structure's.
#ifdef CANDELA_BENCH_EMBREE
            const auto embree_trace = [&](size_t i, float* t) {
                const Ray& ray = c.rays[i];
                RTCIntersectContext ctx;
                rtcInitIntersectContext(&ctx);
                if (c.shadow) {
                    RTCRay er{ray.o.x, ray.o.y, ray.o.z, ray.t_min, ray.d.x, ray.d.y, ray.d.z,
                              0, c.t_max[i], 0xFFFFFFFFu, 0, 0};
                    rtcOccluded1(es->scene, &ctx, &er);
                    *t = 1;
                    return er.tfar == -INFINITY;
                }
                RTCRayHit rh;
                rh.ray = {ray.o.x, ray.o.y, ray.o.z, ray.t_min, ray.d.x, ray.d.y, ray.d.z,
                          0, ray.t_max, 0xFFFFFFFFu, 0, 0};
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(es->scene, &ctx, &rh);
                *t = rh.ray.tfar;
                return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
            };
#endif
            // The BVH's nearest hits through PrimitiveQuery (what rtcIntersect1 reports) unless
            // --full-record; other structures through intersect.
            const auto light_query = [&](const PrimitiveQuery& q) {
                return q.valid() && !opt.full_record;
            };
            const auto structure_trace = [&](const Intersector& s, const PrimitiveQuery& query) {
                const bool light = light_query(query);
                return [&c, &s, &query, light](size_t i, float* t) {
                    if (c.shadow) {
                        *t = 1;
                        return s.occluded(c.rays[i], c.t_max[i]);
                    }
                    if (light) {
                        PrimitiveHit h;
                        bool ok = query.intersect(c.rays[i], &h);
                        *t = h.t;
                        return ok;
                    }
                    Hit h;
                    bool ok = s.intersect(c.rays[i], &h);
                    *t = h.t;
                    return ok;
                };
            };
            std::vector<PrimitiveQuery> queries;
            for (const Built& bt : built) queries.emplace_back(*bt.s);
            // The repeats interleaved: each runs every side once, Embree first in even repeats
            // and last in odd ones, so that a drift of the machine's speed over the seconds of
            // a case (this machine is shared) falls on both sides alike rather than on whichever
            // went second.
            std::vector<Result> embree_runs;
            std::vector<std::vector<Result>> runs(built.size());
            const size_t n = std::max<size_t>(1, c.rays.size());  // (an empty case: one pass)
            const int passes = int(std::max<size_t>(1, (opt.min_rays + n / 2) / n));
            const auto peer = [&] {
#ifdef CANDELA_BENCH_EMBREE
                if (opt.peer) embree_runs.push_back(run(c.rays, threads, passes, embree_trace));
#endif
            };
            for (int rep = 0; rep < opt.repeat; ++rep) {
                if (rep % 2 == 0) peer();
                for (size_t b = 0; b < built.size(); ++b)
                    runs[b].push_back(
                        run(c.rays, threads, passes, structure_trace(*built[b].s, queries[b])));
                if (rep % 2 == 1) peer();
            }
#ifdef CANDELA_BENCH_EMBREE
            if (opt.peer) {
                const Result r = median(embree_runs);
                embree_mrays = double(c.rays.size()) / r.seconds * 1e-6;
                embree_cpu = double(c.rays.size()) / r.cpu_seconds * 1e-6;
                double mean_t = r.hits ? r.sum_t / double(r.hits) : 0;
                std::printf("  %-10s %-7s %3d %9zu %10.2f %8s %10.2f %8s %10llu %10.5f\n",
                            c.name.c_str(), "embree", threads, c.rays.size(), embree_mrays, "1.00",
                            embree_cpu, "1.00", (unsigned long long)r.hits, mean_t);
                records->push_back({name, "embree", c.name, threads, c.rays.size(), embree_mrays,
                                    embree_build[ti], mean_t, 1.0, r.hits, 0, 0, 0, embree_cpu,
                                    1.0, c.shadow ? "rtcOccluded1" : "rtcIntersect1"});
            }
#endif
            for (size_t b = 0; b < built.size(); ++b) {
                const Built& bt = built[b];
                const Intersector& s = *bt.s;
                const bool light = light_query(queries[b]);
                const Result r = median(runs[b]);
                double mrays = double(c.rays.size()) / r.seconds * 1e-6;
                double ratio = embree_mrays > 0 ? mrays / embree_mrays : 0;
                double cpu = double(c.rays.size()) / r.cpu_seconds * 1e-6;
                double cpu_ratio = embree_cpu > 0 ? cpu / embree_cpu : 0;
                double mean_t = r.hits ? r.sum_t / double(r.hits) : 0;
                char ratio_s[16];
                std::snprintf(ratio_s, sizeof ratio_s, embree_mrays > 0 ? "%.2f" : "-", ratio);
                char cpu_ratio_s[16];
                std::snprintf(cpu_ratio_s, sizeof cpu_ratio_s, embree_cpu > 0 ? "%.2f" : "-",
                              cpu_ratio);
                // The traversal cost per ray (what --aov cost shows), untimed: intersect() only,
                // since occluded() does not report it.
                double nodes = 0, prims = 0;
                for (const Ray& ray : c.rays) {
                    Hit h;
                    s.intersect(ray, &h);
                    nodes += h.nodes_visited;
                    prims += h.prims_tested;
                }
                nodes /= double(c.rays.size());
                prims /= double(c.rays.size());
                std::printf("  %-10s %-7s %3d %9zu %10.2f %8s %10.2f %8s %10llu %10.5f %7.1f %7.1f\n",
                            c.name.c_str(), bt.name.c_str(), threads, c.rays.size(), mrays, ratio_s,
                            cpu, cpu_ratio_s, (unsigned long long)r.hits, mean_t, nodes, prims);
                records->push_back({name, bt.name, c.name, threads, c.rays.size(), mrays,
                                    bt.build_ms[ti], mean_t, ratio, r.hits,
                                    double(s.stats().memory_bytes) / double(mesh.triangle_count()),
                                    nodes, prims, cpu, cpu_ratio,
                                    c.shadow ? "occluded"
                                    : light  ? "PrimitiveQuery::intersect"
                                             : "intersect"});
            }
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    Options opt;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "accel_bench: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--bunny") opt.bunny = next();
        else if (a == "--big-side") opt.big_side = std::stoi(next());
        else if (a == "--repeat") opt.repeat = std::max(1, std::stoi(next()));
        else if (a == "--json") opt.json = next();
        else if (a == "--primary-side") opt.primary_side = std::stoi(next());
        else if (a == "--incoherent") opt.incoherent = std::stoi(next());
        else if (a == "--min-rays") opt.min_rays = std::stoul(next());
        else if (a == "--threads") {
            opt.threads.clear();
            for (const std::string& t : split_list(next())) opt.threads.push_back(std::max(1, std::stoi(t)));
            if (opt.threads.empty()) opt.threads = {1};
        }
        else if (a == "--structures") opt.structures = split_list(next());
        else if (a == "--cases") opt.cases = split_list(next());
        else if (a == "--meshes") opt.meshes = split_list(next());
        else if (a == "--no-embree") opt.peer = false;
        else if (a == "--full-record") opt.full_record = true;
        else {
            std::fprintf(stderr,
                         "usage: accel_bench [--bunny PATH] [--big-side N] [--repeat N] "
                         "[--structures bvh,grid,octree] [--primary-side N] [--incoherent N] "
                         "[--min-rays N] [--threads 1,2] [--json FILE] "
                         "[--cases primary,incoherent,shadow] "
                         "[--meshes bunny,procedural] [--no-embree] [--full-record]\n");
            return 2;
        }
    }
    std::printf("accel_bench: nearest hits: %s; shadow rays: %s\n",
                opt.full_record
                    ? "every structure through Intersector::intersect (the full hit record)"
                    : "bvh through PrimitiveQuery::intersect (t, u, v, primitive, mesh, "
                      "unnormalised Ng: what rtcIntersect1 returns), grid and octree through "
                      "Intersector::intersect (the full hit record)",
                "Intersector::occluded against rtcOccluded1");
#ifdef CANDELA_BENCH_EMBREE
    std::printf("accel_bench: Embree 3 peer enabled\n");
#else
    std::printf("accel_bench: built without Embree (run bench/setup-peers.sh and reconfigure)\n");
#endif
    std::vector<Record> records;
    TriangleMesh bunny = load_obj(opt.bunny);
    if (bunny.triangle_count() > 0 && contains(opt.meshes, "bunny"))
        bench_mesh("bunny", bunny, opt, &records);
    if (opt.big_side > 0 && contains(opt.meshes, "procedural"))
        bench_mesh("procedural", procedural_mesh(opt.big_side), opt, &records);
    if (!opt.json.empty()) {
        std::ofstream f(opt.json);
        f << "[\n";
        for (size_t i = 0; i < records.size(); ++i) {
            const Record& r = records[i];
            char buf[768];
            std::snprintf(buf, sizeof buf,
                          "  {\"mesh\": \"%s\", \"structure\": \"%s\", \"case\": \"%s\", "
                          "\"threads\": %d, \"rays\": %zu, \"mrays_per_s\": %.4f, "
                          "\"ratio_to_embree\": %.4f, \"build_ms\": %.3f, \"hits\": %llu, "
                          "\"mean_t\": %.6f, \"bytes_per_triangle\": %.2f, "
                          "\"nodes_per_ray\": %.2f, \"prims_per_ray\": %.2f, "
                          "\"cpu_mrays_per_s\": %.4f, \"cpu_ratio_to_embree\": %.4f, "
                          "\"query\": \"%s\"}%s\n",
                          r.mesh.c_str(), r.structure.c_str(), r.case_name.c_str(), r.threads,
                          r.rays, r.mrays, r.ratio, r.build_ms, (unsigned long long)r.hits,
                          r.mean_t, r.bytes_per_tri, r.nodes_per_ray, r.prims_per_ray,
                          r.cpu_mrays, r.cpu_ratio, r.query, i + 1 < records.size() ? "," : "");
            f << buf;
        }
        f << "]\n";
    }
    return 0;
}
