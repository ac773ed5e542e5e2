// Scenes that several tests build the same way: the furnace (the inside of the unit box, one
// emitting diffuse material) and the diffuse Cornell box with its one area light. Defined here
// once so that the tests comparing methods on them (tests/methods_agree_test.cpp, the radiosity
// and path-traced light-map tests) solve exactly the same problem.
#pragma once

#include <cmath>
#include <vector>

#include "candela/io/load.h"
#include "candela/scene/scene.h"

namespace candela::testing {

// The inside of the unit box as six inward-facing quads of one material: albedo rho, emission e.
// Every point's radiance is e / (1 − rho).
inline scene::Scene furnace_scene(float rho, float e) {
    scene::Scene s;
    scene::Material m;
    m.kd = Vec3f(rho);
    m.ke = Vec3f(e);
    s.materials.push_back(m);
    const Vec3f n[6] = {{0, 1, 0}, {0, -1, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}};
    for (Vec3f in : n) {
        scene::Shape q;
        q.type = scene::ShapeType::kQuad;
        q.center = Vec3f(0.5f) - in * 0.5f;
        q.u = std::fabs(in.x) > 0.5f ? Vec3f(0, 1, 0) : Vec3f(1, 0, 0);
        q.v = cross(in, q.u);  // u × v = in: the front faces the inside
        s.shapes.push_back(q);
    }
    return s;
}

// scenes/cornell-box.json with one emitter, the scene's area light (front face down, as
// radiosity's patches and every method's emitters: DESIGN.md "Emitters"). McGuire's OBJ brings
// its own emissive quad 1 mm above that light, facing down onto the light's black back: switched
// off here, in every method alike (only paths through the 1 mm gap could carry its light, a
// firefly source that would make the path tracer slow to converge, not a difference between the
// methods). The path tracer's depth is set to path_depth.
inline scene::Scene cornell_box_one_emitter(int path_depth) {
    scene::Scene s = io::load_scene(CANDELA_SOURCE_DIR "/scenes/cornell-box.json");
    s.settings.path.max_depth = path_depth;
    std::vector<bool> light_material(s.materials.size(), false);
    for (const scene::Light& l : s.lights)
        if (l.shape >= 0) light_material[size_t(s.shapes[size_t(l.shape)].material)] = true;
    for (size_t i = 0; i < s.materials.size(); ++i)
        if (!light_material[i]) s.materials[i].ke = Vec3f(0);
    return s;
}

}  // namespace candela::testing
