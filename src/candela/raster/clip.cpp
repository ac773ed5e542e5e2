#include "candela/raster/clip.h"

#include <algorithm>
#include <cmath>

namespace candela::raster {

GuardBand guard_band_for(int width, int height, float margin_px) {
    // Window x = (ndc + 1)·W/2, so |ndc| ≤ 1 + 2·margin/W keeps x within margin of the viewport.
    return {1.0f + 2.0f * margin_px / static_cast<float>(std::max(width, 1)),
            1.0f + 2.0f * margin_px / static_cast<float>(std::max(height, 1))};
}

float clip_distance(Vec4f p, uint32_t plane, GuardBand g) {
    switch (plane) {
        case kClipNear:
            return p.z + p.w;
        case kClipFar:
            return p.w - p.z;
        case kClipLeft:
            return p.x + g.x * p.w;
        case kClipRight:
            return g.x * p.w - p.x;
        case kClipBottom:
            return p.y + g.y * p.w;
        case kClipTop:
            return g.y * p.w - p.y;
        default:
            return 0;
    }
}

uint32_t outcode(Vec4f p, GuardBand g) {
    if (!std::isfinite(p.x + p.y + p.z + p.w)) return kClipAll;  // rejected by every plane
    uint32_t c = 0;
    if (p.z < -p.w) c |= kClipNear;
    if (p.z > p.w) c |= kClipFar;
    if (p.x < -g.x * p.w) c |= kClipLeft;
    if (p.x > g.x * p.w) c |= kClipRight;
    if (p.y < -g.y * p.w) c |= kClipBottom;
    if (p.y > g.y * p.w) c |= kClipTop;
    // w ≤ 0 is behind the eye; the near plane alone catches it for perspective projections.
    if (!(p.w > 0)) c |= kClipNear;
    return c;
}

int clip_polygon(const Vertex* in, int n, uint32_t planes, GuardBand g, Vertex* out) {
    Vertex buf[2][kMaxClipVertices];
    const Vertex* src = in;
    int count = n;
    int which = 0;
    for (uint32_t plane = 1; plane <= kClipTop; plane <<= 1) {
        if (!(planes & plane) || count == 0) continue;
        Vertex* dst = buf[which];
        int m = 0;
        for (int i = 0; i < count; ++i) {
            const Vertex& a = src[i];
            const Vertex& b = src[(i + 1) % count];
            float da = clip_distance(a.clip, plane, g);
            float db = clip_distance(b.clip, plane, g);
            bool ain = da >= 0, bin = db >= 0;
            if (ain && m < kMaxClipVertices) dst[m++] = a;
            if (ain != bin && m < kMaxClipVertices) {
                // Interpolate from the inside end so a shared edge yields the same point twice.
                if (ain)
                    dst[m++] = lerp(a, b, da / (da - db));
                else
                    dst[m++] = lerp(b, a, db / (db - da));
            }
        }
        count = m;
        src = dst;
        which ^= 1;
    }
    if (count < 3) return 0;
    std::copy(src, src + count, out);
    return count;
}

}  // namespace candela::raster
