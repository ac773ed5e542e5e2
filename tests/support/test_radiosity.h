// Radiosity fixtures that several radiosity/ tests build the same way: a quad patch polygon and
// the bake options of the Cornell-box tests.
#pragma once

#include "candela/radiosity/mesh.h"
#include "candela/radiosity/radiosity_renderer.h"

namespace candela::testing {

// The quad a, b, c, d (counter-clockwise about its normal).
inline radiosity::Polygon quad(Vec3f a, Vec3f b, Vec3f c, Vec3f d) {
    radiosity::Polygon p;
    p.p[0] = a, p.p[1] = b, p.p[2] = c, p.p[3] = d;
    p.n = 4;
    return p;
}

// The bake of scenes/cornell-box.json the radiosity and light-map tests share: patches 0.5,
// elements 0.25, 64² hemicubes, solved to a residual of 1 %.
inline radiosity::BakeOptions cornell_bake_options() {
    radiosity::BakeOptions bo;
    bo.mesh.patch_size = 0.5f;
    bo.mesh.element_size = 0.25f;
    bo.solve.form_factors.hemicube_resolution = 64;
    bo.solve.threshold = 0.01f;
    return bo;
}

}  // namespace candela::testing
