// The objectives and criteria tables. The thresholds are the paper's high-weight list (thirds
// error <= 0.04, normals fraction >= 0.25, weight >= 1.21 by default), read from the settings.
#include "flypath/planner/objectives.h"

#include <algorithm>

namespace flypath {

namespace {

double thirdsError(const ViewScores& s) { return s.thirdsError; }
double normalsFraction(const ViewScores& s) { return s.normalsFraction; }
double weight(const ViewScores& s) { return s.weight; }

// The framing term comes off the qualities that frame the subject; the normals fraction has
// no framing in it.
double thirdsQuality(const ViewScores& s) {
    return std::max(0.0, 1.0 - s.thirdsError - s.framingPenalty);
}
double normalsQuality(const ViewScores& s) { return s.normalsFraction; }
double comboQuality(const ViewScores& s) { return std::max(0.0, s.weight - s.framingPenalty); }

constexpr Objective kObjectives[] = {
    {.name = "thirds",
     .measure = thirdsError,
     .lowerIsBetter = true,
     .viewQuality = thirdsQuality,
     .highWeight = &PlannerSettings::highWeightThirdsError,
     .expansionStart = &CriterionValues::thirds,
     .refinesFraming = true},
    {.name = "normals",
     .measure = normalsFraction,
     .lowerIsBetter = false,
     .viewQuality = normalsQuality,
     .highWeight = &PlannerSettings::highWeightNormals,
     .expansionStart = &CriterionValues::normals,
     .refinesFraming = false},
    {.name = "combo",
     .measure = weight,
     .lowerIsBetter = false,
     .viewQuality = comboQuality,
     .highWeight = &PlannerSettings::highWeightCombo,
     .expansionStart = &CriterionValues::combo,
     .refinesFraming = true},
};
constexpr const Objective& kThirds = kObjectives[0];
constexpr const Objective& kNormals = kObjectives[1];
constexpr const Objective& kCombo = kObjectives[2];

constexpr CriterionPlan kCriteria[] = {
    {Criterion::Thirds, kThirds, PlannerMode::Prm,
     "thirds: quality = 1 &minus; thirds error (the rule of thirds alone)"},
    {Criterion::Normals, kNormals, PlannerMode::Prm,
     "normals: quality = normals fraction (surfaces facing the camera alone)"},
    {Criterion::Combo, kCombo, PlannerMode::Prm,
     "combo: quality = weight = (1 &minus; thirds error) + normals fraction (the paper's Eq. 2)"},
    {Criterion::Flat, kCombo, PlannerMode::Flat,
     "flat baseline: constant height and pitch (the best root's); the combo weight is reported "
     "but did not steer anything"},
    {Criterion::Random, kCombo, PlannerMode::RandomWalk,
     "random baseline: a random walk with the same deltas; the combo weight is reported but did "
     "not steer anything"},
};

}  // namespace

double Objective::quality(const ViewScores& scores, double coverageWeight) const {
    double q = viewQuality(scores);
    if (!scores.subjects.empty()) q *= 1.0 - coverageWeight * (1.0 - scores.coverage);
    return q;
}

double Objective::highWeightQuality(const PlannerSettings& planner) const {
    return lowerIsBetter ? 1.0 - planner.*highWeight : planner.*highWeight;
}

std::span<const Objective> objectives() { return kObjectives; }

std::span<const CriterionPlan> criteria() { return kCriteria; }

const CriterionPlan& criterionPlan(Criterion criterion) {
    for (const CriterionPlan& plan : kCriteria)
        if (plan.criterion == criterion) return plan;
    return kCriteria[2];  // unreachable: the table test checks every criterion has a row
}

}  // namespace flypath
