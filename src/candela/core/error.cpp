#include "candela/core/error.h"

#include <atomic>

namespace candela {

namespace {
std::atomic<WarningSink> g_sink{nullptr};
}

void set_warning_sink(WarningSink sink) { g_sink.store(sink); }

void warn(const std::string& message) {
    if (WarningSink s = g_sink.load()) s(message);
}

}  // namespace candela
