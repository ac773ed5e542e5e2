// PLY (Stanford polygon file) meshes: ASCII, binary_little_endian and binary_big_endian 1.0.
// Read: element "vertex" with x, y, z (required), nx, ny, nz (all or none) and texcoords as
// u/v, s/t, texture_u/texture_v or texture_s/texture_t (all as they are: v up, as OBJ); element
// "face" with a list "vertex_indices" (or "vertex_index") of any polygon size, triangulated as a
// fan around its first vertex. Other elements and properties are parsed and skipped.
//
// Every count, size and index is checked against the file before use: an element count is
// refused when the bytes left cannot hold it (so no allocation is larger than the file can
// justify), a list count must fit the bytes left, an index must name a vertex. Errors are
// candela::Error naming the file and the header/ASCII line or, in binary data, the byte offset.
#pragma once

#include <string>
#include <string_view>

#include "candela/scene/scene.h"

namespace candela::io {

// Reads a PLY file into an unrepaired mesh (positions, and normals/uvs where the file has them).
scene::Mesh read_ply(const std::string& path);

// The same from bytes in memory; `path` names them in messages.
scene::Mesh parse_ply(std::string_view bytes, const std::string& path);

// Repairs the mesh (scene/mesh_ops.h; one warning with the counts) and appends it as a kMesh
// shape with `material`. Returns the shape's index.
int add_ply_mesh(scene::Scene& scene, scene::Mesh mesh, const Mat4& world_from_object,
                 int material);

// A scene with the PLY's mesh and one GL-default material "default" (no camera or lights: see
// load.h).
scene::Scene load_ply(const std::string& path);

}  // namespace candela::io
