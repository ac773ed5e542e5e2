// Homogeneous clipping in clip space (Sutherland & Hodgman 1974; Blinn & Newell 1978, "Clipping
// using homogeneous coordinates"). A point is inside the GL view volume when −w ≤ x, y, z ≤ w.
// The rasterizer always clips against near and far (so every rasterized point has w > 0) and
// clips x and y against a guard band |x| ≤ g·w, larger than the viewport, so that almost no
// triangle is cut at the sides (the rasterizer scissors to the viewport instead) while window
// coordinates stay small enough for exact 24.8 fixed-point edge functions.
#pragma once

#include <cstdint>

#include "candela/raster/vertex.h"

namespace candela::raster {

enum ClipBits : uint32_t {
    kClipNear = 1u << 0,    // z < −w
    kClipFar = 1u << 1,     // z > w
    kClipLeft = 1u << 2,    // x < −g_x·w
    kClipRight = 1u << 3,   // x > g_x·w
    kClipBottom = 1u << 4,  // y < −g_y·w
    kClipTop = 1u << 5,     // y > g_y·w
    kClipAll = 63u,
};

// Guard band in NDC units (1 = exactly the view volume).
struct GuardBand {
    float x = 1, y = 1;
};

// The guard band that keeps window coordinates within ±margin_px pixels outside the viewport.
GuardBand guard_band_for(int width, int height, float margin_px = 8192);

// Signed distance of a clip-space point to one plane (≥ 0 inside); `plane` is one ClipBits bit.
float clip_distance(Vec4f p, uint32_t plane, GuardBand g);

// The planes that p lies outside of.
uint32_t outcode(Vec4f p, GuardBand g);

constexpr int kMaxClipVertices = 16;  // a triangle cut by 6 planes has at most 9 vertices

// Clips the convex polygon in[0..n) against the planes in `planes` and writes the result to out
// (capacity kMaxClipVertices); returns the vertex count (0 when nothing is left, else ≥ 3).
// A new vertex on an edge is always interpolated from the inside end towards the outside end,
// so two triangles sharing an edge get bit-identical new vertices there.
int clip_polygon(const Vertex* in, int n, uint32_t planes, GuardBand g, Vertex* out);

}  // namespace candela::raster
