// The objectives and criteria tables: every entry checked as a whole, then each objective's
// quality on known scores.
#include "flypath/planner/objectives.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace flypath {
namespace {

ViewScores viewScores(double thirdsError, double normalsFraction) {
    ViewScores scores;
    scores.thirdsError = thirdsError;
    scores.normalsFraction = normalsFraction;
    scores.weight = (1.0 - thirdsError) + normalsFraction;
    scores.subjectSeen = true;
    return scores;
}

// Views around every default threshold and on it: thirds error 0.04, normals 0.25, weight 1.21.
std::vector<ViewScores> gridViews() {
    std::vector<ViewScores> views;
    for (double thirds : {0.0, 0.01, 0.03, 0.04, 0.05, 0.1, 0.3, 1.0})
        for (double normals : {0.0, 0.1, 0.2, 0.25, 0.26, 0.3, 0.6})
            views.push_back(viewScores(thirds, normals));
    ViewScores onCombo = viewScores(0.0, 0.0);
    onCombo.weight = 1.21;
    views.push_back(onCombo);
    return views;
}

bool measureMeetsThreshold(const Objective& objective, const ViewScores& scores,
                           const PlannerSettings& planner) {
    const double measure = objective.measure(scores);
    const double threshold = planner.*objective.highWeight;
    return objective.lowerIsBetter ? measure <= threshold : measure >= threshold;
}

PlannerSettings otherThresholds() {
    PlannerSettings planner;
    planner.highWeightThirdsError = 0.1;
    planner.highWeightNormals = 0.3;
    planner.highWeightCombo = 1.0;
    return planner;
}

TEST(Objectives, EveryEntryIsACriterionAndItsThresholdHoldsForItsQuality) {
    std::set<std::string> names;
    for (const Objective& objective : objectives()) {
        SCOPED_TRACE(objective.name);
        EXPECT_TRUE(names.insert(objective.name).second) << "names are unique";
        // Its name is the criterion that plans by it, with the PRM.
        const std::optional<Criterion> criterion = parseCriterion(objective.name);
        ASSERT_TRUE(criterion);
        EXPECT_EQ(&objectiveOf(*criterion), &objective);
        EXPECT_EQ(criterionPlan(*criterion).mode, PlannerMode::Prm);
        // A view joins the high-weight list by its quality exactly when its own measure meets
        // the settings' threshold, and the grid has views on both sides.
        for (const PlannerSettings& planner : {PlannerSettings{}, otherThresholds()}) {
            int above = 0, below = 0;
            for (const ViewScores& scores : gridViews()) {
                const bool joins =
                    objective.quality(scores) >= objective.highWeightQuality(planner);
                EXPECT_EQ(joins, measureMeetsThreshold(objective, scores, planner))
                    << "thirds error " << scores.thirdsError << ", normals "
                    << scores.normalsFraction << ", weight " << scores.weight;
                (joins ? above : below) += 1;
            }
            EXPECT_GT(above, 0);
            EXPECT_GT(below, 0);
        }
        EXPECT_GE(objective.quality(viewScores(1.0, 0.0)), 0.0);
    }
    EXPECT_EQ(names.size(), 3u);
}

TEST(Objectives, ThePapersThresholdsAsQualities) {
    const PlannerSettings planner;
    EXPECT_EQ(objectiveOf(Criterion::Thirds).highWeightQuality(planner), 1.0 - 0.04);
    EXPECT_EQ(objectiveOf(Criterion::Normals).highWeightQuality(planner), 0.25);
    EXPECT_EQ(objectiveOf(Criterion::Combo).highWeightQuality(planner), 1.21);
    // The expansion threshold starts at the objective's own planner.expansion_start value.
    EXPECT_EQ(planner.expansionStart.*objectiveOf(Criterion::Thirds).expansionStart, 0.80);
    EXPECT_EQ(planner.expansionStart.*objectiveOf(Criterion::Normals).expansionStart, 0.10);
    EXPECT_EQ(planner.expansionStart.*objectiveOf(Criterion::Combo).expansionStart, 0.90);
}

TEST(CriteriaTable, EveryNameHasOneRowThatParsesBack) {
    const auto names = enumNames(Criterion{});
    ASSERT_EQ(criteria().size(), names.size());
    std::set<std::string> seen;
    for (std::size_t i = 0; i < criteria().size(); ++i) {
        const CriterionPlan& plan = criteria()[i];
        const std::string name = criterionName(plan.criterion);
        SCOPED_TRACE(name);
        EXPECT_TRUE(seen.insert(name).second) << "names are unique";
        EXPECT_EQ(plan.criterion, names[i].value) << "in the order of the names: the study's rows";
        EXPECT_EQ(parseCriterion(name), plan.criterion);
        EXPECT_EQ(&criterionPlan(plan.criterion), &plan);
        EXPECT_NE(std::string(plan.summary).find(name), std::string::npos);
    }
}

TEST(CriteriaTable, TheBaselinesArePlannerModesThatReportTheComboQuality) {
    EXPECT_EQ(criterionPlan(Criterion::Flat).mode, PlannerMode::Flat);
    EXPECT_EQ(criterionPlan(Criterion::Random).mode, PlannerMode::RandomWalk);
    EXPECT_EQ(&objectiveOf(Criterion::Flat), &objectiveOf(Criterion::Combo));
    EXPECT_EQ(&objectiveOf(Criterion::Random), &objectiveOf(Criterion::Combo));
    EXPECT_EQ(criterionPlan(Criterion::Thirds).mode, PlannerMode::Prm);
    EXPECT_EQ(criterionPlan(Criterion::Normals).mode, PlannerMode::Prm);
    EXPECT_EQ(criterionPlan(Criterion::Combo).mode, PlannerMode::Prm);
}

TEST(Objectives, QualityByCriterion) {
    const ViewScores scores = viewScores(0.1, 0.3);  // weight 1.2
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Thirds).quality(scores), 0.9);
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Normals).quality(scores), 0.3);
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Combo).quality(scores), 1.2);
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Flat).quality(scores), 1.2);
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Random).quality(scores), 1.2);
    EXPECT_EQ(objectiveOf(Criterion::Thirds).measure(scores), 0.1);
    EXPECT_EQ(objectiveOf(Criterion::Normals).measure(scores), 0.3);
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Combo).measure(scores), 1.2);
}

TEST(Objectives, TheFramingPenaltyComesOffTheThirdsAndComboQualities) {
    ViewScores scores = viewScores(0.1, 0.2);  // weight 1.1
    scores.framingPenalty = 0.5;
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Thirds).quality(scores), 0.4);
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Combo).quality(scores), 0.6);
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Flat).quality(scores), 0.6);
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Normals).quality(scores), 0.2);  // no framing term
    EXPECT_TRUE(objectiveOf(Criterion::Thirds).refinesFraming);
    EXPECT_TRUE(objectiveOf(Criterion::Combo).refinesFraming);
    EXPECT_FALSE(objectiveOf(Criterion::Normals).refinesFraming);
    scores.framingPenalty = 0.0;
    EXPECT_DOUBLE_EQ(objectiveOf(Criterion::Combo).quality(scores), 1.1);
    // Never below the hard fail's 0.
    scores.framingPenalty = 1.0;
    EXPECT_EQ(objectiveOf(Criterion::Thirds).quality(scores), 0.0);
    EXPECT_NEAR(objectiveOf(Criterion::Combo).quality(scores), 0.1, 1e-12);
}

TEST(Objectives, CoverageScalesTheQualityOfSeveralSubjectsOnly) {
    ViewScores scores = viewScores(0.1, 0.3);
    scores.coverage = 0.4;
    const Objective& combo = objectiveOf(Criterion::Combo);
    // One subject: its list stays empty and the coverage weight changes nothing.
    EXPECT_EQ(combo.quality(scores, 0.5), combo.quality(scores));
    scores.subjects.resize(2);
    const double base = combo.quality(scores);
    EXPECT_NEAR(combo.quality(scores, 0.5), base * (1.0 - 0.5 * (1.0 - 0.4)), 1e-12);
    EXPECT_NEAR(objectiveOf(Criterion::Thirds).quality(scores, 1.0), 0.9 * 0.4, 1e-12);
}

}  // namespace
}  // namespace flypath
