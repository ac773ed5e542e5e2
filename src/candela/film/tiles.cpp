#include "candela/film/tiles.h"

namespace candela::film {

namespace {

TileShare g_share;

// Tile rows [begin, end) of rank `rank`'s band.
void band_of(const TileShare& s, int rows, int* begin, int* end) {
    *begin = int(int64_t(rows) * s.rank / s.ranks);
    *end = int(int64_t(rows) * (s.rank + 1) / s.ranks);
}

}  // namespace

int TileShare::interleaved_rank(const TileGrid& grid, int64_t i) const {
    const int64_t tx = i % grid.tiles_x, ty = i / grid.tiles_x;
    return int((tx + ty) % ranks);
}

bool TileShare::owns(const TileGrid& grid, int64_t i) const {
    if (ranks <= 1) return true;
    if (!banded) return interleaved_rank(grid, i) == rank;
    int b0, b1;
    band_of(*this, grid.tiles_y, &b0, &b1);
    const int row = int(i / grid.tiles_x);
    return row >= b0 && row < b1;
}

bool TileShare::renders(const TileGrid& grid, int64_t i) const {
    if (ranks <= 1) return true;
    if (!banded) return interleaved_rank(grid, i) == rank;
    int b0, b1;
    band_of(*this, grid.tiles_y, &b0, &b1);
    if (b0 == b1) return false;  // more ranks than tile rows: this one has none
    const int row = int(i / grid.tiles_x);
    return row >= b0 - halo && row < b1 + halo;
}

const TileShare& tile_share() { return g_share; }
void set_tile_share(const TileShare& share) { g_share = share; }

}  // namespace candela::film
