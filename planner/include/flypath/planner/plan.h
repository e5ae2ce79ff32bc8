#pragma once
// A whole plan by criterion: the PRM or one of the paper's two baselines, as the criterion's
// planner mode says (objectives.h), and best-of-N. Still free of rendering: everything comes
// through the problem's scorer, so tests run it on analytic scores.
#include <functional>
#include <vector>

#include "flypath/core/expected.h"
#include "flypath/planner/prm.h"

namespace flypath {

struct PlannedPath {
    Criterion criterion = Criterion::Combo;
    std::uint64_t seed = 0;
    std::vector<RoadmapNode> keyframes;  // root -> leaf; depth k at index k
    std::vector<RoadmapNode> roadmap;    // every node inserted; keyframes' parents index it
    std::vector<int> pathNodes;          // roadmap index of each keyframe
    long evaluations = 0;                // root candidates included
    long iterations = 0;                 // PRM selections (0 for the baselines)
    double averageQuality() const;
};

struct PlanCallbacks {
    std::function<void(const PlanProgress&)> progress;
    std::function<void(const SelectionTrace&)> selection;  // PRM criteria only
};

// Plans one path with problem.planner.seed. PRM failures become errors: bad settings are
// Error::badInput, the rest (no valid root, evaluation limit) Error::runtime, naming the cause.
Expected<PlannedPath> planPath(const PlanningProblem& problem, const PlanCallbacks& callbacks = {},
                               const PrmOptions& options = {});

// Plans `count` paths from seeds seed..seed+count-1 and keeps the one with the best average
// keyframe quality (ties: the lower seed). Plans that fail are skipped; if all fail, the first
// error is returned.
Expected<PlannedPath> planBestOf(const PlanningProblem& problem, int count,
                                 const PlanCallbacks& callbacks = {},
                                 const PrmOptions& options = {});

// The baselines. flat: the root (best of the root candidates by the scorer's quality, which for
// the flat criterion is the combo weight) held at constant radius, height and pitch along the
// arc. random: a random walk from a random root with the PRM's deltas and clamps; no score
// steers it. Both evaluate every keyframe, for reporting only.
Expected<PlannedPath> planFlat(const PlanningProblem& problem);
Expected<PlannedPath> planRandomWalk(const PlanningProblem& problem);
// The random walk's stream (root and steps).
inline constexpr std::uint64_t kRandomWalkStream = 2;

}  // namespace flypath
