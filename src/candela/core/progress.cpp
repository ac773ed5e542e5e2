#include "candela/core/progress.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>

namespace candela {

namespace {
volatile std::sig_atomic_t g_cancel = 0;
}

void request_cancel() { g_cancel = 1; }
void clear_cancel() { g_cancel = 0; }
bool cancelled() { return g_cancel != 0; }

bool Progress::stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, int64_t total, bool enabled)
    : label_(std::move(label)), total_(total > 0 ? total : 1), enabled_(enabled) {
    start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

void Progress::advance(int64_t n) {
    const int64_t done = done_.fetch_add(n) + n;
    if (observer_) observer_(done);
    if (!enabled_) return;
    auto now = std::chrono::steady_clock::now();
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock() || now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    draw(false);
}

void Progress::finish() {
    if (!enabled_ || finished_) return;
    std::lock_guard lock(mutex_);
    finished_ = true;
    draw(true);
}

void Progress::draw(bool final_line) {
    double frac = std::min(1.0, static_cast<double>(done_.load()) / static_cast<double>(total_));
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
    constexpr int kWidth = 30;
    int filled = static_cast<int>(frac * kWidth);
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = 0;
    if (final_line) {
        std::fprintf(stderr, "\r%s [%s] %3.0f%% %.1fs        \n", label_.c_str(), bar, frac * 100, elapsed);
    } else {
        std::fprintf(stderr, "\r%s [%s] %3.0f%% ETA %.1fs   ", label_.c_str(), bar, frac * 100, eta);
    }
    std::fflush(stderr);
}

}  // namespace candela
