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
    const RenderScene* scene = builtInSceneOrSkip(state);
    if (!scene) return;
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
    const double cpuStart = processCpuSeconds();
    for (auto _ : state) {
        tbb::parallel_for(std::size_t{0}, poses.size(), [&](std::size_t i) {
            ImageBuffers& view = buffers.local();
            scene->render(poses[i], options, view);
            benchmark::DoNotOptimize(view.depth.data());
        });
    }
    const double cpu = processCpuSeconds() - cpuStart;
    const double views = double(state.iterations()) * double(poses.size());
    // Per CPU-second of all threads: steadier than the wall-time rate on a shared machine.
    state.counters["rays_per_cpu_second"] = views * options.width * options.height / cpu;
    state.counters["views_per_second"] = benchmark::Counter(views, benchmark::Counter::kIsRate);
    state.counters["rays_per_second"] =
        benchmark::Counter(views * options.width * options.height, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareRayCast)->Arg(64)->UseRealTime()->Unit(benchmark::kMillisecond);

// BENCHMARKS.md "Final frames": 1280x720 frames of one view, shaded, with shadows, tiles on
// the pool. BM_RenderFrame/default is what `render` does by default on the built-in scene
// (adaptive sampling up to its render.spp), /adaptive16 the same up to 16 samples; /1, /4 and /16
// are fixed samples a pixel, for comparison. Counters:
// frames and pixels a second, primary rays a pixel, and the PSNR (8-bit sRGB, dB) against a
// 64-spp fixed render of the same view (rendered once, outside the timing).
const CameraPose& frameView(const RenderScene& scene) {
    static const CameraPose pose = [&] {
        const SceneSettings& settings = scene.settings();
        return poseFromConfig(sampleViewpoints(settings, 8)[3], settings.orbit,
                              settings.camera.fovDeg);
    }();
    return pose;
}

const ImageBuffers& referenceFrame(const RenderScene& scene, const RenderOptions& options) {
    static const ImageBuffers reference = [&] {
        RenderOptions fixed = options;
        fixed.adaptive.enabled = false;
        fixed.spp = 64;
        ImageBuffers image;
        scene.render(frameView(scene), fixed, image);
        return image;
    }();
    return reference;
}

void renderFrames(benchmark::State& state, const RenderOptions& options) {
    const RenderScene* scene = builtInSceneOrSkip(state);
    if (!scene) return;
    const CameraPose& pose = frameView(*scene);
    ImageBuffers frame;
    RenderStats stats;
    const double cpuStart = processCpuSeconds();
    for (auto _ : state) {
        stats = scene->render(pose, options, frame);
        benchmark::DoNotOptimize(frame.color.data());
    }
    const double cpu = processCpuSeconds() - cpuStart;
    const double frames = double(state.iterations());
    const double pixels = double(options.width) * double(options.height);
    state.counters["frames_per_second"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
    state.counters["pixels_per_second"] =
        benchmark::Counter(frames * pixels, benchmark::Counter::kIsRate);
    state.counters["pixels_per_cpu_second"] = frames * pixels / cpu;
    state.counters["samples_per_pixel"] = double(stats.samples) / pixels;
    state.counters["refined_pixels"] = double(stats.refinedPixels) / pixels;
    state.counters["psnr_db"] = psnr8(frame, referenceFrame(*scene, options));
}

void BM_RenderFrame(benchmark::State& state) {
    RenderOptions options = frameRenderOptions(RenderSettings{});
    options.adaptive.enabled = false;
    options.spp = int(state.range(0));
    renderFrames(state, options);
}
BENCHMARK(BM_RenderFrame)->Arg(1)->Arg(4)->Arg(16)->UseRealTime()->Unit(benchmark::kMillisecond);

// What `render`, `still` and `run` do by default on the built-in scene: its scene.json's
// render settings (adaptive, up to its render.spp of 8 samples a pixel; scripts/run.sh).
void BM_RenderFrameDefault(benchmark::State& state) {
    const RenderScene* scene = builtInSceneOrSkip(state);
    if (!scene) return;
    renderFrames(state, frameRenderOptions(scene->settings().render));
}
// Adaptive up to 16 samples: what a scene file that gives no render.spp gets.
void BM_RenderFrameAdaptive16(benchmark::State& state) {
    renderFrames(state, frameRenderOptions(RenderSettings{}));
}
// Named BM_RenderFrame/default and /adaptive16, beside the fixed ones.
const auto* registeredDefault =
    benchmark::RegisterBenchmark("BM_RenderFrame/default", BM_RenderFrameDefault) -> UseRealTime()
        -> Unit(benchmark::kMillisecond);
const auto* registeredAdaptive16 =
    benchmark::RegisterBenchmark("BM_RenderFrame/adaptive16", BM_RenderFrameAdaptive16)
        -> UseRealTime() -> Unit(benchmark::kMillisecond);

// Preparing the scene for a new time t: seaweed and bubbles re-posed, the scene recommitted.
void BM_SetTime(benchmark::State& state) {
    const RenderScene* shared = builtInSceneOrSkip(state);
    if (!shared) return;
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
