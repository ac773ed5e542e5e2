// Checkpoints (render/checkpoint.h): the bytes read back are the frame that was written; a bad
// or truncated file is an error with its byte offset, never a crash; and a render stopped at any
// point — after any pass, or part-way through one — saved, read back into a fresh session and
// resumed ends with the bits of an uninterrupted render, with the box filter and a Gaussian, at
// one and at two threads.
#include "candela/render/checkpoint.h"

#include <gtest/gtest.h>

#include <cstring>

#include "candela/app/methods.h"
#include "candela/core/error.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"
#include "candela/film/tiles.h"
#include "support/test_scenes.h"

namespace candela::render {
namespace {

template <class V>
bool same_bits(const V& a, const V& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

bool same_frame(const film::Frame& a, const film::Frame& b) {
    return a.width == b.width && a.height == b.height && a.samples == b.samples &&
           same_bits(a.sum, b.sum) && same_bits(a.weight, b.weight) &&
           same_bits(a.film.rgb, b.film.rgb) && same_bits(a.film.depth, b.film.depth) &&
           same_bits(a.film.normal, b.film.normal) && same_bits(a.film.albedo, b.film.albedo) &&
           same_bits(a.film.spp, b.film.spp);
}

film::Frame some_frame() {
    film::Frame f;
    f.reset(3, 2);
    f.samples = 4;
    for (int i = 0; i < 6; ++i) {
        f.sum.push_back(Vec3f(float(i), 0.5f * float(i), -1.0f / float(i + 1)));
        f.weight.push_back(float(i) + 0.25f);
        f.film.depth.push_back(i == 2 ? INFINITY : float(i));
        f.film.normal.push_back(Vec3f(0, 1, float(i)));
        f.film.albedo.push_back(Vec3f(0.1f * float(i)));
    }
    return f;
}

TEST(Checkpoint, BytesReadBackAreTheFrame) {
    const film::Frame f = some_frame();
    const std::vector<uint8_t> bytes = encode_checkpoint("method=path\nspp=8\n", f);
    const Checkpoint c = decode_checkpoint(bytes, "ck");
    EXPECT_EQ(c.identity, "method=path\nspp=8\n");
    EXPECT_TRUE(same_frame(c.frame, f));
    EXPECT_TRUE(c.frame.film.rgb.empty());  // a channel the frame did not keep stays empty
}

// Every prefix of a checkpoint is refused with the offset where it ends, as is the file with any
// one byte changed (a field out of range, or else the checksum), and one with bytes after it.
TEST(Checkpoint, TruncatedOrDamagedFilesAreErrorsWithTheirByteOffset) {
    const std::vector<uint8_t> bytes = encode_checkpoint("spp=8\n", some_frame());
    for (size_t n = 0; n < bytes.size(); ++n) {
        const std::vector<uint8_t> part(bytes.begin(), bytes.begin() + long(n));
        try {
            decode_checkpoint(part, "ck.bin");
            ADD_FAILURE() << "a prefix of " << n << " bytes was accepted";
        } catch (const Error& e) {
            const std::string m = e.what();
            EXPECT_EQ(m.rfind("ck.bin: byte ", 0), 0u) << m;
            EXPECT_NE(m.find("truncated"), std::string::npos) << n << ": " << m;
        }
    }
    for (size_t i = 0; i < bytes.size(); ++i) {
        std::vector<uint8_t> bad = bytes;
        bad[i] ^= 0x5a;
        EXPECT_THROW(decode_checkpoint(bad, "ck.bin"), Error) << "byte " << i;
    }
    std::vector<uint8_t> longer = bytes;
    longer.push_back(0);
    EXPECT_THROW(decode_checkpoint(longer, "ck.bin"), Error);
    std::vector<uint8_t> other = bytes;
    std::memcpy(other.data(), "GIF89a..", 8);
    try {
        decode_checkpoint(other, "x.gif");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("x.gif: byte 0: not a Candela checkpoint"),
                  std::string::npos)
            << e.what();
    }
}

// A frame whose size field claims 32768 × 32768 pixels in a file of a few hundred bytes is
// refused at the channel's size, before anything of that size is allocated.
TEST(Checkpoint, SizesAreCheckedAgainstTheFile) {
    std::vector<uint8_t> bytes = encode_checkpoint("", some_frame());
    const size_t at_width = 8 + 4 + 8;
    const int32_t huge = 32768;
    std::memcpy(bytes.data() + at_width, &huge, 4);
    std::memcpy(bytes.data() + at_width + 4, &huge, 4);
    try {
        decode_checkpoint(bytes, "ck");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("pixels (0 or 32768x32768"), std::string::npos)
            << e.what();
    }
}

scene::Scene small_box(scene::FilterKind filter) {
    scene::Scene s = testing::cornell_box_one_emitter(3);
    s.settings.width = 40;
    s.settings.height = 30;
    s.settings.spp = 8;
    s.settings.seed = 5;
    s.settings.path.filter = filter;
    s.settings.path.filter_radius = filter == scene::FilterKind::kBox ? 0.5f : 1.5f;
    return s;
}

// A session that requests cancellation once `at` units of a pass's work are done (a tile each),
// as Ctrl-C or SIGTERM would part-way through the pass.
class StoppingSession final : public Session {
public:
    StoppingSession(Session& inner, int pass, int64_t at) : inner_(inner), pass_(pass), at_(at) {}
    bool progressive() const override { return inner_.progressive(); }
    int64_t work(const View& v, int samples) const override { return inner_.work(v, samples); }
    void render(const View& v, int first, int end, film::Frame& frame, Progress* p) override {
        if (passes_++ == pass_ && p) {
            const int64_t start = p->done();
            p->set_observer([this, start](int64_t done) {
                if (done - start >= at_) request_cancel();
            });
        }
        inner_.render(v, first, end, frame, p);
    }

private:
    Session& inner_;
    int pass_;
    int64_t at_;
    int passes_ = 0;
};

struct ResumeCase {
    scene::FilterKind filter;
    int threads;
};

class Resume : public ::testing::TestWithParam<ResumeCase> {
protected:
    void TearDown() override {
        set_thread_count(0);
        clear_cancel();
    }
};

TEST_P(Resume, AStoppedAndResumedRenderIsTheUninterruptedOne) {
    set_thread_count(GetParam().threads);
    const scene::Scene s = small_box(GetParam().filter);
    const std::unique_ptr<Method> method = app::make_method("path");
    const View view = scene_view(s, {});
    const std::string identity = render_identity("path", s, {}, scene_digest(s));

    film::Frame whole;
    clear_cancel();
    render_frame(*method->prepare(s, {}), view, whole, FrameLoop{});
    ASSERT_EQ(whole.samples, 8);
    const film::Film expected = whole.image();

    // Stopped after each whole pass (1, 2, 4 samples), and part-way through each pass.
    struct Stop {
        int pass;    // the pass during which to stop (0-based)
        int64_t at;  // after this many tiles of it; 0 = before it starts (after pass - 1)
    };
    const int64_t tiles = film::TileGrid(view.width, view.height).count();
    std::vector<Stop> stops;
    for (int pass = 0; pass < 4; ++pass) {
        stops.push_back({pass, 0});
        stops.push_back({pass, tiles / 2});
    }
    for (const Stop& stop : stops) {
        SCOPED_TRACE("pass " + std::to_string(stop.pass) + ", tile " + std::to_string(stop.at));
        std::unique_ptr<Session> first = method->prepare(s, {});
        FrameLoop loop;
        int passes = 0;
        std::vector<uint8_t> saved;
        loop.after_pass = [&](const film::Frame& f) {
            // A checkpoint after every pass, as --checkpoint-every 0 writes.
            saved = encode_checkpoint(identity, f);
            if (++passes == stop.pass && stop.at == 0) request_cancel();
        };
        clear_cancel();
        if (stop.pass == 0 && stop.at == 0) request_cancel();  // before the first pass
        film::Frame frame;
        StoppingSession stopping(*first, stop.pass, stop.at > 0 ? stop.at : INT64_MAX);
        render_frame(stopping, view, frame, loop);
        ASSERT_TRUE(cancelled());
        // What the process would write at the stop: the frame as it stands.
        const std::vector<uint8_t> at_stop = encode_checkpoint(identity, frame);
        EXPECT_LT(frame.samples, 8);
        if (!saved.empty()) {
            EXPECT_EQ(saved, at_stop);  // a cancelled pass changes nothing
        }

        // A new process: a fresh session, the frame read back from the bytes.
        clear_cancel();
        Checkpoint c = decode_checkpoint(at_stop, "ck");
        check_identity(c.identity, identity, "ck");
        FrameLoop again;
        again.resume = true;
        render_frame(*method->prepare(s, {}), view, c.frame, again);
        ASSERT_EQ(c.frame.samples, 8);
        EXPECT_TRUE(same_frame(c.frame, whole));
        const film::Film got = c.frame.image();
        EXPECT_TRUE(same_bits(got.rgb, expected.rgb));
        EXPECT_TRUE(same_bits(got.spp, expected.spp));
    }
}

INSTANTIATE_TEST_SUITE_P(FiltersAndThreads, Resume,
                         ::testing::Values(ResumeCase{scene::FilterKind::kBox, 1},
                                           ResumeCase{scene::FilterKind::kBox, 2},
                                           ResumeCase{scene::FilterKind::kGaussian, 1},
                                           ResumeCase{scene::FilterKind::kGaussian, 2}),
                         [](const auto& info) {
                             return std::string(info.param.filter == scene::FilterKind::kBox
                                                    ? "Box"
                                                    : "Gaussian") +
                                    std::to_string(info.param.threads) + "Threads";
                         });

// The photon method's passes resume too (its photon maps are traced again, identically, by the
// new session's prepare).
TEST(Checkpoint, PhotonMappingResumes) {
    scene::Scene s = small_box(scene::FilterKind::kBox);
    s.settings.spp = 4;
    s.settings.photon.photons = 5000;
    s.settings.photon.caustic_photons = 5000;
    s.settings.photon.gather_rays = 4;
    const std::unique_ptr<Method> method = app::make_method("photon");
    const View view = scene_view(s, {});
    clear_cancel();
    film::Frame whole;
    render_frame(*method->prepare(s, {}), view, whole, FrameLoop{});
    film::Frame part;
    FrameLoop loop;
    loop.after_pass = [](const film::Frame& f) {
        if (f.samples == 2) request_cancel();
    };
    render_frame(*method->prepare(s, {}), view, part, loop);
    ASSERT_EQ(part.samples, 2);
    clear_cancel();
    Checkpoint c = decode_checkpoint(encode_checkpoint("", part), "ck");
    FrameLoop again;
    again.resume = true;
    render_frame(*method->prepare(s, {}), view, c.frame, again);
    EXPECT_TRUE(same_frame(c.frame, whole));
}

// A one-pass method does not resume; a frame of another size or with more samples is refused.
TEST(Checkpoint, ResumeRefusesWhatItCannotContinue) {
    scene::Scene s = small_box(scene::FilterKind::kBox);
    const View view = scene_view(s, {});
    film::Frame f;
    f.reset(view.width, view.height);
    FrameLoop loop;
    loop.resume = true;
    EXPECT_THROW(render_frame(*app::make_method("whitted")->prepare(s, {}), view, f, loop), Error);
    const std::unique_ptr<Session> path = app::make_method("path")->prepare(s, {});
    film::Frame other;
    other.reset(view.width + 1, view.height);
    EXPECT_THROW(render_frame(*path, view, other, loop), Error);
    f.samples = 9;
    EXPECT_THROW(render_frame(*path, view, f, loop), Error);
}

TEST(Checkpoint, IdentityNamesTheSettingThatDiffers) {
    const scene::Scene s = small_box(scene::FilterKind::kBox);
    const std::string digest = scene_digest(s);
    const std::string a = render_identity("path", s, {}, digest);
    Settings more;
    more.spp = 16;
    try {
        check_identity(a, render_identity("path", s, more, digest), "ck");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("ck: the checkpoint is of spp=8, this render asks for "
                                             "spp=16"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW(check_identity(a, render_identity("photon", s, {}, digest), "ck"), Error);
    Settings seeded;
    seeded.seed = 6;
    EXPECT_THROW(check_identity(a, render_identity("path", s, seeded, digest), "ck"), Error);
    // Threads and time limits do not change the image, so they are not part of it.
    Settings timed;
    timed.time_limit_s = 3;
    EXPECT_NO_THROW(check_identity(a, render_identity("path", s, timed, digest), "ck"));
    // The scene's data: one vertex moved, one material darker, the camera turned.
    scene::Scene moved = s;
    moved.meshes.at(0).positions.at(0).x += 1e-3f;
    EXPECT_NE(scene_digest(moved), digest);
    scene::Scene darker = s;
    darker.materials.at(0).kd = darker.materials.at(0).kd * 0.5f;
    EXPECT_NE(scene_digest(darker), digest);
    scene::Scene turned = s;
    turned.camera.fov_y_deg += 1;
    EXPECT_NE(scene_digest(turned), digest);
    EXPECT_EQ(scene_digest(s), digest);
    EXPECT_NE(scene_digest(s, "file bytes"), digest);
}

}  // namespace
}  // namespace candela::render
