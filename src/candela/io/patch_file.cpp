// Newell patch files: the text is split into numbers (each with its line, for messages), then
// read as counts, indices and vertices, and the indices are resolved to control points.

#include "candela/io/patch_file.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "candela/core/error.h"

namespace candela::io {

namespace {

struct Token {
    double v;
    int line;
};

// Every number in the file, in order; anything else is an error.
std::vector<Token> read_numbers(const std::string& full) {
    std::ifstream in(full, std::ios::binary);
    if (!in) throw Error(full, 0, 0, "cannot open patch file");
    std::vector<Token> tok;
    std::string line;
    for (int ln = 1; std::getline(in, line); ++ln) {
        for (char& c : line)
            if (c == ',') c = ' ';
        std::istringstream ls(line);
        std::string w;
        while (ls >> w) {
            char* end = nullptr;
            double d = std::strtod(w.c_str(), &end);
            if (end == w.c_str() || *end != 0 || !std::isfinite(d))
                throw Error(full, ln, 0, "expected a number, got \"" + w + "\"");
            tok.push_back({d, ln});
        }
    }
    return tok;
}

}  // namespace

std::vector<Vec3f> read_newell_patches(const std::string& full) {
    const std::vector<Token> tok = read_numbers(full);
    size_t i = 0;
    auto next = [&](const char* what) -> const Token& {
        if (i >= tok.size())
            throw Error(full, tok.empty() ? 0 : tok.back().line, 0,
                        std::string("unexpected end of file, expected ") + what);
        return tok[i++];
    };
    auto count = [&](const char* what, double hi) {
        const Token& t = next(what);
        if (t.v != std::floor(t.v) || t.v < 1 || t.v > hi)
            throw Error(full, t.line, 0, std::string(what) + " must be an integer in [1, " +
                                             std::to_string(int64_t(hi)) + "]");
        return int64_t(t.v);
    };
    const int64_t np = count("a patch count", 1e6);
    std::vector<std::pair<int64_t, int>> idx;
    for (int64_t k = 0; k < np * 16; ++k) {
        const Token& t = next("a control-point index");
        if (t.v != std::floor(t.v) || t.v < 1)
            throw Error(full, t.line, 0, "control-point indices must be integers >= 1");
        idx.emplace_back(int64_t(t.v), t.line);
    }
    const int64_t nv = count("a vertex count", 1e7);
    std::vector<Vec3f> verts;
    for (int64_t k = 0; k < nv; ++k) {
        Vec3f p;
        for (int c = 0; c < 3; ++c) p[c] = float(next("a vertex coordinate").v);
        verts.push_back(p);
    }
    std::vector<Vec3f> points;
    for (auto [k, ln] : idx) {
        if (k > nv)
            throw Error(full, ln, 0, "control-point index " + std::to_string(k) +
                                         " is out of range (" + std::to_string(nv) +
                                         " vertices)");
        points.push_back(verts[size_t(k - 1)]);
    }
    return points;
}

}  // namespace candela::io
