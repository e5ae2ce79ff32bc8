#pragma once
// The outcome of evaluating one viewpoint: its scores and the planner's quality of it. The
// planner sees only this; rendering the view is the pipeline's business (pipeline/evaluate.h).
#include "flypath/scoring/scores.h"

namespace flypath {

struct Evaluation {
    ViewScores scores;
    double quality = 0.0;    // 0 for a hard fail
    bool valid = false;      // camera outside geometry and above min_clearance
    double clearance = 0.0;  // distance to the nearest surface
};

}  // namespace flypath
