#include "candela/film/frame.h"

#include <cmath>

namespace candela::film {

void Frame::reset(int w, int h) {
    width = w;
    height = h;
    samples = 0;
    film.width = w;
    film.height = h;
    film.rgb.clear();
    film.depth.clear();
    film.normal.clear();
    film.albedo.clear();
    film.spp.clear();
    sum.clear();
    weight.clear();
}

Film& Frame::start_image(int w, int h, Vec3f background) {
    reset(w, h);
    const size_t n = size_t(w) * size_t(h);
    film.rgb.assign(n, background);
    film.depth.assign(n, INFINITY);
    film.normal.assign(n, Vec3f{});
    return film;
}

Film Frame::image() const {
    Film out = film;
    const size_t n = size_t(width) * size_t(height);
    out.width = width;
    out.height = height;
    if (sum.size() != n) {  // a one-pass method's colours, or black where none were written
        if (out.rgb.size() != n) out.rgb.assign(n, Vec3f{});
        return out;
    }
    out.rgb.resize(n);
    out.spp.assign(n, float(samples));
    for (size_t i = 0; i < n; ++i) out.rgb[i] = weight[i] != 0 ? sum[i] / weight[i] : Vec3f{};
    return out;
}

Film Frame::take_image() {
    const size_t n = size_t(width) * size_t(height);
    film.width = width;
    film.height = height;
    if (sum.size() == n) {
        film.rgb.resize(n);
        film.spp.assign(n, float(samples));
        for (size_t i = 0; i < n; ++i)
            film.rgb[i] = weight[i] != 0 ? sum[i] / weight[i] : Vec3f{};
    } else if (film.rgb.size() != n) {
        film.rgb.assign(n, Vec3f{});
    }
    Film out = std::move(film);
    reset(width, height);
    return out;
}

}  // namespace candela::film
