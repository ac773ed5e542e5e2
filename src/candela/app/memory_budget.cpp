#include "candela/app/memory_budget.h"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "candela/core/error.h"

namespace candela::app {

using render::format_bytes;

uint64_t parse_size(const std::string& text, const std::string& option) {
    const std::string message =
        option + " \"" + text + "\": expected a size such as 4G, 512M or 1.5T (bytes, K, M, G, T)";
    if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '.'))
        throw Error(message);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    std::string unit(end);
    for (char& c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
    if (unit.size() > 1 && (unit.substr(1) == "B" || unit.substr(1) == "IB")) unit.resize(1);
    double scale = 1;
    if (unit.empty() || unit == "B")
        scale = 1;
    else if (unit == "K")
        scale = 1024.0;
    else if (unit == "M")
        scale = 1024.0 * 1024;
    else if (unit == "G")
        scale = 1024.0 * 1024 * 1024;
    else if (unit == "T")
        scale = 1024.0 * 1024 * 1024 * 1024;
    else
        throw Error(message);
    const double bytes = v * scale;
    if (!std::isfinite(bytes) || bytes < 1 || bytes > 1.8e19) throw Error(message);
    return uint64_t(bytes);
}

namespace {

// The first number in `path`, 0 if the file is missing or says "max".
uint64_t read_number(const char* path) {
    std::ifstream in(path);
    std::string s;
    if (!(in >> s) || s.empty() || !std::isdigit(static_cast<unsigned char>(s[0]))) return 0;
    return std::strtoull(s.c_str(), nullptr, 10);
}

}  // namespace

MachineMemory machine_memory() {
    MachineMemory m;
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) m.physical = uint64_t(pages) * uint64_t(page);
    // cgroup v2, then v1 (whose "no limit" is a huge number: ignored when above physical).
    m.cgroup = read_number("/sys/fs/cgroup/memory.max");
    if (!m.cgroup) m.cgroup = read_number("/sys/fs/cgroup/memory/memory.limit_in_bytes");
    if (m.physical && m.cgroup >= m.physical) m.cgroup = 0;
    std::ifstream meminfo("/proc/meminfo");
    std::string line;
    while (std::getline(meminfo, line)) {
        if (line.rfind("MemAvailable:", 0) != 0) continue;
        std::istringstream in(line.substr(13));
        uint64_t kib = 0;
        if (in >> kib) m.available = kib * 1024;
    }
    return m;
}

uint64_t default_memory_limit(const MachineMemory& m) { return m.usable() / 4 * 3; }

void check_memory_budget(const render::MemoryEstimate& e, std::optional<uint64_t> limit,
                         const std::string& what) {
    const MachineMemory m = machine_memory();
    const bool by_default = !limit;
    const uint64_t max = limit ? *limit : default_memory_limit(m);
    if (max == 0 || e.total() <= max) return;  // 0: the machine's memory is unknown
    std::string machine = format_bytes(m.physical) + " of memory";
    if (m.cgroup) machine += ", " + format_bytes(m.cgroup) + " for this process (cgroup)";
    if (m.available) machine += ", " + format_bytes(m.available) + " available now";
    const std::string per_pixel = std::to_string(e.pixels ? e.frame_bytes / e.pixels : 0);
    const std::string frame = e.pixels == 0 ? std::string("")  // a bake: no frame
                                            : "frame " + format_bytes(e.frame_bytes) + ", " +
                                                  per_pixel + " bytes per pixel × " +
                                                  std::to_string(e.pixels) + " pixels; ";
    throw Error(what + ": the " + (e.pixels == 0 ? "solve" : "render") + " needs about " +
                format_bytes(e.total()) + " (" + frame + "scene " + format_bytes(e.scene_bytes) +
                (e.scene_detail.empty() ? "" : ", " + e.scene_detail) +
                "), more than the limit of " + format_bytes(max) +
                (by_default ? " (75 % of this machine's memory)" : " (--max-memory)") +
                "; this machine has " + machine + ". --max-memory SIZE (e.g. 4G) sets the limit");
}

}  // namespace candela::app
