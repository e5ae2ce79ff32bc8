#include "video.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "flypath/core/atomic_file.h"
#include "interrupt.h"

extern char** environ;

namespace flypath::cli {

namespace {

// Fixed encoder threads keep the video identical whatever --threads is.
constexpr const char* kEncoderThreads = "2";
// x264's constant rate factor and preset: the encoder shares the CPU with the renderer, and a
// fast preset at a lower factor keeps as close to the frames for less CPU time, in somewhat
// larger files (BENCHMARKS.md "Final frames").
constexpr const char* kQuality = "16";
constexpr const char* kPreset = "veryfast";

std::string fpsText(double fps) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", fps);
    return text;
}

std::string tail(const std::filesystem::path& log) {
    std::ifstream in(log);
    std::string line, last;
    while (std::getline(in, line)) {
        if (!line.empty()) last = line;
    }
    return last;
}

// Starts ffmpeg with stdout/stderr into `log`; `stdinPipe` receives the write end of a pipe
// to its stdin when asked for.
Status spawnFfmpeg(const std::vector<std::string>& args, const std::filesystem::path& log,
                   int* stdinPipe, int& pid) {
    std::vector<std::string> storage{"ffmpeg"};
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : storage) argv.push_back(a.data());
    argv.push_back(nullptr);

    int fds[2] = {-1, -1};
    if (stdinPipe && ::pipe2(fds, O_CLOEXEC) != 0) {
        return Error::runtime(std::string("cannot create a pipe to ffmpeg: ") +
                              std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (stdinPipe) {
        posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
    } else {
        posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    }
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int rc = posix_spawnp(&pid, "ffmpeg", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (stdinPipe) ::close(fds[0]);
    if (rc != 0) {
        if (stdinPipe) ::close(fds[1]);
        return Error::runtime("cannot run ffmpeg (" + std::string(std::strerror(rc)) +
                              "): install Debian's ffmpeg package (scripts/setup.sh does)");
    }
    if (stdinPipe) *stdinPipe = fds[1];
    return Status::success();
}

// Waits for ffmpeg; on SIGINT/SIGTERM stops it instead, so a long encode is interruptible too.
Status waitFor(int pid, const std::filesystem::path& file, const std::filesystem::path& log) {
    int status = 0;
    for (;;) {
        const pid_t done = ::waitpid(pid, &status, WNOHANG);
        if (done == pid) break;
        if (done < 0 && errno != EINTR) {
            return Error::runtime(file.string() +
                                  ": lost track of ffmpeg: " + std::strerror(errno));
        }
        if (interrupted()) {
            ::kill(pid, SIGTERM);
            while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
            return Error::runtime(file.string() + ": interrupted");
        }
        ::usleep(20'000);
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        return Error::runtime(file.string() + ": ffmpeg failed: " + tail(log));
    }
    return Status::success();
}

std::vector<std::string> encoderArgs() {
    return {"-c:v",    "libx264",  "-preset",       kPreset,     "-crf",       kQuality, "-pix_fmt",
            "yuv420p", "-threads", kEncoderThreads, "-movflags", "+faststart", "-f",     "mp4"};
}

}  // namespace

VideoEncoder::~VideoEncoder() {
    if (pipe_ >= 0) ::close(pipe_);
    if (pid_ > 0) {
        ::kill(pid_, SIGTERM);
        int status = 0;
        ::waitpid(pid_, &status, 0);
    }
    std::error_code ec;
    if (!temporary_.empty()) std::filesystem::remove(temporary_, ec);
    if (!log_.empty()) std::filesystem::remove(log_, ec);
}

Status VideoEncoder::open(const std::filesystem::path& file, int width, int height, double fps) {
    if (Status status = checkWritableFolder(file); !status) return status;
    file_ = file;
    temporary_ = temporarySibling(file);
    log_ = temporary_;
    log_ += ".log";
    frameBytes_ = std::size_t(width) * std::size_t(height) * 3;
    std::vector<std::string> args{"-y",        "-hide_banner",
                                  "-loglevel", "error",
                                  "-f",        "rawvideo",
                                  "-pix_fmt",  "rgb24",
                                  "-s",        std::to_string(width) + "x" + std::to_string(height),
                                  "-r",        fpsText(fps),
                                  "-i",        "pipe:0"};
    for (auto& a : encoderArgs()) args.push_back(a);
    args.push_back("-r");
    args.push_back(fpsText(fps));
    args.push_back(temporary_.string());
    return spawnFfmpeg(args, log_, &pipe_, pid_);
}

Status VideoEncoder::write(const std::vector<std::uint8_t>& rgb) {
    if (pipe_ < 0 || rgb.size() != frameBytes_) {
        return Error::runtime(file_.string() + ": video frame of the wrong size");
    }
    std::size_t written = 0;
    while (written < rgb.size()) {
        const ssize_t n = ::write(pipe_, rgb.data() + written, rgb.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return Error::runtime(file_.string() + ": ffmpeg stopped: " + tail(log_));
        written += std::size_t(n);
    }
    return Status::success();
}

Status VideoEncoder::finish() {
    ::close(pipe_);
    pipe_ = -1;
    const int pid = pid_;
    pid_ = -1;
    if (Status status = waitFor(pid, file_, log_); !status) return status;
    std::error_code ec;
    std::filesystem::remove(log_, ec);
    log_.clear();
    const std::filesystem::path temporary = temporary_;
    temporary_.clear();
    return commitTemporary(temporary, file_);
}

Status encodePngSequence(const std::filesystem::path& file, const std::string& pattern,
                         long firstFrame, long frames, double fps) {
    if (Status status = checkWritableFolder(file); !status) return status;
    const std::filesystem::path temporary = temporarySibling(file);
    std::filesystem::path log = temporary;
    log += ".log";
    std::vector<std::string> args{
        "-y",         "-hide_banner", "-loglevel",     "error",
        "-framerate", fpsText(fps),   "-start_number", std::to_string(firstFrame),
        "-i",         pattern,        "-frames:v",     std::to_string(frames)};
    for (auto& a : encoderArgs()) args.push_back(a);
    args.push_back(temporary.string());
    int pid = -1;
    if (Status status = spawnFfmpeg(args, log, nullptr, pid); !status) return status;
    Status status = waitFor(pid, file, log);
    std::error_code ec;
    std::filesystem::remove(log, ec);
    if (!status) {
        std::filesystem::remove(temporary, ec);
        return status;
    }
    return commitTemporary(temporary, file);
}

}  // namespace flypath::cli
