// load_bench: how fast meshes load, per format, beside tinyobjloader's own parse of the same OBJ.
// Generates a flat grid of N triangles (positions only) into a folder (default /tmp) as OBJ,
// binary little-endian PLY and a pbrt-v4 `trianglemesh`, then times, for each size:
//   tinyobjloader   tinyobj::ObjReader::ParseFromFile alone (triangulate on, as Candela calls it)
//   candela obj     io::read_obj: Candela's validation scan + tinyobjloader + de-indexing + repair
//   candela ply     io::read_ply
//   candela pbrt    io::load_pbrt (tokenizer, parameter lists, mesh baked into the world)
// Each is the median of --reps runs of a warm (page-cached) file; MB/s is the file's size over
// that time, Mtri/s the triangles over it. The files are removed at the end unless --keep.
//   load_bench [--dir D] [--reps R] [--keep] [--only obj|ply|pbrt|tinyobj] [N ...]
//   (default N: 1000000 10000000; --only times one loader and writes only its file)
#include <tiny_obj_loader.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/obj.h"
#include "candela/io/pbrt.h"
#include "candela/io/ply.h"

namespace {

namespace fs = std::filesystem;
using namespace candela;

// A k × k grid of quads, two triangles each, on z = 0 (k chosen so that 2k² ≥ n, then cut to n).
struct Grid {
    std::vector<float> p;       // xyz
    std::vector<uint32_t> idx;  // 3 per triangle
};

Grid make_grid(size_t n) {
    size_t k = 1;
    while (2 * k * k < n) ++k;
    Grid g;
    g.p.reserve((k + 1) * (k + 1) * 3);
    for (size_t j = 0; j <= k; ++j)
        for (size_t i = 0; i <= k; ++i) {
            g.p.push_back(float(i) / float(k));
            g.p.push_back(float(j) / float(k));
            g.p.push_back(0.001f * float((i * 7 + j * 13) % 17));  // not all equal
        }
    g.idx.reserve(n * 3);
    for (size_t j = 0; j < k && g.idx.size() < 3 * n; ++j)
        for (size_t i = 0; i < k && g.idx.size() < 3 * n; ++i) {
            const uint32_t a = uint32_t(j * (k + 1) + i), b = a + 1, c = a + uint32_t(k + 1),
                           d = c + 1;
            for (uint32_t v : {a, b, d}) g.idx.push_back(v);
            if (g.idx.size() < 3 * n)
                for (uint32_t v : {a, d, c}) g.idx.push_back(v);
        }
    return g;
}

void write_obj(const std::string& path, const Grid& g) {
    FILE* f = std::fopen(path.c_str(), "wb");
    for (size_t i = 0; i < g.p.size(); i += 3)
        std::fprintf(f, "v %.6g %.6g %.6g\n", g.p[i], g.p[i + 1], g.p[i + 2]);
    for (size_t t = 0; t < g.idx.size(); t += 3)
        std::fprintf(f, "f %u %u %u\n", g.idx[t] + 1, g.idx[t + 1] + 1, g.idx[t + 2] + 1);
    std::fclose(f);
}

void write_ply(const std::string& path, const Grid& g) {
    FILE* f = std::fopen(path.c_str(), "wb");
    std::fprintf(f,
                 "ply\nformat binary_little_endian 1.0\nelement vertex %zu\nproperty float x\n"
                 "property float y\nproperty float z\nelement face %zu\n"
                 "property list uchar int vertex_indices\nend_header\n",
                 g.p.size() / 3, g.idx.size() / 3);
    std::fwrite(g.p.data(), sizeof(float), g.p.size(), f);  // little-endian host
    for (size_t t = 0; t < g.idx.size(); t += 3) {
        const unsigned char three = 3;
        std::fwrite(&three, 1, 1, f);
        std::fwrite(&g.idx[t], sizeof(uint32_t), 3, f);
    }
    std::fclose(f);
}

void write_pbrt(const std::string& path, const Grid& g) {
    FILE* f = std::fopen(path.c_str(), "wb");
    std::fprintf(f, "LookAt 0.5 0.5 2  0.5 0.5 0  0 1 0\nCamera \"perspective\"\nWorldBegin\n"
                    "Shape \"trianglemesh\"\n  \"point3 P\" [\n");
    for (size_t i = 0; i < g.p.size(); i += 3)
        std::fprintf(f, "    %.6g %.6g %.6g\n", g.p[i], g.p[i + 1], g.p[i + 2]);
    std::fprintf(f, "  ]\n  \"integer indices\" [\n");
    for (size_t t = 0; t < g.idx.size(); t += 3)
        std::fprintf(f, "    %u %u %u\n", g.idx[t], g.idx[t + 1], g.idx[t + 2]);
    std::fprintf(f, "  ]\n");
    std::fclose(f);
}

double median_seconds(int reps, const std::function<size_t()>& load, size_t* triangles) {
    std::vector<double> t;
    for (int r = 0; r < reps; ++r) {
        const auto a = std::chrono::steady_clock::now();
        *triangles = load();
        const auto b = std::chrono::steady_clock::now();
        t.push_back(std::chrono::duration<double>(b - a).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    std::string dir = "/tmp";
    int reps = 3;
    bool keep = false;
    std::string only;
    std::vector<size_t> sizes;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--dir" && i + 1 < argc) {
            dir = argv[++i];
        } else if (a == "--reps" && i + 1 < argc) {
            reps = std::max(1, std::atoi(argv[++i]));
        } else if (a == "--only" && i + 1 < argc) {
            only = argv[++i];
        } else if (a == "--keep") {
            keep = true;
        } else if (!a.empty() && a[0] != '-') {
            sizes.push_back(size_t(std::stod(a)));
        } else {
            std::fprintf(stderr, "usage: load_bench [--dir D] [--reps R] [--keep] [--only L] [N ...]\n");
            return 2;
        }
    }
    if (sizes.empty()) sizes = {1000000, 10000000};
    set_warning_sink([](const std::string&) {});  // repair notes are not timed output
    std::printf("%-12s %-15s %9s %9s %9s %9s\n", "triangles", "loader", "MB", "s", "MB/s",
                "Mtri/s");
    for (size_t n : sizes) {
        const std::string base = dir + "/candela_load_bench_" + std::to_string(n);
        const Grid g = make_grid(n);
        const bool obj = only.empty() || only == "obj" || only == "tinyobj";
        if (obj) write_obj(base + ".obj", g);
        if (only.empty() || only == "ply") write_ply(base + ".ply", g);
        if (only.empty() || only == "pbrt") write_pbrt(base + ".pbrt", g);
        struct Case {
            const char* key;
            const char* name;
            std::string file;
            std::function<size_t()> load;
        };
        const Case cases[] = {
            {"tinyobj", "tinyobjloader", base + ".obj",
             [&] {
                 tinyobj::ObjReaderConfig c;
                 c.triangulate = true;
                 c.vertex_color = false;
                 tinyobj::ObjReader r;
                 if (!r.ParseFromFile(base + ".obj", c)) throw Error(r.Error());
                 size_t t = 0;
                 for (const auto& s : r.GetShapes()) t += s.mesh.num_face_vertices.size();
                 return t;
             }},
            {"obj", "candela obj", base + ".obj",
             [&] {
                 const io::ObjModel m = io::read_obj(base + ".obj");
                 size_t t = 0;
                 for (const auto& mesh : m.meshes) t += mesh.triangle_count();
                 return t;
             }},
            {"ply", "candela ply", base + ".ply",
             [&] { return io::read_ply(base + ".ply").triangle_count(); }},
            {"pbrt", "candela pbrt", base + ".pbrt",
             [&] {
                 const scene::Scene s = io::load_pbrt(base + ".pbrt");
                 size_t t = 0;
                 for (const auto& mesh : s.meshes) t += mesh.triangle_count();
                 return t;
             }},
        };
        for (const Case& c : cases) {
            if (!only.empty() && only != c.key) continue;
            const double mb = double(fs::file_size(c.file)) / 1e6;
            size_t tris = 0;
            const double s = median_seconds(reps, c.load, &tris);
            if (tris != n) {
                std::fprintf(stderr, "%s: read %zu triangles, wrote %zu\n", c.name, tris, n);
                return 1;
            }
            std::printf("%-12zu %-15s %9.1f %9.3f %9.1f %9.2f\n", n, c.name, mb, s, mb / s,
                        double(n) / s / 1e6);
            std::fflush(stdout);
        }
        if (!keep)
            for (const char* ext : {".obj", ".ply", ".pbrt"}) fs::remove(base + ext);  // if there
    }
    return 0;
}
