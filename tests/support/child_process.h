#pragma once
// A program started in the background (no shell), its output into files, so a test can watch
// it run, signal it and wait for it; a child still running when the object goes is killed.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace flypath::testing {

class ChildProcess {
public:
    ChildProcess(const std::string& program, const std::vector<std::string>& args,
                 const std::filesystem::path& outFile, const std::filesystem::path& errFile) {
        std::vector<std::string> storage{program};
        storage.insert(storage.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& a : storage) argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&actions, 1, outFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                         0644);
        posix_spawn_file_actions_addopen(&actions, 2, errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                         0644);
        if (posix_spawnp(&pid_, program.c_str(), &actions, nullptr, argv.data(), environ) != 0) {
            pid_ = -1;
        }
        posix_spawn_file_actions_destroy(&actions);
    }
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;
    ~ChildProcess() { stop(SIGKILL, std::chrono::seconds(10)); }

    bool started() const { return pid_ > 0; }
    pid_t pid() const { return pid_; }

    // The exit code (128 + signal when killed), or nothing if it still runs at the deadline.
    std::optional<int> waitFor(std::chrono::duration<double> limit) {
        const auto deadline = std::chrono::steady_clock::now() + limit;
        while (pid_ > 0 && !exitCode_ && !reap(WNOHANG)) {
            if (std::chrono::steady_clock::now() > deadline) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        return exitCode_;
    }
    // Blocks until it exits: the exit code (nothing if it never started).
    std::optional<int> wait() {
        if (pid_ > 0 && !exitCode_) reap(0);
        return exitCode_;
    }
    bool running() { return started() && !waitFor(std::chrono::seconds(0)); }

    // Sends `number`, waits up to `limit`, then kills; the exit code.
    std::optional<int> stop(int number, std::chrono::duration<double> limit) {
        if (!running()) return exitCode_;
        ::kill(pid_, number);
        if (waitFor(limit)) return exitCode_;
        ::kill(pid_, SIGKILL);
        return waitFor(std::chrono::seconds(10));
    }

private:
    // One waitpid with `options`: true (and the exit code kept) when the child has exited.
    bool reap(int options) {
        int status = 0;
        if (::waitpid(pid_, &status, options) != pid_) return false;
        exitCode_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return true;
    }

    pid_t pid_ = -1;
    std::optional<int> exitCode_;
};

}  // namespace flypath::testing
