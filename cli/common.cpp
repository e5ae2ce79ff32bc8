#include "common.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sched.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "flypath/assets/model_loader.h"
#include "flypath/assets/scene_file.h"
#include "flypath/core/atomic_file.h"
#include "flypath/core/settings.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/planner/spline.h"

namespace flypath::cli {

void addGlobalOptions(CLI::App& command, GlobalOptions& options) {
    command
        .add_option(
            "--threads", options.threads,
            "Worker threads (default: the CPUs this process may use, at most SLURM_CPUS_PER_TASK)")
        ->check(CLI::Range(0, 4096));
    command.add_flag("--quiet,-q", options.quiet, "No progress output (warnings still print)");
}

int defaultThreadCount() {
    // The CPUs this process may run on (a batch system's or taskset's affinity mask)...
    int cpus = tbb::info::default_concurrency();
    cpu_set_t mask;
    CPU_ZERO(&mask);
    if (::sched_getaffinity(0, sizeof mask, &mask) == 0 && CPU_COUNT(&mask) > 0) {
        cpus = CPU_COUNT(&mask);
    }
    // ...and at most what Slurm allocated per task, which it need not enforce with a mask
    // (TaskPlugin=task/none).
    if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK")) {
        char* end = nullptr;
        const long allocated = std::strtol(slurm, &end, 10);
        if (end != slurm && *end == '\0' && allocated > 0) {
            cpus = int(std::min<long>(cpus, allocated));
        }
    }
    return std::max(1, cpus);
}

ThreadLimit::ThreadLimit(int threads) {
    threads_ = threads > 0 ? threads : defaultThreadCount();
    control_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                     std::size_t(threads_));
}
ThreadLimit::~ThreadLimit() = default;

void addSceneOptions(CLI::App& command, SceneOptions& options) {
    command.add_option("scene", options.scene,
                       "Scene JSON file (default: the built-in shipwreck scene)");
    command.add_option("--model", options.model,
                       "Use this model as the subject: glTF 2.0 (.gltf, .glb), OBJ (.obj, with "
                       "its MTL and textures), PLY (.ply), STL, FBX, COLLADA, 3DS, OFF, or a point "
                       "cloud (PLY, OBJ, .xyz, .pts, .las)");
    command
        .add_option("--environment", options.environment,
                    "Surroundings for --model: underwater or studio")
        ->check(CLI::IsMember(enumNameList<EnvironmentType>()));
    command
        .add_option("--up", options.up,
                    "The up axis of --model's file: y (glTF's, the default) or z (most scanners "
                    "and GIS; LAS's default)")
        ->check(CLI::IsMember(enumNameList<UpAxis>()));
    command
        .add_option("--lighting", options.lighting,
                    "How --model is lit: as its materials say (KHR_materials_unlit), lit, or "
                    "unlit (its textures hold baked light: shown as they are)")
        ->check(CLI::IsMember(enumNameList<SubjectLighting>()));
    addAllowExternalFiles(command, options.allowExternalFiles);
}

void addAllowExternalFiles(CLI::App& command, bool& allow) {
    command.add_flag("--allow-external-files", allow,
                     "Let glTF URIs point outside the model's folder");
}

SceneSettings resolveSceneSettings(const SceneOptions& options) {
    if (!options.model.empty()) {
        if (!options.scene.empty()) {
            fail(Error::badInput("give either a SCENE file or --model, not both"));
        }
        std::error_code ec;
        const auto model = std::filesystem::absolute(options.model, ec);
        if (std::filesystem::is_directory(model, ec)) {
            fail(Error::badInput(options.model + ": is a directory, not a model file"));
        }
        if (!std::filesystem::is_regular_file(model, ec)) {
            fail(Error::badInput(options.model + ": no such model file"));
        }
        SceneSettings settings =
            sceneForModel(model, *parseEnum<EnvironmentType>(options.environment),
                          parseEnum<UpAxis>(options.up).value_or(naturalUpAxis(model)));
        settings.subjects.front().lighting = *parseEnum<SubjectLighting>(options.lighting);
        return settings;
    }
    if (!options.up.empty()) {
        fail(Error::badInput("--up goes with --model (a scene file gives subject.up)"));
    }
    if (options.lighting != enumName(SubjectLighting::Materials)) {
        fail(
            Error::badInput("--lighting is for --model; a scene file gives each subject's "
                            "\"lighting\""));
    }
    const std::filesystem::path file =
        options.scene.empty() ? orFail(builtInScenePath()) : std::filesystem::path(options.scene);
    return orFail(loadSceneFile(file));
}

namespace {

// The model limits users can raise (docs/limits.md "Input limits"): variable, loader option it
// sets, unit.
struct ModelLimit {
    const char* variable;
    const char* option;  // as the loader's messages name it: "the limit maxTriangles (...)"
    std::uint64_t defaultValue;
    std::uint64_t largest;  // beyond this a model could not be held in memory anyway
};
constexpr ModelLimit kFileMegabytes{"FLYPATH_MAX_FILE_MB", "maxFileBytes", 1024, 1u << 20};
constexpr ModelLimit kTriangles{"FLYPATH_MAX_TRIANGLES", "maxTriangles", 100'000'000,
                                2'000'000'000};
constexpr ModelLimit kPoints{"FLYPATH_MAX_POINTS", "maxPoints", 20'000'000, 2'000'000'000};
constexpr ModelLimit kTextureSide{"FLYPATH_MAX_TEXTURE", "maxTextureDimension", 16384, 65536};
constexpr ModelLimit kTextureMegabytes{"FLYPATH_MAX_TEXTURE_MB", "maxTextureBytes", 4096, 1u << 20};
constexpr ModelLimit kNodes{"FLYPATH_MAX_NODES", "maxNodes", 100'000, 100'000'000};
constexpr ModelLimit kNodeDepth{"FLYPATH_MAX_NODE_DEPTH", "maxNodeDepth", 256, 100'000};
constexpr ModelLimit kImportSeconds{"FLYPATH_IMPORT_SECONDS", "importSeconds", 600, 86'400};
constexpr const ModelLimit* kModelLimits[] = {&kFileMegabytes, &kTriangles,        &kPoints,
                                              &kTextureSide,   &kTextureMegabytes, &kNodes,
                                              &kNodeDepth,     &kImportSeconds};

std::uint64_t limitFromEnvironment(const ModelLimit& limit) {
    const char* text = std::getenv(limit.variable);
    if (text == nullptr || *text == '\0') return limit.defaultValue;
    const std::string value = text;
    const bool digits = std::all_of(value.begin(), value.end(),
                                    [](unsigned char c) { return std::isdigit(c) != 0; });
    errno = 0;
    const unsigned long long parsed = digits ? std::strtoull(value.c_str(), nullptr, 10) : 0;
    if (!digits || errno != 0 || parsed < 1 || parsed > limit.largest) {
        fail(Error::badInput(std::string(limit.variable) + "=" + value +
                             ": expected a whole number in 1.." + std::to_string(limit.largest)));
    }
    return parsed;
}

// The loader names its limits by option; say which variable raises the one that was hit.
std::string withRaiseHint(std::string message) {
    for (const ModelLimit* limit : kModelLimits) {
        if (message.find(std::string(limit->option) + " (") == std::string::npos) continue;
        message += std::string("; raise it with ") + limit->variable + "=N (default " +
                   std::to_string(limit->defaultValue) +
                   (limit == &kFileMegabytes || limit == &kTextureMegabytes ? " megabytes)" : ")");
        break;
    }
    return message;
}

// A line of /proc/self/status in bytes ("VmRSS": resident now, "VmHWM": the peak so far);
// nothing where there is no such file.
std::optional<std::uint64_t> processMemoryBytes(const char* key) {
    std::ifstream status("/proc/self/status");
    const std::string prefix = std::string(key) + ":";
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind(prefix, 0) != 0) continue;
        try {
            return std::uint64_t(std::stoull(line.substr(prefix.size()))) * 1024;  // kB
        } catch (const std::exception&) {
            return std::nullopt;
        }
    }
    return std::nullopt;
}

// "7680000 subject triangles, peak memory 1.07 GB (130 bytes a triangle)": the bytes a
// triangle are what the peak rose by during the load (BM_LoadModel's bytes_per_triangle).
constexpr std::size_t kTrianglesForBytesATriangle = 1'000'000;
std::string loadSummary(std::size_t triangles, std::size_t points,
                        std::optional<std::uint64_t> residentBefore,
                        std::optional<std::uint64_t> peak) {
    std::string summary = std::to_string(triangles) + " subject triangles";
    if (points > 0) summary += ", " + std::to_string(points) + " points";
    if (!residentBefore || !peak) return summary;
    const double rise = *peak > *residentBefore ? double(*peak - *residentBefore) : 0.0;
    summary += fmt::format(", peak memory {:.2f} GB", double(*peak) / 1e9);
    // Below a million triangles the process's own tens of megabytes outweigh the model's.
    if (triangles < kTrianglesForBytesATriangle) return summary;
    return summary + fmt::format(" ({:.0f} bytes a triangle)", rise / double(triangles));
}

}  // namespace

GltfLoadOptions modelLimits() {
    GltfLoadOptions limits;
    limits.maxFileBytes = limitFromEnvironment(kFileMegabytes) << 20;
    limits.maxTriangles = limitFromEnvironment(kTriangles);
    limits.maxPoints = limitFromEnvironment(kPoints);
    limits.maxTextureDimension = int(limitFromEnvironment(kTextureSide));
    limits.maxTextureBytes = limitFromEnvironment(kTextureMegabytes) << 20;
    limits.maxNodes = limitFromEnvironment(kNodes);
    limits.maxNodeDepth = int(limitFromEnvironment(kNodeDepth));
    limits.importSeconds = double(limitFromEnvironment(kImportSeconds));
    return limits;
}

RenderScene buildScene(const SceneSettings& settings, bool allowExternalFiles, bool quiet,
                       bool printModelWarnings, std::optional<RayIsa> isa) {
    BuildOptions build;
    build.isa = isa;
    build.allowExternalFiles = allowExternalFiles;
    build.limits = modelLimits();
    Progress progress("load", 1, quiet);
    const std::optional<std::uint64_t> residentBefore = processMemoryBytes("VmRSS");
    Expected<RenderScene> built = loadRenderScene(settings, build);
    if (!built) {
        Error error = built.error();
        error.message = withRaiseHint(std::move(error.message));
        fail(std::move(error));
    }
    RenderScene scene = std::move(built).value();
    progress.finish(loadSummary(scene.stats().subjectTriangles, scene.stats().subjectPoints,
                                residentBefore, processMemoryBytes("VmHWM")));
    if (printModelWarnings) printWarnings(scene.warnings());
    return scene;
}

long checkedFrameCount(double fps, double seconds, const std::string& advice) {
    constexpr long kMaxFrames = 1'000'000;
    const long count = playbackFrameCount(fps, seconds);
    if (count > kMaxFrames) {
        fail(Error::badInput("--fps x --seconds gives " + std::to_string(count) +
                             " frames, more than the limit of " + std::to_string(kMaxFrames) +
                             " (a fixed limit" + advice + ")"));
    }
    return count;
}

std::pair<int, int> parseShard(const std::string& text) {
    const auto slash = text.find('/');
    try {
        if (slash == std::string::npos) throw std::invalid_argument("");
        std::size_t used = 0;
        const int index = std::stoi(text.substr(0, slash), &used);
        if (used != slash) throw std::invalid_argument("");
        const int count = std::stoi(text.substr(slash + 1), &used);
        if (used != text.size() - slash - 1) throw std::invalid_argument("");
        if (count < 1 || index < 0 || index >= count) throw std::invalid_argument("");
        return {index, count};
    } catch (const std::exception&) {
        fail(Error::badInput("--shard " + text + ": expected I/K with 0 <= I < K, e.g. 0/4"));
    }
}

void checkOutputFile(const std::filesystem::path& file,
                     const std::vector<std::string>& extensions) {
    if (!extensions.empty()) {
        std::string ext = file.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
        if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
            std::string expected;
            for (const auto& allowed : extensions) {
                expected += (expected.empty() ? "" : " or ") + allowed;
            }
            fail(Error::badInput(file.string() + ": expected a " + expected + " file name"));
        }
    }
    orFail(checkWritableFolder(file));
    const std::filesystem::path probe = temporarySibling(file);
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
        const int reason = errno;
        fail(Error::badInput(file.string() +
                             ": cannot write: the folder does not accept new files (" +
                             std::strerror(reason) + ")"));
    }
    ::close(fd);
    ::unlink(probe.c_str());
}

std::string parseErrorMessage(const CLI::App& root, const CLI::ParseError& error) {
    const std::vector<std::string> unknown = root.remaining(true);
    if (unknown.empty()) return error.what();
    const std::vector<CLI::App*> chosen = root.get_subcommands();
    if (chosen.empty() && unknown.front().rfind('-', 0) != 0) {
        std::string names;
        for (const CLI::App* command : root.get_subcommands([](const CLI::App*) { return true; })) {
            names += (names.empty() ? "" : ", ") + command->get_name();
        }
        return "unknown command '" + unknown.front() + "' (commands: " + names + ")";
    }
    std::string words;
    for (const auto& word : unknown) words += (words.empty() ? "" : " ") + word;
    const std::string where = chosen.empty() ? "" : " for " + chosen.front()->get_name();
    return "unknown option or argument" + where + ": " + words;
}

CameraConfig parseCameraSpec(const std::string& text, const SceneSettings& settings) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    std::string part;
    while (std::getline(in, part, ',')) parts.push_back(part);
    // getline drops an empty last field, so "1,2,3,4," would otherwise pass as four values.
    if (parts.size() != 4 || std::count(text.begin(), text.end(), ',') != 3) {
        fail(Error::badInput("--camera " + text +
                             ": expected ANGLE,RADIUS,HEIGHT,PITCH (numbers or auto)"));
    }
    const char* names[] = {"ANGLE", "RADIUS", "HEIGHT", "PITCH"};
    // On a footprint track ANGLE is the arc position (degrees of 360) and RADIUS the standoff.
    const DistanceRange distances = distanceRange(settings.orbit);
    const double middles[] = {0.5 * settings.orbit.arcDeg, 0.5 * (distances.min + distances.max),
                              0.5 * (settings.camera.heightMin + settings.camera.heightMax),
                              0.5 * (settings.camera.pitchMinDeg + settings.camera.pitchMaxDeg)};
    double values[4];
    for (int i = 0; i < 4; ++i) {
        // A footprint track's standoffs are resolved with the scene: until then auto is 0.
        if (parts[i] == "auto") {
            values[i] = middles[i];
            continue;
        }
        try {
            std::size_t used = 0;
            values[i] = std::stod(parts[i], &used);
            if (used != parts[i].size() || !std::isfinite(values[i]))
                throw std::invalid_argument("");
        } catch (const std::exception&) {
            fail(Error::badInput("--camera " + text + ": " + names[i] + " '" + parts[i] +
                                 "' is not a number or auto"));
        }
    }
    // The bound scene files and models have: past it, single-precision ray casting overflows.
    constexpr double kMaxMagnitude = 1e10;
    for (int i = 0; i < 4; ++i) {
        if (std::fabs(values[i]) > kMaxMagnitude) {
            fail(Error::badInput("--camera " + text + ": " + names[i] + " " + parts[i] +
                                 " is larger than 1e10 in magnitude"));
        }
    }
    if (values[1] <= 0.0 && parts[1] != "auto")
        fail(Error::badInput("--camera " + text + ": RADIUS must be > 0"));
    return {values[0], values[1], values[2], values[3]};
}

void checkImagePixels(int width, int height, const std::string& what) {
    // About 40 bytes a pixel are held while a frame is rendered and written: 32 Mi pixels (8K
    // UHD fits) is about 1.3 GB.
    constexpr ModelLimit kPixels{"FLYPATH_MAX_PIXELS", "", 33'554'432, 1'073'741'824};
    const std::uint64_t limit = limitFromEnvironment(kPixels);
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    if (pixels > limit) {
        fail(Error::badInput(what + ": " + std::to_string(pixels) +
                             " pixels, more than the limit of " + std::to_string(limit) +
                             " pixels; raise it with FLYPATH_MAX_PIXELS=N (default " +
                             std::to_string(kPixels.defaultValue) + ")"));
    }
}

std::pair<int, int> parseSize(const std::string& text, const char* option) {
    const auto x = text.find('x');
    int w = 0, h = 0;
    try {
        // Digits only: stoi alone would also take " 64x36" and "+64x+36".
        const auto isDigit = [](unsigned char c) { return std::isdigit(c) != 0; };
        if (x == std::string::npos || !std::all_of(text.begin(), text.begin() + long(x), isDigit) ||
            !std::all_of(text.begin() + long(x) + 1, text.end(), isDigit)) {
            throw std::invalid_argument("");
        }
        std::size_t used = 0;
        w = std::stoi(text.substr(0, x), &used);
        if (used != x) throw std::invalid_argument("");
        h = std::stoi(text.substr(x + 1), &used);
        if (used != text.size() - x - 1) throw std::invalid_argument("");
    } catch (const std::exception&) {
        fail(Error::badInput(std::string(option) + " " + text + ": expected WxH, e.g. 1280x720"));
    }
    constexpr int kMaxSide = 16384;
    if (w < 8 || h < 8 || w > kMaxSide || h > kMaxSide) {
        fail(Error::badInput(std::string(option) + " " + text + ": each side must be 8.." +
                             std::to_string(kMaxSide) + " pixels (a fixed limit)"));
    }
    checkImagePixels(w, h, std::string(option) + " " + text);
    return {w, h};
}

Progress::Progress(std::string label, long total, bool quiet)
    : label_(std::move(label)),
      total_(std::max(1L, total)),
      quiet_(quiet),
      terminal_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_ - std::chrono::seconds(1)) {}

Progress::~Progress() {
    if (!finished_ && terminal_ && !quiet_ && lastPercentPrinted_ >= 0) std::cerr << "\n";
}

void Progress::update(long done, const std::string& detail) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const int percent = int(100 * std::min(done, total_) / total_);
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (terminal_) {
        if (now - lastDraw_ < std::chrono::milliseconds(100) && done < total_) return;
        lastDraw_ = now;
        constexpr int kWidth = 30;
        const int filled = kWidth * percent / 100;
        std::string bar(std::size_t(filled), '#');
        bar.resize(kWidth, '.');
        const double eta = done > 0 ? elapsed * double(total_ - done) / double(done) : 0.0;
        std::cerr << fmt::format("\r{} [{}] {:3}% {} ETA {:.0f}s   ", label_, bar, percent, detail,
                                 eta)
                  << std::flush;
        lastPercentPrinted_ = percent;
        return;
    }
    // Plain lines for logs: every 10 percent.
    if (percent / 10 == lastPercentPrinted_ / 10 && lastPercentPrinted_ >= 0) return;
    lastPercentPrinted_ = percent;
    std::cerr << fmt::format("{}: {}% {} ({:.1f}s)\n", label_, percent, detail, elapsed)
              << std::flush;
}

void Progress::finish(const std::string& summary) {
    if (quiet_ || finished_) return;
    finished_ = true;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (terminal_ && lastPercentPrinted_ >= 0) std::cerr << "\n";
    std::cerr << fmt::format("{}: done in {:.1f}s{}{}\n", label_, elapsed,
                             summary.empty() ? "" : ", ", summary)
              << std::flush;
}

void printWarnings(const std::vector<std::string>& warnings) {
    for (const auto& w : warnings) std::cerr << "flypath: warning: " << w << "\n";
}

void writeReportFile(const RenderScene& scene, const PathFile& path,
                     const std::filesystem::path& html, ReportOptions options) {
    Progress progress("report", 4, options.quiet);
    options.progress = [&progress](int step, int steps, const std::string& what) {
        if (step < steps)
            progress.update(step, what);
        else
            progress.finish(what);
    };
    orFail(writeReport(scene, path, html, options));
}

CreatedOutputs::~CreatedOutputs() {
    if (kept_) return;
    std::error_code ec;
    for (const std::filesystem::path& f : files_) std::filesystem::remove(f, ec);
    for (auto it = folders_.rbegin(); it != folders_.rend(); ++it) {
        if (std::filesystem::is_empty(*it, ec) && !ec) std::filesystem::remove(*it, ec);
    }
}

void CreatedOutputs::folder(const std::filesystem::path& path) {
    std::vector<std::filesystem::path> missing;
    std::error_code ec;
    for (std::filesystem::path p = path; !p.empty() && !std::filesystem::exists(p, ec);
         p = p.parent_path()) {
        missing.push_back(p);
        if (p == p.parent_path()) break;
    }
    std::filesystem::create_directories(path, ec);
    if (ec || !std::filesystem::is_directory(path)) {
        fail(Error::badInput(path.string() + ": cannot create the output folder (" +
                             (ec ? ec.message() : std::string("not a folder")) + ")"));
    }
    folders_.insert(folders_.end(), missing.rbegin(), missing.rend());
}

}  // namespace flypath::cli
