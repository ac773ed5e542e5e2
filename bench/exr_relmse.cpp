// exr_relmse: the relative MSE of linear EXR images against a reference (film::rel_mse, the
// metric of `candela compare`: mean over pixels and channels of (x − r)²/(r² + 0.01)), over the
// whole image and over a rectangle of pixels, for bench/sppm_vs_path.sh.
//
//   exr_relmse REF.exr X0 Y0 X1 Y1 IMAGE.exr [IMAGE.exr ...]
//
// The rectangle is [X0, X1) × [Y0, Y1), row 0 at the top. One line per image:
// "IMAGE relmse_image R relmse_region R mean_region G spp S" (G: the region's mean green, to see
// the bias; S: the mean of the file's spp channel, samples or passes per pixel, 0 without one).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "candela/film/film.h"
#include "candela/film/metrics.h"
#include "candela/io/image.h"

using namespace candela;

namespace {

// The film, and the mean of its "spp" channel (samples or passes per pixel; 0 without one).
film::Film read(const std::string& path, double* spp) {
    int w = 0, h = 0;
    auto ch = io::read_exr_channels(path, &w, &h);
    film::Film f(w, h);
    for (size_t i = 0; i < size_t(w) * h; ++i) f.rgb[i] = Vec3f(ch["R"][i], ch["G"][i], ch["B"][i]);
    *spp = 0;
    if (ch.count("spp"))
        for (float s : ch["spp"]) *spp += double(s) / (double(w) * h);
    return f;
}

film::Film crop(const film::Film& f, int x0, int y0, int x1, int y1) {
    film::Film c(x1 - x0, y1 - y0);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            c.rgb[size_t(y - y0) * c.width + (x - x0)] = f.rgb[size_t(y) * f.width + x];
    return c;
}

double mean_g(const film::Film& f) {
    double s = 0;
    for (const Vec3f& c : f.rgb) s += c.y;
    return s / double(f.rgb.size());
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 7) {
        std::fprintf(stderr, "usage: exr_relmse REF.exr X0 Y0 X1 Y1 IMAGE.exr [IMAGE.exr ...]\n");
        return 2;
    }
    try {
        double spp = 0;
        const film::Film ref = read(argv[1], &spp);
        const int x0 = std::atoi(argv[2]), y0 = std::atoi(argv[3]), x1 = std::atoi(argv[4]),
                  y1 = std::atoi(argv[5]);
        if (!(0 <= x0 && x0 < x1 && x1 <= ref.width && 0 <= y0 && y0 < y1 && y1 <= ref.height)) {
            std::fprintf(stderr, "exr_relmse: the rectangle lies outside the %dx%d reference\n",
                         ref.width, ref.height);
            return 2;
        }
        const film::Film ref_region = crop(ref, x0, y0, x1, y1);
        std::printf("%s mean_region %.5f spp %.0f\n", argv[1], mean_g(ref_region), spp);
        for (int i = 6; i < argc; ++i) {
            const film::Film im = read(argv[i], &spp);
            if (im.width != ref.width || im.height != ref.height) {
                std::fprintf(stderr, "exr_relmse: %s is not the reference's size\n", argv[i]);
                return 2;
            }
            const film::Film region = crop(im, x0, y0, x1, y1);
            std::printf("%s relmse_image %.5g relmse_region %.5g mean_region %.5f spp %.0f\n",
                        argv[i], film::rel_mse(im, ref), film::rel_mse(region, ref_region),
                        mean_g(region), spp);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "exr_relmse: %s\n", e.what());
        return 1;
    }
    return 0;
}
