// One view rendered by every rank of a team (dist/team.h) together, with the image of one
// process, bit for bit, at any rank count.
//
// How the work is split. Every rank has prepared the same session. The image's tiles (film/
// tiles.h, 16² pixels) are shared out by a fixed schedule (film::TileShare): the tile in column
// tx and row ty of tiles is rank (tx + ty) mod N's — interleaved along diagonals, so that costly
// regions spread over every rank — and each rank renders only its tiles, every pass of the frame. With a reconstruction filter wider than a pixel a
// sample reaches the neighbouring tiles, so ranks own contiguous bands of tile rows instead and
// also render the rows of tiles next to their band (a halo; its pixels are thrown away).
//
// Why the bits are the same. Every pixel's samples depend only on (seed, pixel, sample,
// dimension), and all of a pixel's samples are added on the one rank that owns its tile, in the
// order one process adds them (film/splat.h): no sum is ever split across ranks, so there is no
// reduction whose order could change a bit. At the end rank 0 copies every other rank's own
// tiles, every channel (sums, weights, colours, AOVs), into its frame: copies, not additions.
//
// Passes, the time limit and signals. After every pass the ranks agree (one MPI_Allreduce of
// two flags): whether any rank was cancelled (SIGINT, SIGTERM) during it, and whether rank 0's
// clock has passed --time-limit. A pass cancelled anywhere is dropped everywhere (each rank
// keeps a copy of its frame from before the pass), so the frame holds the same whole passes on
// every rank, as one process would after a cancel.
//
// What is not split: a session without tiles (the rasterizer bins rows, SPPM gathers per pixel
// into one photon pass) and any AOV picture (--aov normalises over the whole image) render the
// whole frame on every rank; rank 0's frame is the image and the copies change nothing.
#pragma once

#include "candela/render/session.h"
#include "candela/render/team.h"

namespace candela::dist {

// What a rank spent on a frame: rendering its tiles, and in MPI calls (the agreement after each
// pass, where the difference between the ranks' rendering times shows up as waiting, and the
// final gather).
struct FrameTimes {
    double render_s = 0;      // wall seconds in the session's passes
    double render_cpu_s = 0;  // CPU seconds of the process (all its threads) in them: the work
                              // itself, whatever else shares the cores
    double agree_s = 0;       // wall seconds in the agreement after each pass: mostly waiting
                              // for the slowest rank
    double gather_s = 0;      // wall seconds in the final gather of the tiles to rank 0
};

// render::render_frame over the team: the same passes, time limit and cancellation, the finished
// frame on rank 0 (the other ranks' frames hold only their tiles). `split` false renders the
// whole frame on every rank. The progress bar (loop.progress) is drawn by rank 0 alone and counts
// rank 0's share of the work. Checkpoints (loop.resume, loop.after_pass) are not supported
// (candela::Error).
FrameTimes render_frame(render::Team& team, render::Session& session, const render::View& view,
                        film::Frame& frame, const render::FrameLoop& loop, bool split,
                        float filter_radius);

// Whether cancelled() is set on any rank (collective): a loop over several renders asks this,
// not cancelled(), so that every rank leaves it at the same turn; sets it on every rank if so.
bool cancelled_anywhere(render::Team& team);

}  // namespace candela::dist
