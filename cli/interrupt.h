#pragma once
// Ctrl-C and SIGTERM: the first signal only sets a flag, so the work in progress (a frame being
// written, a planner round) finishes cleanly and the long loops stop at their next check; a
// second signal exits at once. flypath exits with kExitInterrupted after a signal.
#include <string>

namespace flypath::cli {

// 128 + SIGINT, what shells report for Ctrl-C; used for SIGTERM too so that scripts test one code.
constexpr int kExitInterrupted = 130;

// Installs the SIGINT and SIGTERM handlers. Call once at startup.
void installInterruptHandlers();

// The signal that arrived (SIGINT or SIGTERM), or 0.
int interruptSignal();
inline bool interrupted() { return interruptSignal() != 0; }

// Thrown by the long loops when a signal arrived; main prints it and exits kExitInterrupted.
struct Interrupted {
    int signal = 0;
    std::string aftermath;  // what was kept, e.g. "complete frames are kept, run again to resume"
    // "interrupted (SIGTERM); complete frames are kept, run again to resume"
    std::string message() const;
};

// Throws Interrupted{signal, aftermath} when a signal arrived.
void throwIfInterrupted(const std::string& aftermath);

}  // namespace flypath::cli
