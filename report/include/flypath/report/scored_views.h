#pragma once
// Views the way the planner scored them, with the score overlay drawn on, and contact sheets of
// them: the report's keyframe cards and the study's sheets.
#include <cstdint>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/core/settings.h"
#include "flypath/renderer/render_scene.h"
#include "flypath/scoring/evaluation.h"

namespace flypath {

// A view the way the planner scored it: rendered at the evaluation size (shaded, so people see
// what the camera sees), with the bounding box, thirds lines and camera-facing pixels drawn on.
struct ScoredView {
    CameraConfig config;
    Evaluation evaluation;
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> overlay;  // RGB, width * height * 3
};
// Scores with a ViewEvaluator for `criterion` (the quality column follows it); all three
// measures are always filled in.
std::vector<ScoredView> scoreViews(const RenderScene& scene, Criterion criterion,
                                   const std::vector<CameraConfig>& configs);
// Keyframe images side by side in rows of `columns`, each enlarged by a whole factor until it is
// at least minWidth pixels wide (small evaluation sizes stay legible, pixels stay honest).
struct ContactSheet {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;
};
ContactSheet makeContactSheet(const std::vector<ScoredView>& views, int columns, int minWidth);

}  // namespace flypath
