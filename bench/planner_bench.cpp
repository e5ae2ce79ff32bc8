// BM_Plan/N: one `flypath plan` (PRM + playback check) on the built-in scene, N keyframes.
#include <benchmark/benchmark.h>

#include <optional>
#include <string>

#include "flypath/assets/scene_file.h"
#include "flypath/core/settings.h"
#include "flypath/pipeline/plan_scene.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/renderer/render_scene.h"

namespace {

struct LoadedScene {
    std::optional<flypath::RenderScene> scene;
    std::string error;
};

// Built once: the benchmark measures planning, not scene loading.
const LoadedScene& builtInScene() {
    static const LoadedScene loaded = [] {
        LoadedScene result;
        flypath::Expected<std::filesystem::path> path = flypath::builtInScenePath();
        if (!path) {
            result.error = path.error().message;
            return result;
        }
        flypath::Expected<flypath::SceneSettings> settings = flypath::loadSceneFile(*path);
        if (!settings) {
            result.error = settings.error().message;
            return result;
        }
        flypath::Expected<flypath::RenderScene> scene =
            flypath::loadRenderScene(std::move(settings.value()));
        if (!scene) {
            result.error = scene.error().message;
            return result;
        }
        result.scene.emplace(std::move(scene.value()));
        return result;
    }();
    return loaded;
}

void BM_Plan(benchmark::State& state) {
    const LoadedScene& loaded = builtInScene();
    if (!loaded.scene) {
        state.SkipWithError(("built-in scene missing: " + loaded.error).c_str());
        return;
    }
    flypath::PlanRequest request = flypath::PlanRequest::from(loaded.scene->settings());
    request.criterion = flypath::Criterion::Combo;
    request.planner.nodes = static_cast<int>(state.range(0));
    long plans = 0;
    std::size_t roadmapNodes = 0;
    long evaluations = 0;
    for (auto _ : state) {
        flypath::Expected<flypath::ScenePlan> plan = flypath::planScene(*loaded.scene, request);
        if (!plan) {
            state.SkipWithError(plan.error().message.c_str());
            return;
        }
        roadmapNodes += plan->path.roadmap.size();
        evaluations += plan->path.evaluations;
        benchmark::DoNotOptimize(plan->path.keyframes.data());
        ++plans;
    }
    state.counters["plans_per_second"] =
        benchmark::Counter(static_cast<double>(plans), benchmark::Counter::kIsRate);
    if (plans > 0) {
        state.counters["roadmap_nodes"] = static_cast<double>(roadmapNodes) / plans;
        state.counters["evaluations"] = static_cast<double>(evaluations) / plans;
    }
}
BENCHMARK(BM_Plan)
    ->Arg(12)
    ->Arg(24)
    ->Arg(48)
    ->Arg(96)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
