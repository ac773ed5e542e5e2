#include "candela/render/session.h"

#include <algorithm>
#include <chrono>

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
    const int spp = std::max(1, view.spp);
    Progress bar(label, session.work(view, session.progressive() ? spp : 1), progress);
    const auto start = std::chrono::steady_clock::now();
    int done = 0;
    frame.reset(view.width, view.height);
    while (done < spp && !cancelled()) {
        // Passes of 1, 1, 2, 4, ... samples: the image after a pass is the image of exactly
        // that many spp. A one-pass session takes them all at once.
        const int end = session.progressive() ? std::min(spp, done + std::max(1, done)) : spp;
        session.render(view, done, end, frame, &bar);
        if (cancelled()) break;  // the frame keeps the passes finished before
        done = end;
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (time_limit_s > 0 && elapsed >= double(time_limit_s)) break;
    }
    bar.finish();
}

}  // namespace candela::render
