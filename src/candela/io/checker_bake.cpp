// Checker baking: each texel takes scene::checker_color at its centre.

#include "candela/io/checker_bake.h"

#include <algorithm>
#include <cmath>

namespace candela::io {

scene::Texture bake_checker(const scene::Checker& c) {
    scene::Texture t;
    t.path = "<checker>";
    t.width = std::clamp(int(std::ceil(c.scale.x * 16)), 16, 4096);
    t.height = std::clamp(int(std::ceil(c.scale.y * 16)), 16, 4096);
    t.rgba.resize(size_t(t.width) * t.height * 4);
    for (int y = 0; y < t.height; ++y) {
        for (int x = 0; x < t.width; ++x) {
            // Row 0 is the top of the image: v = 1 there.
            Vec2f uv{(float(x) + 0.5f) / float(t.width), 1 - (float(y) + 0.5f) / float(t.height)};
            Vec3f col = scene::checker_color(c, uv);
            float* px = &t.rgba[(size_t(y) * t.width + x) * 4];
            px[0] = col.x;
            px[1] = col.y;
            px[2] = col.z;
            px[3] = 1;
        }
    }
    return t;
}

}  // namespace candela::io
