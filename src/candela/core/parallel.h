// Parallel loops over tiles with oneTBB. The thread count comes from a global task arena that the
// app sets from --threads; results never depend on it (work is partitioned by index, not by thread).
#pragma once

#include <cstdint>
#include <functional>

namespace candela {

// 0 = all cores.
void set_thread_count(int n);
int thread_count();

// Calls body(i) for i in [0, n), in parallel, each index exactly once.
void parallel_for(int64_t n, const std::function<void(int64_t)>& body);

}  // namespace candela
