// The PRM alone, on an analytic scorer: no rendering.
#include "flypath/planner/prm.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <map>

#include "flypath/planner/objectives.h"
#include "flypath/scoring/evaluation.h"
#include "support/analytic_evaluation.h"

namespace flypath {
namespace {

// A smooth, known quality landscape: best at height 9, pitch 20, a little better near angle 0.
// Cameras below height 3 count as inside geometry. Evaluated with tbb::parallel_for so thread
// counts can be compared.
Evaluation analyticEvaluation(const CameraConfig& c) {
    const double landscape = std::exp(-(c.height - 9.0) * (c.height - 9.0) / 30.0 -
                                      (c.pitchDeg - 20.0) * (c.pitchDeg - 20.0) / 800.0 -
                                      (c.radius - 27.0) * (c.radius - 27.0) / 50.0) *
                             (0.85 + 0.15 * std::cos(glm::radians(c.angleDeg)));
    Evaluation e = testing::landscapeEvaluation(landscape, c.height >= 3.0);
    e.clearance = c.height;
    return e;
}

std::vector<Evaluation> parallelScorer(const std::vector<CameraConfig>& configs) {
    std::vector<Evaluation> result(configs.size());
    tbb::parallel_for(std::size_t{0}, configs.size(),
                      [&](std::size_t i) { result[i] = analyticEvaluation(configs[i]); });
    return result;
}

double slopedGround(double x, double z) { return 0.5 + 0.08 * x + 0.03 * z; }

PlanningProblem analyticProblem(int batch = 8, std::uint64_t seed = 7) {
    PlanningProblem problem;
    problem.planner.batch = batch;
    problem.planner.seed = seed;
    problem.criterion = Criterion::Combo;
    problem.scorer = parallelScorer;
    problem.groundHeight = slopedGround;
    return problem;
}

void expectSameRoadmap(const std::vector<RoadmapNode>& a, const std::vector<RoadmapNode>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].parent, b[i].parent) << i;
        EXPECT_EQ(a[i].depth, b[i].depth) << i;
        EXPECT_EQ(a[i].config.angleDeg, b[i].config.angleDeg) << i;
        EXPECT_EQ(a[i].config.radius, b[i].config.radius) << i;
        EXPECT_EQ(a[i].config.height, b[i].config.height) << i;
        EXPECT_EQ(a[i].config.pitchDeg, b[i].config.pitchDeg) << i;
        EXPECT_EQ(a[i].quality(), b[i].quality()) << i;
    }
}

// Solves the problem make() returns in task arenas of 1, 2 and 4 threads; the roadmaps must match.
template <typename MakeProblem>
void expectSameRoadmapOnAnyThreadCount(MakeProblem make) {
    std::vector<std::vector<RoadmapNode>> roadmaps;
    for (int threads : {1, 2, 4}) {
        tbb::task_arena arena(threads);
        arena.execute([&] {
            PrmPlanner planner(make());
            ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
            roadmaps.push_back(planner.roadmap());
        });
    }
    ASSERT_EQ(roadmaps.size(), 3u);
    expectSameRoadmap(roadmaps[0], roadmaps[1]);
    expectSameRoadmap(roadmaps[0], roadmaps[2]);
}

TEST(Prm, SolvesAndThePathIsAChainFromRootToLeaf) {
    PrmPlanner planner(analyticProblem());
    ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
    const std::vector<int> path = planner.path();
    ASSERT_EQ(path.size(), 12u);
    const auto& roadmap = planner.roadmap();
    EXPECT_EQ(roadmap[static_cast<std::size_t>(path[0])].parent, -1);
    for (std::size_t k = 0; k < path.size(); ++k) {
        const RoadmapNode& node = roadmap[static_cast<std::size_t>(path[k])];
        EXPECT_EQ(node.depth, static_cast<int>(k));
        EXPECT_TRUE(node.evaluation.valid);
        if (k > 0) {
            EXPECT_EQ(node.parent, path[k - 1]);
        }
    }
    // Every parent precedes its child and is one level up.
    for (std::size_t i = 1; i < roadmap.size(); ++i) {
        ASSERT_GE(roadmap[i].parent, 0);
        ASSERT_LT(roadmap[i].parent, static_cast<int>(i));
        EXPECT_EQ(roadmap[i].depth, roadmap[static_cast<std::size_t>(roadmap[i].parent)].depth + 1);
    }
    // The root candidates plus one evaluation per inserted child.
    EXPECT_EQ(planner.evaluations(), 200 + static_cast<long>(roadmap.size()) - 1);
}

TEST(Prm, RootIsTheBestCandidate) {
    const PlanningProblem problem = analyticProblem();
    PrmPlanner planner(problem);
    ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
    const std::vector<CameraConfig> candidates = PrmPlanner::rootCandidates(problem);
    ASSERT_EQ(candidates.size(), 200u);
    double best = -1.0;
    for (const CameraConfig& c : candidates) {
        EXPECT_EQ(c.angleDeg, 0.0);
        EXPECT_GE(c.radius, problem.orbit.radiusMin);
        EXPECT_LE(c.radius, problem.orbit.radiusMax);
        EXPECT_GE(c.height, problem.camera.heightMin);
        EXPECT_LE(c.height, problem.camera.heightMax);
        EXPECT_GE(c.pitchDeg, problem.camera.pitchMinDeg);
        EXPECT_LE(c.pitchDeg, problem.camera.pitchMaxDeg);
        best = std::max(best, analyticEvaluation(c).quality);
    }
    EXPECT_EQ(planner.roadmap()[0].quality(), best);
}

TEST(Prm, ChildrenRespectDeltasClampsAndArcSteps) {
    PlanningProblem problem = analyticProblem();
    problem.orbit.maxHeight = 10.0;  // low enough that the ceiling clamp is exercised
    problem.planner.pitchLimitMaxDeg = 25.0;
    problem.planner.nodes = 24;
    PrmPlanner planner(problem);
    ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
    const double step = problem.orbit.arcDeg / (problem.planner.nodes - 1);
    const double eps = 1e-9;
    const auto& orbit = problem.orbit;
    const auto& camera = problem.camera;
    int clampedHigh = 0;
    for (std::size_t i = 1; i < planner.roadmap().size(); ++i) {
        const RoadmapNode& child = planner.roadmap()[i];
        const CameraConfig& parent =
            planner.roadmap()[static_cast<std::size_t>(child.parent)].config;
        const CameraConfig& c = child.config;
        EXPECT_NEAR(c.angleDeg - parent.angleDeg, step, 1e-9);
        EXPECT_NEAR(c.angleDeg, step * child.depth, 1e-9);

        EXPECT_GE(c.radius, orbit.radiusMin);
        EXPECT_LE(c.radius, orbit.radiusMax);
        EXPECT_LE(std::abs(c.radius - parent.radius), orbit.radiusDelta + eps);

        const glm::dvec3 p = orbitPosition(c, orbit);
        const double lowest = slopedGround(p.x, p.z) + orbit.minClearance;
        EXPECT_GE(c.height, lowest - eps);
        if (lowest <= orbit.maxHeight) {
            EXPECT_LE(c.height, orbit.maxHeight + eps);
        }
        const bool atBound =
            std::abs(c.height - lowest) < eps || std::abs(c.height - orbit.maxHeight) < eps;
        if (!atBound) {
            EXPECT_LE(std::abs(c.height - parent.height), camera.heightDelta + eps);
        }
        if (std::abs(c.height - orbit.maxHeight) < eps) ++clampedHigh;

        EXPECT_GE(c.pitchDeg, problem.planner.pitchLimitMinDeg);
        EXPECT_LE(c.pitchDeg, problem.planner.pitchLimitMaxDeg);
        EXPECT_LE(std::abs(c.pitchDeg - parent.pitchDeg), camera.pitchDeltaDeg + eps);
    }
    EXPECT_GT(clampedHigh, 0);
    EXPECT_NEAR(planner.roadmap()[static_cast<std::size_t>(planner.path().back())].config.angleDeg,
                orbit.arcDeg, 1e-12);
}

TEST(Prm, SelectionAlternatesBetweenTheTwoRules) {
    PrmPlanner planner(analyticProblem());
    std::vector<SelectionTrace> traces;
    planner.setSelectionObserver([&](const SelectionTrace& t) { traces.push_back(t); });
    ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
    ASSERT_EQ(static_cast<long>(traces.size()), planner.iterations());
    int highWeight = 0;
    int threshold = 0;
    int frontier = 0;
    for (std::size_t i = 0; i < traces.size(); ++i) {
        const SelectionTrace& t = traces[i];
        EXPECT_EQ(t.iteration, static_cast<long>(i));
        if (t.iteration % 2 == 1) {
            EXPECT_TRUE(t.rule == SelectionRule::Threshold || t.rule == SelectionRule::BestFallback)
                << i;
        } else {
            EXPECT_TRUE(t.rule == SelectionRule::HighWeight || t.rule == SelectionRule::Frontier)
                << i;
            if (t.highWeightSize == 0) {
                EXPECT_EQ(t.rule, SelectionRule::Frontier) << i;
            }
        }
        const RoadmapNode& node = planner.roadmap()[static_cast<std::size_t>(t.node)];
        if (t.rule == SelectionRule::HighWeight) {
            ++highWeight;
            EXPECT_GE(node.quality(), 1.21);
        } else if (t.rule == SelectionRule::Threshold) {
            ++threshold;
            EXPECT_GE(node.quality(), t.threshold);
        } else if (t.rule == SelectionRule::Frontier) {
            ++frontier;
        }
        EXPECT_TRUE(node.evaluation.valid);
        EXPECT_LT(node.depth, 11);
    }
    EXPECT_GT(highWeight, 0);
    EXPECT_GT(threshold, 0);
    EXPECT_GT(frontier, 0);  // the analytic landscape has no high-weight views near 180 deg
}

TEST(Prm, ThresholdDecaysEveryIteration) {
    PlanningProblem problem = analyticProblem(3);
    problem.planner.expansionStart.combo = 0.05;  // every valid node qualifies: no extra decay
    problem.planner.expansionDecay = 0.9;
    PrmPlanner planner(problem);
    std::vector<SelectionTrace> traces;
    planner.setSelectionObserver([&](const SelectionTrace& t) { traces.push_back(t); });
    ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
    double expected = 0.05;
    for (const SelectionTrace& t : traces) {
        EXPECT_EQ(t.threshold, expected) << t.iteration;
        expected *= 0.9;
    }
    EXPECT_EQ(planner.expansionThreshold(), expected);
}

TEST(Prm, UnreachableThresholdKeepsDecayingAndNeverStalls) {
    PlanningProblem problem = analyticProblem(1);
    problem.planner.expansionStart.combo = 100.0;
    problem.planner.highWeightCombo = 100.0;  // empty high-weight list: frontier every even
    PrmPlanner planner(problem);
    std::vector<SelectionTrace> traces;
    planner.setSelectionObserver([&](const SelectionTrace& t) { traces.push_back(t); });
    ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
    ASSERT_GE(traces.size(), 2u);
    EXPECT_EQ(traces[0].rule, SelectionRule::Frontier);
    EXPECT_EQ(traces[1].rule, SelectionRule::Threshold);
    // Decayed just far enough for the best expandable node to qualify.
    double best = 0.0;
    for (int i = 0; i < 2; ++i) {
        if (planner.roadmap()[static_cast<std::size_t>(i)].evaluation.valid) {
            best = std::max(best, planner.roadmap()[static_cast<std::size_t>(i)].quality());
        }
    }
    EXPECT_LE(traces[1].threshold, best);
    EXPECT_GT(traces[1].threshold, best * 0.995);

    // A decay of 1 never reaches any node: the bounded loop falls back to the best node.
    problem.planner.expansionDecay = 1.0;
    PrmOptions options;
    options.maxThresholdDecays = 50;
    PrmPlanner stuck(problem, options);
    std::vector<SelectionTrace> stuckTraces;
    stuck.setSelectionObserver([&](const SelectionTrace& t) { stuckTraces.push_back(t); });
    ASSERT_EQ(stuck.solve(Termination{}), PlanStatus::Solved);
    ASSERT_GE(stuckTraces.size(), 2u);
    EXPECT_EQ(stuckTraces[1].rule, SelectionRule::BestFallback);
    EXPECT_EQ(stuckTraces[1].threshold, 100.0);
}

TEST(Prm, HighWeightListHoldsExactlyTheNodesAboveItsThreshold) {
    for (Criterion criterion : {Criterion::Combo, Criterion::Thirds}) {
        PlanningProblem problem = analyticProblem();
        problem.criterion = criterion;
        PrmPlanner planner(problem);
        ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
        const double threshold = objectiveOf(criterion).highWeightQuality(problem.planner);
        std::vector<int> expected;
        for (std::size_t i = 0; i < planner.roadmap().size(); ++i) {
            const RoadmapNode& node = planner.roadmap()[i];
            if (node.evaluation.valid && node.quality() >= threshold)
                expected.push_back(static_cast<int>(i));
        }
        EXPECT_EQ(planner.highWeightNodes(), expected);
    }
}

// The paper's loop written out plainly, with the same random streams.
std::vector<RoadmapNode> sequentialReference(const PlanningProblem& problem) {
    const PlannerSettings& s = problem.planner;
    const OrbitSettings& orbit = problem.orbit;
    const CameraSettings& camera = problem.camera;
    std::vector<RoadmapNode> roadmap;
    {
        Rng rng(s.seed, PrmPlanner::kRootStream);
        RoadmapNode best;
        bool have = false;
        for (int i = 0; i < s.rootCandidates; ++i) {
            CameraConfig c;
            c.radius = rng.uniform(orbit.radiusMin, orbit.radiusMax);
            c.height = rng.uniform(camera.heightMin, camera.heightMax);
            c.pitchDeg = rng.uniform(camera.pitchMinDeg, camera.pitchMaxDeg);
            const Evaluation e = analyticEvaluation(c);
            if (e.valid && (!have || e.quality > best.quality())) {
                best.config = c;
                best.evaluation = e;
                have = true;
            }
        }
        roadmap.push_back(best);
    }
    double threshold = s.expansionStart.combo;
    const auto expandable = [&](const RoadmapNode& n) {
        return n.evaluation.valid && n.depth < s.nodes - 1;
    };
    for (long iteration = 0;; ++iteration) {
        Rng rng(s.seed, PrmPlanner::kExpansionStreamBase + static_cast<std::uint64_t>(iteration));
        int chosen = -1;
        if (iteration % 2 == 0) {
            // Widen the deepest level from the best node before it until it holds
            // levelBreadth views, then go on from its best.
            // (The analytic scorer reports no thirds offsets, so there is no framing
            // refinement to reproduce.)
            std::vector<int> levelSize(static_cast<std::size_t>(s.nodes), 0);
            int deepest = 0;
            for (const RoadmapNode& n : roadmap) {
                if (!n.evaluation.valid) continue;
                levelSize[static_cast<std::size_t>(n.depth)] += 1;
                deepest = std::max(deepest, n.depth);
            }
            int level = deepest;
            for (int l = 1; l <= deepest; ++l) {
                if (levelSize[static_cast<std::size_t>(l)] < PrmOptions{}.levelBreadth) {
                    level = l - 1;
                    break;
                }
            }
            // The level's node whose chain from the root has the best mean quality.
            const auto chainMean = [&](int node) {
                std::vector<double> chain;
                for (int k = node; k >= 0; k = roadmap[static_cast<std::size_t>(k)].parent)
                    chain.push_back(roadmap[static_cast<std::size_t>(k)].quality());
                double sum = 0.0;
                for (auto q = chain.rbegin(); q != chain.rend(); ++q) sum += *q;  // root first
                return sum / double(chain.size());
            };
            for (std::size_t i = 0; i < roadmap.size(); ++i) {
                const RoadmapNode& n = roadmap[i];
                if (!expandable(n) || n.depth != level) continue;
                if (chosen < 0 || chainMean(static_cast<int>(i)) > chainMean(chosen))
                    chosen = static_cast<int>(i);
            }
            if (chosen < 0) {
                for (std::size_t i = 0; i < roadmap.size(); ++i) {
                    const RoadmapNode& n = roadmap[i];
                    if (!expandable(n)) continue;
                    if (chosen < 0) {
                        chosen = static_cast<int>(i);
                        continue;
                    }
                    const RoadmapNode& c = roadmap[static_cast<std::size_t>(chosen)];
                    if (n.depth > c.depth || (n.depth == c.depth && n.quality() > c.quality()))
                        chosen = static_cast<int>(i);
                }
            }
        } else {
            // Odd expansions do not grow the last level while another is expandable.
            bool earlier = false;
            for (const RoadmapNode& n : roadmap)
                earlier = earlier || (expandable(n) && n.depth < s.nodes - 2);
            const auto explorable = [&](const RoadmapNode& n) {
                return expandable(n) && (!earlier || n.depth < s.nodes - 2);
            };
            double best = -1.0;
            for (const RoadmapNode& n : roadmap)
                if (explorable(n)) best = std::max(best, n.quality());
            while (threshold > best) threshold *= s.expansionDecay;
            std::vector<int> pool;
            for (std::size_t i = 0; i < roadmap.size(); ++i)
                if (explorable(roadmap[i]) && roadmap[i].quality() >= threshold)
                    pool.push_back(static_cast<int>(i));
            chosen = pool[rng.index(pool.size())];
        }
        roadmap[static_cast<std::size_t>(chosen)].children += 1;
        const RoadmapNode parent = roadmap[static_cast<std::size_t>(chosen)];
        RoadmapNode child;
        child.parent = chosen;
        child.depth = parent.depth + 1;
        child.config.angleDeg = orbit.arcDeg * child.depth / (s.nodes - 1);
        child.config.radius = std::clamp(rng.uniform(parent.config.radius - orbit.radiusDelta,
                                                     parent.config.radius + orbit.radiusDelta),
                                         orbit.radiusMin, orbit.radiusMax);
        const glm::dvec3 p = orbitPosition(child.config, orbit);
        const double h = rng.uniform(parent.config.height - camera.heightDelta,
                                     parent.config.height + camera.heightDelta);
        child.config.height = std::max(std::min(h, orbit.maxHeight),
                                       problem.groundHeight(p.x, p.z) + orbit.minClearance);
        child.config.pitchDeg =
            std::clamp(rng.uniform(parent.config.pitchDeg - camera.pitchDeltaDeg,
                                   parent.config.pitchDeg + camera.pitchDeltaDeg),
                       s.pitchLimitMinDeg, s.pitchLimitMaxDeg);
        child.evaluation = analyticEvaluation(child.config);
        threshold *= s.expansionDecay;
        roadmap.push_back(child);
        if (child.evaluation.valid && child.depth == s.nodes - 1) return roadmap;
    }
}

TEST(Prm, BatchOfOneIsThePapersSequentialLoop) {
    for (std::uint64_t seed : {1u, 7u, 42u}) {
        const PlanningProblem problem = analyticProblem(1, seed);
        PrmPlanner planner(problem);
        ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
        expectSameRoadmap(planner.roadmap(), sequentialReference(problem));
    }
}

TEST(Prm, OutputDoesNotDependOnTheThreadCount) {
    for (int batch : {1, 3, 8}) {
        expectSameRoadmapOnAnyThreadCount([batch] {
            PlanningProblem problem = analyticProblem(batch);
            problem.planner.nodes = 24;
            return problem;
        });
    }
}

TEST(Prm, InvalidNodesAreNeverExpanded) {
    PlanningProblem problem = analyticProblem();
    problem.scorer = [](const std::vector<CameraConfig>& configs) {
        std::vector<Evaluation> result;
        for (const CameraConfig& c : configs) {
            Evaluation e = analyticEvaluation(c);
            // Every third height band is "inside a rock".
            if (static_cast<long>(std::floor(c.height * 4.0)) % 3 == 0 && c.angleDeg > 0.0) {
                e.valid = false;
                e.quality = 0.0;
            }
            result.push_back(e);
        }
        return result;
    };
    PrmPlanner planner(problem);
    ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
    int invalid = 0;
    for (const RoadmapNode& node : planner.roadmap()) {
        if (!node.evaluation.valid) ++invalid;
        if (node.parent >= 0) {
            EXPECT_TRUE(planner.roadmap()[static_cast<std::size_t>(node.parent)].evaluation.valid);
        }
    }
    EXPECT_GT(invalid, 0);
}

TEST(Prm, StopsWithAStatusAtTheEvaluationLimit) {
    PlanningProblem problem = analyticProblem(8);
    problem.scorer = [](const std::vector<CameraConfig>& configs) {
        std::vector<Evaluation> result;
        for (const CameraConfig& c : configs) {
            Evaluation e = analyticEvaluation(c);
            if (c.angleDeg > 0.0) e = Evaluation{};  // every child is inside geometry
            result.push_back(e);
        }
        return result;
    };
    problem.planner.maxEvaluations = 1000;
    PrmPlanner planner(problem);
    EXPECT_EQ(planner.solve(Termination::from(problem.planner)), PlanStatus::EvaluationLimit);
    EXPECT_EQ(planner.evaluations(), 1000);
    EXPECT_TRUE(planner.path().empty());

    // Too small a limit for even the root candidates.
    PrmPlanner tiny(problem);
    EXPECT_EQ(tiny.solve(Termination{100}), PlanStatus::EvaluationLimit);
    EXPECT_EQ(tiny.evaluations(), 0);
}

TEST(Prm, ReportsNoValidRootAndBadSettings) {
    PlanningProblem problem = analyticProblem();
    problem.scorer = [](const std::vector<CameraConfig>& configs) {
        return std::vector<Evaluation>(configs.size());
    };
    EXPECT_EQ(PrmPlanner(problem).solve(Termination{}), PlanStatus::NoValidRoot);
    problem = analyticProblem();
    problem.planner.nodes = 1;
    EXPECT_EQ(PrmPlanner(problem).solve(Termination{}), PlanStatus::InvalidSettings);
    problem = analyticProblem();
    problem.scorer = [](const std::vector<CameraConfig>&) { return std::vector<Evaluation>(1); };
    EXPECT_EQ(PrmPlanner(problem).solve(Termination{}), PlanStatus::ScorerFailed);
}

TEST(Prm, LongPathsGrowAboutLinearly) {
    std::map<int, std::size_t> sizes;
    for (int nodes : {12, 48}) {
        PlanningProblem problem = analyticProblem();
        problem.planner.nodes = nodes;
        PrmPlanner planner(problem);
        ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved) << nodes;
        sizes[nodes] = planner.roadmap().size();
    }
    EXPECT_LT(sizes[48], sizes[12] * 4 * 3);
}

TEST(Prm, ProgressReportsGrowth) {
    PrmPlanner planner(analyticProblem());
    std::vector<PlanProgress> reports;
    planner.setProgressCallback([&](const PlanProgress& p) { reports.push_back(p); });
    ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
    ASSERT_GE(reports.size(), 2u);
    EXPECT_EQ(reports.front().roadmapNodes, 1u);
    EXPECT_EQ(reports.front().evaluations, 200);
    EXPECT_EQ(reports.back().depthReached, 11);
    EXPECT_EQ(reports.back().roadmapNodes, planner.roadmap().size());
    EXPECT_EQ(reports.back().evaluations, planner.evaluations());
    for (std::size_t i = 1; i < reports.size(); ++i)
        EXPECT_GE(reports[i].bestQuality, reports[i - 1].bestQuality);
}

}  // namespace
}  // namespace flypath

namespace flypath {
namespace {

// A scorer that reports signed thirds offsets: the subject's top edge sits on the thirds line
// at a pitch that depends on angle and height, and moves 0.027 of the image per degree.
Evaluation framingEvaluation(const CameraConfig& c, Criterion criterion) {
    Evaluation e;
    e.valid = c.height >= 3.0;
    const double ideal = 14.0 + 0.8 * (c.height - 8.0) + 6.0 * std::sin(glm::radians(c.angleDeg));
    const double offset = 0.027 * (ideal - c.pitchDeg) + 0.002 * std::sin(0.7 * c.pitchDeg);
    e.scores.subjectSeen = true;
    e.scores.thirdsOffset = offset;
    e.scores.thirdsError = std::min(1.0, std::abs(offset));
    e.scores.normalsFraction = 0.3 - 0.002 * std::abs(c.pitchDeg - 20.0);
    e.scores.weight = (1.0 - e.scores.thirdsError) + e.scores.normalsFraction;
    e.quality = e.valid ? objectiveOf(criterion).quality(e.scores) : 0.0;
    e.clearance = c.height;
    return e;
}

PlanningProblem framingProblem(Criterion criterion, std::uint64_t seed) {
    PlanningProblem problem = analyticProblem(8, seed);
    problem.criterion = criterion;
    problem.scorer = [criterion](const std::vector<CameraConfig>& configs) {
        std::vector<Evaluation> result(configs.size());
        tbb::parallel_for(std::size_t{0}, configs.size(), [&](std::size_t i) {
            result[i] = framingEvaluation(configs[i], criterion);
        });
        return result;
    };
    return problem;
}

double meanPathThirdsError(const PrmPlanner& planner) {
    double sum = 0.0;
    for (int node : planner.path())
        sum += planner.roadmap()[static_cast<std::size_t>(node)].evaluation.scores.thirdsError;
    return sum / double(planner.path().size());
}

TEST(PrmFraming, RefinementPutsKeyframesOnTheThirdsLineWithinTheDeltas) {
    for (Criterion criterion : {Criterion::Thirds, Criterion::Combo}) {
        double withRefinement = 0.0, without = 0.0;
        for (std::uint64_t seed = 1; seed <= 5; ++seed) {
            const PlanningProblem problem = framingProblem(criterion, seed);
            PrmPlanner planner(problem);
            std::vector<SelectionTrace> traces;
            planner.setSelectionObserver([&](const SelectionTrace& t) { traces.push_back(t); });
            ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
            withRefinement += meanPathThirdsError(planner) / 5.0;

            // Refinements are even selections; their children keep to the parent's deltas.
            int refinements = 0;
            for (const SelectionTrace& t : traces) {
                if (t.rule != SelectionRule::Refine) continue;
                ++refinements;
                EXPECT_EQ(t.iteration % 2, 0);
            }
            EXPECT_GE(refinements, problem.planner.nodes - 2);  // every level and the last
            for (std::size_t i = 1; i < planner.roadmap().size(); ++i) {
                const RoadmapNode& child = planner.roadmap()[i];
                const RoadmapNode& parent =
                    planner.roadmap()[static_cast<std::size_t>(child.parent)];
                EXPECT_EQ(child.depth, parent.depth + 1);
                EXPECT_LE(std::abs(child.config.pitchDeg - parent.config.pitchDeg),
                          problem.camera.pitchDeltaDeg + 1e-9);
                EXPECT_LE(std::abs(child.config.radius - parent.config.radius),
                          problem.orbit.radiusDelta + 1e-9);
            }

            PrmOptions off;
            off.refineFraming = false;
            PrmPlanner plain(problem, off);
            ASSERT_EQ(plain.solve(Termination{}), PlanStatus::Solved);
            without += meanPathThirdsError(plain) / 5.0;
        }
        // Random children within +-7.5 degrees miss the line by a fraction of their spread;
        // the Newton step on a near-linear offset lands on it.
        EXPECT_LT(withRefinement, 0.5 * without) << criterionName(criterion);
        EXPECT_LT(withRefinement, 0.01) << criterionName(criterion);
    }
}

TEST(PrmFraming, NormalsCriterionIsNotRefined) {
    const PlanningProblem problem = framingProblem(Criterion::Normals, 3);
    PrmPlanner planner(problem);
    std::vector<SelectionTrace> traces;
    planner.setSelectionObserver([&](const SelectionTrace& t) { traces.push_back(t); });
    ASSERT_EQ(planner.solve(Termination{}), PlanStatus::Solved);
    for (const SelectionTrace& t : traces) EXPECT_NE(t.rule, SelectionRule::Refine);
}

TEST(PrmFraming, RefinedPlansDoNotDependOnTheThreadCount) {
    for (int batch : {1, 8}) {
        expectSameRoadmapOnAnyThreadCount([batch] {
            PlanningProblem problem = framingProblem(Criterion::Combo, 11);
            problem.planner.batch = batch;
            return problem;
        });
    }
}

}  // namespace
}  // namespace flypath
