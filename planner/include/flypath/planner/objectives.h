#pragma once
// What the planner maximizes, as tables (docs/scoring.md "The planner"). An objective is a view's
// quality computed from its scores, with its thresholds; a criterion, the name a user picks, is
// an objective and a planner mode. A new criterion is its name in settings.h's Criterion and a
// row of each table (objectives.cpp); objectives_test.cpp checks every row.
#include <span>

#include "flypath/core/settings.h"
#include "flypath/scoring/scores.h"

namespace flypath {

struct Objective {
    const char* name;  // the criterion that plans by it
    // The view's own measure, what the paper's tables average (thirds error, normals fraction,
    // weight), and whether a lower one is better.
    double (*measure)(const ViewScores& scores);
    bool lowerIsBetter;
    // The quality before the several-subjects coverage factor: higher is better, never below 0.
    double (*viewQuality)(const ViewScores& scores);
    // The high-weight list's threshold on the measure (planner.high_weight.*), and where the
    // expansion threshold on the quality starts (planner.expansion_start.*).
    double PlannerSettings::*highWeight;
    double CriterionValues::*expansionStart;
    // The quality rises as the subject's top edge nears the thirds line, so the PRM's framing
    // refinement (PrmOptions::refineFraming) has a line to aim at.
    bool refinesFraming;

    // The planner's quality of a view: viewQuality, and with several subjects times
    // 1 - coverageWeight x (1 - coverage).
    double quality(const ViewScores& scores, double coverageWeight = 0.0) const;
    // The quality a view needs to join the high-weight list: the threshold, or 1 minus it for a
    // measure where lower is better (a thirds error of 0.04 is a quality of 0.96).
    double highWeightQuality(const PlannerSettings& planner) const;
};

// Every objective: thirds, normals, combo.
std::span<const Objective> objectives();

// How the planner searches: the paper's PRM (Algorithm 1), or one of its two baselines (plan.h).
enum class PlannerMode { Prm, Flat, RandomWalk };

// A criterion as --criterion and path.json name it. The baselines report their objective's
// quality, but it does not steer them.
struct CriterionPlan {
    Criterion criterion;
    const Objective& objective;
    PlannerMode mode;
    const char* summary;  // what the criterion's quality means, as the report prints it (HTML)
};

// Every criterion, in the order of enumNames(Criterion): the study's rows.
std::span<const CriterionPlan> criteria();
const CriterionPlan& criterionPlan(Criterion criterion);
inline const Objective& objectiveOf(Criterion criterion) {
    return criterionPlan(criterion).objective;
}

}  // namespace flypath
