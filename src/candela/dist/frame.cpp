#include "candela/dist/frame.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>

#include "candela/core/error.h"
#include "candela/core/progress.h"
#include "candela/film/tiles.h"

namespace candela::dist {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU seconds of this process so far, every thread's.
double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The share in force for a scope (a session's passes), every tile again after it.
class ScopedShare {
public:
    explicit ScopedShare(const film::TileShare& share) { film::set_tile_share(share); }
    ~ScopedShare() { film::set_tile_share({}); }
    ScopedShare(const ScopedShare&) = delete;
    ScopedShare& operator=(const ScopedShare&) = delete;
};

// The per-pixel channels of a frame, each with its bytes per pixel; a channel the frame does not
// keep (an empty vector) is skipped, and is empty on every rank alike (the same session code ran).
template <class F>
void for_each_channel(film::Frame& f, const F& fn) {
    auto visit = [&](auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        if (!v.empty()) fn(reinterpret_cast<uint8_t*>(v.data()), sizeof(T), v.size());
    };
    visit(f.sum);
    visit(f.weight);
    visit(f.film.rgb);
    visit(f.film.depth);
    visit(f.film.normal);
    visit(f.film.albedo);
    visit(f.film.spp);
}

// The pixels of the tiles rank `rank` owns, channel by channel, tile by tile, row by row.
std::vector<uint8_t> pack_owned(film::Frame& f, const film::TileShare& share) {
    const film::TileGrid grid(f.width, f.height);
    std::vector<uint8_t> out;
    for_each_channel(f, [&](const uint8_t* data, size_t bpp, size_t n) {
        if (n != size_t(f.width) * size_t(f.height))
            throw Error("distributed frame: a channel of " + std::to_string(n) +
                        " pixels in a frame of " + std::to_string(f.width) + "x" +
                        std::to_string(f.height));
        for (int64_t i = 0; i < grid.count(); ++i) {
            if (!share.owns(grid, i)) continue;
            const film::Tile t = grid.tile(i);
            for (int y = t.y0; y < t.y1; ++y) {
                const uint8_t* row = data + (size_t(y) * size_t(f.width) + size_t(t.x0)) * bpp;
                out.insert(out.end(), row, row + size_t(t.x1 - t.x0) * bpp);
            }
        }
    });
    return out;
}

// The inverse of pack_owned, into rank 0's frame.
void unpack_owned(film::Frame& f, const film::TileShare& share, const std::vector<uint8_t>& in) {
    const film::TileGrid grid(f.width, f.height);
    size_t at = 0;
    for_each_channel(f, [&](uint8_t* data, size_t bpp, size_t) {
        for (int64_t i = 0; i < grid.count(); ++i) {
            if (!share.owns(grid, i)) continue;
            const film::Tile t = grid.tile(i);
            for (int y = t.y0; y < t.y1; ++y) {
                const size_t n = size_t(t.x1 - t.x0) * bpp;
                if (at + n > in.size())
                    throw Error("distributed frame: rank " + std::to_string(share.rank) +
                                " sent " + std::to_string(in.size()) +
                                " bytes, fewer than its tiles");
                std::memcpy(data + (size_t(y) * size_t(f.width) + size_t(t.x0)) * bpp,
                            in.data() + at, n);
                at += n;
            }
        }
    });
    if (at != in.size())
        throw Error("distributed frame: rank " + std::to_string(share.rank) + " sent " +
                    std::to_string(in.size()) + " bytes, its tiles are " + std::to_string(at));
}

}  // namespace

FrameTimes render_frame(render::Team& team, render::Session& session, const render::View& view,
                        film::Frame& frame, const render::FrameLoop& loop, bool split,
                        float filter_radius) {
    if (loop.resume || loop.after_pass)
        throw Error("--checkpoint, --resume: not in a render spread over MPI ranks");
    const int ranks = team.size(), rank = team.rank();
    film::TileShare share;
    if (split && ranks > 1) {
        share.rank = rank;
        share.ranks = ranks;
        const int apron = std::max(0, int(std::ceil(filter_radius - 0.5f)));
        share.banded = apron > 0;
        share.halo = (apron + film::kTile - 1) / film::kTile;
    }
    const film::TileGrid grid(view.width, view.height);
    int64_t rendered = 0;
    for (int64_t i = 0; i < grid.count(); ++i) rendered += share.renders(grid, i) ? 1 : 0;

    FrameTimes times;
    const int spp = std::max(1, view.spp);
    int done = 0;
    frame.reset(view.width, view.height);
    // Rank 0's bar: its own share of the work (the shares are interleaved, so every rank's
    // progresses alike).
    const int64_t work = session.work(view, session.progressive() ? spp : 1);
    const int64_t share_work =
        split && grid.count() > 0 ? work * rendered / grid.count() : work;
    Progress bar(ranks > 1 ? loop.label + " (rank 0 of " + std::to_string(ranks) + ")" : loop.label,
                 share_work, loop.progress && rank == 0);
    const auto start = Clock::now();
    film::Frame before;
    while (done < spp) {
        const int end = session.progressive() ? std::min(spp, done + std::max(1, done)) : spp;
        if (session.progressive() && ranks > 1) before = frame;
        const auto t0 = Clock::now();
        const double c0 = cpu_seconds();
        {
            const ScopedShare scoped(share);
            session.render(view, done, end, frame, &bar);
        }
        times.render_s += seconds_since(t0);
        times.render_cpu_s += cpu_seconds() - c0;
        // The agreement: cancelled anywhere, and rank 0's clock past the time limit.
        const auto t1 = Clock::now();
        std::vector<int64_t> flags = {
            cancelled() ? 1 : 0,
            rank == 0 && loop.time_limit_s > 0 && seconds_since(start) >= double(loop.time_limit_s)
                ? 1
                : 0};
        team.max_all(flags);
        times.agree_s += seconds_since(t1);
        if (flags[0]) {
            request_cancel();  // every rank stops as a cancelled one would
            if (session.progressive() && ranks > 1) frame = std::move(before);
            break;
        }
        done = end;
        if (flags[1]) break;
    }
    bar.finish();

    if (share.ranks > 1) {
        const auto t2 = Clock::now();
        // Rank 0 sends nothing: its tiles are in place.
        const std::vector<std::vector<uint8_t>> parts =
            team.gather(rank == 0 ? std::vector<uint8_t>{} : pack_owned(frame, share));
        if (rank == 0)
            for (int r = 1; r < ranks; ++r) {
                film::TileShare theirs = share;
                theirs.rank = r;
                unpack_owned(frame, theirs, parts[size_t(r)]);
            }
        times.gather_s += seconds_since(t2);
    }
    return times;
}

bool cancelled_anywhere(render::Team& team) {
    std::vector<int64_t> flag = {cancelled() ? 1 : 0};
    team.max_all(flag);
    if (flag[0]) request_cancel();
    return flag[0] != 0;
}

}  // namespace candela::dist
