#pragma once
// What the benchmarks share: the built-in scene, loaded once, and a fixed set of viewpoints.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/renderer/render_scene.h"

namespace flypath {

// The built-in scene, built once for every benchmark that needs it; null (with the reason in
// `error`) when it cannot be loaded.
const RenderScene* builtInScene(std::string& error);
// The built-in scene for `state`'s benchmark; null, with the benchmark skipped and the reason
// given, when it cannot be loaded.
const RenderScene* builtInSceneOrSkip(benchmark::State& state);

// Viewpoints spread over the orbit and the initial height and pitch ranges, as the planner's
// root candidates and children are: a fixed, well-mixed sequence, so every run measures the
// same work.
std::vector<CameraConfig> sampleViewpoints(const SceneSettings& settings, int count);

// CPU seconds of every thread of the process so far: on a shared machine, a steadier measure
// of the work than the wall time.
double processCpuSeconds();

}  // namespace flypath
