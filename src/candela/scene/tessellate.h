// Triangle meshes for analytic shapes, for the methods that need triangles (the rasterizer,
// radiosity patches). Positions are mapped to world space by the shape's transform and normals by
// its inverse transpose (normalized); uvs follow the usual parameterisations (sphere: u = azimuth
// / 2π from +x towards −z... see tessellate.cpp; quad: (0,0) at center − u/2 − v/2; box: per face;
// quadrics, disks, polygons and Bézier patches as accel/geometry.h parameterises them, so that a
// texture lands in the same place whether a shape is rasterized or ray traced). Polygons are
// triangulated by ear clipping and must be simple (the ray tracers also accept self-intersecting
// ones, by the even–odd rule).
#pragma once

#include "candela/scene/scene.h"

namespace candela::scene {

struct TessellationOptions {
    int sphere_slices = 64;  // around the y axis
    int sphere_stacks = 32;  // pole to pole
    int quadric_slices = 64;  // around the axis (quadrics, disks)
    int quadric_stacks = 16;  // along the axis (ellipsoids: pole to pole, twice this)
    int patch_grid = 12;      // quads per side of each Bézier patch
};

// A world-space mesh for any shape (meshes too: transformed copy). Counter-clockwise front faces
// seen from outside; per-vertex normals always present (for meshes: as the mesh has them, or
// computed by the scene's normal mode — see mesh_ops.h).
Mesh tessellate(const Scene& scene, const Shape& shape, const TessellationOptions& options = {});

// Whether tessellate(scene, shape) would return the scene's own mesh unchanged (a mesh shape with
// the identity transform whose file normals are kept): a caller may then use the scene's mesh in
// place of a copy.
bool tessellation_is_copy(const Scene& scene, const Shape& shape);

// How many times tessellate() has run in this process (all threads): render sessions are checked
// against it, a prepared scene's later frames tessellating nothing.
int64_t tessellation_count();

}  // namespace candela::scene
