// A whole plan (plan.h): the PRM or a baseline by the criterion's planner mode, and best-of-N.
#include "flypath/planner/plan.h"

#include <optional>
#include <string>
#include <utility>

#include "flypath/planner/objectives.h"
#include "flypath/scoring/evaluation.h"

namespace flypath {
namespace {

Error scorerError() { return Error::runtime(planStatusName(PlanStatus::ScorerFailed)); }

bool validSettings(const PlannerSettings& planner) {
    return planner.nodes >= 2 && planner.batch >= 1 && planner.rootCandidates >= 1;
}

// Turns a chain of configurations into a path whose roadmap is the chain itself.
Expected<PlannedPath> chainPath(const PlanningProblem& problem, std::vector<CameraConfig> configs,
                                std::vector<Evaluation> evaluations, long evaluationCount) {
    if (evaluations.size() != configs.size()) return scorerError();
    PlannedPath path;
    path.criterion = problem.criterion;
    path.seed = problem.planner.seed;
    path.evaluations = evaluationCount;
    for (std::size_t k = 0; k < configs.size(); ++k) {
        RoadmapNode node;
        node.config = configs[k];
        node.depth = static_cast<int>(k);
        node.parent = static_cast<int>(k) - 1;
        node.evaluation = evaluations[k];
        path.keyframes.push_back(node);
        path.pathNodes.push_back(static_cast<int>(k));
    }
    path.roadmap = path.keyframes;
    return path;
}

}  // namespace

double PlannedPath::averageQuality() const {
    if (keyframes.empty()) return 0.0;
    double sum = 0.0;
    for (const RoadmapNode& node : keyframes) sum += node.quality();
    return sum / static_cast<double>(keyframes.size());
}

Expected<PlannedPath> planFlat(const PlanningProblem& problem) {
    const PlannerSettings& planner = problem.planner;
    if (!validSettings(planner) || !problem.scorer)
        return Error::badInput(planStatusName(PlanStatus::InvalidSettings));
    const std::vector<CameraConfig> candidates = PrmPlanner::rootCandidates(problem);
    const std::vector<Evaluation> rootEvaluations = problem.scorer(candidates);
    if (rootEvaluations.size() != candidates.size()) return scorerError();
    std::size_t best = 0;
    bool haveValid = false;
    for (std::size_t i = 0; i < rootEvaluations.size(); ++i) {
        if (!rootEvaluations[i].valid) continue;
        if (!haveValid || rootEvaluations[i].quality > rootEvaluations[best].quality) best = i;
        haveValid = true;
    }
    if (!haveValid) return Error::runtime(planStatusName(PlanStatus::NoValidRoot));

    std::vector<CameraConfig> configs{candidates[best]};
    for (int k = 1; k < planner.nodes; ++k) {
        CameraConfig config = candidates[best];
        config.angleDeg = problem.orbit.arcDeg * k / (planner.nodes - 1);
        configs.push_back(config);
    }
    // The root keeps the evaluation it was chosen by; the rest are evaluated in one batch.
    const std::vector<CameraConfig> rest(configs.begin() + 1, configs.end());
    std::vector<Evaluation> evaluations = problem.scorer(rest);
    if (evaluations.size() != rest.size()) return scorerError();
    evaluations.insert(evaluations.begin(), rootEvaluations[best]);
    return chainPath(problem, std::move(configs), std::move(evaluations),
                     static_cast<long>(candidates.size() + rest.size()));
}

Expected<PlannedPath> planRandomWalk(const PlanningProblem& problem) {
    const PlannerSettings& planner = problem.planner;
    if (!validSettings(planner) || !problem.scorer)
        return Error::badInput(planStatusName(PlanStatus::InvalidSettings));
    Rng rng(planner.seed, kRandomWalkStream);
    std::vector<CameraConfig> configs(1);
    const DistanceRange distances = distanceRange(problem.orbit);
    configs[0].radius = rng.uniform(distances.min, distances.max);
    configs[0].height = rng.uniform(problem.camera.heightMin, problem.camera.heightMax);
    configs[0].pitchDeg = rng.uniform(problem.camera.pitchMinDeg, problem.camera.pitchMaxDeg);
    for (int k = 1; k < planner.nodes; ++k)
        configs.push_back(PrmPlanner::makeChild(configs.back(), k, problem, rng));
    std::vector<Evaluation> evaluations = problem.scorer(configs);
    const long count = static_cast<long>(configs.size());
    return chainPath(problem, std::move(configs), std::move(evaluations), count);
}

Expected<PlannedPath> planPath(const PlanningProblem& problem, const PlanCallbacks& callbacks,
                               const PrmOptions& options) {
    switch (criterionPlan(problem.criterion).mode) {
        case PlannerMode::Flat:
            return planFlat(problem);
        case PlannerMode::RandomWalk:
            return planRandomWalk(problem);
        case PlannerMode::Prm:
            break;
    }

    PrmPlanner planner(problem, options);
    if (callbacks.selection) planner.setSelectionObserver(callbacks.selection);
    if (callbacks.progress) planner.setProgressCallback(callbacks.progress);
    const PlanStatus status = planner.solve(Termination::from(problem.planner));
    if (status == PlanStatus::InvalidSettings) return Error::badInput(planStatusName(status));
    if (status != PlanStatus::Solved) {
        std::string message = std::string("plan (seed ") + std::to_string(problem.planner.seed) +
                              "): " + planStatusName(status);
        if (status == PlanStatus::EvaluationLimit)
            message +=
                " (planner.max_evaluations = " + std::to_string(problem.planner.maxEvaluations) +
                ")";
        return Error::runtime(std::move(message));
    }
    PlannedPath path;
    path.criterion = problem.criterion;
    path.seed = problem.planner.seed;
    path.roadmap = planner.roadmap();
    path.pathNodes = planner.path();
    for (int index : path.pathNodes)
        path.keyframes.push_back(path.roadmap[static_cast<std::size_t>(index)]);
    path.evaluations = planner.evaluations();
    path.iterations = planner.iterations();
    return path;
}

Expected<PlannedPath> planBestOf(const PlanningProblem& problem, int count,
                                 const PlanCallbacks& callbacks, const PrmOptions& options) {
    if (count < 1) return Error::badInput("--best-of: expected a count >= 1");
    std::optional<PlannedPath> best;
    std::optional<Error> firstError;
    for (int i = 0; i < count; ++i) {
        PlanningProblem seeded = problem;
        seeded.planner.seed = problem.planner.seed + static_cast<std::uint64_t>(i);
        PlanCallbacks tagged = callbacks;
        if (callbacks.progress) {
            tagged.progress = [&callbacks, i, count](const PlanProgress& progress) {
                PlanProgress copy = progress;
                copy.plan = i;
                copy.plans = count;
                callbacks.progress(copy);
            };
        }
        Expected<PlannedPath> path = planPath(seeded, tagged, options);
        if (!path) {
            if (!firstError) firstError = path.error();
            continue;
        }
        // Strictly better replaces: ties keep the lower seed.
        if (!best || path->averageQuality() > best->averageQuality())
            best = std::move(path.value());
    }
    if (!best) return *firstError;
    return std::move(*best);
}

}  // namespace flypath
