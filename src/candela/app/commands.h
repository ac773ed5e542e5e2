// The `candela` command line's subcommands. Each returns the process exit status:
// 0 success, 2 bad input (candela::Error), 130 interrupted (the partial image is still written).
#pragma once

#include <string>

namespace candela::app {

struct RenderArgs {
    std::string scene;
    std::string method;      // empty: the scene's
    std::string output;      // empty: out/<scene stem>-<method>.png
    std::string resolution;  // "WxH", empty: the scene's
    int spp = 0;
    int threads = 0;
    float exposure = -1;     // < 0: the scene's
    std::string tonemap;     // empty: the scene's
    std::string accel;       // ray-traced methods: bvh, grid, octree, embree, brute
    std::string aov;         // ray-traced methods: normal, depth, primitive, uv, cost
};

int render_command(const RenderArgs& args);
int info_command(const std::string& scene_path);

}  // namespace candela::app
