// Loop subdivision of a triangle mesh (Loop, "Smooth Subdivision Surfaces Based on Triangles",
// M.S. thesis, University of Utah, 1987), as pbrt's "loopsubdiv" shape does it (PBRT 3rd ed.,
// §3.8): each level splits every triangle into four; even (old) vertices move by Loop's weights
// (interior of valence n: (1 − nβ)·v + β·Σ ring, β = 3/16 for n = 3, else 3/(8n); boundary:
// ¾·v + ⅛·(its two boundary neighbours)), odd (edge) vertices are ⅜·(a + b) + ⅛·(c + d) inside and
// ½·(a + b) on a boundary. After the last level every vertex is pushed to its limit position
// (interior: (1 − nγ)·v + γ·Σ ring, γ = 1/(n + 3/(8β)); boundary: ⅔·v + ⅙·(boundary neighbours),
// the limit of the cubic B-spline the boundary rules refine; pbrt uses ⅗ and ⅕ there, which is
// not invariant under refinement, so open meshes' boundaries differ from pbrt's slightly).
// Windings are kept; normals and uvs are not produced (the renderers' smooth normals apply).
#pragma once

#include "candela/scene/scene.h"

namespace candela::scene {

// The most triangles loop_subdivide makes by default (2^24, a 10⁷-class mesh): a few levels more
// on a large mesh would take all the memory there is. set_max_loop_triangles changes it for the
// process (the pbrt fuzz target lowers it: 10 levels of a tetrahedron, 4·4^10 triangles, are
// legitimate work but take over 10 s under ASan; docs/fuzzing.md, F13).
constexpr size_t kMaxLoopTriangles = size_t(1) << 24;
size_t max_loop_triangles();
void set_max_loop_triangles(size_t n);

// `levels` ≥ 0 levels of subdivision of positions/indices, then the limit positions. Throws
// candela::Error (no file position) for an edge shared by more than two triangles, or when the
// result would exceed max_loop_triangles().
Mesh loop_subdivide(const Mesh& mesh, int levels);

// Loop's limit position of every vertex of `mesh` (the masks above), without subdividing.
std::vector<Vec3f> loop_limit_positions(const Mesh& mesh);

}  // namespace candela::scene
