// candela::gl against Mesa (OSMesa): every case of cases.inc drawn by both from the same GL source,
// compared pixel by pixel. A pixel matches when each RGBA channel is within 2/255; each case needs
// ≥ 99.5 % matching pixels (silhouettes may differ by the rasterizers' tie rules). The error cases
// must give exactly Mesa's glGetError sequence.
//
// CANDELA_GL_DUMP=<dir> writes <dir>/<case>_{candela,mesa,diff}.ppm; the printed table lists, per
// case, the matching fraction and the largest channel difference. GALLIUM_DRIVER=softpipe runs the
// reference on softpipe instead of llvmpipe.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "gl/gl_cases.h"

namespace candela::gl_conformance {
namespace {

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr int kTolerance = 2;
constexpr double kMinMatching = 0.995;

void write_ppm(const std::string& path, const std::vector<uint8_t>& rgba, int w, int h) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return;
    std::fprintf(f, "P6\n%d %d\n255\n", w, h);
    for (int y = h - 1; y >= 0; --y)  // GL rows are bottom-up
        for (int x = 0; x < w; ++x) std::fwrite(&rgba[(size_t(y) * w + x) * 4], 1, 3, f);
    std::fclose(f);
}

class GLConformance : public ::testing::TestWithParam<int> {};

TEST_P(GLConformance, MatchesMesa) {
    const int i = GetParam();
    std::vector<uint8_t> mesa = render_mesa_case(i, kWidth, kHeight);
    std::vector<uint8_t> ours = render_candela_case(i, kWidth, kHeight);
    ASSERT_EQ(mesa.size(), ours.size());
    int matching = 0, max_diff = 0, first_bad = -1;
    std::vector<uint8_t> diff(mesa.size(), 255);
    for (size_t p = 0; p < mesa.size() / 4; ++p) {
        int d = 0;
        for (int k = 0; k < 4; ++k)
            d = std::max(d, std::abs(int(mesa[p * 4 + k]) - ours[p * 4 + k]));
        max_diff = std::max(max_diff, d);
        if (d <= kTolerance) {
            ++matching;
        } else if (first_bad < 0) {
            first_bad = int(p);
        }
        for (int k = 0; k < 3; ++k) diff[p * 4 + k] = uint8_t(std::min(255, d * 16));
    }
    const double fraction = double(matching) / double(kWidth * kHeight);
    std::printf("[ gl case ] %-28s %7.3f %% within %d/255, max diff %3d\n", case_name(i),
                100 * fraction, kTolerance, max_diff);
    if (const char* dir = std::getenv("CANDELA_GL_DUMP")) {
        std::string base = std::string(dir) + "/" + case_name(i);
        write_ppm(base + "_mesa.ppm", mesa, kWidth, kHeight);
        write_ppm(base + "_candela.ppm", ours, kWidth, kHeight);
        write_ppm(base + "_diff.ppm", diff, kWidth, kHeight);
    }
    std::string where;
    if (first_bad >= 0) {
        size_t p = size_t(first_bad);
        where = " first mismatch at (" + std::to_string(first_bad % kWidth) + ", " +
                std::to_string(first_bad / kWidth) + "): mesa " + std::to_string(mesa[p * 4]) +
                "," + std::to_string(mesa[p * 4 + 1]) + "," + std::to_string(mesa[p * 4 + 2]) +
                " candela " + std::to_string(ours[p * 4]) + "," + std::to_string(ours[p * 4 + 1]) +
                "," + std::to_string(ours[p * 4 + 2]);
    }
    EXPECT_GE(fraction, kMinMatching)
        << case_name(i) << where << " (CANDELA_GL_DUMP=<dir> writes the images)";
}

INSTANTIATE_TEST_SUITE_P(Cases, GLConformance, ::testing::Range(0, case_count()),
                         [](const ::testing::TestParamInfo<int>& info) {
                             return std::string(case_name(info.param));
                         });

class GLErrorConformance : public ::testing::TestWithParam<int> {};

TEST_P(GLErrorConformance, SameErrorsAsMesa) {
    const int i = GetParam();
    std::vector<long> mesa = run_mesa_error_case(i);
    std::vector<long> ours = run_candela_error_case(i);
    ASSERT_EQ(mesa.size(), ours.size());
    for (size_t k = 0; k < mesa.size(); ++k)
        EXPECT_EQ(ours[k], mesa[k]) << error_case_name(i) << " step " << k;
}

INSTANTIATE_TEST_SUITE_P(Cases, GLErrorConformance, ::testing::Range(0, error_case_count()),
                         [](const ::testing::TestParamInfo<int>& info) {
                             return std::string(error_case_name(info.param));
                         });

TEST(GLConformanceInfo, MesaRenderer) {
    std::string r = mesa_renderer();
    std::printf("[ gl case ] reference: %s\n", r.c_str());
    EXPECT_FALSE(r.empty());
}

}  // namespace
}  // namespace candela::gl_conformance
