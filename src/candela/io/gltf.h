// glTF 2.0 reading (via tinygltf): `.gltf` (external or data-URI buffers and images) and `.glb`.
// The reference is the Khronos glTF 2.0 specification; docs/gltf.md lists what maps to what.
//
// Geometry: every TRIANGLES primitive of every mesh becomes one scene::Mesh (other modes are
// skipped with one warning per file); indices of any component type, POSITION, NORMAL,
// TEXCOORD_0 → uvs, TEXCOORD_1 → uvs1 (normalized integer UVs decoded), TANGENT → tangents
// (w = ±1; the bitangent is w·(n × t) as glTF defines it). glTF's UV origin is the top-left of
// the image, Candela's (OpenGL's) the bottom-left, so v is stored as 1 − v. A primitive without
// normals gets flat ones (the spec's rule) from scene::compute_vertex_normals.
//
// The node hierarchy of the default scene (or scene 0) is walked with TRS or matrix transforms
// multiplied down the tree; a mesh used by several nodes becomes one scene::Shape per instance,
// all sharing its scene::Mesh. Materials are metallic-roughness (scene::BsdfModel::
// kMetallicRoughness) with the classic face derived by DESIGN.md's rule; textures are decoded to
// linear RGBA (baseColor and emissive from sRGB, metallicRoughness and normal as data).
// KHR_lights_punctual lights are scaled by 1/π (DESIGN.md "Light units": the path tracer's π·I is
// then the glTF candela or lux value); cameras are read from their nodes.
//
// Every malformed input — unparsable or truncated file, missing buffer or image, an accessor past
// its buffer view, a buffer view past its buffer, an index past the vertex count — throws
// candela::Error naming the file and the accessor/mesh at fault. Nothing is read unchecked.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::io {

struct GltfImport {
    std::vector<int> shapes;              // indices of the shapes added to the scene
    std::vector<int> lights;              // indices of the KHR_lights_punctual lights added
    std::optional<scene::Camera> camera;  // the first camera node in the scene's node order
};

// Appends the glTF file's default scene to `scene`, every world transform premultiplied by
// `world_from_object`. With material_override < 0 the file's materials (and textures) are
// appended and used; otherwise every shape gets material_override. Throws candela::Error.
GltfImport add_gltf(scene::Scene& scene, const std::string& path,
                    const Mat4& world_from_object = Mat4::identity(), int material_override = -1);

// A scene rendering the glTF as it is: its first camera (or one framing the bounds, as for
// .obj), its lights (or the .obj default light when it has none) and GL's global ambient 0.2.
scene::Scene load_gltf(const std::string& path);

}  // namespace candela::io
