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

void Frame::resolve_into(Film& out) const {
    const size_t n = size_t(width) * size_t(height);
    out.width = width;
    out.height = height;
    if (sum.size() != n) {  // a one-pass method's colours, or black where none were written
        if (out.rgb.size() != n) out.rgb.assign(n, Vec3f{});
        return;
    }
    out.rgb.resize(n);
    out.spp.assign(n, float(samples));
    for (size_t i = 0; i < n; ++i) out.rgb[i] = weight[i] != 0 ? sum[i] / weight[i] : Vec3f{};
}

Film Frame::image() const {
    Film out = film;
    resolve_into(out);
    return out;
}

Film Frame::take_image() {
    resolve_into(film);
    Film out = std::move(film);
    reset(width, height);
    return out;
}

}  // namespace candela::film
