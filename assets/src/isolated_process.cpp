#include "isolated_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <thread>

namespace flypath::isolation {
namespace {

using Clock = std::chrono::steady_clock;

// The child's result, sent last so the parent can drop it without moving the payload.
enum Outcome : unsigned char { kResult = 0, kFailure = 1, kOutOfMemory = 2 };
constexpr int kExitWriteFailed = 3;
constexpr int kExitOrphaned = 4;
// An importer that waits rather than computes (a lock that fork left held) is stopped after
// this many times its CPU-time limit in wall-clock time; a busy machine slows honest ones.
constexpr double kWallClockFactor = 4.0;

std::string errorText() { return std::strerror(errno); }

bool writeAll(int fd, const unsigned char* data, std::size_t size) {
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        data += n;
        size -= std::size_t(n);
    }
    return true;
}

void setLimit(int resource, rlim_t soft, rlim_t hard) {
    const rlimit limit{soft, hard};
    ::setrlimit(resource, &limit);
}

[[noreturn]] void runChild(int fd, const std::function<std::vector<unsigned char>()>& work,
                           const Limits& limits, std::uint64_t addressSpace, pid_t parent) {
    // Die with the parent, and not before it is there to read.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(kExitOrphaned);
    // The parent's other files (pipes to encoders, other children's pipes) stay the parent's.
    if (fd > 3) ::close_range(3, unsigned(fd) - 1, 0);
    ::close_range(unsigned(fd) + 1, UINT_MAX, 0);
    const auto cpu = rlim_t(std::ceil(std::max(limits.cpuSeconds, 1.0)));
    setLimit(RLIMIT_CPU, cpu, cpu + 2);  // SIGXCPU, then SIGKILL should it be caught
    setLimit(RLIMIT_CORE, 0, 0);         // a crash writes no core file of the whole program
    if (addressSpace > 0) setLimit(RLIMIT_AS, rlim_t(addressSpace), rlim_t(addressSpace));

    Outcome outcome = kResult;
    std::vector<unsigned char> payload;
    try {
        payload = work();
    } catch (const std::bad_alloc&) {
        outcome = kOutOfMemory;
        payload = {};
    } catch (const std::exception& exception) {
        outcome = kFailure;
        const char* what = exception.what();
        payload.assign(what, what + std::strlen(what));
    }
    const unsigned char last = outcome;
    const bool written = writeAll(fd, payload.data(), payload.size()) && writeAll(fd, &last, 1);
    ::_exit(written ? 0 : kExitWriteFailed);
}

// Reads until the end of the pipe or the deadline; false at the deadline.
bool readAll(int fd, Clock::time_point deadline, std::vector<unsigned char>& bytes) {
    constexpr std::size_t kChunk = 1 << 20;
    for (;;) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (left.count() <= 0) return false;
        pollfd wait{fd, POLLIN, 0};
        const int ready = ::poll(&wait, 1, int(std::min<long long>(left.count(), INT_MAX)));
        if (ready <= 0) continue;  // interrupted by a signal, or the time is up (checked above)
        const std::size_t used = bytes.size();
        bytes.resize(used + kChunk);
        const ssize_t n = ::read(fd, bytes.data() + used, kChunk);
        bytes.resize(used + std::size_t(std::max<ssize_t>(n, 0)));
        if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) return true;
    }
}

// Waits for the child, killing it once the deadline has passed: its status and resource use.
int reap(pid_t pid, Clock::time_point deadline, rusage& usage) {
    int status = 0;
    for (;;) {
        const bool late = Clock::now() >= deadline;
        if (late) ::kill(pid, SIGKILL);
        const pid_t done = ::wait4(pid, &status, late ? 0 : WNOHANG, &usage);
        if (done == pid) return status;
        if (done < 0 && errno != EINTR) return 0;
        if (!late) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

std::string seconds(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

std::string megabytes(std::uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

double cpuSecondsOf(const rusage& usage) {
    auto of = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
    return of(usage.ru_utime) + of(usage.ru_stime);
}

std::string signalDescription(int number) {
    const char* abbreviation = ::sigabbrev_np(number);
    return (abbreviation != nullptr ? "SIG" + std::string(abbreviation)
                                    : "signal " + std::to_string(number)) +
           ", " + ::strsignal(number);
}

// The current size of this process's address space (what a forked child starts with).
std::uint64_t addressSpaceBytes() {
    std::ifstream statm("/proc/self/statm");
    std::uint64_t pages = 0;
    statm >> pages;
    return pages * std::uint64_t(::sysconf(_SC_PAGESIZE));
}

Error failure(std::string what) { return Error::badInput(std::move(what)); }

Expected<std::vector<unsigned char>> outcomeOf(int status, const rusage& usage, bool timedOut,
                                               std::vector<unsigned char> bytes,
                                               const Limits& limits, std::uint64_t budget) {
    const std::string cpuLimit =
        "the limit " + limits.secondsName + " (" + seconds(limits.cpuSeconds) + ")";
    if (timedOut) {
        if (limits.wallSeconds > 0) {
            return failure("it ran for more than " + seconds(limits.wallSeconds) +
                           " s and was stopped");
        }
        return failure("it ran for more than " + seconds(kWallClockFactor * limits.cpuSeconds) +
                       " s (" + seconds(kWallClockFactor) + " times " + cpuLimit +
                       " of CPU time) and was stopped");
    }
    if (WIFSIGNALED(status)) {
        const int number = WTERMSIG(status);
        if (number == SIGXCPU || (number == SIGKILL && cpuSecondsOf(usage) >= limits.cpuSeconds)) {
            return failure("it used more CPU time than " + cpuLimit + " and was stopped");
        }
        if (number == SIGKILL) {
            return failure("it was killed (SIGKILL; the system may have run out of memory)");
        }
        return failure("it crashed (" + signalDescription(number) + ")");
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code != 0 || bytes.empty()) {
        return failure("it ended with exit status " + std::to_string(code) + " before its result");
    }
    const unsigned char outcome = bytes.back();
    bytes.pop_back();
    if (outcome == kResult) return bytes;
    if (outcome == kOutOfMemory) {
        return failure(budget > 0 ? "it needed more than " + megabytes(budget) +
                                        " of memory (the limit for an importer)"
                                  : std::string("it ran out of memory"));
    }
    return failure("it failed (" + std::string(bytes.begin(), bytes.end()) + ")");
}

}  // namespace

std::uint64_t physicalMemoryBytes() {
    return std::uint64_t(::sysconf(_SC_PHYS_PAGES)) * std::uint64_t(::sysconf(_SC_PAGESIZE));
}

bool limitsAddressSpace() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    return false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
    return false;
#else
    return true;
#endif
#else
    return true;
#endif
}

Expected<std::vector<unsigned char>> runInChildProcess(
    const std::function<std::vector<unsigned char>()>& work, const Limits& limits) {
    int pipe[2];
    if (::pipe2(pipe, O_CLOEXEC) != 0) {
        return Error::runtime("cannot make a pipe to an importer process: " + errorText());
    }
    ::fcntl(pipe[0], F_SETPIPE_SZ, 1 << 20);  // fewer, larger reads; the default still works
    const std::uint64_t budget =
        limitsAddressSpace() ? (limits.memoryBytes > 0 ? limits.memoryBytes : physicalMemoryBytes())
                             : 0;
    const std::uint64_t addressSpace = budget > 0 ? addressSpaceBytes() + budget : 0;
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
        const std::string why = errorText();
        ::close(pipe[0]);
        ::close(pipe[1]);
        return Error::runtime("cannot start an importer process: " + why);
    }
    if (pid == 0) {
        ::close(pipe[0]);
        runChild(pipe[1], work, limits, addressSpace, parent);
    }
    ::close(pipe[1]);
    const double wall =
        limits.wallSeconds > 0 ? limits.wallSeconds : kWallClockFactor * limits.cpuSeconds;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(wall));
    std::vector<unsigned char> bytes;
    const bool timedOut = !readAll(pipe[0], deadline, bytes);
    ::close(pipe[0]);
    rusage usage{};
    const int status = reap(pid, timedOut ? Clock::now() : deadline, usage);
    return outcomeOf(status, usage, timedOut, std::move(bytes), limits, budget);
}

}  // namespace flypath::isolation
