// Elements inside solids are isolated (buried.h): the floor under a box resting on it, and only
// that, gets reflectance 0 in patches of its own; the patches that held them become one patch per
// element.
#include "candela/radiosity/buried.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "candela/scene/scene.h"

namespace candela::radiosity {
namespace {

// A 2 × 2 floor (y = 0, facing up) under a box of side 0.5 centred at (0.25, ·, 0.25) — `open`:
// without its bottom face, as McGuire's boxes are.
scene::Scene floor_and_box(bool open) {
    scene::Scene s;
    scene::Material m;
    m.kd = Vec3f(0.5f);
    s.materials.push_back(m);
    scene::Shape floor;
    floor.type = scene::ShapeType::kQuad;
    floor.center = {0, 0, 0};
    floor.u = {0, 0, 2};
    floor.v = {2, 0, 0};  // u × v = +y
    s.shapes.push_back(floor);
    scene::Mesh box;
    const float lo = 0, hi = 0.5f;
    box.positions = {{lo, 0, lo}, {hi, 0, lo}, {hi, 0, hi}, {lo, 0, hi},
                     {lo, hi, lo}, {hi, hi, lo}, {hi, hi, hi}, {lo, hi, hi}};
    const std::vector<uint32_t> faces = {4, 7, 6, 4, 6, 5,   // top
                                         0, 1, 5, 0, 5, 4,   // z = lo
                                         2, 3, 7, 2, 7, 6,   // z = hi
                                         3, 0, 4, 3, 4, 7,   // x = lo
                                         1, 2, 6, 1, 6, 5,   // x = hi
                                         0, 2, 1, 0, 3, 2};  // bottom
    // Each triangle wound counter-clockwise seen from outside (its normal away from the centre).
    const Vec3f centre{0.25f, 0.25f, 0.25f};
    for (size_t t = 0; t + 3 <= faces.size() - (open ? 6 : 0); t += 3) {
        uint32_t a = faces[t], b = faces[t + 1], c = faces[t + 2];
        const Vec3f n = cross(box.positions[b] - box.positions[a], box.positions[c] - box.positions[a]);
        if (dot(n, box.positions[a] - centre) < 0) std::swap(b, c);
        box.indices.insert(box.indices.end(), {a, b, c});
    }
    s.meshes.push_back(box);
    scene::Shape b;
    b.type = scene::ShapeType::kMesh;
    b.mesh = 0;
    s.shapes.push_back(b);
    return s;
}

TEST(Buried, TheFloorUnderABoxAndNothingElse) {
    for (const bool open : {true, false}) {
        SCOPED_TRACE(open ? "open box" : "closed box");
        const scene::Scene s = floor_and_box(open);
        MeshOptions o;
        o.patch_size = 0.5f;
        o.element_size = 0.125f;
        const Mesh m = build_mesh(s, o);
        double floor_area = 0, live_floor = 0, box_area = 0;
        for (const Patch& p : m.patches) {
            double a = 0;
            bool under = false;
            for (int k = 0; k < p.element_count; ++k) {
                const Element& e = m.elements[size_t(p.first_element + k)];
                EXPECT_EQ(e.patch, int(&p - m.patches.data()));
                a += e.area;
                under = under || (p.shape == 0 && e.centroid.x > 0 && e.centroid.x < 0.5f &&
                                  e.centroid.z > 0 && e.centroid.z < 0.5f);
            }
            EXPECT_NEAR(a, p.area, 1e-5);  // a patch's area is its elements'
            if (under) {  // a buried element: alone in its patch, inert
                EXPECT_EQ(p.element_count, 1);
                EXPECT_EQ(p.reflectance, Vec3f(0));
            } else if (p.shape == 0) {
                EXPECT_EQ(p.reflectance, Vec3f(0.5f));
                live_floor += a;
            }
            (p.shape == 0 ? floor_area : box_area) += a;
        }
        EXPECT_NEAR(floor_area, 4, 1e-4);               // the whole floor is still meshed
        EXPECT_NEAR(live_floor, 4 - 0.25, 1e-4);        // less the footprint's 4 × 4 elements
        // The box stays whole: its five sides, and the bottom of the closed box, which faces
        // down through the floor it lies on and sees nothing (not the inside of a solid).
        EXPECT_NEAR(box_area, (open ? 5 : 6) * 0.25, 1e-4);
    }
}

}  // namespace
}  // namespace candela::radiosity
