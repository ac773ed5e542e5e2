#include "candela/app/stop_signals.h"

#include <csignal>

#include "candela/core/progress.h"

namespace candela::app {

namespace {

volatile std::sig_atomic_t g_signal = 0;

// Async-signal-safe: an atomic flag store each (request_cancel sets a std::atomic<bool>).
extern "C" void on_stop_signal(int sig) {
    if (g_signal == 0) g_signal = sig;
    request_cancel();
}

}  // namespace

struct StopSignals::Saved {
    struct sigaction interrupt {
    }, terminate{};
};

StopSignals::StopSignals() : saved_(std::make_unique<Saved>()) {
    g_signal = 0;
    clear_cancel();
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, &saved_->interrupt);
    sigaction(SIGTERM, &sa, &saved_->terminate);
}

StopSignals::~StopSignals() {
    sigaction(SIGINT, &saved_->interrupt, nullptr);
    sigaction(SIGTERM, &saved_->terminate, nullptr);
}

int StopSignals::received() { return g_signal; }

int StopSignals::exit_status() { return g_signal ? 128 + g_signal : 0; }

const char* StopSignals::name() {
    switch (g_signal) {
        case SIGINT:
            return "SIGINT";
        case SIGTERM:
            return "SIGTERM";
        default:
            return "";
    }
}

}  // namespace candela::app
