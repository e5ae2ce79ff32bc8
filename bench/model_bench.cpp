// Large models (BENCHMARKS.md "Loading large models"): BM_LoadModel (file to a RenderScene: glTF
// load, environment, Embree BVH) and BM_Plan/closed (one `flypath plan --model` of a generated
// closed model), on the built-in scene and on the bumpy torus of closed_model.h at 120k, 1.9M
// and 7.7M triangles, written as .glb into a temporary folder at run time.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "bench_support.h"
#include "closed_model.h"
#include "flypath/assets/scene_file.h"
#include "flypath/pipeline/plan_scene.h"
#include "flypath/pipeline/scene_loader.h"

namespace flypath {
namespace {

namespace fs = std::filesystem;

// The folder of the generated models, removed at exit unless FLYPATH_BENCH_KEEP_MODELS is set
// (then it is $TMPDIR/flypath-bench-models, reused by later runs and by `flypath --model`).
struct ModelFolder {
    fs::path path;
    bool keep = std::getenv("FLYPATH_BENCH_KEEP_MODELS") != nullptr;
    ModelFolder() {
        path = fs::temp_directory_path() / (keep ? std::string("flypath-bench-models")
                                                 : "flypath-bench-" + std::to_string(::getpid()));
        fs::create_directories(path);
    }
    ~ModelFolder() {
        std::error_code ignored;
        if (!keep) fs::remove_all(path, ignored);
    }
};

// The file formats of the generated model (BM_LoadModel's second argument).
enum class ModelFile { Glb, Ply, Obj };

// The generated model with `subdivisions` as a file of `format`, written on first use.
std::optional<fs::path> generatedModel(int subdivisions, ModelFile format, std::string& error) {
    static ModelFolder folder;
    static const char* const kExtensions[] = {".glb", ".ply", ".obj"};
    const fs::path file =
        folder.path / ("closed_torus_" + std::to_string(subdivisions) + kExtensions[int(format)]);
    if (fs::exists(file)) return file;
    const Model model = closedModel(subdivisions);
    const fs::path partial = fs::path(file.string() + ".partial");
    const bool written = format == ModelFile::Glb   ? writeGlb(model, partial, error)
                         : format == ModelFile::Ply ? writePly(model, partial, error)
                                                    : writeObj(model, partial, error);
    if (!written) return std::nullopt;
    fs::rename(partial, file);
    return file;
}

// The scene of benchmark argument `arg`: -1 the built-in scene, else the generated model with
// that many subdivisions as `flypath --model` places it (underwater).
Expected<SceneSettings> sceneOf(int arg, ModelFile format = ModelFile::Glb) {
    if (arg < 0) {
        Expected<fs::path> path = builtInScenePath();
        if (!path) return path.error();
        return loadSceneFile(*path);
    }
    std::string error;
    const std::optional<fs::path> model = generatedModel(arg, format, error);
    if (!model) return Error::runtime(error);
    return sceneForModel(*model, EnvironmentType::Underwater);
}

// Resident and peak resident memory of this process, in bytes (Linux /proc).
std::size_t statusBytes(const char* key) {
    std::ifstream status("/proc/self/status");
    std::string line;
    const std::string prefix = std::string(key) + ":";
    while (std::getline(status, line)) {
        if (line.rfind(prefix, 0) == 0) return std::stoull(line.substr(prefix.size())) * 1024;
    }
    return 0;
}
// Restarts the peak (VmHWM) at the current resident size.
void resetPeak() {
    std::ofstream clear("/proc/self/clear_refs");
    clear << "5";
}

// The runs of the generated models: 0, 2 and 3 subdivisions, twice each, in milliseconds.
void closedModelRuns(benchmark::internal::Benchmark* runs) {
    runs->ArgName("subdivisions")
        ->Arg(0)
        ->Arg(2)
        ->Arg(3)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(2);
}

void measureLoad(benchmark::State& state, ModelFile format) {
    const int arg = int(state.range(0));
    Expected<SceneSettings> settings = sceneOf(arg, format);
    if (!settings) {
        state.SkipWithError(settings.error().message.c_str());
        return;
    }
    double seconds = 0.0, cpuSeconds = 0.0;
    double peakBytes = 0.0, heldBytes = 0.0;
    std::size_t triangles = 0;
    for (auto _ : state) {
        malloc_trim(0);
        const std::size_t before = statusBytes("VmRSS");
        resetPeak();
        const double cpuStart = processCpuSeconds();
        const auto start = std::chrono::steady_clock::now();
        std::optional<Expected<RenderScene>> scene(loadRenderScene(*settings));
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        cpuSeconds += processCpuSeconds() - cpuStart;
        if (!*scene) {
            state.SkipWithError((*scene).error().message.c_str());
            return;
        }
        triangles = (**scene).stats().subjectTriangles;
        peakBytes += double(statusBytes("VmHWM") - before);
        heldBytes += double(statusBytes("VmRSS") - before);
        state.PauseTiming();
        scene.reset();
        state.ResumeTiming();
    }
    const double n = double(state.iterations());
    state.counters["triangles"] = double(triangles);
    state.counters["seconds"] = seconds / n;
    state.counters["cpu_seconds"] = cpuSeconds / n;
    state.counters["triangles_per_second"] =
        benchmark::Counter(double(triangles) * n, benchmark::Counter::kIsRate);
    // Peak resident memory while loading, above what the process held before, per subject
    // triangle; and what the loaded scene keeps.
    state.counters["bytes_per_triangle"] = peakBytes / n / double(triangles);
    state.counters["held_bytes_per_triangle"] = heldBytes / n / double(triangles);
}
void BM_LoadModel(benchmark::State& state) { measureLoad(state, ModelFile::Glb); }
void BM_LoadModelPly(benchmark::State& state) { measureLoad(state, ModelFile::Ply); }
void BM_LoadModelObj(benchmark::State& state) { measureLoad(state, ModelFile::Obj); }
BENCHMARK(BM_LoadModel)->Arg(-1)->Apply(closedModelRuns);
// The models of `subdivisions`, loaded once each.
void onceEach(benchmark::internal::Benchmark* runs, std::initializer_list<int> subdivisions) {
    runs->ArgNames({"subdivisions"})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
    for (int s : subdivisions) runs->Arg(s);
}
// The 30.7M-triangle model (4 subdivisions, a 737 MB .glb), and 1.92M and 7.68M as binary PLY
// and OBJ beside their .glb rows above.
BENCHMARK(BM_LoadModel)->Apply([](benchmark::internal::Benchmark* runs) { onceEach(runs, {4}); });
BENCHMARK(BM_LoadModelPly)
    ->Name("BM_LoadModel/ply")
    ->Apply([](benchmark::internal::Benchmark* runs) {
        onceEach(runs, {2, 3});
    });
BENCHMARK(BM_LoadModelObj)
    ->Name("BM_LoadModel/obj")
    ->Apply([](benchmark::internal::Benchmark* runs) {
        onceEach(runs, {2, 3});
    });

// One scene at a time: the 7.7M-triangle one alone holds about a gigabyte.
const RenderScene* loadedScene(int arg, std::string& error) {
    static std::map<int, std::unique_ptr<RenderScene>> cache;
    if (auto it = cache.find(arg); it != cache.end()) return it->second.get();
    cache.clear();
    Expected<SceneSettings> settings = sceneOf(arg);
    if (!settings) {
        error = settings.error().message;
        return nullptr;
    }
    Expected<RenderScene> scene = loadRenderScene(std::move(settings).value());
    if (!scene) {
        error = scene.error().message;
        return nullptr;
    }
    return (cache[arg] = std::make_unique<RenderScene>(std::move(scene).value())).get();
}

// BM_Plan/closed/subdivisions:S: `flypath plan --model` of the generated model, 12 keyframes,
// the playback check included; the scene is loaded once, outside the timing.
void BM_PlanClosed(benchmark::State& state) {
    std::string error;
    const RenderScene* scene = loadedScene(int(state.range(0)), error);
    if (!scene) {
        state.SkipWithError(error.c_str());
        return;
    }
    PlanRequest request = PlanRequest::from(scene->settings());
    long evaluations = 0;
    double seconds = 0.0, cpuSeconds = 0.0;
    for (auto _ : state) {
        const double cpuStart = processCpuSeconds();
        const auto start = std::chrono::steady_clock::now();
        Expected<ScenePlan> plan = planScene(*scene, request);
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        cpuSeconds += processCpuSeconds() - cpuStart;
        if (!plan) {
            state.SkipWithError(plan.error().message.c_str());
            return;
        }
        evaluations += plan->path.evaluations;
        benchmark::DoNotOptimize(plan->path.keyframes.data());
    }
    const double n = double(state.iterations());
    state.counters["triangles"] = double(scene->stats().subjectTriangles);
    state.counters["seconds"] = seconds / n;
    state.counters["cpu_seconds"] = cpuSeconds / n;
    state.counters["evaluations"] = double(evaluations) / n;
}
BENCHMARK(BM_PlanClosed)->Name("BM_Plan/closed")->Apply(closedModelRuns);

}  // namespace
}  // namespace flypath
