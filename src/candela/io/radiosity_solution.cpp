#include "candela/io/radiosity_solution.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "candela/core/error.h"

namespace candela::radiosity {

namespace {

constexpr const char* kMagic = "candela-radiosity";
constexpr size_t kMaxCount = size_t(1) << 28;
// A count is what the file claims; the arrays grow as its lines are read, so that a short file
// claiming 2^28 triangles is an error at its end instead of a 3 GB allocation
// (fuzz_radiosity_solution).
constexpr size_t kReserveAtMost = size_t(1) << 16;

class Reader {
public:
    Reader(const std::string& path) : path_(path), in_(path) {
        if (!in_) throw Error(path + ": cannot open the radiosity solution");
    }
    // The next non-comment, non-empty line as a stream; false at end of file.
    bool next(std::istringstream* s) {
        std::string line;
        while (std::getline(in_, line)) {
            ++line_;
            size_t b = line.find_first_not_of(" \t\r");
            if (b == std::string::npos || line[b] == '#') continue;
            s->clear();
            s->str(line);
            return true;
        }
        return false;
    }
    [[noreturn]] void fail(const std::string& msg) const { throw Error(path_, line_, 0, msg); }
    std::istringstream& require(std::istringstream* s, const char* what) {
        if (!next(s)) fail(std::string("unexpected end of file, expected ") + what);
        return *s;
    }
    size_t count(const char* keyword) {
        std::istringstream s;
        std::string k;
        size_t n = 0;
        require(&s, keyword) >> k >> n;
        if (!s || k != keyword || n > kMaxCount)
            fail(std::string("expected \"") + keyword + " <count>\"");
        return n;
    }

private:
    std::string path_;
    std::ifstream in_;
    int line_ = 0;
};

}  // namespace

void write_solution(const std::string& path, const SolutionFile& sol) {
    FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw Error(path + ": cannot write the radiosity solution");
    std::fprintf(f, "%s 1\n", kMagic);
    for (const std::string& line : sol.info) std::fprintf(f, "info %s\n", line.c_str());
    const DisplayMesh& d = sol.display;
    std::fprintf(f, "vertices %zu\n", d.positions.size());
    for (size_t i = 0; i < d.positions.size(); ++i) {
        Vec3f p = d.positions[i], r = i < d.radiance.size() ? d.radiance[i] : Vec3f{};
        std::fprintf(f, "%.9g %.9g %.9g %.7g %.7g %.7g\n", p.x, p.y, p.z, r.x, r.y, r.z);
    }
    std::fprintf(f, "triangles %zu\n", d.indices.size() / 3);
    for (size_t t = 0; t + 2 < d.indices.size(); t += 3)
        std::fprintf(f, "%u %u %u\n", d.indices[t], d.indices[t + 1], d.indices[t + 2]);
    std::fprintf(f, "elements %zu\n", sol.elements.size());
    for (size_t e = 0; e < sol.elements.size(); ++e) {
        const Polygon& poly = sol.elements[e].poly;
        std::fprintf(f, "%d", poly.n);
        for (int k = 0; k < poly.n; ++k)
            std::fprintf(f, " %.9g %.9g %.9g", poly.p[k].x, poly.p[k].y, poly.p[k].z);
        Vec3f r = e < sol.element_radiance.size() ? sol.element_radiance[e] : Vec3f{};
        std::fprintf(f, " %.7g %.7g %.7g\n", r.x, r.y, r.z);
    }
    bool ok = std::ferror(f) == 0;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw Error(path + ": error while writing the radiosity solution");
}

SolutionFile read_solution(const std::string& path) {
    Reader in(path);
    SolutionFile sol;
    std::istringstream s;
    std::string word;
    int version = 0;
    in.require(&s, kMagic) >> word >> version;
    if (word != kMagic) in.fail(std::string("not a radiosity solution (expected \"") + kMagic + " 1\")");
    if (version != 1) in.fail("unsupported radiosity solution version " + std::to_string(version));
    // info lines, then vertices.
    size_t nv = 0;
    for (;;) {
        in.require(&s, "vertices") >> word;
        if (word == "info") {
            std::string rest;
            std::getline(s, rest);
            sol.info.push_back(rest.empty() ? rest : rest.substr(1));
            continue;
        }
        if (word != "vertices" || !(s >> nv) || nv > kMaxCount) in.fail("expected \"vertices <count>\"");
        break;
    }
    DisplayMesh& d = sol.display;
    d.positions.reserve(std::min(nv, kReserveAtMost));
    d.radiance.reserve(std::min(nv, kReserveAtMost));
    for (size_t i = 0; i < nv; ++i) {
        Vec3f& p = d.positions.emplace_back();
        Vec3f& r = d.radiance.emplace_back();
        in.require(&s, "a vertex line") >> p.x >> p.y >> p.z >> r.x >> r.y >> r.z;
        if (!s) in.fail("expected \"x y z r g b\"");
    }
    size_t nt = in.count("triangles");
    d.indices.reserve(std::min(nt, kReserveAtMost) * 3);
    for (size_t t = 0; t < nt; ++t) {
        uint32_t id[3] = {};
        in.require(&s, "a triangle line") >> id[0] >> id[1] >> id[2];
        if (!s) in.fail("expected \"i j k\"");
        if (id[0] >= nv || id[1] >= nv || id[2] >= nv)
            in.fail("vertex index out of range (there are " + std::to_string(nv) + " vertices)");
        d.indices.insert(d.indices.end(), id, id + 3);
    }
    size_t ne = in.count("elements");
    sol.elements.reserve(std::min(ne, kReserveAtMost));
    sol.element_radiance.reserve(std::min(ne, kReserveAtMost));
    for (size_t e = 0; e < ne; ++e) {
        Element& el = sol.elements.emplace_back();
        sol.element_radiance.emplace_back();
        in.require(&s, "an element line") >> el.poly.n;
        if (!s || (el.poly.n != 3 && el.poly.n != 4)) in.fail("an element has 3 or 4 corners");
        for (int k = 0; k < el.poly.n; ++k) s >> el.poly.p[k].x >> el.poly.p[k].y >> el.poly.p[k].z;
        Vec3f& r = sol.element_radiance[e];
        s >> r.x >> r.y >> r.z;
        if (!s) in.fail("expected \"n x0 y0 z0 ... r g b\"");
        el.normal = normal(el.poly);
        el.centroid = centroid(el.poly);
        el.area = area(el.poly);
    }
    return sol;
}

}  // namespace candela::radiosity
