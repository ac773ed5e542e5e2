// Random rays that several accel/ tests check their structures with.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "candela/accel/geometry.h"
#include "candela/accel/ray.h"
#include "support/test_random.h"

namespace candela::testing {

// Random rays of several families through the geometry's first mesh: through random points of the
// bounds from outside and inside, at vertices, along edges, axis-parallel (zero direction
// components), and short ones.
inline std::vector<accel::Ray> random_rays(const accel::Geometry& g, uint32_t seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    Bounds3f b = g.bounds();
    Vec3f c = b.center(), e = b.diagonal();
    auto in_box = [&] { return b.lo + Vec3f{u(rng), u(rng), u(rng)} * e; };
    const accel::TriangleMesh& m = g.meshes[0];
    std::vector<accel::Ray> rays;
    rays.reserve(count);
    for (int i = 0; i < count; ++i) {
        accel::Ray r;
        switch (i % 8) {
            case 0:  // outside → a point inside
                r.o = c + random_unit(rng) * (length(e) * 1.5f);
                r.d = in_box() - r.o;
                break;
            case 1:  // origin inside, random direction
                r.o = in_box();
                r.d = random_unit(rng);
                break;
            case 2: {  // through a vertex
                Vec3f v = m.positions[m.indices[rng() % m.indices.size()]];
                r.o = c + random_unit(rng) * length(e);
                r.d = v - r.o;
                break;
            }
            case 3: {  // along an edge of a triangle
                uint32_t t = rng() % m.triangle_count();
                Vec3f a = m.positions[m.indices[3 * t]], bb = m.positions[m.indices[3 * t + 1]];
                r.d = bb - a;
                r.o = a - r.d * (0.5f + u(rng));
                break;
            }
            case 4: {  // axis-parallel
                r.o = in_box();
                Vec3f d;
                d[rng() % 3] = u(rng) < 0.5f ? -1.0f : 1.0f;
                r.d = d;
                break;
            }
            case 5: {  // through an edge's midpoint
                uint32_t t = rng() % m.triangle_count();
                Vec3f a = m.positions[m.indices[3 * t + 1]], bb = m.positions[m.indices[3 * t + 2]];
                r.o = c + random_unit(rng) * length(e);
                r.d = (a + bb) * 0.5f - r.o;
                break;
            }
            case 6:  // in the plane of the axis-aligned and coplanar triangles
                r.o = {c.x - e.x, u(rng) - 0.5f, u(rng) < 0.5f ? -0.9f : 0.3f};
                r.d = {1, u(rng) - 0.5f, 0};
                break;
            default:  // short segment
                r.o = in_box();
                r.d = random_unit(rng);
                r.t_min = 0.01f * u(rng);
                r.t_max = 0.3f * u(rng);
                break;
        }
        rays.push_back(r);
    }
    return rays;
}

}  // namespace candela::testing
