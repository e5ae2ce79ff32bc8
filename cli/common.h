#pragma once
// What every flypath command shares: the scene options, thread control, progress output, and
// the mapping of errors to exit codes (0 success, 1 runtime failure, 2 bad usage or input).
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/core/expected.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/renderer/render_scene.h"
#include "flypath/report/report.h"

namespace flypath::cli {

constexpr int kExitSuccess = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitBadInput = 2;

// Thrown inside a command to stop with a message and an exit code; caught in main.
struct CommandError {
    Error error;
};
[[noreturn]] inline void fail(Error error) { throw CommandError{std::move(error)}; }
template <class T>
T orFail(Expected<T> value) {
    if (!value) fail(value.error());
    return std::move(value).value();
}
inline void orFail(const Status& status) {
    if (!status) fail(status.error());
}

// --threads and --quiet, on every command.
struct GlobalOptions {
    int threads = 0;  // 0: defaultThreadCount()
    bool quiet = false;
};
void addGlobalOptions(CLI::App& command, GlobalOptions& options);

// The default worker count: the CPUs in this process's affinity mask, at most
// SLURM_CPUS_PER_TASK when that is set (README "Commands").
int defaultThreadCount();

// Holds the thread limit for the duration of a command; 0 means defaultThreadCount().
class ThreadLimit {
public:
    explicit ThreadLimit(int threads);
    ~ThreadLimit();
    int threads() const { return threads_; }

private:
    std::unique_ptr<tbb::global_control> control_;
    int threads_;
};

// An enum's names (core/settings.h's table), for CLI::IsMember; parse the chosen one with
// parseEnum.
template <class Enum>
std::vector<std::string> enumNameList() {
    std::vector<std::string> names;
    for (const auto& entry : enumNames(Enum{})) names.emplace_back(entry.name);
    return names;
}

// [SCENE] [--model F] [--environment underwater|studio] [--lighting lit|unlit]
// [--allow-external-files].
struct SceneOptions {
    std::string scene;
    std::string model;
    std::string environment = "underwater";
    std::string up;  // --up: the model's up axis; empty when not given
    std::string lighting = "materials";
    bool allowExternalFiles = false;
};
void addSceneOptions(CLI::App& command, SceneOptions& options);
// --allow-external-files, which every command that loads the subject has.
void addAllowExternalFiles(CLI::App& command, bool& allow);
// The settings the options name: the scene file (built-in by default) or --model.
SceneSettings resolveSceneSettings(const SceneOptions& options);
// The subject's glTF limits, from FLYPATH_MAX_FILE_MB, FLYPATH_MAX_TRIANGLES,
// FLYPATH_MAX_TEXTURE, FLYPATH_MAX_NODES and FLYPATH_MAX_NODE_DEPTH (docs/limits.md "Input
// limits").
GltfLoadOptions modelLimits();
// Loads the scene with modelLimits(), an error naming the variable that raises a limit hit, and
// a progress line of the load's time, triangles and peak memory (docs/own_model.md "Bring your own
// model"). Model warnings print even with --quiet, unless printModelWarnings is false (a scene
// built again from a model already warned about); `isa` defaults to the widest this CPU runs.
RenderScene buildScene(const SceneSettings& settings, bool allowExternalFiles, bool quiet,
                       bool printModelWarnings = true, std::optional<RayIsa> isa = std::nullopt);

// The frames of a playback at fps for seconds (playbackFrameCount), failing (exit 2) past a fixed
// million, so a mistyped rate costs no days of rendering or all memory; `advice` ends the message.
long checkedFrameCount(double fps, double seconds, const std::string& advice);

// "I/K" with 0 <= I < K (--shard of render and study); fails (exit 2) otherwise.
std::pair<int, int> parseShard(const std::string& text);

// Fails before any work is done when `file` cannot be written: its extension (compared in lower
// case) is not one of `extensions` (empty: any), its folder is missing, or the folder refuses new
// files. Root ignores permission bits, so the last check creates and removes a probe file.
void checkOutputFile(const std::filesystem::path& file, const std::vector<std::string>& extensions);

// What a command created before its first result: the folders it made (made here, with
// `folder`) and files it wrote that mean nothing alone (a frame folder's manifest). Unless
// kept, they are removed when it ends (files first, then the folders it made, when empty): bad
// input found after the folders were made (a broken model) leaves nothing behind.
class CreatedOutputs {
public:
    CreatedOutputs() = default;
    CreatedOutputs(const CreatedOutputs&) = delete;
    CreatedOutputs& operator=(const CreatedOutputs&) = delete;
    ~CreatedOutputs();
    // Creates `path` and the folders above it that are missing, recording those it made;
    // fails (exit 2) naming the folder when it cannot.
    void folder(const std::filesystem::path& path);
    void file(const std::filesystem::path& path) { files_.push_back(path); }
    void keep() { kept_ = true; }

private:
    std::vector<std::filesystem::path> folders_;  // outermost first
    std::vector<std::filesystem::path> files_;
    bool kept_ = false;
};

// The message for a command line CLI11 rejected. CLI11 reports a missing required option before
// an unknown command or option, but the unknown word is the real mistake, so it is named first.
std::string parseErrorMessage(const CLI::App& root, const CLI::ParseError& error);

// "ANGLE,RADIUS,HEIGHT,PITCH", each a number or `auto` (the middle of its range).
CameraConfig parseCameraSpec(const std::string& text, const SceneSettings& settings);
// "WxH": each side 8..16384, and width x height within checkImagePixels.
std::pair<int, int> parseSize(const std::string& text, const char* option);
// Fails when width x height is above FLYPATH_MAX_PIXELS (default 32 Mi pixels); `what` names
// where the size came from.
void checkImagePixels(int width, int height, const std::string& what);

// Progress on stderr: a bar on a terminal, plain lines otherwise, nothing with --quiet.
class Progress {
public:
    Progress(std::string label, long total, bool quiet);
    ~Progress();
    void update(long done, const std::string& detail = {});
    void finish(const std::string& summary = {});

private:
    std::string label_;
    long total_;
    bool quiet_;
    bool terminal_;
    bool finished_ = false;
    int lastPercentPrinted_ = -1;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point lastDraw_;
};

void printWarnings(const std::vector<std::string>& warnings);

// writeReport with the report's progress shown, failing the command on error.
void writeReportFile(const RenderScene& scene, const PathFile& path,
                     const std::filesystem::path& html, ReportOptions options);

}  // namespace flypath::cli
