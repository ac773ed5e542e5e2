// The film accumulator: what a render session (render/session.h) writes a frame into, pass by
// pass. A progressive method (the path tracer) keeps filtered sums Σ f·L and weights Σ f per
// pixel, so that a frame can take more samples later (passes of samples [a, b) of every pixel,
// film/splat.h); a one-pass method writes its finished colours into film.rgb and keeps no sums.
// Either way `samples` counts the samples per pixel of the passes finished: a pass that is
// cancelled leaves the frame as it was.
#pragma once

#include <vector>

#include "candela/film/film.h"

namespace candela::film {

struct Frame {
    // Empties the frame for a width × height image (the storage is kept for reuse).
    void reset(int width, int height);
    // reset, then a one-pass image started: rgb filled with `background`, depth +inf, normal 0.
    Film& start_image(int width, int height, Vec3f background);

    int width = 0, height = 0;
    int samples = 0;            // samples per pixel of every finished pass
    Film film;                  // AOVs; rgb: the colour of one-pass methods
    std::vector<Vec3f> sum;     // progressive methods: Σ f·L per pixel (empty otherwise)
    std::vector<float> weight;  // and Σ f

    // The image: film with rgb = sum / weight where sums are kept (the weighted average, pbrt-v4
    // §5.4.2; a pixel whose weights cancel is black) and spp = samples where they are.
    Film image() const;
    // The same, moved out of the frame (which is left empty): no copy of a large film.
    Film take_image();

private:
    // out (the film or a copy of it) made the image: size, rgb, spp.
    void resolve_into(Film& out) const;
};

}  // namespace candela::film
