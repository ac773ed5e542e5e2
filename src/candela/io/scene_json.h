// The Candela JSON scene format, version 1 (reference: docs/scene-format.md). Angles are degrees
// in the file and stay degrees in scene::Scene; colours are linear RGB, [r, g, b] or one number
// for grey. Relative paths (OBJ meshes, textures) are relative to the scene file.
//
// Every error throws candela::Error with the scene file, the line and column (1-based, columns
// count UTF-8 characters) of the offending key or value, and the key path in the message, e.g.
//   scene.json:12:7: camera.fov must be a number in (0, 180), got 200
// Unknown keys are errors everywhere (with a did-you-mean suggestion), duplicate keys too.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "candela/scene/scene.h"

namespace candela::io {

// Reads a JSON scene file. `methods` is the set render.method is checked against: the registry's
// names (app/methods.h), which the app hands in; empty = any name (checked when it renders).
scene::Scene read_scene_json(const std::string& path,
                             const std::vector<std::string>& methods = {});

// Parses JSON scene text; `path` names it in messages and anchors relative paths.
scene::Scene parse_scene_json(const std::string& text, const std::string& path,
                              const std::vector<std::string>& methods = {});

// A scene written as Candela JSON (`candela convert`): the scene file's text and the files it
// names, as paths relative to its folder with their bytes. Every field the format has a key for
// is written out explicitly (defaults too), numbers in the shortest form that reads back as the
// same float, so that reading the JSON gives a scene that renders the same bytes. Meshes become
// binary PLY files `<stem>.meshes/<mesh index>.ply` (one per mesh, shared by its instances, the
// transform kept in the shape), textures and MERL files are named where they are (relative paths
// when possible). Area lights are written as lights (their quad and material come back with
// them); the stand-in lights of a bare model's emissive shapes are left out, with a warning.
// What the format cannot hold (glTF textures other than the diffuse one, texture transforms,
// non-default glTF samplers, anisotropy) is a candela::Error naming it.
struct JsonExport {
    std::string json;
    std::vector<std::pair<std::string, std::vector<uint8_t>>> files;
};
JsonExport scene_to_json(const scene::Scene& scene, const std::string& json_path);
// Reads a camera path (`candela render --camera-path`): a JSON array of cameras in the scene
// format's "camera" syntax, each starting from `base` (the keys it leaves out keep base's
// values), with the same file:line:col errors.
std::vector<scene::Camera> read_camera_path_json(const std::string& path,
                                                 const scene::Camera& base);

// The Levenshtein edit distance, for did-you-mean suggestions.
size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace candela::io
