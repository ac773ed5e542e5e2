// exr_compare: the statistics bench/cycles_vs_candela.sh needs from linear EXR images.
//
//   exr_compare A.exr [B.exr [BRIGHT]]
//
// Prints the mean of R, G, B of A ("mean R G B"), and with B (same size) the per-channel relative
// mean difference (A − B)/B and the RMSE of A against B over all pixels and channels; with BRIGHT,
// also "reldiff_off R G B": the relative mean difference over the pixels that neither image shows
// brighter than BRIGHT in any channel, nor any of their 8 neighbours — i.e. without the light
// itself and its outline, whose few pixels would otherwise dominate the mean. Reads the
// R, G, B channels of any EXR (OpenEXR's RGBA interface), so Candela's and Blender's files alike.
#include <ImfRgbaFile.h>
#include <ImfArray.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <exception>
#include <vector>

namespace {

struct Image {
    int width = 0, height = 0;
    std::vector<double> rgb;  // 3 per pixel, top row first
};

Image read(const char* path) {
    Imf::RgbaInputFile file(path);
    const Imath::Box2i dw = file.dataWindow();
    Image im;
    im.width = dw.max.x - dw.min.x + 1;
    im.height = dw.max.y - dw.min.y + 1;
    Imf::Array2D<Imf::Rgba> px(im.height, im.width);
    file.setFrameBuffer(&px[0][0] - dw.min.x - dw.min.y * im.width, 1, size_t(im.width));
    file.readPixels(dw.min.y, dw.max.y);
    im.rgb.reserve(size_t(im.width) * im.height * 3);
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            im.rgb.push_back(px[y][x].r);
            im.rgb.push_back(px[y][x].g);
            im.rgb.push_back(px[y][x].b);
        }
    return im;
}

void means(const Image& im, double m[3]) {
    m[0] = m[1] = m[2] = 0;
    for (size_t i = 0; i < im.rgb.size(); ++i) m[i % 3] += im.rgb[i];
    const double n = double(im.rgb.size() / 3);
    for (int c = 0; c < 3; ++c) m[c] /= n > 0 ? n : 1;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argc > 4) {
        std::fprintf(stderr, "usage: exr_compare A.exr [B.exr [BRIGHT]]\n");
        return 2;
    }
    try {
        const Image a = read(argv[1]);
        double ma[3];
        means(a, ma);
        std::printf("mean %.6f %.6f %.6f\n", ma[0], ma[1], ma[2]);
        if (argc >= 3) {
            const Image b = read(argv[2]);
            if (a.width != b.width || a.height != b.height) {
                std::fprintf(stderr, "exr_compare: %s is %dx%d, %s is %dx%d\n", argv[1], a.width,
                             a.height, argv[2], b.width, b.height);
                return 2;
            }
            double mb[3];
            means(b, mb);
            std::printf("reldiff %.5f %.5f %.5f\n", (ma[0] - mb[0]) / mb[0],
                        (ma[1] - mb[1]) / mb[1], (ma[2] - mb[2]) / mb[2]);
            double se = 0;
            for (size_t i = 0; i < a.rgb.size(); ++i) {
                const double d = a.rgb[i] - b.rgb[i];
                se += d * d;
            }
            std::printf("rmse %.6f\n", std::sqrt(se / double(a.rgb.size())));
            if (argc == 4) {
                const double bright = std::atof(argv[3]);
                auto lit = [&](int x, int y) {
                    if (x < 0 || y < 0 || x >= a.width || y >= a.height) return false;
                    const size_t i = (size_t(y) * a.width + x) * 3;
                    for (int c = 0; c < 3; ++c)
                        if (a.rgb[i + c] > bright || b.rgb[i + c] > bright) return true;
                    return false;
                };
                double sa[3] = {0, 0, 0}, sb[3] = {0, 0, 0};
                for (int y = 0; y < a.height; ++y)
                    for (int x = 0; x < a.width; ++x) {
                        bool near = false;
                        for (int dy = -1; dy <= 1; ++dy)
                            for (int dx = -1; dx <= 1; ++dx) near = near || lit(x + dx, y + dy);
                        if (near) continue;
                        const size_t i = (size_t(y) * a.width + x) * 3;
                        for (int c = 0; c < 3; ++c) {
                            sa[c] += a.rgb[i + c];
                            sb[c] += b.rgb[i + c];
                        }
                    }
                std::printf("reldiff_off %.5f %.5f %.5f\n", (sa[0] - sb[0]) / sb[0],
                            (sa[1] - sb[1]) / sb[1], (sa[2] - sb[2]) / sb[2]);
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "exr_compare: %s\n", e.what());
        return 2;
    }
    return 0;
}
