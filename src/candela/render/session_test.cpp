// The session contract of render/session.h, checked for every method of the registry: views
// rendered by one prepared session are the images of fresh one-shot renders, bit for bit; passes
// split a frame's samples without changing a bit; a cancelled pass keeps the passes before it;
// later frames repeat no tessellation and no BVH build.
#include "candela/render/session.h"

#include <gtest/gtest.h>

#include <cstring>

#include "candela/accel/intersector.h"
#include "candela/app/methods.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/scene/tessellate.h"
#include "support/test_scenes.h"

namespace candela::render {
namespace {

bool same_bits(const film::Film& a, const film::Film& b) {
    return a.width == b.width && a.height == b.height && a.rgb.size() == b.rgb.size() &&
           !a.rgb.empty() &&
           std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(Vec3f)) == 0 &&
           a.depth.size() == b.depth.size() &&
           // A film without depth (photon, radiosity) has null data(): memcmp must not see it.
           (a.depth.empty() ||
            std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0);
}

// The Cornell box (an OBJ with an area light, quads and boxes: tessellation and a BVH for every
// method), small, with a few samples.
scene::Scene small_box() {
    scene::Scene s = testing::cornell_box_one_emitter(4);
    s.settings.width = 40;
    s.settings.height = 30;
    s.settings.spp = 4;
    s.settings.seed = 11;
    return s;
}

scene::Camera turned(const scene::Camera& c, float dx, float dy) {
    scene::Camera t = c;
    t.position = c.position + Vec3f(dx, dy, 0);
    return t;
}

View view_of(const scene::Scene& s, const scene::Camera& camera) {
    View v = scene_view(s, {});
    v.camera = camera;
    return v;
}

class EveryMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMethod, ViewsOfOneSessionAreFreshOneShotRenders) {
    const scene::Scene s = small_box();
    const std::unique_ptr<Method> method = app::make_method(GetParam());
    const std::unique_ptr<Session> session = method->prepare(s, {});
    const scene::Camera cams[] = {s.camera, turned(s.camera, 0.3f, 0.1f),
                                  turned(s.camera, -0.2f, -0.2f), s.camera};
    film::Frame frame;  // one accumulator for every view, as a viewer keeps one
    film::Film first;
    for (int i = 0; i < 4; ++i) {
        SCOPED_TRACE(i);
        render_frame(*session, view_of(s, cams[i]), frame);
        const film::Film got = frame.image();
        scene::Scene fresh = s;
        fresh.camera = cams[i];
        const film::Film want = app::make_method(GetParam())->render(fresh, {});
        EXPECT_TRUE(same_bits(got, want));
        if (i == 0) first = got;
        if (i > 0 && i < 3) {
            EXPECT_FALSE(same_bits(got, first)) << "the camera moved";
        }
        if (i == 3) {
            EXPECT_TRUE(same_bits(got, first)) << "view A again";
        }
    }
}

TEST_P(EveryMethod, LaterFramesTessellateAndBuildNothing) {
    const scene::Scene s = small_box();
    const int64_t tess0 = scene::tessellation_count(), builds0 = accel::build_count();
    const std::unique_ptr<Session> session = app::make_method(GetParam())->prepare(s, {});
    film::Frame frame;
    render_frame(*session, view_of(s, s.camera), frame);
    const int64_t tess1 = scene::tessellation_count(), builds1 = accel::build_count();
    // Each method prepares something: the rasterizer and radiosity tessellate, the ray tracers
    // build their structure (radiosity traces visibility through one too).
    EXPECT_GT((tess1 - tess0) + (builds1 - builds0), 0);
    for (int i = 0; i < 3; ++i)
        render_frame(*session, view_of(s, turned(s.camera, 0.1f * float(i), 0)), frame);
    EXPECT_EQ(scene::tessellation_count(), tess1);
    EXPECT_EQ(accel::build_count(), builds1);
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryMethod, ::testing::ValuesIn(app::method_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// Passes of 1 + 1 + 2 + 4 samples are one pass of 8, bit for bit, with the box filter (each
// sample its own pixel's) and with a Gaussian of radius 1.5 (samples reach neighbouring tiles),
// for both samplers, at 1 and 2 threads; and the frame says how many samples it holds.
TEST(PathSession, PassesSplitSamplesWithoutChangingABit) {
    for (scene::FilterKind filter : {scene::FilterKind::kBox, scene::FilterKind::kGaussian}) {
        for (scene::SamplerKind sampler :
             {scene::SamplerKind::kSobol, scene::SamplerKind::kIndependent}) {
            SCOPED_TRACE(::testing::Message() << int(filter) << " " << int(sampler));
            scene::Scene s = small_box();
            s.settings.path.filter = filter;
            s.settings.path.filter_radius = filter == scene::FilterKind::kBox ? 0.5f : 1.5f;
            s.settings.path.sampler = sampler;
            const std::unique_ptr<Method> method = app::make_method("path");
            const std::unique_ptr<Session> session = method->prepare(s, {});
            ASSERT_TRUE(session->progressive());
            View v = scene_view(s, {});
            v.spp = 8;
            film::Frame one, split;
            set_thread_count(1);
            session->render(v, 0, 8, one, nullptr);
            set_thread_count(2);
            for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {2, 4}, {4, 8}})
                session->render(v, a, b, split, nullptr);
            set_thread_count(0);
            EXPECT_EQ(one.samples, 8);
            EXPECT_EQ(split.samples, 8);
            EXPECT_TRUE(same_bits(one.image(), split.image()));
            // And other splits: 3 + 5, eight of 1.
            film::Frame odd, ones;
            session->render(v, 0, 3, odd, nullptr);
            session->render(v, 3, 8, odd, nullptr);
            for (int k = 0; k < 8; ++k) session->render(v, k, k + 1, ones, nullptr);
            EXPECT_TRUE(same_bits(one.image(), odd.image()));
            EXPECT_TRUE(same_bits(one.image(), ones.image()));
            // Fewer samples are a different image, so the comparison can fail.
            film::Frame four;
            session->render(v, 0, 4, four, nullptr);
            EXPECT_FALSE(same_bits(one.image(), four.image()));
        }
    }
}

// A pass cancelled part-way through (here after a third of its tiles) leaves the frame with the
// passes finished before it: the image of exactly that many samples.
TEST(PathSession, CancelledPassKeepsTheWholePassesBefore) {
    for (scene::FilterKind filter : {scene::FilterKind::kBox, scene::FilterKind::kMitchell}) {
        SCOPED_TRACE(int(filter));
        scene::Scene s = small_box();
        s.settings.path.filter = filter;
        s.settings.path.filter_radius = filter == scene::FilterKind::kBox ? 0.5f : 2.0f;
        const std::unique_ptr<Session> session = app::make_method("path")->prepare(s, {});
        View v = scene_view(s, {});
        v.spp = 8;
        film::Frame frame;
        session->render(v, 0, 1, frame, nullptr);
        session->render(v, 1, 2, frame, nullptr);
        const film::Film before = frame.image();
        const int64_t tiles = session->work(v, 1);
        Progress progress("test", session->work(v, 2), false);
        progress.set_observer([&](int64_t done) {
            if (done >= tiles / 3) request_cancel();
        });
        clear_cancel();
        session->render(v, 2, 4, frame, &progress);
        EXPECT_TRUE(cancelled());
        clear_cancel();
        EXPECT_EQ(frame.samples, 2);
        EXPECT_TRUE(same_bits(frame.image(), before));
        // The pass again, uncancelled, continues the frame as if nothing had happened.
        session->render(v, 2, 4, frame, nullptr);
        film::Frame fresh;
        session->render(v, 0, 4, fresh, nullptr);
        EXPECT_TRUE(same_bits(frame.image(), fresh.image()));
    }
}

// render_frame stops a cancelled frame after its whole passes too, at any method.
TEST(RenderFrame, CancelledFrameOfAOnePassMethodIsBlackOfItsSize) {
    const scene::Scene s = small_box();
    const std::unique_ptr<Session> session = app::make_method("whitted")->prepare(s, {});
    film::Frame frame;
    request_cancel();
    render_frame(*session, scene_view(s, {}), frame);
    clear_cancel();
    const film::Film f = frame.image();
    EXPECT_EQ(frame.samples, 0);
    ASSERT_EQ(f.rgb.size(), size_t(40 * 30));
    for (const Vec3f& c : f.rgb) EXPECT_EQ(c, Vec3f{});
}

}  // namespace
}  // namespace candela::render
