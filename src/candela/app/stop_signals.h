// SIGINT (Ctrl-C) and SIGTERM (what a cluster scheduler sends when it preempts a job) stop a
// long command cleanly: while a StopSignals lives, either one requests cancellation (core/
// progress.h) instead of killing the process, so the command finishes its whole passes, writes
// them, and exits with 128 + the signal's number (130, 143), as a shell reports a process killed
// by it.
#pragma once

#include <memory>

namespace candela::app {

class StopSignals {
public:
    StopSignals();   // clears the cancel flag and installs the handlers
    ~StopSignals();  // restores the previous handlers
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

    // The signal that stopped the command, 0 if none.
    static int received();
    // 128 + received(), or 0.
    static int exit_status();
    // "SIGINT", "SIGTERM", or "" if none.
    static const char* name();

private:
    struct Saved;
    std::unique_ptr<Saved> saved_;
};

}  // namespace candela::app
