// Clean-up and vertex normals for triangle meshes as real files deliver them.
#pragma once

#include <cstddef>

#include "candela/scene/scene.h"

namespace candela::scene {

struct RepairReport {
    size_t degenerate_triangles = 0;  // removed: zero area, repeated index, or non-finite position
    size_t bad_normals = 0;           // zero-length or non-finite normals, replaced
};

// Removes degenerate triangles and repairs bad normals in place (normals are recomputed from the
// adjacent faces). Never throws; the caller warns once with the counts.
RepairReport repair_mesh(Mesh& mesh);

// Fills mesh.normals according to `mode`. kFromFile keeps normals the mesh has and otherwise
// behaves as kAngleWeighted. kFace gives each triangle its own vertices with the face normal.
// The averaging modes (plain, area-weighted, angle-weighted — Thürmer & Wüthrich 1998) average,
// at each position, the faces of each fan joined by smooth edges: two faces sharing an edge (by
// position, so uv seams do not count) are joined unless their normals differ by more than
// `crease_angle_deg`; a crease splits the vertices along it. At 180° every face at a position is
// averaged, and no vertex is split. O(n log n) in the corners, deterministic.
void compute_vertex_normals(Mesh& mesh, NormalMode mode, float crease_angle_deg);

}  // namespace candela::scene
