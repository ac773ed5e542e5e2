// The one registry of methods: every name `candela render -m` and a scene's render.method accept,
// with its description. Adding a method is one line in methods.cpp.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "candela/render/memory.h"
#include "candela/render/session.h"

namespace candela::app {

struct MethodInfo {
    std::string name;
    std::string description;
};

const std::vector<MethodInfo>& methods();
std::vector<std::string> method_names();

// Throws candela::Error listing the known names when `name` is unknown.
std::unique_ptr<render::Method> make_method(const std::string& name);
// What the method's frames and prepared scene hold, for the memory estimate (render/memory.h).
render::Footprint method_footprint(const std::string& name);

// The typed options of render::Settings from their command-line spellings; each throws
// candela::Error naming the option and the accepted values.
// --res "WxH": width and height in [1, 32768].
void parse_resolution(const std::string& s, int* width, int* height);
render::Aov parse_aov(const std::string& name);                 // --aov
scene::SamplerKind parse_sampler(const std::string& name);      // --sampler
accel::Kind parse_accel(const std::string& name);               // --accel
std::vector<int> parse_iterations(const std::string& list);     // --iterations 1,2,24,100

}  // namespace candela::app
