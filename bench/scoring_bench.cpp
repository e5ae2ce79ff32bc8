// Scoring and evaluation throughput. BM_Score isolates the OpenCV/scan side on a synthetic view;
// BM_EvaluateViewpoints is the planner's inner loop (render + score on the pool).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.h"
#include "flypath/core/settings.h"
#include "flypath/pipeline/evaluate.h"
#include "flypath/renderer/render_scene.h"
#include "flypath/scoring/evaluation.h"
#include "flypath/scoring/scores.h"
#include "support/synthetic_view.h"

namespace flypath {
namespace {

// A 320x240 view shaped like an evaluation render: a dark background, a subject ellipse
// (lit, two thirds of it facing the camera) and some bright seafloor clutter.
ImageBuffers syntheticView() {
    ImageBuffers view = testing::blankView(320, 240, 0.03f);
    for (int y = 0; y < view.height; ++y) {
        for (int x = 0; x < view.width; ++x) {
            const std::size_t i = std::size_t(y) * view.width + x;
            const double u = (x - 160.0) / 110.0, v = (y - 120.0) / 60.0;
            float* color = &view.color[4 * i];
            if (u * u + v * v <= 1.0) {
                view.id[i] = kIdSubject;
                view.normal[3 * i + 2] = float(0.4 + 0.6 * (1.0 - u * u));
                color[0] = 0.5f;
                color[1] = 0.45f;
                color[2] = 0.4f;
            } else if (y > 200 && (x / 16) % 3 == 0) {
                view.id[i] = kIdSeafloor;
                view.normal[3 * i + 2] = 0.8f;
                color[0] = color[1] = color[2] = 0.3f;
            }
        }
    }
    return view;
}

void BM_Score(benchmark::State& state, Detector detector) {
    const ImageBuffers view = syntheticView();
    ScoringSettings settings;
    settings.detector = detector;
    for (auto _ : state) {
        ViewScores scores = scoreView(view, settings);
        benchmark::DoNotOptimize(scores);
    }
    state.counters["scores_per_second"] =
        benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
// Registered as BM_Score/mask and BM_Score/contour, in microseconds per view.
BENCHMARK_CAPTURE(BM_Score, mask, Detector::Mask)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Score, contour, Detector::Contour)->Unit(benchmark::kMicrosecond);

// BENCHMARKS.md: full evaluations (render the evaluation buffers, score) of the built-in
// scene at 320x240, combo criterion, a batch of 64 on the pool as the planner evaluates.
void BM_EvaluateViewpoints(benchmark::State& state) {
    const RenderScene* scene = builtInSceneOrSkip(state);
    if (!scene) return;
    const ViewEvaluator evaluator(*scene, Criterion::Combo);
    const std::vector<CameraConfig> configs =
        sampleViewpoints(scene->settings(), static_cast<int>(state.range(0)));
    evaluator.evaluate(configs);  // warm the per-thread buffers
    for (auto _ : state) {
        std::vector<Evaluation> results = evaluator.evaluate(configs);
        benchmark::DoNotOptimize(results.data());
    }
    state.counters["evaluations_per_second"] = benchmark::Counter(
        double(state.iterations()) * double(configs.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EvaluateViewpoints)->Arg(64)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace flypath
