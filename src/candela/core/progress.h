// Progress reporting for long work: a bar with ETA on a terminal, nothing otherwise.
// Thread-safe: workers call advance() from any thread. Cancellation is cooperative: a SIGINT or
// SIGTERM handler (installed by the app, app/stop_signals.h) sets the flag, renderers poll
// cancelled() between tiles and return what they finished.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace candela {

class Progress {
public:
    // enabled = false makes every call a no-op except the counter (e.g. stderr is not a TTY).
    Progress(std::string label, int64_t total, bool enabled);
    ~Progress();
    void advance(int64_t n = 1);
    void finish();
    int64_t done() const { return done_.load(); }
    // Called with the new count after every advance, from the advancing thread (e.g. a test that
    // cancels a render part-way through a pass). Set it before the work starts.
    void set_observer(std::function<void(int64_t done)> observer) { observer_ = std::move(observer); }

    static bool stderr_is_terminal();

private:
    void draw(bool final_line);

    std::string label_;
    int64_t total_;
    bool enabled_;
    bool finished_ = false;
    std::atomic<int64_t> done_{0};
    std::function<void(int64_t)> observer_;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point last_draw_;
    std::mutex mutex_;
};

// Set from a signal handler; polled by long-running loops.
void request_cancel();
void clear_cancel();
bool cancelled();

}  // namespace candela
