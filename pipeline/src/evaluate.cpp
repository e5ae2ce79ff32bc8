// Viewpoint evaluation: validity, render, score. Parallel over views (one view per task), each
// view rendered single-threaded into its thread's reused buffers.
#include "flypath/pipeline/evaluate.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "flypath/planner/objectives.h"
#include "flypath/scoring/evaluation.h"

namespace flypath {

namespace {

// One set of evaluation buffers per thread, kept for the life of the program: the planner
// calls evaluate() with small batches, and fresh buffers each batch would mean megabytes of
// allocation and page faults per batch. render() resizes them as needed.
tbb::enumerable_thread_specific<ImageBuffers>& threadScratch() {
    static tbb::enumerable_thread_specific<ImageBuffers> scratch;
    return scratch;
}

}  // namespace

ViewEvaluator::ViewEvaluator(const RenderScene& scene, Criterion criterion)
    : scene_(scene), criterion_(criterion), scoring_(ScoringSettings::from(scene.settings())) {}

RenderOptions ViewEvaluator::renderOptions() const {
    const EvaluationSettings& evaluation = scene_.settings().evaluation;
    RenderOptions options;
    options.width = evaluation.width;
    options.height = evaluation.height;
    options.spp = evaluation.spp;
    // The mask detector reads only ids and normals: primary rays, no shading, no shadow rays.
    options.shade = scoring_.detector == Detector::Contour;
    // The mask scores read only subject pixels: trace just the subject's screen rectangle.
    options.subjectOnly = scoring_.detector == Detector::Mask;
    // evaluate() is already parallel over views.
    options.parallel = false;
    return options;
}

Evaluation ViewEvaluator::evaluateOne(const CameraConfig& config, ImageBuffers& scratch) const {
    const SceneSettings& settings = scene_.settings();
    const CameraPose pose = poseFromConfig(config, settings.orbit, settings.camera.fovDeg);

    Evaluation evaluation;
    evaluation.clearance = scene_.clearance(pose.position);
    const double heightAboveGround =
        pose.position.y - scene_.groundHeight(pose.position.x, pose.position.z);
    evaluation.valid = evaluation.clearance >= settings.orbit.minClearance &&
                       heightAboveGround >= settings.orbit.minClearance;
    if (!evaluation.valid) return evaluation;  // a hard fail: quality 0, nothing to render

    const RenderOptions options = renderOptions();
    scene_.render(pose, options, scratch);
    evaluation.scores = scoreView(scratch, scoring_);
    if (scoring_.framing) {
        const ScreenRect whole = scene_.subjectScreenRect(pose, options.width, options.height);
        // Only a footprint track looks at the part between the frame's sides.
        const ScreenRect betweenSides =
            scoring_.sidesMayCut
                ? scene_.subjectScreenRectBetweenSides(pose, options.width, options.height)
                : whole;
        applyFraming(evaluation.scores, whole, betweenSides, options.width, options.height,
                     scoring_);
    }
    if (!settings.pointsOfInterest.empty()) {
        scorePoints(evaluation.scores, pose, settings.pointsOfInterest, options.width,
                    options.height, scoring_.pointFramedDistance, [&](std::size_t i) {
                        return scene_.pointVisible(pose.position, settings.pointsOfInterest[i]);
                    });
    }
    evaluation.quality =
        objectiveOf(criterion_).quality(evaluation.scores, scoring_.coverageWeight);
    return evaluation;
}

std::vector<Evaluation> ViewEvaluator::evaluate(const std::vector<CameraConfig>& configs) const {
    std::vector<Evaluation> results(configs.size());
    auto& scratch = threadScratch();
    // Each result depends only on its own config, so any schedule gives the same vector.
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, configs.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t i = range.begin(); i != range.end(); ++i) {
                // Isolated, so that a nested wait inside (OpenCV runs on the same pool) never
                // starts another view on this thread while it holds the thread's buffers.
                tbb::this_task_arena::isolate(
                    [&] { results[i] = evaluateOne(configs[i], scratch.local()); });
            }
        },
        tbb::simple_partitioner());
    return results;
}

}  // namespace flypath
