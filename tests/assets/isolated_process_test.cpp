// Work in a child process under limits (isolated_process.h): its bytes come back whole, and
// whatever ends it early (a crash, an exception, the CPU, wall-clock or memory limit) is an
// error saying so while this process goes on.
#include "isolated_process.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace flypath {
namespace {

using isolation::Limits;
using isolation::runInChildProcess;
using Bytes = std::vector<unsigned char>;

std::string failureOf(const std::function<Bytes()>& work, const Limits& limits = {}) {
    const Expected<Bytes> result = runInChildProcess(work, limits);
    if (result) return "(succeeded)";
    EXPECT_EQ(result.error().kind, Error::Kind::BadInput);
    return result.error().message;
}

TEST(IsolatedProcess, HandsBackWhatTheWorkReturns) {
    // Larger than any pipe buffer, so the parent must read while the child writes.
    Bytes expected(48 << 20);
    for (std::size_t i = 0; i < expected.size(); ++i) expected[i] = (i * 2654435761u) >> 24;
    const Expected<Bytes> result = runInChildProcess([&] { return expected; }, {});
    ASSERT_TRUE(result) << result.error().message;
    EXPECT_TRUE(*result == expected);
    const Expected<Bytes> empty = runInChildProcess([] { return Bytes{}; }, {});
    ASSERT_TRUE(empty) << empty.error().message;
    EXPECT_TRUE(empty->empty());
}

TEST(IsolatedProcess, TheWorkRunsInAnotherProcess) {
    const pid_t self = ::getpid();
    const Expected<Bytes> result = runInChildProcess(
        [] {
            const pid_t child = ::getpid();
            Bytes out(sizeof child);
            std::memcpy(out.data(), &child, sizeof child);
            return out;
        },
        {});
    ASSERT_TRUE(result) << result.error().message;
    pid_t child = 0;
    std::memcpy(&child, result->data(), sizeof child);
    EXPECT_NE(child, self);
}

TEST(IsolatedProcess, ACrashIsAnErrorNamingTheSignal) {
    EXPECT_EQ(failureOf([]() -> Bytes {
                  ::signal(SIGSEGV, SIG_DFL);  // past AddressSanitizer's handler, if any
                  ::raise(SIGSEGV);
                  return {};
              }),
              "it crashed (SIGSEGV, Segmentation fault)");
    EXPECT_EQ(failureOf([]() -> Bytes { std::abort(); }), "it crashed (SIGABRT, Aborted)");
}

TEST(IsolatedProcess, AnExceptionIsAnErrorWithItsMessage) {
    EXPECT_EQ(failureOf([]() -> Bytes { throw std::runtime_error("no such thing"); }),
              "it failed (no such thing)");
    EXPECT_EQ(failureOf([]() -> Bytes { ::_exit(7); }),
              "it ended with exit status 7 before its result");
}

TEST(IsolatedProcess, TheCpuTimeLimitStopsABusyChild) {
    Limits limits;
    limits.cpuSeconds = 1.0;
    limits.wallSeconds = 120.0;  // however busy the machine, the CPU limit comes first
    EXPECT_EQ(failureOf(
                  []() -> Bytes {
                      volatile unsigned long spin = 0;
                      for (;;) spin = spin + 1;
                  },
                  limits),
              "it used more CPU time than the limit importSeconds (1) and was stopped");
}

TEST(IsolatedProcess, TheWallClockLimitStopsAWaitingChild) {
    Limits limits;
    limits.cpuSeconds = 0.25;  // four times that: a second of waiting
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(failureOf(
                  []() -> Bytes {
                      std::this_thread::sleep_for(std::chrono::seconds(60));
                      return {};
                  },
                  limits),
              "it ran for more than 1 s (4 times the limit importSeconds (0.25) of CPU time) "
              "and was stopped");
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

TEST(IsolatedProcess, TheMemoryLimitStopsAGreedyChild) {
    if (!isolation::limitsAddressSpace()) {
        GTEST_SKIP() << "the sanitizers reserve more address space than any limit";
    }
    Limits limits;
    limits.memoryBytes = 64 << 20;
    EXPECT_EQ(failureOf(
                  [] {
                      Bytes huge(std::size_t(1) << 30, 1);
                      return Bytes(huge.begin(), huge.begin() + 1);
                  },
                  limits),
              "it needed more than 64 MiB of memory (the limit for an importer)");
    // Within the limit, the same work succeeds.
    limits.memoryBytes = 256 << 20;
    EXPECT_TRUE(runInChildProcess([] { return Bytes(32 << 20, 1); }, limits));
}

}  // namespace
}  // namespace flypath
