#include "candela/core/error.h"

#include <atomic>

#include "candela/core/excerpt.h"

namespace candela {

namespace {
std::atomic<WarningSink> g_sink{nullptr};
}

// Out of line and built with append(): GCC 12 reports a false -Wrestrict (GCC bug 105329) for
// the inlined `s += ":" + std::to_string(n)` form.
std::string Error::format(const std::string& file, int line, int column, const std::string& msg) {
    std::string s = file;
    if (line > 0) s.append(":").append(std::to_string(line));
    if (line > 0 && column > 0) s.append(":").append(std::to_string(column));
    if (!s.empty()) s.append(": ");
    return s.append(msg);
}

std::string excerpt(std::string_view text, size_t max_chars) {
    if (text.size() <= max_chars) return std::string(text);
    size_t n = max_chars > 3 ? max_chars - 3 : 0;
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;  // a lead byte
    return std::string(text.substr(0, n)) + "... (" + std::to_string(text.size()) + " bytes)";
}

void set_warning_sink(WarningSink sink) { g_sink.store(sink); }

void warn(const std::string& message) {
    if (WarningSink s = g_sink.load()) s(message);
}

}  // namespace candela
