// The session seam every method implements (DESIGN.md, "Data flow"). A Method prepares a scene
// once — the view-independent work: tessellation, acceleration structures, light tables, the
// radiosity solution — into a Session; the session renders views (a camera and an image size)
// into a film accumulator (film/frame.h), one pass of samples at a time. `candela render` is a
// session with one view; a viewer, a turntable or distributed ranks keep one session for many
// frames or passes.
//
// The contract, which the session tests check for every method:
//   - a session renders view A, then B, then A again: both images of A are the same, bit for bit,
//     and the same as a fresh one-shot render of A;
//   - passes are deterministic by (seed, pixel, sample, dimension): for a progressive session
//     passes of 1 + 1 + 2 + 4 samples give the bits of one pass of 8; a one-pass session renders
//     all of a frame's samples in its first pass, and later passes add nothing;
//   - a pass polls cancelled() (core/progress.h) between tiles; a cancelled pass leaves the frame
//     as it was, so what is kept is whole passes;
//   - a frame after the first repeats none of the view-independent work (tessellation and BVH
//     builds are counted: scene::tessellation_count(), accel::build_count()).
// A session is not thread-safe (it keeps scratch buffers between frames); its passes run on all
// threads.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "candela/film/frame.h"
#include "candela/render/settings.h"
#include "candela/scene/scene.h"

namespace candela {
class Progress;
}

namespace candela::render {

// What one frame shows: a camera, the image size and the frame's samples per pixel (the strata
// its samples are spread over; passes add parts of them).
struct View {
    scene::Camera camera;
    int width = 1, height = 1;
    int spp = 1;
};

// The scene's own view, with settings' overrides (resolve()).
View scene_view(const scene::Scene& scene, const Settings& settings);

class Session {
public:
    virtual ~Session() = default;

    // Whether passes may split a frame's samples (the path tracer). A one-pass session renders
    // the whole frame in the pass that starts at sample 0.
    virtual bool progressive() const { return false; }

    // Progress units of one pass of `samples` samples per pixel, for the bar (Progress).
    virtual int64_t work(const View& view, int samples) const = 0;

    // Adds samples [first, end) of every pixel of `view` to `frame`; first == 0 starts the frame
    // (frame.reset). Honours cancelled() between tiles. `progress` may be null.
    virtual void render(const View& view, int first, int end, film::Frame& frame,
                        Progress* progress) = 0;
};

class Method {
public:
    virtual ~Method() = default;

    // The view-independent work, once: the returned session renders any view of `scene` (which
    // must outlive it) with `settings` (copied). Throws candela::Error for options the method
    // cannot honour.
    virtual std::unique_ptr<Session> prepare(const scene::Scene& scene,
                                             const Settings& settings) const = 0;

    // One frame from scratch: prepare, then render_frame of the scene's view.
    film::Film render(const scene::Scene& scene, const Settings& settings = {}) const;
};

// The method of a session type whose constructor does the preparing: prepare() is
// std::make_unique<S>(scene, settings, options).
template <class S, class Options>
class SessionMethod final : public Method {
public:
    explicit SessionMethod(Options options) : options_(std::move(options)) {}
    std::unique_ptr<Session> prepare(const scene::Scene& scene,
                                     const Settings& settings) const override {
        return std::make_unique<S>(scene, settings, options_);
    }

private:
    Options options_;
};

// How render_frame runs a frame's passes.
struct FrameLoop {
    bool progress = false;   // draw one progress bar labelled `label`
    float time_limit_s = 0;  // > 0: stop after the pass that crosses it
    std::string label = "render";
    // The frame holds the finished passes of an earlier run of this view (a checkpoint,
    // render/checkpoint.h): go on after its frame.samples instead of starting over. Only a
    // progressive session resumes; the frame must be of the view's size with at most view.spp
    // samples (else candela::Error).
    bool resume = false;
    // Called after every finished pass, with the frame as it stands (e.g. to save a checkpoint);
    // not after a cancelled pass.
    std::function<void(const film::Frame&)> after_pass;
};

// Renders `view` into `frame` in passes of 1, 1, 2, 4, ... samples up to view.spp (one pass for
// a one-pass session), so that the frame after k passes is the image of that many spp; stops
// after the pass that crosses loop.time_limit_s, or when cancelled, keeping the finished passes.
// The next pass depends only on the samples done, so a resumed frame takes the passes an
// uninterrupted one would have taken and ends with the same bits.
void render_frame(Session& session, const View& view, film::Frame& frame, const FrameLoop& loop);
void render_frame(Session& session, const View& view, film::Frame& frame, bool progress = false,
                  float time_limit_s = 0, const std::string& label = "render");

}  // namespace candela::render
