#include "candela/film/tiles.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace candela::film {
namespace {

// Every tile is owned by exactly one rank, and every rank renders the tiles it owns.
void expect_partition(const TileGrid& grid, int ranks, bool banded, int halo) {
    std::vector<int> owners(size_t(grid.count()), 0);
    for (int r = 0; r < ranks; ++r) {
        TileShare s;
        s.rank = r;
        s.ranks = ranks;
        s.banded = banded;
        s.halo = halo;
        for (int64_t i = 0; i < grid.count(); ++i) {
            if (s.owns(grid, i)) {
                ++owners[size_t(i)];
                EXPECT_TRUE(s.renders(grid, i)) << "rank " << r << " tile " << i;
            }
        }
    }
    for (int64_t i = 0; i < grid.count(); ++i)
        EXPECT_EQ(owners[size_t(i)], 1) << ranks << " ranks, tile " << i;
}

TEST(TileShare, EveryTileHasOneOwnerAtAnyRankCount) {
    for (int ranks : {1, 2, 3, 4, 7, 64})
        for (const TileGrid& grid : {TileGrid(64, 48), TileGrid(100, 37), TileGrid(16, 16)}) {
            expect_partition(grid, ranks, false, 0);
            expect_partition(grid, ranks, true, 1);
        }
}

TEST(TileShare, InterleavedAlongDiagonals) {
    const TileGrid grid(64, 64);  // 4 × 4 tiles
    TileShare s;
    s.rank = 1;
    s.ranks = 3;
    for (int64_t i = 0; i < grid.count(); ++i)
        EXPECT_EQ(s.owns(grid, i), (i % 4 + i / 4) % 3 == 1) << i;
}

TEST(TileShare, EveryRankHasTilesInEveryColumnWhenTheWidthIsAMultipleOfTheRanks) {
    // 8 ranks and 32 tile columns: by tile index alone each rank would own whole columns (and
    // the ranks with the image's edges less work); the diagonals give each a share of each.
    const TileGrid grid(512, 512);
    for (int r = 0; r < 8; ++r) {
        TileShare s;
        s.rank = r;
        s.ranks = 8;
        for (int tx = 0; tx < grid.tiles_x; ++tx) {
            int owned = 0;
            for (int ty = 0; ty < grid.tiles_y; ++ty) owned += s.owns(grid, ty * grid.tiles_x + tx);
            EXPECT_EQ(owned, 4) << "rank " << r << " column " << tx;
        }
    }
}

TEST(TileShare, BandsRenderTheirHaloRows) {
    const TileGrid grid(32, 96);  // 2 × 6 tiles: 3 ranks own 2 rows each
    TileShare s;
    s.rank = 1;
    s.ranks = 3;
    s.banded = true;
    s.halo = 1;
    for (int64_t i = 0; i < grid.count(); ++i) {
        const int row = int(i / grid.tiles_x);
        EXPECT_EQ(s.owns(grid, i), row == 2 || row == 3) << i;
        EXPECT_EQ(s.renders(grid, i), row >= 1 && row <= 4) << i;
    }
}

TEST(TileShare, ForEachTileVisitsOnlyTheShare) {
    TileShare s;
    s.rank = 0;
    s.ranks = 2;
    set_tile_share(s);
    std::atomic<int> visited{0}, wrong{0};
    for_each_tile(64, 64, [&](const Tile& t) {
        ++visited;
        if ((t.x0 / kTile + t.y0 / kTile) % 2 != 0) ++wrong;  // rank 0: even diagonals
    });
    set_tile_share({});
    EXPECT_EQ(visited.load(), 8);
    EXPECT_EQ(wrong.load(), 0);
    visited = 0;
    for_each_tile(64, 64, [&](const Tile&) { ++visited; });
    EXPECT_EQ(visited.load(), 16);  // the share is gone: every tile again
}

}  // namespace
}  // namespace candela::film
