// A sequence of frames (a turntable, `--orbit N`) over the ranks of a team, one whole frame each:
// frame i is rank i mod N's, rendered by it alone (on all its threads) exactly as one process
// renders that frame, and sent to rank 0, which hands the frames on in frame order.
#pragma once

#include <functional>

#include "candela/film/film.h"
#include "candela/render/team.h"

namespace candela::dist {

// Calls render(i) on frame i's rank for its image, and deliver(i, image) on rank 0 for every
// frame in order. A rank that finds cancelled() set before one of its frames starts no more and
// tells rank 0 so; the frames every rank finished (and the one each was in when the signal
// came, with its whole passes, as in one process) are delivered. Returns this rank's seconds
// waiting on the others (receiving on rank 0, the final wait for sends elsewhere).
double render_frames(render::Team& team, int count, const std::function<film::Film(int)>& render,
                     const std::function<void(int, film::Film)>& deliver);

// A film as bytes and back (size, then every channel: rgb, depth, normal, albedo, spp, each
// with its pixel count). decode throws candela::Error on bytes that do not make a film.
std::vector<uint8_t> encode_film(const film::Film& film);
film::Film decode_film(const std::vector<uint8_t>& bytes);

}  // namespace candela::dist
