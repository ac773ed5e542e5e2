// The memory budget of a render: the limit (`--max-memory SIZE`, default 75 % of the machine's
// memory) against render::estimate_memory's estimate, checked before anything large is allocated.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "candela/render/memory.h"

namespace candela::app {

// "4G", "512M", "1.5T", "64k", "1000000" (bytes): binary units (K = 1024), an optional "B" or
// "iB". Throws candela::Error naming `option` for anything else, or for 0.
uint64_t parse_size(const std::string& text, const std::string& option = "--max-memory");

struct MachineMemory {
    uint64_t physical = 0;   // sysconf(_SC_PHYS_PAGES) × page size
    uint64_t cgroup = 0;     // this process's cgroup limit (memory.max), 0 = none
    uint64_t available = 0;  // /proc/meminfo MemAvailable, 0 = unknown
    // The memory this process may use: the smaller of physical and the cgroup's limit.
    uint64_t usable() const { return cgroup && cgroup < physical ? cgroup : physical; }
};
MachineMemory machine_memory();

// The default limit: 75 % of the usable memory.
uint64_t default_memory_limit(const MachineMemory& m);

// Throws candela::Error (exit 2) when the estimate exceeds `limit` (unset: the default), giving
// the estimate, its parts and the machine's memory. `what` names the render ("--res 640x480").
void check_memory_budget(const render::MemoryEstimate& estimate, std::optional<uint64_t> limit,
                         const std::string& what);

}  // namespace candela::app
