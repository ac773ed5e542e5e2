// The Dear ImGui panel of `candela view` (Tab or F1 shows and hides it; docs/viewer.md) and the
// help overlay (h). Scene edits go through ViewScene, which counts them (version()); what the
// viewer itself holds — the method, samples per pixel, exposure, tone map, the light-drag mode —
// is in ViewControls. Call between ImGui::NewFrame and ImGui::Render.
#pragma once

#include <string>

#include "candela/app/view_scene.h"
#include "candela/film/film.h"

namespace candela::app {

struct ViewControls {
    std::string method;
    int target_spp = 1;          // the still picture's samples per pixel
    float exposure = 1;
    film::ToneMap tonemap = film::ToneMap::kClamp;
    bool light_drag = false;     // l: the left drag turns the selected light, not the camera
    int light = 0;               // the light and material the panel edits
    int material = 0;
    bool panel = false;          // Tab / F1
    bool help = false;           // h
};

// What the panel shows of the last frames.
struct ViewFigures {
    double frame_ms = 0;      // the last frame's render time
    double fps = 0;           // frames shown per second, over the last second
    double rays_per_s = 0;    // camera rays per second of the last ray-traced pass (0: raster)
    int spp = 0;              // samples per pixel in the picture so far
    double seconds = 0;       // since the picture started
    int preview_scale = 1;    // > 1: the moving picture is rendered at 1/scale resolution
};

struct PanelResult {
    bool restart = false;  // the method or spp changed: start the picture over
    bool retone = false;   // exposure or tone map changed: tone-map the frame again
};

PanelResult draw_panel(ViewScene& view, ViewControls& controls, const ViewFigures& figures);
void draw_help_overlay(const char* help);

// The tone maps by name, in the order of film::ToneMap.
extern const char* const kToneMapNames[4];

}  // namespace candela::app
