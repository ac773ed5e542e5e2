// The memory estimate (render/memory.h): it grows with what a render allocates — pixels, samples
// of the rasterizer's framebuffer, a wide filter's tile aprons, triangles, photons — and a
// 32768 × 32768 path-traced frame is estimated at what its buffers take.
#include "candela/render/memory.h"

#include <gtest/gtest.h>

#include "support/test_scenes.h"

namespace candela::render {
namespace {

View view_of(int w, int h, int spp) {
    View v;
    v.width = w;
    v.height = h;
    v.spp = spp;
    return v;
}

TEST(Memory, TheFrameGrowsWithPixelsAndTheMethodsBuffers) {
    scene::Scene s;
    using F = Footprint::Frame;
    const Footprint path{F::kProgressive, true}, whitted{F::kOnePass, true}, raster{F::kRaster};
    const MemoryEstimate small = estimate_memory(s, {}, view_of(100, 100, 1), path, true);
    const MemoryEstimate big = estimate_memory(s, {}, view_of(1000, 100, 1), path, true);
    EXPECT_EQ(small.pixels, 10000u);
    EXPECT_EQ(big.frame_bytes, 10 * small.frame_bytes);
    // At least the sums, weights and the image's rgb: 28 bytes a pixel.
    EXPECT_GE(small.frame_bytes, 28u * 10000);
    EXPECT_GT(small.frame_bytes,
              estimate_memory(s, {}, view_of(100, 100, 1), whitted, true).frame_bytes);
    // The PNG writer's buffers come on top of an EXR's.
    EXPECT_GT(estimate_memory(s, {}, view_of(100, 100, 1), path, false).frame_bytes,
              small.frame_bytes);
    // The rasterizer keeps a colour and a depth per sample.
    const uint64_t r1 = estimate_memory(s, {}, view_of(100, 100, 1), raster, true).frame_bytes;
    const uint64_t r4 = estimate_memory(s, {}, view_of(100, 100, 4), raster, true).frame_bytes;
    EXPECT_EQ(r4 - r1, 3u * 20 * 10000);
    // A Gaussian's tile aprons.
    scene::Scene wide;
    wide.settings.path.filter = scene::FilterKind::kGaussian;
    wide.settings.path.filter_radius = 1.5f;
    EXPECT_GT(estimate_memory(wide, {}, view_of(100, 100, 1), path, true).frame_bytes,
              small.frame_bytes);
    // The largest --res: tens of GiB, never an overflow.
    const MemoryEstimate huge = estimate_memory(s, {}, view_of(32768, 32768, 1), path, false);
    EXPECT_EQ(huge.pixels, 32768ull * 32768ull);
    EXPECT_GT(huge.total(), 64ull << 30);
}

TEST(Memory, TheSceneGrowsWithTrianglesAndPhotons) {
    const scene::Scene box = testing::cornell_box_one_emitter(3);
    scene::Scene empty;
    using F = Footprint::Frame;
    const View v = view_of(10, 10, 1);
    const MemoryEstimate a = estimate_memory(box, {}, v, {F::kProgressive, true}, true);
    EXPECT_GT(a.scene_bytes,
              estimate_memory(empty, {}, v, {F::kProgressive, true}, true).scene_bytes);
    const MemoryEstimate photons = estimate_memory(box, {}, v, {F::kProgressive, true, true}, true);
    EXPECT_GT(photons.scene_bytes, a.scene_bytes);
}

TEST(Memory, BytesAreWrittenInBinaryUnits) {
    EXPECT_EQ(format_bytes(12), "12 bytes");
    EXPECT_EQ(format_bytes(1536), "1.50 KiB");
    EXPECT_EQ(format_bytes(512ull << 20), "512.0 MiB");
    EXPECT_EQ(format_bytes(3ull << 30), "3.00 GiB");
}

}  // namespace
}  // namespace candela::render
