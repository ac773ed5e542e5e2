#include "candela/render/settings.h"

#include <algorithm>

namespace candela::render {

scene::RenderSettings resolve(const scene::Scene& scene, const Settings& s) {
    scene::RenderSettings r = scene.settings;
    if (s.width > 0) r.width = s.width;
    if (s.height > 0) r.height = s.height;
    if (s.spp > 0) r.spp = s.spp;
    if (s.seed) r.seed = *s.seed;
    if (s.sampler) r.path.sampler = *s.sampler;
    if (s.time_limit_s) r.path.time_limit_s = *s.time_limit_s;
    if (s.photons) r.photon.photons = r.sppm.photons = std::max(1, *s.photons);
    r.width = std::max(r.width, 1);
    r.height = std::max(r.height, 1);
    r.spp = std::max(r.spp, 1);
    return r;
}

}  // namespace candela::render
