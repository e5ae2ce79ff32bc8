#include "flypath/planner/prm.h"

#include <algorithm>
#include <utility>

namespace flypath {

double criterionValue(const CriterionValues& values, Criterion criterion) {
    switch (criterion) {
        case Criterion::Thirds:
            return values.thirds;
        case Criterion::Normals:
            return values.normals;
        case Criterion::Combo:
        case Criterion::Flat:
        case Criterion::Random:
            break;
    }
    return values.combo;
}

const char* planStatusName(PlanStatus status) {
    switch (status) {
        case PlanStatus::Solved:
            return "solved";
        case PlanStatus::EvaluationLimit:
            return "evaluation limit reached before the path was complete";
        case PlanStatus::NoValidRoot:
            return "every root candidate is an invalid camera (inside or too close to geometry)";
        case PlanStatus::InvalidSettings:
            return "invalid planner settings (nodes >= 2, batch >= 1, root_candidates >= 1)";
        case PlanStatus::ScorerFailed:
            return "the scorer returned a wrong number of evaluations";
    }
    return "unknown";
}

PrmPlanner::PrmPlanner(PlanningProblem problem, PrmOptions options)
    : problem_(std::move(problem)), options_(options) {
    highWeight_ = criterionValue(problem_.planner.highWeight, problem_.criterion);
    threshold_ = criterionValue(problem_.planner.expansionStart, problem_.criterion);
}

void PrmPlanner::setSelectionObserver(std::function<void(const SelectionTrace&)> observer) {
    observer_ = std::move(observer);
}

void PrmPlanner::setProgressCallback(std::function<void(const PlanProgress&)> callback) {
    progress_ = std::move(callback);
}

std::vector<CameraConfig> PrmPlanner::rootCandidates(const PlanningProblem& problem) {
    const OrbitSettings& orbit = problem.orbit;
    const CameraSettings& camera = problem.camera;
    Rng rng(problem.planner.seed, kRootStream);
    std::vector<CameraConfig> candidates(
        static_cast<std::size_t>(std::max(problem.planner.rootCandidates, 0)));
    for (CameraConfig& candidate : candidates) {
        candidate.angleDeg = 0.0;
        candidate.radius = rng.uniform(orbit.radiusMin, orbit.radiusMax);
        candidate.height = rng.uniform(camera.heightMin, camera.heightMax);
        candidate.pitchDeg = rng.uniform(camera.pitchMinDeg, camera.pitchMaxDeg);
    }
    return candidates;
}

CameraConfig PrmPlanner::makeChild(const CameraConfig& parent, int childDepth,
                                   const PlanningProblem& problem, Rng& rng) {
    const OrbitSettings& orbit = problem.orbit;
    const CameraSettings& camera = problem.camera;
    const PlannerSettings& planner = problem.planner;
    CameraConfig child;
    // From the depth rather than by accumulation, so the last keyframe sits exactly at arc_deg.
    child.angleDeg = orbit.arcDeg * childDepth / (planner.nodes - 1);
    child.radius = std::clamp(
        rng.uniform(parent.radius - orbit.radiusDelta, parent.radius + orbit.radiusDelta),
        orbit.radiusMin, orbit.radiusMax);
    const glm::dvec3 position = orbitPosition(child, orbit);
    const double lowest = problem.groundHeight(position.x, position.z) + orbit.minClearance;
    double height =
        rng.uniform(parent.height - camera.heightDelta, parent.height + camera.heightDelta);
    // Clearance wins over max_height when the ground rises above it: a camera under the ceiling
    // but inside the seafloor is worse than one a little too high.
    height = std::max(std::min(height, orbit.maxHeight), lowest);
    child.height = height;
    child.pitchDeg = std::clamp(
        rng.uniform(parent.pitchDeg - camera.pitchDeltaDeg, parent.pitchDeg + camera.pitchDeltaDeg),
        planner.pitchLimitMinDeg, planner.pitchLimitMaxDeg);
    return child;
}

bool PrmPlanner::expandable(const RoadmapNode& node) const {
    // Invalid cameras are kept in the roadmap (they were evaluated and are reported) but a path
    // through the inside of a rock is never grown from them.
    return node.evaluation.valid && node.depth < problem_.planner.nodes - 1;
}

void PrmPlanner::insert(const CameraConfig& config, int parent, const Evaluation& evaluation) {
    RoadmapNode node;
    node.config = config;
    node.parent = parent;
    node.depth = parent < 0 ? 0 : roadmap_[static_cast<std::size_t>(parent)].depth + 1;
    node.evaluation = evaluation;
    const int index = static_cast<int>(roadmap_.size());
    roadmap_.push_back(node);
    if (evaluation.valid && evaluation.quality >= highWeight_) highWeightNodes_.push_back(index);
    if (evaluation.valid) {
        depthReached_ = std::max(depthReached_, node.depth);
        if (bestNode_ < 0 ||
            evaluation.quality > roadmap_[static_cast<std::size_t>(bestNode_)].quality()) {
            bestNode_ = index;
        }
    }
    // Only a valid camera may end the path; the first in selection order wins.
    if (completed_ < 0 && evaluation.valid && node.depth == problem_.planner.nodes - 1) {
        completed_ = index;
    }
}

PlanStatus PrmPlanner::chooseRoot() {
    std::vector<CameraConfig> candidates = rootCandidates(problem_);
    std::vector<Evaluation> evaluations = problem_.scorer(candidates);
    evaluations_ += static_cast<long>(candidates.size());
    if (evaluations.size() != candidates.size()) return PlanStatus::ScorerFailed;
    int best = -1;
    for (std::size_t i = 0; i < evaluations.size(); ++i) {
        if (!evaluations[i].valid) continue;
        // Strictly greater: ties go to the lowest index.
        if (best < 0 ||
            evaluations[i].quality > evaluations[static_cast<std::size_t>(best)].quality)
            best = static_cast<int>(i);
    }
    if (best < 0) return PlanStatus::NoValidRoot;
    insert(candidates[static_cast<std::size_t>(best)], -1,
           evaluations[static_cast<std::size_t>(best)]);
    reportProgress();
    return PlanStatus::Solved;
}

int PrmPlanner::selectEven(SelectionRule& rule) {
    // Level by level: a level is widened (the best node of the level before it expanded again)
    // until it holds levelBreadth valid views, then its own best view is expanded. Each step
    // along the orbit so keeps the best of several candidates near a good parent, and the
    // roadmap grows linearly with the path length. The best node of a level is from the
    // high-weight list exactly when the level has a high-weight node.
    std::vector<int> levelSize(static_cast<std::size_t>(problem_.planner.nodes), 0);
    int deepest = 0;
    for (const RoadmapNode& node : roadmap_) {
        if (!node.evaluation.valid) continue;
        levelSize[static_cast<std::size_t>(node.depth)] += 1;
        deepest = std::max(deepest, node.depth);
    }
    // The first level short of views (random odd-iteration expansions can run ahead) is
    // widened from the level before it; with none short, the deepest level goes on.
    int level = deepest;
    for (int l = 1; l <= deepest; ++l) {
        if (levelSize[static_cast<std::size_t>(l)] < options_.levelBreadth) {
            level = l - 1;
            break;
        }
    }
    int chosen = -1;
    for (std::size_t i = 0; i < roadmap_.size(); ++i) {
        const RoadmapNode& node = roadmap_[i];
        if (!expandable(node) || node.depth != level) continue;
        // Strictly better: ties go to the lowest index.
        if (chosen < 0 || node.quality() > roadmap_[static_cast<std::size_t>(chosen)].quality())
            chosen = static_cast<int>(i);
    }
    if (chosen < 0) {
        // Nothing expandable at that level: the best node of the deepest expandable level.
        for (std::size_t i = 0; i < roadmap_.size(); ++i) {
            const RoadmapNode& node = roadmap_[i];
            if (!expandable(node)) continue;
            if (chosen < 0) {
                chosen = static_cast<int>(i);
                continue;
            }
            const RoadmapNode& best = roadmap_[static_cast<std::size_t>(chosen)];
            if (node.depth > best.depth ||
                (node.depth == best.depth && node.quality() > best.quality()))
                chosen = static_cast<int>(i);
        }
    }
    if (chosen < 0) chosen = 0;
    rule = roadmap_[static_cast<std::size_t>(chosen)].quality() >= highWeight_
               ? SelectionRule::HighWeight
               : SelectionRule::Frontier;
    return chosen;
}

int PrmPlanner::selectOdd(Rng& rng, SelectionRule& rule) {
    // The paper redraws random nodes until one is above the threshold; drawing uniformly from
    // the nodes above it is the same distribution and always ends. When none is above it, the
    // threshold keeps decaying (a bounded number of times).
    int best = -1;
    for (std::size_t i = 0; i < roadmap_.size(); ++i) {
        if (!expandable(roadmap_[i])) continue;
        if (best < 0 || roadmap_[i].quality() > roadmap_[static_cast<std::size_t>(best)].quality())
            best = static_cast<int>(i);
    }
    if (best < 0) {
        rule = SelectionRule::BestFallback;
        return 0;  // unreachable: the root is valid and at depth 0 < nodes - 1
    }
    const double bestQuality = roadmap_[static_cast<std::size_t>(best)].quality();
    for (int decays = 0; threshold_ > bestQuality && decays < options_.maxThresholdDecays;
         ++decays) {
        threshold_ *= problem_.planner.expansionDecay;
    }
    if (bestQuality < threshold_) {
        // Nothing reaches even the decayed threshold (all qualities 0, or a decay of 1).
        rule = SelectionRule::BestFallback;
        return best;
    }
    std::vector<int> pool;
    for (std::size_t i = 0; i < roadmap_.size(); ++i) {
        if (expandable(roadmap_[i]) && roadmap_[i].quality() >= threshold_)
            pool.push_back(static_cast<int>(i));
    }
    rule = SelectionRule::Threshold;
    return pool[rng.index(pool.size())];
}

int PrmPlanner::select(Rng& rng) {
    SelectionTrace trace;
    trace.iteration = iteration_;
    trace.highWeightSize = highWeightNodes_.size();
    trace.node = iteration_ % 2 == 0 ? selectEven(trace.rule) : selectOdd(rng, trace.rule);
    trace.threshold = threshold_;
    roadmap_[static_cast<std::size_t>(trace.node)].children += 1;
    if (observer_) observer_(trace);
    return trace.node;
}

void PrmPlanner::reportProgress() const {
    if (!progress_) return;
    PlanProgress progress;
    progress.roadmapNodes = roadmap_.size();
    progress.depthReached = depthReached_;
    progress.bestQuality =
        bestNode_ < 0 ? 0.0 : roadmap_[static_cast<std::size_t>(bestNode_)].quality();
    progress.evaluations = evaluations_;
    progress_(progress);
}

PlanStatus PrmPlanner::solve(const Termination& termination) {
    const PlannerSettings& planner = problem_.planner;
    if (planner.nodes < 2 || planner.batch < 1 || planner.rootCandidates < 1 || !problem_.scorer)
        return PlanStatus::InvalidSettings;
    if (completed_ >= 0) return PlanStatus::Solved;
    if (roadmap_.empty()) {
        if (evaluations_ + planner.rootCandidates > termination.maxEvaluations)
            return PlanStatus::EvaluationLimit;
        const PlanStatus rootStatus = chooseRoot();
        if (rootStatus != PlanStatus::Solved) return rootStatus;
    }

    std::vector<CameraConfig> children;
    std::vector<int> parents;
    while (completed_ < 0) {
        const long remaining = termination.maxEvaluations - evaluations_;
        if (remaining <= 0) return PlanStatus::EvaluationLimit;
        const long round = std::min<long>(planner.batch, remaining);
        children.clear();
        parents.clear();
        // Selection and generation are serial and see only the roadmap as it was at the start
        // of the round, so the round's output depends on the seed alone, never on threads.
        for (long k = 0; k < round; ++k) {
            Rng rng(planner.seed, kExpansionStreamBase + static_cast<std::uint64_t>(iteration_));
            const int parent = select(rng);
            const RoadmapNode& node = roadmap_[static_cast<std::size_t>(parent)];
            children.push_back(makeChild(node.config, node.depth + 1, problem_, rng));
            parents.push_back(parent);
            threshold_ *= planner.expansionDecay;
            ++iteration_;
        }
        std::vector<Evaluation> evaluations = problem_.scorer(children);
        evaluations_ += static_cast<long>(children.size());
        if (evaluations.size() != children.size()) return PlanStatus::ScorerFailed;
        for (std::size_t k = 0; k < children.size(); ++k)
            insert(children[k], parents[k], evaluations[k]);
        reportProgress();
    }
    return PlanStatus::Solved;
}

std::vector<int> PrmPlanner::path() const {
    std::vector<int> chain;
    for (int node = completed_; node >= 0; node = roadmap_[static_cast<std::size_t>(node)].parent)
        chain.push_back(node);
    std::reverse(chain.begin(), chain.end());
    return chain;
}

}  // namespace flypath
