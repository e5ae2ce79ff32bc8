#pragma once
// Batch evaluation of viewpoints: render the evaluation buffers, check validity, score. Many
// views run on the oneTBB pool, one view per task, with per-thread buffers reused.
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/renderer/render_scene.h"
#include "flypath/scoring/evaluation.h"
#include "flypath/scoring/scores.h"

namespace flypath {

class ViewEvaluator {
public:
    // Uses scene.settings().evaluation for size, detector and thresholds.
    ViewEvaluator(const RenderScene& scene, Criterion criterion);

    // Results in input order; deterministic whatever the thread count.
    std::vector<Evaluation> evaluate(const std::vector<CameraConfig>& configs) const;
    // One view, single-threaded, into caller-provided buffers.
    Evaluation evaluateOne(const CameraConfig& config, ImageBuffers& scratch) const;

    // The render options an evaluation uses (what the detector needs, nothing more).
    RenderOptions renderOptions() const;
    Criterion criterion() const { return criterion_; }
    const ScoringSettings& scoring() const { return scoring_; }

private:
    const RenderScene& scene_;
    Criterion criterion_;
    ScoringSettings scoring_;
};

}  // namespace flypath
