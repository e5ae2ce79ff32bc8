// Ray-casting throughput: the bare primary-ray ceiling, final frames, and re-posing the
// animated scene for a new time t.
#include <benchmark/benchmark.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "bench_support.h"
#include "flypath/core/image.h"
#include "flypath/pipeline/scene_loader.h"

namespace flypath {
namespace {

// BENCHMARKS.md: the same viewpoints as BM_EvaluateViewpoints, primary rays only (closest hit,
// nothing shaded, nothing scored), one view per task on the pool as the evaluator runs them.
void BM_BareRayCast(benchmark::State& state) {
    std::string error;
    const RenderScene* scene = builtInScene(error);
    if (!scene) {
        state.SkipWithError(("built-in scene: " + error).c_str());
        return;
    }
    const SceneSettings& settings = scene->settings();
    const std::vector<CameraConfig> configs = sampleViewpoints(settings, int(state.range(0)));
    std::vector<CameraPose> poses;
    for (const auto& c : configs) {
        poses.push_back(poseFromConfig(c, settings.orbit, settings.camera.fovDeg));
    }
    RenderOptions options;
    options.width = 320;
    options.height = 240;
    options.castOnly = true;
    options.parallel = false;
    tbb::enumerable_thread_specific<ImageBuffers> buffers;
    for (auto _ : state) {
        tbb::parallel_for(std::size_t{0}, poses.size(), [&](std::size_t i) {
            ImageBuffers& view = buffers.local();
            scene->render(poses[i], options, view);
            benchmark::DoNotOptimize(view.depth.data());
        });
    }
    const double views = double(state.iterations()) * double(poses.size());
    state.counters["views_per_second"] = benchmark::Counter(views, benchmark::Counter::kIsRate);
    state.counters["rays_per_second"] =
        benchmark::Counter(views * options.width * options.height, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareRayCast)->Arg(64)->UseRealTime()->Unit(benchmark::kMillisecond);

// BENCHMARKS.md: 1280x720 final frames (4 samples a pixel, shaded, shadows), tiles on the pool.
void BM_RenderFrame(benchmark::State& state) {
    std::string error;
    const RenderScene* scene = builtInScene(error);
    if (!scene) {
        state.SkipWithError(("built-in scene: " + error).c_str());
        return;
    }
    const SceneSettings& settings = scene->settings();
    const CameraPose pose =
        poseFromConfig(sampleViewpoints(settings, 8)[3], settings.orbit, settings.camera.fovDeg);
    RenderOptions options;
    options.width = 1280;
    options.height = 720;
    options.spp = int(state.range(0));
    ImageBuffers frame;
    for (auto _ : state) {
        scene->render(pose, options, frame);
        benchmark::DoNotOptimize(frame.color.data());
    }
    const double frames = double(state.iterations());
    state.counters["frames_per_second"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
    state.counters["rays_per_second"] = benchmark::Counter(
        frames * options.width * options.height * options.spp, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->Arg(4)->UseRealTime()->Unit(benchmark::kMillisecond);

// Preparing the scene for a new time t: seaweed and bubbles re-posed, the scene recommitted.
void BM_SetTime(benchmark::State& state) {
    std::string error;
    const RenderScene* shared = builtInScene(error);
    if (!shared) {
        state.SkipWithError(("built-in scene: " + error).c_str());
        return;
    }
    // A scene of its own: setTime changes it.
    static Expected<RenderScene> scene = loadRenderScene(shared->settings());
    if (!scene) {
        state.SkipWithError(scene.error().message.c_str());
        return;
    }
    double t = 0.0;
    for (auto _ : state) {
        t += 1.0 / 30.0;
        if (!scene->setTime(t)) state.SkipWithError("Embree failed to pose the scene");
    }
    state.counters["updates_per_second"] =
        benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SetTime)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace flypath
