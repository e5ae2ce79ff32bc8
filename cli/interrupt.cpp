#include "interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>

namespace flypath::cli {

namespace {

// Lock-free, so reading and writing it from a signal handler is safe.
std::atomic<int> receivedSignal{0};
static_assert(std::atomic<int>::is_always_lock_free);

void onInterrupt(int signal) {
    int expected = 0;
    if (receivedSignal.compare_exchange_strong(expected, signal)) return;
    // Second signal: the user does not want to wait for the current frame or round.
    constexpr char kMessage[] = "flypath: interrupted again, exiting now\n";
    [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(kExitInterrupted);
}

const char* signalName(int signal) {
    return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "signal";
}

}  // namespace

void installInterruptHandlers() {
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    // Restarted system calls keep reads, writes and waits working while the flag is pending.
    action.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &action, nullptr);
    ::sigaction(SIGTERM, &action, nullptr);
}

int interruptSignal() { return receivedSignal.load(std::memory_order_relaxed); }

std::string Interrupted::message() const {
    std::string text = std::string("interrupted (") + signalName(signal) + ")";
    if (!aftermath.empty()) text += "; " + aftermath;
    return text;
}

void throwIfInterrupted(const std::string& aftermath) {
    if (const int signal = interruptSignal(); signal != 0) throw Interrupted{signal, aftermath};
}

}  // namespace flypath::cli
