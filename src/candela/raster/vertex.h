// A vertex as the rasterizer's lower layer receives it: already transformed to clip space, with
// every attribute a fixed-function GL pipeline interpolates. Eye space is GL's: right-handed, the
// eye at the origin looking down −z. Colours are the lit, clamped vertex colours (front and back
// face, as GL computes both under two-sided lighting); eye_pos/eye_normal feed per-pixel (Phong)
// lighting; `fog` is the fog coordinate |z_eye| (per-fragment fog) or the fog factor itself
// (per-vertex fog), see RasterState::fog_per_vertex.
#pragma once

#include "candela/core/math.h"

namespace candela::raster {

struct Vertex {
    Vec4f clip;  // clip-space position (before the perspective divide)
    Vec4f color[2] = {{1, 1, 1, 1}, {1, 1, 1, 1}};  // [0] front, [1] back
    Vec3f eye_pos;
    Vec3f eye_normal;
    Vec2f uv;  // texcoord, (0,0) = bottom-left of the texture
    float fog = 0;
};

// Linear blend of every attribute (clipping interpolates in clip space, before the divide, so the
// result is the correct point of the primitive).
inline Vertex lerp(const Vertex& a, const Vertex& b, float t) {
    Vertex r;
    r.clip = a.clip + (b.clip - a.clip) * t;
    for (int f = 0; f < 2; ++f) r.color[f] = a.color[f] + (b.color[f] - a.color[f]) * t;
    r.eye_pos = a.eye_pos + (b.eye_pos - a.eye_pos) * t;
    r.eye_normal = a.eye_normal + (b.eye_normal - a.eye_normal) * t;
    r.uv = a.uv + (b.uv - a.uv) * t;
    r.fog = a.fog + (b.fog - a.fog) * t;
    return r;
}

}  // namespace candela::raster
