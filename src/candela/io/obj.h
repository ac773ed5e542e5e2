// Wavefront OBJ + MTL reading (via tinyobjloader). Polygons are triangulated (fan) and the faces
// split into one indexed scene::Mesh per material; vertices are de-indexed from OBJ's separate
// position/uv/normal streams. Every index is validated before use: an out-of-range index, a
// malformed number or a short face throws candela::Error naming the OBJ (or MTL) file, line and
// column. A missing MTL or texture is a warning (candela::warn), as in most tools; faces without a
// material get a GL-default material called "default".
//
// MTL → Material: Ka Kd Ks Ke as they are; Ns → shininess, clamped to GL's [0, 128] (one warning
// per file when any is above); Ni → ior; d → alpha (Tr = 1 − d when d is absent); illum kept;
// kr = Ks for illum 3–7 (ray-traced reflection); kt = Tf for illum 4, 6, 7, 9 (transmission);
// map_Kd → diffuse texture, resolved relative to the MTL file.
#pragma once

#include <string>
#include <vector>

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::io {

struct ObjModel {
    std::string path;
    std::vector<scene::Mesh> meshes;         // one per material used, already repaired
    std::vector<int> mesh_material;          // per mesh: index into `materials`
    std::vector<scene::Material> materials;  // every MTL material (+ "default" when used)
    std::vector<std::string> texture_paths;  // Material::diffuse_texture indexes this list
};

// Reads and validates an OBJ file and its MTL libraries. Throws candela::Error.
ObjModel read_obj(const std::string& path);

// Appends the model to the scene: one kMesh Shape per mesh with the given transform. With
// material_override < 0 the OBJ's materials (and their textures, deduplicated by path) are
// appended and used; otherwise every shape gets material_override and no material is added.
// Returns the indices of the shapes added.
std::vector<int> add_obj(scene::Scene& scene, const ObjModel& model,
                         const Mat4& world_from_object = Mat4::identity(),
                         int material_override = -1);

// A scene with the OBJ's meshes, materials and textures only (no camera or lights: see load.h).
scene::Scene load_obj(const std::string& path);

// The index of the texture at `path` in scene.textures, reading it (sRGB-decoded) on first use;
// paths are compared after lexical normalisation. Throws candela::Error when it cannot be read.
int add_texture(scene::Scene& scene, const std::string& path);

}  // namespace candela::io
