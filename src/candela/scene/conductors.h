// Named conductors for the scene format's "conductor" key: the complex index of refraction η + i·k
// at the Rec.709 primaries, from the measured spectral data pbrt-v4 and Mitsuba ship (Palik,
// "Handbook of Optical Constants of Solids", 1985), reduced to RGB as Mitsuba 0.6's
// ComplexIorData does. Plain data: the scene loader (io/) and the BSDFs (trace/bsdf/) read it.
#pragma once

#include <string_view>

#include "candela/core/math.h"

namespace candela::scene {

struct ConductorPreset {
    std::string_view name;
    Vec3f eta, k;
};

inline const ConductorPreset* conductor_preset(std::string_view name) {
    static const ConductorPreset kPresets[] = {
        {"gold", {0.143119f, 0.374957f, 1.44248f}, {3.98316f, 2.38572f, 1.60322f}},
        {"copper", {0.200438f, 0.924033f, 1.10221f}, {3.91295f, 2.45285f, 2.14219f}},
        {"silver", {0.155265f, 0.116723f, 0.138342f}, {4.82835f, 3.12225f, 2.14696f}},
        {"aluminium", {1.65746f, 0.880369f, 0.521229f}, {9.22387f, 6.26952f, 4.837f}},
    };
    for (const ConductorPreset& p : kPresets)
        if (p.name == name) return &p;
    if (name == "aluminum") return &kPresets[3];
    return nullptr;
}

}  // namespace candela::scene
