// Test geometry that several accel/ tests add to their scenes the same way.
#pragma once

#include "candela/accel/geometry.h"

namespace candela::testing {

// A concave pentagon in the plane z = 0.1 (a notch at (−0.5, 0.7)), as shape `shape`: the
// polygon inside–outside test's hard case, in the scenes the structures are checked on.
inline void append_concave_pentagon(accel::Geometry& g, int shape) {
    accel::append_polygon(g,
                          {{-0.8f, 0.6f, 0.1f},
                           {-0.2f, 0.6f, 0.1f},
                           {-0.5f, 0.7f, 0.1f},
                           {-0.2f, 0.9f, 0.1f},
                           {-0.8f, 0.9f, 0.1f}},
                          shape);
}

}  // namespace candela::testing
