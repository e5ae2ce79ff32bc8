#pragma once
// The planner tests' analytic scorer: an evaluation whose scores follow a known quality
// landscape (1 at its best, falling towards 0), so a test knows where the planner should go.
#include "flypath/scoring/evaluation.h"

namespace flypath::testing {

// The evaluation of a camera where the landscape is `landscape` (0..1): thirds error
// 1 - landscape, normals fraction 0.4 landscape, their weight; quality 0 when not `valid`
// (the camera inside geometry).
inline Evaluation landscapeEvaluation(double landscape, bool valid) {
    Evaluation e;
    e.valid = valid;
    e.scores.thirdsError = 1.0 - landscape;
    e.scores.normalsFraction = 0.4 * landscape;
    e.scores.weight = (1.0 - e.scores.thirdsError) + e.scores.normalsFraction;
    e.quality = e.valid ? e.scores.weight : 0.0;
    return e;
}

}  // namespace flypath::testing
