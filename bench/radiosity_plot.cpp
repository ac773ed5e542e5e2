// radiosity_plot: the log-log plot of radiosity_bench's CSV (total wall time against elements,
// one line per solver, with O(n) and O(n²) guides through the first progressive point), drawn
// with nothing but Candela's own PNG writer and a 3×5 pixel font, so that the benchmark needs no
// plotting package.   radiosity_plot IN.csv OUT.png
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "candela/core/error.h"
#include "candela/io/image.h"

namespace {

constexpr int W = 800, H = 560, L = 96, R = 48, T = 24, B = 64, S = 2;  // S: font scale

struct Canvas {
    std::vector<uint8_t> rgb = std::vector<uint8_t>(size_t(W) * H * 3, 255);
    void dot(int x, int y, const uint8_t c[3]) {
        if (x < 0 || y < 0 || x >= W || y >= H) return;
        for (int k = 0; k < 3; ++k) rgb[(size_t(y) * W + x) * 3 + k] = c[k];
    }
    void line(float x0, float y0, float x1, float y1, const uint8_t c[3], int width = 2, int dash = 0) {
        int n = int(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0))) + 1;
        for (int i = 0; i <= n; ++i) {
            if (dash && (i / dash) % 2) continue;
            float t = float(i) / n;
            int x = int(std::lround(x0 + (x1 - x0) * t)), y = int(std::lround(y0 + (y1 - y0) * t));
            for (int dy = 0; dy < width; ++dy)
                for (int dx = 0; dx < width; ++dx) dot(x + dx - width / 2, y + dy - width / 2, c);
        }
    }
    void box(int x, int y, int r, const uint8_t c[3]) {
        for (int dy = -r; dy <= r; ++dy)
            for (int dx = -r; dx <= r; ++dx) dot(x + dx, y + dy, c);
    }
    // 3×5 glyphs; unknown characters are blank.
    void text(int x, int y, const std::string& s, const uint8_t c[3]) {
        static const std::map<char, const char*> font = {
            {'0', "####.##.##.####"}, {'1', ".#.##..#..#.###"}, {'2', "###..#####..###"},
            {'3', "###..####..####"}, {'4', "#.##.####..#..#"}, {'5', "####..###..####"},
            {'6', "####..####.####"}, {'7', "###..#..#..#..#"}, {'8', "####.#####.####"},
            {'9', "####.####..####"}, {'.', ".............#."}, {'-', "......###......"},
            {'a', "....###.##.#.##"}, {'c', "....###..#...##"}, {'d', "..#.###.##.#.##"},
            {'e', ".#.#.#####...##"}, {'g', ".###.#.##..###."}, {'h', "#..#..##.#.##.#"},
            {'i', ".#.....#..#..#."}, {'l', "#..#..#..#...#."}, {'m', "...##.####.##.#"},
            {'n', "...##.#.##.##.#"}, {'o', "....#.#.##.#.#."}, {'p', "...##.#.###.#.."},
            {'r', "...#.###.#..#.."}, {'s', ".###...#...###."}, {'t', ".#.###.#..#..#."},
            {'v', "...#.##.##.#.#."}, {'w', "...#.##.#####.#"}, {'u', "...#.##.##.####"},
            {'k', "#..#.###.##.#.#"}, {'f', ".###..##.#..#.."}, {'x', "...#.#.#..#.#.#"},
            {'(', "..#.#..#..#...#"}, {')', "#...#..#..#.#.."}, {'^', ".#.#.#........."},
            {'O', "####.##.##.####"}, {'/', "..#..#.#..#.#.."}, {',', "...........#.#."},
        };
        for (size_t i = 0; i < s.size(); ++i) {
            auto it = font.find(s[i]);
            if (it == font.end()) continue;
            const char* g = it->second;
            for (int r = 0; r < 5; ++r)
                for (int q = 0; q < 3; ++q)
                    if (g[r * 3 + q] == '#')
                        for (int dy = 0; dy < S; ++dy)
                            for (int dx = 0; dx < S; ++dx)
                                dot(x + int(i) * 4 * S + q * S + dx, y + r * S + dy, c);
        }
    }
};

std::string number(double v) {
    char b[32];
    std::snprintf(b, sizeof b, v >= 1 ? "%.0f" : "%g", v);
    return b;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: radiosity_plot IN.csv OUT.png\n");
        return 2;
    }
    std::ifstream in(argv[1]);
    if (!in) {
        std::fprintf(stderr, "radiosity_plot: cannot read %s\n", argv[1]);
        return 2;
    }
    std::map<std::string, std::vector<std::pair<double, double>>> series;  // solver → (n, s)
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
        if (f.size() < 10) continue;
        series[f[0]].push_back({std::stod(f[2]), std::stod(f[8])});
    }
    double xmin = 1e30, xmax = 0, ymin = 1e30, ymax = 0;
    for (auto& [name, pts] : series) {
        std::sort(pts.begin(), pts.end());
        for (auto [n, s] : pts) {
            xmin = std::min(xmin, n), xmax = std::max(xmax, n);
            ymin = std::min(ymin, s), ymax = std::max(ymax, s);
        }
    }
    if (series.empty() || !(xmax > 0) || !(ymax > 0)) {
        std::fprintf(stderr, "radiosity_plot: no data in %s\n", argv[1]);
        return 2;
    }
    const double lx0 = std::floor(std::log10(xmin)), lx1 = std::ceil(std::log10(xmax));
    const double ly0 = std::floor(std::log10(std::max(ymin, 1e-3))), ly1 = std::ceil(std::log10(ymax));
    auto px = [&](double n) { return L + (std::log10(n) - lx0) / std::max(lx1 - lx0, 1.0) * (W - L - R); };
    auto py = [&](double s) {
        return H - B - (std::log10(std::max(s, 1e-3)) - ly0) / std::max(ly1 - ly0, 1.0) * (H - T - B);
    };
    Canvas c;
    const uint8_t black[3] = {0, 0, 0}, grey[3] = {200, 200, 200}, guide[3] = {120, 120, 120};
    const uint8_t colour[2][3] = {{200, 40, 40}, {40, 80, 200}};
    for (double d = lx0; d <= lx1; ++d) {
        c.line(px(std::pow(10, d)), T, px(std::pow(10, d)), H - B, grey, 1);
        const std::string label = number(std::pow(10, d));
        c.text(int(px(std::pow(10, d))) - int(label.size()) * 2 * S, H - B + 10, label, black);
    }
    for (double d = ly0; d <= ly1; ++d) {
        c.line(L, py(std::pow(10, d)), W - R, py(std::pow(10, d)), grey, 1);
        c.text(L - 10 - int(number(std::pow(10, d)).size()) * 4 * S, int(py(std::pow(10, d))) - 5,
               number(std::pow(10, d)), black);
    }
    c.line(L, T, L, H - B, black, 2);
    c.line(L, H - B, W - R, H - B, black, 2);
    c.text((W - L) / 2 + L - 40, H - 28, "elements", black);
    c.text(4, (T + H - B) / 2 + 14, "seconds", black);
    // Guides through the first progressive point: O(n) and O(n^2).
    if (series.count("progressive")) {
        auto [n0, s0] = series["progressive"].front();
        for (int k = 1; k <= 2; ++k) {
            // To the right edge or the top, whichever comes first.
            double n1 = std::min(std::pow(10, lx1), n0 * std::pow(std::pow(10, ly1) / s0, 1.0 / k));
            double s1 = s0 * std::pow(n1 / n0, k);
            c.line(px(n0), py(s0), px(n1), py(s1), guide, 1, 6);
            c.text(int(px(n1)) - 56, int(py(s1)) + 8, k == 1 ? "O(n)" : "O(n^2)", guide);
        }
    }
    int legend = 0;
    for (auto& [name, pts] : series) {
        const uint8_t* col = colour[name == "hierarchical" ? 1 : 0];
        for (size_t i = 0; i + 1 < pts.size(); ++i)
            c.line(px(pts[i].first), py(pts[i].second), px(pts[i + 1].first), py(pts[i + 1].second), col, 3);
        for (auto [n, s] : pts) c.box(int(px(n)), int(py(s)), 4, col);
        c.box(L + 24, T + 16 + legend * 20, 4, col);
        c.text(L + 36, T + 11 + legend * 20, name, col);
        ++legend;
    }
    try {
        candela::io::write_png(argv[2], W, H, c.rgb);
    } catch (const candela::Error& e) {
        std::fprintf(stderr, "radiosity_plot: %s\n", e.what());
        return 2;
    }
    return 0;
}
