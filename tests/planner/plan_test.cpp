// Plans by criterion: the baselines and best-of-N, on an analytic scorer.
#include "flypath/planner/plan.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flypath/scoring/evaluation.h"
#include "support/analytic_evaluation.h"

namespace flypath {
namespace {

// Best at height 9, pitch 20; cameras below height 3 count as inside geometry.
Evaluation analyticEvaluation(const CameraConfig& c) {
    const double landscape = std::exp(-(c.height - 9.0) * (c.height - 9.0) / 30.0 -
                                      (c.pitchDeg - 20.0) * (c.pitchDeg - 20.0) / 800.0);
    return testing::landscapeEvaluation(landscape, c.height >= 3.0);
}

PlanningProblem analyticProblem(Criterion criterion) {
    PlanningProblem problem;
    problem.criterion = criterion;
    problem.scorer = [](const std::vector<CameraConfig>& configs) {
        std::vector<Evaluation> result;
        for (const CameraConfig& c : configs) result.push_back(analyticEvaluation(c));
        return result;
    };
    problem.groundHeight = [](double x, double) { return 1.0 + 0.05 * x; };
    return problem;
}

TEST(Criteria, FlatKeepsTheRootsHeightPitchAndRadius) {
    const PlanningProblem problem = analyticProblem(Criterion::Flat);
    Expected<PlannedPath> path = planPath(problem);
    ASSERT_TRUE(path) << path.error().message;
    ASSERT_EQ(path->keyframes.size(), 12u);
    const CameraConfig& root = path->keyframes[0].config;
    // The root is the best candidate by (combo) quality.
    double best = 0.0;
    for (const CameraConfig& c : PrmPlanner::rootCandidates(problem))
        best = std::max(best, analyticEvaluation(c).quality);
    EXPECT_EQ(path->keyframes[0].quality(), best);
    for (std::size_t k = 0; k < path->keyframes.size(); ++k) {
        const RoadmapNode& node = path->keyframes[k];
        EXPECT_EQ(node.config.height, root.height);
        EXPECT_EQ(node.config.pitchDeg, root.pitchDeg);
        EXPECT_EQ(node.config.radius, root.radius);
        EXPECT_NEAR(node.config.angleDeg, 360.0 * static_cast<double>(k) / 11.0, 1e-9);
        EXPECT_EQ(node.depth, static_cast<int>(k));
        EXPECT_EQ(node.quality(), analyticEvaluation(node.config).quality);
    }
    EXPECT_EQ(path->evaluations, 200 + 11);
}

TEST(Criteria, RandomWalkStaysWithinDeltasAndClamps) {
    const PlanningProblem problem = analyticProblem(Criterion::Random);
    Expected<PlannedPath> path = planPath(problem);
    ASSERT_TRUE(path) << path.error().message;
    ASSERT_EQ(path->keyframes.size(), 12u);
    EXPECT_EQ(path->evaluations, 12);
    const double eps = 1e-9;
    for (std::size_t k = 1; k < path->keyframes.size(); ++k) {
        const CameraConfig& a = path->keyframes[k - 1].config;
        const CameraConfig& b = path->keyframes[k].config;
        EXPECT_NEAR(b.angleDeg - a.angleDeg, 360.0 / 11.0, 1e-9);
        EXPECT_LE(std::abs(b.radius - a.radius), problem.orbit.radiusDelta + eps);
        EXPECT_GE(b.radius, problem.orbit.radiusMin);
        EXPECT_LE(b.radius, problem.orbit.radiusMax);
        const glm::dvec3 p = orbitPosition(b, problem.orbit);
        const double lowest = problem.groundHeight(p.x, p.z) + problem.orbit.minClearance;
        EXPECT_GE(b.height, lowest - eps);
        EXPECT_LE(b.height, problem.orbit.maxHeight + eps);
        if (std::abs(b.height - lowest) > eps &&
            std::abs(b.height - problem.orbit.maxHeight) > eps) {
            EXPECT_LE(std::abs(b.height - a.height), problem.camera.heightDelta + eps);
        }
        EXPECT_LE(std::abs(b.pitchDeg - a.pitchDeg), problem.camera.pitchDeltaDeg + eps);
        EXPECT_GE(b.pitchDeg, problem.planner.pitchLimitMinDeg);
        EXPECT_LE(b.pitchDeg, problem.planner.pitchLimitMaxDeg);
    }
    // Same seed, same walk; another seed, another walk.
    Expected<PlannedPath> again = planPath(problem);
    EXPECT_EQ(again->keyframes[5].config.height, path->keyframes[5].config.height);
    PlanningProblem other = problem;
    other.planner.seed = 8;
    EXPECT_NE(planPath(other)->keyframes[5].config.height, path->keyframes[5].config.height);
}

TEST(Criteria, PrmCriteriaSolve) {
    for (Criterion criterion : {Criterion::Thirds, Criterion::Normals, Criterion::Combo}) {
        Expected<PlannedPath> path = planPath(analyticProblem(criterion));
        ASSERT_TRUE(path) << path.error().message;
        EXPECT_EQ(path->keyframes.size(), 12u);
        EXPECT_EQ(path->criterion, criterion);
        EXPECT_GT(path->roadmap.size(), 11u);
    }
}

TEST(Criteria, BestOfKeepsTheHighestAverage) {
    const PlanningProblem problem = analyticProblem(Criterion::Combo);
    Expected<PlannedPath> best = planBestOf(problem, 5);
    ASSERT_TRUE(best) << best.error().message;
    double bestAverage = -1.0;
    std::uint64_t bestSeed = 0;
    for (std::uint64_t i = 0; i < 5; ++i) {
        PlanningProblem seeded = problem;
        seeded.planner.seed = problem.planner.seed + i;
        Expected<PlannedPath> path = planPath(seeded);
        ASSERT_TRUE(path);
        if (path->averageQuality() > bestAverage) {
            bestAverage = path->averageQuality();
            bestSeed = seeded.planner.seed;
        }
    }
    EXPECT_EQ(best->seed, bestSeed);
    EXPECT_EQ(best->averageQuality(), bestAverage);
}

TEST(Criteria, BestOfTiesGoToTheLowerSeed) {
    PlanningProblem problem = analyticProblem(Criterion::Combo);
    problem.scorer = [](const std::vector<CameraConfig>& configs) {
        std::vector<Evaluation> result(configs.size());
        for (Evaluation& e : result) {
            e.valid = true;
            e.quality = 1.0;
        }
        return result;
    };
    Expected<PlannedPath> best = planBestOf(problem, 4);
    ASSERT_TRUE(best);
    EXPECT_EQ(best->seed, problem.planner.seed);
}

TEST(Criteria, FailuresBecomeErrors) {
    PlanningProblem problem = analyticProblem(Criterion::Combo);
    problem.planner.nodes = 1;
    Expected<PlannedPath> bad = planPath(problem);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().kind, Error::Kind::BadInput);
    problem = analyticProblem(Criterion::Combo);
    problem.planner.maxEvaluations = 150;
    Expected<PlannedPath> limited = planPath(problem);
    ASSERT_FALSE(limited);
    EXPECT_EQ(limited.error().kind, Error::Kind::Runtime);
    EXPECT_NE(limited.error().message.find("max_evaluations"), std::string::npos);
}

}  // namespace
}  // namespace flypath
