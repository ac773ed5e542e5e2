// A checkpoint of a progressive render: the film accumulator (film::Frame: the filtered sums and
// weights, the AOVs, the samples per pixel of the passes finished) and the identity of the render
// it belongs to (the scene, the method, the settings that change the image, the seed), so that a
// render stopped after any pass and resumed from its checkpoint ends with the bits of an
// uninterrupted one (render_frame with FrameLoop::resume), and a checkpoint of another render is
// refused. This is the byte format only; app/ reads and writes the files (docs/sessions.md,
// "Checkpoints", describes the layout).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "candela/film/frame.h"
#include "candela/render/session.h"

namespace candela::render {

inline constexpr char kCheckpointMagic[8] = {'C', 'N', 'D', 'L', 'C', 'K', 'P', 'T'};
inline constexpr uint32_t kCheckpointVersion = 1;

// The identity of a render, as "key=value" lines: the method, the image size, spp, seed, sampler,
// filter, the methods' settings that change the image, and `scene_digest` (the caller's digest of
// the scene's data). Threads and time limits are not part of it: they do not change the bits.
std::string render_identity(const std::string& method, const scene::Scene& scene,
                            const Settings& settings, const std::string& scene_digest);

// A 64-bit FNV-1a digest, hex, of the scene's data: meshes (vertices, normals, uvs, indices),
// shapes, materials' classic coefficients, lights, camera, textures' texels. `extra` (e.g. the
// scene file's bytes) is digested first.
std::string scene_digest(const scene::Scene& scene, const std::string& extra = {});

// The checkpoint file's bytes.
std::vector<uint8_t> encode_checkpoint(const std::string& identity, const film::Frame& frame);

struct Checkpoint {
    std::string identity;
    film::Frame frame;
};
// Reads encode_checkpoint's bytes back. A wrong magic or version, a size out of range, a short
// file or a damaged one (the checksum) throws candela::Error "`name`: byte N: what was expected".
Checkpoint decode_checkpoint(const std::vector<uint8_t>& bytes, const std::string& name);

// Throws candela::Error naming the first setting in which `saved` (a checkpoint's identity)
// differs from `wanted` (this render's), e.g. "`name`: the checkpoint is of spp=64, this render
// asks for spp=16".
void check_identity(const std::string& saved, const std::string& wanted, const std::string& name);

}  // namespace candela::render
