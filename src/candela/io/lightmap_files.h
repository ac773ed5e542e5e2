// The light-map bake on disk (`candela bake SCENE --lightmap DIR`, docs/radiosity.md):
//   DIR/lightmap.exr   the atlas, linear float32 RGB: outgoing radiance B (scene units)
//   DIR/lightmap.png   the same, sRGB after exposure 1 and the clamp tone map (the renderer's
//                      default, so it looks like `candela render -m radiosity`)
//   DIR/scene.gltf     glTF 2.0: the baked geometry (one primitive per chart: POSITION, NORMAL,
//   DIR/scene.bin      TEXCOORD_0 = TEXCOORD_1 = the light-map UVs) and one material,
//                      KHR_materials_unlit with lightmap.png as its baseColorTexture, so that
//                      any viewer shows the baked lighting as it is (viewers without the
//                      extension light it once more, with the baked map as its albedo).
// Every file is written beside its target as NAME.partial and renamed, so an existing bake is
// replaced only by complete files.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "candela/radiosity/lightmap.h"

namespace candela::io {

// How each file reaches its place: write(tmp) fills a temporary file, which then replaces `path`.
// Empty: NAME.partial (keeping the extension, which picks the image format) renamed over it. The
// command line passes app::write_atomically (app/output_file.h), which also keeps an existing
// file's mode and owner and names the real cause of a failure.
using FileWriter = std::function<void(const std::filesystem::path& path,
                                      const std::function<void(const std::string& tmp)>& write)>;

// Writes the four files into the existing folder `dir`; throws candela::Error naming a path.
void write_lightmap(const std::string& dir, const radiosity::Lightmap& map,
                    const FileWriter& writer = {});

// The glTF alone (the .bin is `bin_name` beside it; the texture is `image_name`).
void write_lightmap_gltf(const std::string& gltf_path, const std::string& bin_name,
                         const std::string& image_name, const radiosity::Lightmap& map,
                         const FileWriter& writer = {});

}  // namespace candela::io
