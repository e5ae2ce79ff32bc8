#include "flypath/planner/prm.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <utility>

#include "flypath/planner/objectives.h"
#include "flypath/scoring/evaluation.h"

namespace flypath {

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
    const Objective& objective = objectiveOf(problem_.criterion);
    highWeight_ = objective.highWeightQuality(problem_.planner);
    threshold_ = problem_.planner.expansionStart.*objective.expansionStart;
}

void PrmPlanner::setSelectionObserver(std::function<void(const SelectionTrace&)> observer) {
    observer_ = std::move(observer);
}

void PrmPlanner::setProgressCallback(std::function<void(const PlanProgress&)> callback) {
    progress_ = std::move(callback);
}

std::vector<CameraConfig> PrmPlanner::rootCandidates(const PlanningProblem& problem) {
    const DistanceRange distances = distanceRange(problem.orbit);
    const CameraSettings& camera = problem.camera;
    Rng rng(problem.planner.seed, kRootStream);
    std::vector<CameraConfig> candidates(
        static_cast<std::size_t>(std::max(problem.planner.rootCandidates, 0)));
    for (CameraConfig& candidate : candidates) {
        candidate.angleDeg = 0.0;
        candidate.radius = rng.uniform(distances.min, distances.max);
        candidate.height = rng.uniform(camera.heightMin, camera.heightMax);
        candidate.pitchDeg = rng.uniform(camera.pitchMinDeg, camera.pitchMaxDeg);
        // Only with free yaw: scenes without it keep the paper's random stream.
        if (camera.yawRangeDeg > 0.0)
            candidate.yawDeg = rng.uniform(-camera.yawRangeDeg, camera.yawRangeDeg);
    }
    return candidates;
}

StepLimits stepLimits(const PlanningProblem& problem) {
    const CameraSettings& camera = problem.camera;
    StepLimits limits{camera.pitchDeltaDeg, camera.yawDeltaDeg, camera.heightDelta};
    const double step = problem.seconds / std::max(1, problem.planner.nodes - 1);
    if (camera.maxPitchRateDegS > 0.0)
        limits.pitchDeg = std::min(limits.pitchDeg, kRateShare * camera.maxPitchRateDegS * step);
    if (camera.maxYawRateDegS > 0.0)
        limits.yawDeg = std::min(limits.yawDeg, kRateShare * camera.maxYawRateDegS * step);
    if (camera.maxHeightRate > 0.0)
        limits.height = std::min(limits.height, kRateShare * camera.maxHeightRate * step);
    return limits;
}

double pointDemandBonus(const ViewScores& scores, const std::vector<int>& framedBefore,
                        const PlanningProblem& problem) {
    if (problem.points.empty() || scores.points.size() != problem.points.size()) return 0.0;
    double sum = 0.0;
    int needed = 0;
    for (std::size_t i = 0; i < problem.points.size(); ++i) {
        const int before = i < framedBefore.size() ? framedBefore[i] : 0;
        if (before >= problem.points[i].minKeyframes) continue;
        ++needed;
        const PointScores& point = scores.points[i];
        if (point.framed) {
            sum += 1.0;
        } else if (point.visible) {
            const double reach = 4.0 * problem.pointFramedDistance;
            sum += 0.25 * std::max(0.0, 1.0 - point.thirdsDistance / reach);
        }
    }
    return needed == 0 ? 0.0 : problem.pointWeight * sum / needed;
}

namespace {

// The eye-space tangents (x right, y up) at which `point` is seen from `config`'s pose, and
// whether it is in front of the camera.
bool eyeTangents(const CameraConfig& config, const glm::dvec3& point,
                 const PlanningProblem& problem, double& tx, double& ty) {
    const CameraPose pose = poseFromConfig(config, problem.orbit, problem.camera.fovDeg);
    const glm::dvec3 eye = eyeFromWorld(pose) * (point - pose.position);
    if (eye.z >= -1e-9) return false;
    tx = eye.x / -eye.z;
    ty = eye.y / -eye.z;
    return true;
}

}  // namespace

CameraConfig aimAt(CameraConfig config, const glm::dvec3& point, const PlanningProblem& problem,
                   const CameraConfig& reference, double radiusWindow) {
    const CameraSettings& camera = problem.camera;
    const StepLimits limits = stepLimits(problem);
    const double tanHalf = std::tan(0.5 * glm::radians(camera.fovDeg));
    const double tanHalfX = tanHalf * problem.aspect;
    const bool yaw = camera.yawRangeDeg > 0.0;
    // The thirds lines in eye tangents: x = -+tanHalfX / 3, y = +-tanHalf / 3.
    const auto nearestLine = [](double t, double third) { return t < 0.0 ? -third : third; };
    if (!yaw && radiusWindow > 0.0) {
        // The radius that brings the point nearest a vertical thirds line.
        const DistanceRange distances = distanceRange(problem.orbit);
        const double low = std::max(distances.min, config.radius - radiusWindow);
        const double high = std::min(distances.max, config.radius + radiusWindow);
        double bestRadius = config.radius, bestMiss = INFINITY;
        constexpr int kSteps = 16;
        for (int k = 0; k <= kSteps && high >= low; ++k) {
            CameraConfig trial = config;
            trial.radius = low + (high - low) * k / kSteps;
            double tx = 0.0, ty = 0.0;
            if (!eyeTangents(trial, point, problem, tx, ty)) continue;
            const double miss = std::abs(tx - nearestLine(tx, tanHalfX / 3.0));
            if (miss < bestMiss) {
                bestMiss = miss;
                bestRadius = trial.radius;
            }
        }
        config.radius = bestRadius;
    }
    // A few fixed-point steps: turning by the angle between where the point is seen and the
    // line moves it there exactly on the optical axis, nearly so elsewhere.
    for (int step = 0; step < 6; ++step) {
        double tx = 0.0, ty = 0.0;
        if (!eyeTangents(config, point, problem, tx, ty)) return config;
        // Looking further down (+pitch) moves what is seen up.
        config.pitchDeg += glm::degrees(std::atan(nearestLine(ty, tanHalf / 3.0)) - std::atan(ty));
        config.pitchDeg = std::clamp(config.pitchDeg, reference.pitchDeg - limits.pitchDeg,
                                     reference.pitchDeg + limits.pitchDeg);
        config.pitchDeg = std::clamp(config.pitchDeg, problem.planner.pitchLimitMinDeg,
                                     problem.planner.pitchLimitMaxDeg);
        if (yaw) {
            // Turning left (+yaw) moves what is seen to the right.
            config.yawDeg +=
                glm::degrees(std::atan(nearestLine(tx, tanHalfX / 3.0)) - std::atan(tx));
            config.yawDeg = std::clamp(config.yawDeg, reference.yawDeg - limits.yawDeg,
                                       reference.yawDeg + limits.yawDeg);
            config.yawDeg = std::clamp(config.yawDeg, -camera.yawRangeDeg, camera.yawRangeDeg);
        }
    }
    return config;
}

CameraConfig PrmPlanner::makeChild(const CameraConfig& parent, int childDepth,
                                   const PlanningProblem& problem, Rng& rng) {
    const OrbitSettings& orbit = problem.orbit;
    const CameraSettings& camera = problem.camera;
    const PlannerSettings& planner = problem.planner;
    CameraConfig child;
    // From the depth rather than by accumulation, so the last keyframe sits exactly at arc_deg.
    child.angleDeg = orbit.arcDeg * childDepth / (planner.nodes - 1);
    const DistanceRange distances = distanceRange(orbit);
    child.radius =
        std::clamp(rng.uniform(parent.radius - distances.delta, parent.radius + distances.delta),
                   distances.min, distances.max);
    const glm::dvec3 position = orbitPosition(child, orbit);
    const double lowest = problem.groundHeight(position.x, position.z) + orbit.minClearance;
    const StepLimits limits = stepLimits(problem);
    double height = rng.uniform(parent.height - limits.height, parent.height + limits.height);
    // Clearance wins over max_height when the ground rises above it: a camera under the ceiling
    // but inside the seafloor is worse than one a little too high.
    height = std::max(std::min(height, orbit.maxHeight), lowest);
    child.height = height;
    child.pitchDeg = std::clamp(
        rng.uniform(parent.pitchDeg - limits.pitchDeg, parent.pitchDeg + limits.pitchDeg),
        planner.pitchLimitMinDeg, planner.pitchLimitMaxDeg);
    if (camera.yawRangeDeg > 0.0) {
        child.yawDeg =
            std::clamp(rng.uniform(parent.yawDeg - limits.yawDeg, parent.yawDeg + limits.yawDeg),
                       -camera.yawRangeDeg, camera.yawRangeDeg);
    }
    return child;
}

bool PrmPlanner::expandable(const RoadmapNode& node) const {
    // Invalid cameras are kept in the roadmap (they were evaluated and are reported) but a path
    // through the inside of a rock is never grown from them.
    return node.evaluation.valid && node.depth < problem_.planner.nodes - 1;
}

std::vector<int> PrmPlanner::framedOnChain(int node) const {
    std::vector<int> counts(problem_.points.size(), 0);
    for (; node >= 0; node = roadmap_[static_cast<std::size_t>(node)].parent) {
        const auto& points = roadmap_[static_cast<std::size_t>(node)].evaluation.scores.points;
        for (std::size_t i = 0; i < points.size() && i < counts.size(); ++i)
            counts[i] += points[i].framed ? 1 : 0;
    }
    return counts;
}

void PrmPlanner::insert(const CameraConfig& config, int parent, const Evaluation& scored) {
    Evaluation evaluation = scored;
    if (!problem_.points.empty() && evaluation.valid) {
        evaluation.quality += pointDemandBonus(evaluation.scores, framedOnChain(parent), problem_);
    }
    RoadmapNode node;
    node.config = config;
    node.parent = parent;
    node.depth = parent < 0 ? 0 : roadmap_[static_cast<std::size_t>(parent)].depth + 1;
    node.evaluation = evaluation;
    const int index = static_cast<int>(roadmap_.size());
    roadmap_.push_back(node);
    chainSums_.push_back((parent < 0 ? 0.0 : chainSums_[static_cast<std::size_t>(parent)]) +
                         node.quality());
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
    // Ranked as insert() will score them: with the points bonus of a path that starts there.
    const auto rootQuality = [&](std::size_t i) {
        return evaluations[i].quality +
               (problem_.points.empty() ? 0.0
                                        : pointDemandBonus(evaluations[i].scores, {}, problem_));
    };
    int best = -1;
    double bestQuality = 0.0;
    for (std::size_t i = 0; i < evaluations.size(); ++i) {
        if (!evaluations[i].valid) continue;
        // Strictly greater: ties go to the lowest index.
        const double q = rootQuality(i);
        if (best < 0 || q > bestQuality) {
            best = static_cast<int>(i);
            bestQuality = q;
        }
    }
    if (best < 0) return PlanStatus::NoValidRoot;
    for (std::size_t i = 0; i < evaluations.size(); ++i) {
        if (!evaluations[i].valid || !evaluations[i].scores.subjectSeen) continue;
        rootPoints_.push_back({candidates[i].pitchDeg, candidates[i].height, candidates[i].radius});
        rootOffsets_.push_back(evaluations[i].scores.thirdsOffset);
    }
    insert(candidates[static_cast<std::size_t>(best)], -1,
           evaluations[static_cast<std::size_t>(best)]);
    reportProgress();
    return PlanStatus::Solved;
}

namespace {

// Least squares fit of offset ~ a + b . (x - mean) over points (x in R^3), by the normal
// equations with Gaussian elimination; false when the system is singular.
struct LinearFit {
    std::array<double, 3> mean{};
    std::array<double, 4> coefficients{};  // a, then the slopes
};

bool fitLinear(const std::vector<std::array<double, 3>>& xs, const std::vector<double>& ys,
               LinearFit& fit) {
    const std::size_t n = xs.size();
    if (n < 6) return false;
    fit.mean = {0.0, 0.0, 0.0};
    for (const auto& x : xs)
        for (int k = 0; k < 3; ++k) fit.mean[k] += x[k] / double(n);
    std::array<std::array<double, 5>, 4> m{};  // augmented normal equations
    for (std::size_t i = 0; i < n; ++i) {
        const std::array<double, 4> row{1.0, xs[i][0] - fit.mean[0], xs[i][1] - fit.mean[1],
                                        xs[i][2] - fit.mean[2]};
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) m[r][c] += row[r] * row[c];
            m[r][4] += row[r] * ys[i];
        }
    }
    for (int col = 0; col < 4; ++col) {
        int pivot = col;
        for (int r = col + 1; r < 4; ++r)
            if (std::abs(m[r][col]) > std::abs(m[pivot][col])) pivot = r;
        if (std::abs(m[pivot][col]) < 1e-12) return false;
        std::swap(m[col], m[pivot]);
        for (int r = 0; r < 4; ++r) {
            if (r == col) continue;
            const double f = m[r][col] / m[col][col];
            for (int c = col; c < 5; ++c) m[r][c] -= f * m[col][c];
        }
    }
    for (int r = 0; r < 4; ++r) fit.coefficients[r] = m[r][4] / m[r][r];
    return true;
}

}  // namespace

bool PrmPlanner::framingFit(int level, double& pitchSlope, std::vector<int>& members) const {
    if (!options_.refineFraming || !objectiveOf(problem_.criterion).refinesFraming) return false;
    members.clear();
    std::vector<std::array<double, 3>> xs;
    std::vector<double> offsets;
    for (std::size_t i = 0; i < roadmap_.size(); ++i) {
        const RoadmapNode& node = roadmap_[i];
        if (node.depth != level || !node.evaluation.valid || !node.evaluation.scores.subjectSeen)
            continue;
        members.push_back(static_cast<int>(i));
        xs.push_back({node.config.pitchDeg, node.config.height, node.config.radius});
        offsets.push_back(node.evaluation.scores.thirdsOffset);
    }
    LinearFit fit;
    if (!fitLinear(xs, offsets, fit)) return false;
    pitchSlope = fit.coefficients[1];  // offset per degree of pitch
    return std::abs(pitchSlope) >= 1e-4;
}

int PrmPlanner::refineLevel(int level, std::optional<CameraConfig>& refined) {
    if (level < 1) return -1;
    const auto l = static_cast<std::size_t>(level);
    if (refinedLevels_.size() <= l) refinedLevels_.resize(l + 1, 0);
    // One refinement round per level: the even selections of the round that first sees the
    // level complete. The roadmap does not change within a round, so the fit is the same for
    // each of them and the k-th takes the level's k-th best view.
    if (refinedLevels_[l] && refiningLevel_ != level) return -1;
    // Before the last level every even selection of the round refines: an expansion there
    // would end the path with a random child.
    if (refinementsThisRound_ >= options_.refineCandidates && level != problem_.planner.nodes - 2)
        return -1;

    std::vector<int> members;
    double pitchSlope = 0.0;
    if (!framingFit(level, pitchSlope, members)) return -1;

    // The level's best views by their chains' mean quality, best first (ties by roadmap order).
    std::stable_sort(members.begin(), members.end(),
                     [&](int a, int b) { return chainMean(a) > chainMean(b); });
    const auto rank = static_cast<std::size_t>(refinementsThisRound_);
    if (rank >= members.size()) return -1;
    const RoadmapNode& view = roadmap_[static_cast<std::size_t>(members[rank])];
    if (view.parent < 0) return -1;
    const RoadmapNode& parent = roadmap_[static_cast<std::size_t>(view.parent)];
    const PlannerSettings& planner = problem_.planner;
    const double target = view.config.pitchDeg - view.evaluation.scores.thirdsOffset / pitchSlope;
    const double pitchStep = stepLimits(problem_).pitchDeg;
    const double lo = std::max(parent.config.pitchDeg - pitchStep, planner.pitchLimitMinDeg);
    const double hi = std::min(parent.config.pitchDeg + pitchStep, planner.pitchLimitMaxDeg);
    if (lo > hi) return -1;
    const double pitch = std::clamp(target, lo, hi);
    if (std::abs(pitch - view.config.pitchDeg) < 1e-6) return -1;

    refinedLevels_[l] = 1;
    refiningLevel_ = level;
    ++refinementsThisRound_;
    CameraConfig child = view.config;
    child.pitchDeg = pitch;
    refined = child;
    return view.parent;
}

bool PrmPlanner::aimFinal(int from, std::optional<CameraConfig>& aimed) {
    // The completion rule takes the first valid view at the last depth, so the last keyframe
    // would be one random child. Its first even child is aimed instead: the parent's height
    // and radius one arc step on, pitched by the parent's level fit onto the thirds line.
    const RoadmapNode& parent = roadmap_[static_cast<std::size_t>(from)];
    if (finalAimed_ || parent.depth != problem_.planner.nodes - 2) return false;
    // Not while the parent's level is being refined: the refined views are evaluated with this
    // round, and the aim starts from the best of them in the next.
    if (refiningLevel_ == parent.depth) return false;
    std::vector<int> members;
    double pitchSlope = 0.0;
    if (!framingFit(parent.depth, pitchSlope, members)) return false;
    if (!parent.evaluation.scores.subjectSeen) return false;
    const OrbitSettings& orbit = problem_.orbit;
    const PlannerSettings& planner = problem_.planner;
    CameraConfig child = parent.config;
    child.angleDeg = orbit.arcDeg;
    const glm::dvec3 position = orbitPosition(child, orbit);
    child.height = std::max(std::min(child.height, orbit.maxHeight),
                            problem_.groundHeight(position.x, position.z) + orbit.minClearance);
    double target = parent.config.pitchDeg - parent.evaluation.scores.thirdsOffset / pitchSlope;
    // A closed orbit ends where it began: the root candidates, all evaluated at that very
    // angle, say better than the parent's level where the line is. From the root's own offset,
    // the fit over the candidates carries it to the child's height, radius and pitch.
    LinearFit rootFit;
    const RoadmapNode& root = roadmap_.front();
    if (std::abs(orbit.arcDeg - 360.0) < 1e-9 && root.evaluation.scores.subjectSeen &&
        fitLinear(rootPoints_, rootOffsets_, rootFit) &&
        std::abs(rootFit.coefficients[1]) >= 1e-4) {
        const auto& k = rootFit.coefficients;
        const double atChild = root.evaluation.scores.thirdsOffset +
                               k[2] * (child.height - root.config.height) +
                               k[3] * (child.radius - root.config.radius);
        target = root.config.pitchDeg - atChild / k[1];
    }
    const double pitchStep = stepLimits(problem_).pitchDeg;
    child.pitchDeg = std::clamp(
        std::clamp(target, parent.config.pitchDeg - pitchStep, parent.config.pitchDeg + pitchStep),
        planner.pitchLimitMinDeg, planner.pitchLimitMaxDeg);
    finalAimed_ = true;
    aimed = child;
    return true;
}

int PrmPlanner::selectEven(SelectionRule& rule, std::optional<CameraConfig>& refined) {
    // Level by level (PrmOptions::levelBreadth). The best node of a level is from the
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
    // The level's node whose chain from the root has the best mean quality: the path is a
    // chain, and a fine view grown from a poor parent (an odd, random expansion) would take
    // its poor parent into the path with it.
    int chosen = -1;
    for (std::size_t i = 0; i < roadmap_.size(); ++i) {
        const RoadmapNode& node = roadmap_[i];
        if (!expandable(node) || node.depth != level) continue;
        // Strictly better: ties go to the lowest index.
        if (chosen < 0 || chainMean(static_cast<int>(i)) > chainMean(chosen))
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
    if (roadmap_[static_cast<std::size_t>(chosen)].depth == level) {
        const int parent = refineLevel(level, refined);
        if (parent >= 0) {
            rule = SelectionRule::Refine;
            return parent;
        }
        if (aimFinal(chosen, refined)) {
            rule = SelectionRule::Refine;
            return chosen;
        }
    }
    rule = roadmap_[static_cast<std::size_t>(chosen)].quality() >= highWeight_
               ? SelectionRule::HighWeight
               : SelectionRule::Frontier;
    return chosen;
}

int PrmPlanner::selectOdd(Rng& rng, SelectionRule& rule) {
    // Drawing uniformly from the nodes above the threshold is the paper's redraw-until-above,
    // in a loop that always ends. Past the paper, these exploring expansions never grow the
    // last level, so the even, best-first rule completes the path (unless nothing else is
    // expandable, as with nodes = 2).
    const int last = problem_.planner.nodes - 2;
    bool earlier = false;
    for (const RoadmapNode& node : roadmap_)
        earlier = earlier || (expandable(node) && node.depth < last);
    const auto explorable = [&](const RoadmapNode& node) {
        return expandable(node) && (!earlier || node.depth < last);
    };
    int best = -1;
    for (std::size_t i = 0; i < roadmap_.size(); ++i) {
        if (!explorable(roadmap_[i])) continue;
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
        if (explorable(roadmap_[i]) && roadmap_[i].quality() >= threshold_)
            pool.push_back(static_cast<int>(i));
    }
    rule = SelectionRule::Threshold;
    return pool[rng.index(pool.size())];
}

int PrmPlanner::select(Rng& rng, std::optional<CameraConfig>& refined) {
    SelectionTrace trace;
    trace.iteration = iteration_;
    trace.highWeightSize = highWeightNodes_.size();
    trace.node = iteration_ % 2 == 0 ? selectEven(trace.rule, refined) : selectOdd(rng, trace.rule);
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
        refinementsThisRound_ = 0;
        refiningLevel_ = -1;
        // Selection and generation are serial and see only the roadmap as it was at the start
        // of the round, so the round's output depends on the seed alone, never on threads.
        for (long k = 0; k < round; ++k) {
            Rng rng(planner.seed, kExpansionStreamBase + static_cast<std::uint64_t>(iteration_));
            std::optional<CameraConfig> refined;
            const int parent = select(rng, refined);
            const RoadmapNode& node = roadmap_[static_cast<std::size_t>(parent)];
            CameraConfig child =
                refined ? *refined : makeChild(node.config, node.depth + 1, problem_, rng);
            // Points of interest: half the random children are aimed at a point their path still
            // needs (draws only with points, so other scenes keep their streams).
            if (!refined && !problem_.points.empty() && rng.uniform(0.0, 1.0) < 0.5) {
                const std::vector<int> framed = framedOnChain(parent);
                std::vector<std::size_t> needed;
                for (std::size_t i = 0; i < problem_.points.size(); ++i)
                    if (framed[i] < problem_.points[i].minKeyframes) needed.push_back(i);
                if (!needed.empty()) {
                    const AimPoint& point = problem_.points[needed[rng.index(needed.size())]];
                    child = aimAt(child, point.position, problem_, node.config,
                                  distanceRange(problem_.orbit).delta);
                }
            }
            children.push_back(child);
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
