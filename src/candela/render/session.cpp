#include "candela/render/session.h"

#include <algorithm>
#include <chrono>

#include "candela/core/error.h"
#include "candela/core/progress.h"

namespace candela::render {

View scene_view(const scene::Scene& scene, const Settings& settings) {
    const scene::RenderSettings r = resolve(scene, settings);
    View v;
    v.camera = scene.camera;
    v.width = r.width;
    v.height = r.height;
    v.spp = r.spp;
    return v;
}

film::Film Method::render(const scene::Scene& scene, const Settings& settings) const {
    std::unique_ptr<Session> session = prepare(scene, settings);
    film::Frame frame;
    const scene::RenderSettings r = resolve(scene, settings);
    render_frame(*session, scene_view(scene, settings), frame, settings.progress,
                 r.path.time_limit_s);
    return frame.take_image();
}

void render_frame(Session& session, const View& view, film::Frame& frame, bool progress,
                  float time_limit_s, const std::string& label) {
    FrameLoop loop;
    loop.progress = progress;
    loop.time_limit_s = time_limit_s;
    loop.label = label;
    render_frame(session, view, frame, loop);
}

void render_frame(Session& session, const View& view, film::Frame& frame, const FrameLoop& loop) {
    const int spp = std::max(1, view.spp);
    int done = 0;
    if (loop.resume) {
        if (!session.progressive())
            throw Error("resume: only a progressive method (path, photon) continues a frame");
        if (frame.width != view.width || frame.height != view.height)
            throw Error("resume: the frame is " + std::to_string(frame.width) + "x" +
                        std::to_string(frame.height) + ", the view " + std::to_string(view.width) +
                        "x" + std::to_string(view.height));
        if (frame.samples < 0 || frame.samples > spp)
            throw Error("resume: the frame has " + std::to_string(frame.samples) +
                        " samples per pixel, more than the view's " + std::to_string(spp));
        done = frame.samples;
    } else {
        frame.reset(view.width, view.height);
    }
    Progress bar(loop.label, session.work(view, session.progressive() ? spp - done : 1),
                 loop.progress);
    const auto start = std::chrono::steady_clock::now();
    while (done < spp && !cancelled()) {
        // Passes of 1, 1, 2, 4, ... samples: the image after a pass is the image of exactly
        // that many spp. A one-pass session takes them all at once.
        const int end = session.progressive() ? std::min(spp, done + std::max(1, done)) : spp;
        session.render(view, done, end, frame, &bar);
        if (cancelled()) break;  // the frame keeps the passes finished before
        done = end;
        if (loop.after_pass) loop.after_pass(frame);
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (loop.time_limit_s > 0 && elapsed >= double(loop.time_limit_s)) break;
    }
    bar.finish();
}

}  // namespace candela::render
