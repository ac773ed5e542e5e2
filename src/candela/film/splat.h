// One pass of a progressive method: samples [first, end) of every pixel, splatted with a
// reconstruction filter (film/filter.h) into a frame's sums (film/frame.h), tile by tile in
// parallel, with a result that depends neither on the thread count nor on how a frame's samples
// are split into passes: passes 1 + 1 + 2 + 4 give the bits of one pass of 8.
//
// How. A tile owns its pixels. With a filter no wider than a pixel (the box of radius ½, the
// default: each sample counts for its own pixel only) every tile adds its samples straight into a
// copy of the frame's sums, each pixel's in sample order. With a wider filter a sample also
// reaches pixels of neighbouring tiles, so a tile accumulates into a private buffer with an
// apron around its pixels; the pass goes one sample index at a time — every tile's sample k, its
// buffer merged back (own pixels copied, then the aprons added in tile order), then sample k + 1
// — so every pixel sees the same additions in the same order however the samples are split.
// The copy becomes the frame's sums when the pass completes; a cancelled pass (cancelled(),
// core/progress.h, polled between tiles) is thrown away and the frame keeps what it had.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/core/math.h"
#include "candela/core/progress.h"
#include "candela/film/filter.h"
#include "candela/film/frame.h"
#include "candela/film/tiles.h"

namespace candela::film {

// Adds one sample at film position (sx, sy) (pixel (x, y) covers [x, x+1) × [y, y+1)) to a
// buffer of sums and weights: the pixels whose centres lie in (s − r, s + r], clipped to the
// image and to the buffer's rectangle [ox, ox + bw) × [oy, oy + bh), whose pixel (ox, oy) is at
// sum[0], weight[0] and whose rows are `stride` apart.
class Splatter {
public:
    Splatter(const Filter& filter, int width, int height, Vec3f* sum, float* weight, int ox,
             int oy, int bw, int bh, int stride)
        : filter_(filter), width_(width), height_(height), sum_(sum), weight_(weight), ox_(ox),
          oy_(oy), bw_(bw), bh_(bh), stride_(stride) {}

    void operator()(float sx, float sy, Vec3f c) const {
        const float r = filter_.radius;
        const int px0 = std::max({int(std::floor(sx - 0.5f - r)) + 1, 0, ox_});
        const int px1 = std::min({int(std::floor(sx - 0.5f + r)), width_ - 1, ox_ + bw_ - 1});
        const int py0 = std::max({int(std::floor(sy - 0.5f - r)) + 1, 0, oy_});
        const int py1 = std::min({int(std::floor(sy - 0.5f + r)), height_ - 1, oy_ + bh_ - 1});
        for (int py = py0; py <= py1; ++py) {
            const float fy = filter_.eval_1d(sy - (float(py) + 0.5f));
            for (int px = px0; px <= px1; ++px) {
                const float f = filter_.eval_1d(sx - (float(px) + 0.5f)) * fy;
                if (f == 0) continue;
                const size_t b = size_t(py - oy_) * size_t(stride_) + size_t(px - ox_);
                sum_[b] += c * f;
                weight_[b] += f;
            }
        }
    }

private:
    const Filter& filter_;
    int width_, height_;
    Vec3f* sum_;
    float* weight_;
    int ox_, oy_, bw_, bh_, stride_;
};

// Renders samples [first, end) of every pixel of `frame` (reset to its size; its sums are made
// on its first pass) by calling pixel(x, y, k0, k1, splat) for pixel (x, y) and its samples
// [k0, k1), which calls splat(sx, sy, L) once per sample in sample order. `progress` advances by
// k1 − k0 per tile. Returns false, the frame untouched, when the pass was cancelled.
template <class PixelFn>
bool splat_pass(Frame& frame, const Filter& filter, int first, int end, const PixelFn& pixel,
                Progress* progress) {
    const int w = frame.width, h = frame.height;
    const size_t n = size_t(w) * size_t(h);
    if (frame.sum.size() != n) {
        frame.sum.assign(n, Vec3f{});
        frame.weight.assign(n, 0.0f);
    }
    if (end <= first || n == 0) return !cancelled();
    std::vector<Vec3f> sum = frame.sum;
    std::vector<float> weight = frame.weight;
    const TileGrid grid(w, h);
    const int apron = std::max(0, int(std::ceil(filter.radius - 0.5f)));
    auto advance = [&](int64_t k) {
        if (progress) progress->advance(k);
    };

    if (apron == 0) {
        for_each_tile(w, h, [&](const Tile& t) {
            // The buffer is the copy of the image's sums, clipped to the tile.
            const size_t o = size_t(t.y0) * w + t.x0;
            const Splatter splat(filter, w, h, sum.data() + o, weight.data() + o, t.x0, t.y0,
                                 t.x1 - t.x0, t.y1 - t.y0, w);
            for (int y = t.y0; y < t.y1; ++y)
                for (int x = t.x0; x < t.x1; ++x) pixel(x, y, first, end, splat);
            advance(end - first);
        });
        if (cancelled()) return false;
    } else {
        const int bw = kTile + 2 * apron;
        std::vector<std::vector<Vec3f>> tile_sum(size_t(grid.count()));
        std::vector<std::vector<float>> tile_weight(size_t(grid.count()));
        for (int k = first; k < end; ++k) {
            for_each_tile(w, h, [&](const Tile& t) {
                const int64_t ti = int64_t(t.y0 / kTile) * grid.tiles_x + t.x0 / kTile;
                std::vector<Vec3f>& bs = tile_sum[size_t(ti)];
                std::vector<float>& bwt = tile_weight[size_t(ti)];
                bs.assign(size_t(bw) * bw, Vec3f{});
                bwt.assign(size_t(bw) * bw, 0.0f);
                const int ox = t.x0 - apron, oy = t.y0 - apron;  // buffer origin in pixels
                for (int y = t.y0; y < t.y1; ++y)
                    for (int x = t.x0; x < t.x1; ++x) {
                        const size_t b = size_t(y - oy) * bw + size_t(x - ox);
                        bs[b] = sum[size_t(y) * w + x];
                        bwt[b] = weight[size_t(y) * w + x];
                    }
                const Splatter splat(filter, w, h, bs.data(), bwt.data(), ox, oy, bw, bw, bw);
                for (int y = t.y0; y < t.y1; ++y)
                    for (int x = t.x0; x < t.x1; ++x) pixel(x, y, k, k + 1, splat);
                advance(1);
            });
            if (cancelled()) return false;
            for (int64_t ti = 0; ti < grid.count(); ++ti) {  // own pixels first
                if (!renders_tile(grid, ti)) continue;  // another process's (TileShare)
                const Tile t = grid.tile(ti);
                const std::vector<Vec3f>& bs = tile_sum[size_t(ti)];
                const std::vector<float>& bwt = tile_weight[size_t(ti)];
                for (int y = t.y0; y < t.y1; ++y)
                    for (int x = t.x0; x < t.x1; ++x) {
                        const size_t b = size_t(y - t.y0 + apron) * bw + size_t(x - t.x0 + apron);
                        sum[size_t(y) * w + x] = bs[b];
                        weight[size_t(y) * w + x] = bwt[b];
                    }
            }
            for (int64_t ti = 0; ti < grid.count(); ++ti) {  // then the aprons, in tile order
                if (!renders_tile(grid, ti)) continue;
                const Tile t = grid.tile(ti);
                const std::vector<Vec3f>& bs = tile_sum[size_t(ti)];
                const std::vector<float>& bwt = tile_weight[size_t(ti)];
                for (int by = 0; by < bw; ++by) {
                    const int y = t.y0 - apron + by;
                    if (y < 0 || y >= h) continue;
                    for (int bx = 0; bx < bw; ++bx) {
                        const int x = t.x0 - apron + bx;
                        if (x < 0 || x >= w || (x >= t.x0 && x < t.x1 && y >= t.y0 && y < t.y1))
                            continue;
                        const size_t b = size_t(by) * bw + size_t(bx);
                        if (bwt[b] == 0 && bs[b] == Vec3f{}) continue;
                        sum[size_t(y) * w + x] += bs[b];
                        weight[size_t(y) * w + x] += bwt[b];
                    }
                }
            }
        }
    }
    frame.sum.swap(sum);
    frame.weight.swap(weight);
    frame.samples = std::max(frame.samples, end);
    return true;
}

}  // namespace candela::film
