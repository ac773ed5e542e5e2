// The image's tiles: the unit of parallel work, of progress and of cancellation for every method
// that renders pixel by pixel (the ray tracers, the path tracer's passes). Tiles are kTile²
// pixels in row-major order of tiles; the last row and column are cut at the image's edge.
#pragma once

#include <algorithm>
#include <cstdint>

#include "candela/core/parallel.h"
#include "candela/core/progress.h"

namespace candela::film {

constexpr int kTile = 16;

struct Tile {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels [x0, x1) × [y0, y1)
};

struct TileGrid {
    TileGrid(int width, int height)
        : width(width), height(height),
          tiles_x((std::max(width, 0) + kTile - 1) / kTile),
          tiles_y((std::max(height, 0) + kTile - 1) / kTile) {}

    int64_t count() const { return int64_t(tiles_x) * tiles_y; }
    Tile tile(int64_t i) const {
        Tile t;
        t.x0 = int(i % tiles_x) * kTile;
        t.y0 = int(i / tiles_x) * kTile;
        t.x1 = std::min(t.x0 + kTile, width);
        t.y1 = std::min(t.y0 + kTile, height);
        return t;
    }

    int width, height, tiles_x, tiles_y;
};

// The tiles this process renders: every one, unless a frame spread over processes (dist/frame.h)
// has given it a share for the time of a session's render(). The tiles outside the share are
// skipped by for_each_tile and splat_pass and keep what the frame had; dist/ copies them from the
// ranks that rendered them.
struct TileShare {
    int rank = 0, ranks = 1;
    // Not banded: the tile in column tx and row ty of tiles is rank (tx + ty) mod ranks'
    // (interleaved along diagonals, so that every rank has tiles in every row and every column
    // of the image — the cost of a region is shared out whatever the image's width). Banded:
    // rank r owns the r-th of `ranks` contiguous bands of whole tile rows and renders it with
    // `halo` rows of tiles around it (a reconstruction filter wider than a pixel reaches into
    // the neighbouring tiles).
    bool banded = false;
    int halo = 0;

    // Whether rank `rank` owns tile i of `grid` (its pixels are the rank's to deliver).
    bool owns(const TileGrid& grid, int64_t i) const;
    // Whether it renders it: its own tiles and, banded, the halo around them.
    bool renders(const TileGrid& grid, int64_t i) const;
    // The owner of tile i when not banded.
    int interleaved_rank(const TileGrid& grid, int64_t i) const;
};

// The share in force (every tile, ranks = 1, unless set), and setting it: scoped by dist/.
const TileShare& tile_share();
void set_tile_share(const TileShare& share);

// Whether this process renders tile i of `grid` under the share in force.
inline bool renders_tile(const TileGrid& grid, int64_t i) {
    const TileShare& s = tile_share();
    return s.ranks <= 1 || s.renders(grid, i);
}

// body(tile) for every tile of a width × height image that this process renders (every tile but
// in a frame spread over processes, TileShare), in parallel (core/parallel.h), each once. Tiles
// that start after cancelled() (core/progress.h) turns true are skipped: the caller checks
// cancelled() afterwards and throws away what the tiles wrote if it must.
template <class Body>
void for_each_tile(int width, int height, const Body& body) {
    const TileGrid grid(width, height);
    parallel_for(grid.count(), [&](int64_t i) {
        if (cancelled() || !renders_tile(grid, i)) return;
        body(grid.tile(i));
    });
}

}  // namespace candela::film
