#pragma once
// The paper's PRM (Algorithm 1; docs/scoring.md "The planner"), deterministic and parallel, after
// OMPL's shape: the planner is handed a sampler description (the settings), a clamp description
// (limits and the ground height under the camera) and a batch scorer; `solve` returns a status and
// the roadmap can be read back afterwards. Nothing here renders: a test hands it an analytic
// scorer.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/core/random.h"
#include "flypath/core/settings.h"
#include "flypath/scoring/evaluation.h"
#include "flypath/scoring/scores.h"

namespace flypath {

// Evaluates a batch of configurations; results in input order, one per configuration. The
// production scorer is ViewEvaluator::evaluate (pipeline/evaluate.h; the TBB pool is inside it).
// Invalid cameras come back with valid = false and quality 0.
using BatchScorer = std::function<std::vector<Evaluation>(const std::vector<CameraConfig>&)>;
// Height of the ground at (x, z), for the children's clearance clamp.
using GroundHeight = std::function<double(double x, double z)>;

// A point of interest as the planner sees it: where it is and how many keyframes should frame it.
struct AimPoint {
    glm::dvec3 position{0.0};
    int minKeyframes = 1;
};

// Everything a plan depends on. The output is a function of these values alone.
struct PlanningProblem {
    OrbitSettings orbit;
    CameraSettings camera;
    PlannerSettings planner;
    // Points of interest (docs/sites.md "Points of interest"): children are sometimes aimed so that
    // a point still needed on their path lands on a thirds intersection of a view of this aspect,
    // and framing a needed point adds pointWeight to the node's quality (pointDemandBonus).
    std::vector<AimPoint> points;
    double aspect = 16.0 / 9.0;
    double pointWeight = 0.5;
    double pointFramedDistance = 0.04;
    // The playback's duration, for the motion limits: a child may change pitch, yaw and height
    // by at most kRateShare of what the limit allows over one keyframe's share of it.
    double seconds = 15.0;
    // Its objective's thresholds (objectives.h) steer the search; the quality comes from scorer.
    Criterion criterion = Criterion::Combo;
    BatchScorer scorer;
    GroundHeight groundHeight = [](double, double) { return -1e300; };
};

// The share of a motion limit a keyframe step may use: the spline through the keyframes turns
// faster than the straight steps between them, up to about 1.5 times.
inline constexpr double kRateShare = 0.6;

// The largest pitch, yaw and height changes one keyframe step may make: the deltas, narrowed by
// the motion limits when they are set.
struct StepLimits {
    double pitchDeg = 0.0;
    double yawDeg = 0.0;
    double height = 0.0;
};
StepLimits stepLimits(const PlanningProblem& problem);

// What framing the view's points of interest adds to its quality: pointWeight times the mean,
// over the points still needed (framed in fewer than min_keyframes keyframes before it on its
// path, `framedBefore`), of 1 for a framed point and up to 0.25 for a visible one near an
// intersection (within 4 x point_framed_distance), so random children can climb towards it.
double pointDemandBonus(const ViewScores& scores, const std::vector<int>& framedBefore,
                        const PlanningProblem& problem);

// `config` turned so that `point` lands on the thirds intersection nearest where it projects:
// pitch always, yaw when camera.yaw_range_deg allows, and, without yaw, the radius within
// `radiusWindow` of config's that brings the point closest to a vertical thirds line. The
// pitch stays within pitchWindow of `reference`, the yaw within yawWindow of it.
CameraConfig aimAt(CameraConfig config, const glm::dvec3& point, const PlanningProblem& problem,
                   const CameraConfig& reference, double radiusWindow);

struct RoadmapNode {
    CameraConfig config;
    int depth = 0;     // steps along the arc from the root
    int parent = -1;   // index in the roadmap, -1 for the root
    int children = 0;  // times selected for expansion
    Evaluation evaluation;
    double quality() const { return evaluation.quality; }
};

enum class PlanStatus {
    Solved,           // a node reached depth nodes - 1
    EvaluationLimit,  // termination.maxEvaluations reached first
    NoValidRoot,      // every root candidate was an invalid camera
    InvalidSettings,  // nodes < 2, batch < 1, rootCandidates < 1, or no scorer
    ScorerFailed,     // the scorer returned the wrong number of evaluations
};
const char* planStatusName(PlanStatus status);

// Counts, never wall-clock time: a plan is reproducible on any machine.
struct Termination {
    long maxEvaluations = 50'000;  // root candidates included
    static Termination from(const PlannerSettings& planner) { return {planner.maxEvaluations}; }
};

// How a node to expand was chosen, for tests and diagnostics.
enum class SelectionRule {
    HighWeight,    // even iteration: a deepest node of the high-weight list
    Frontier,      // even iteration, high-weight list empty or exhausted: best deepest node
    Threshold,     // odd iteration: a uniformly random node above the expansion threshold
    BestFallback,  // odd iteration, nothing reached the threshold after maxThresholdDecays decays
    Refine,        // even iteration: a framing refinement of a completed level (PrmOptions)
};

struct SelectionTrace {
    long iteration = 0;
    SelectionRule rule = SelectionRule::Threshold;
    int node = -1;                   // the roadmap node selected
    double threshold = 0.0;          // expansion threshold used for this selection
    std::size_t highWeightSize = 0;  // high-weight list size at selection time
};

struct PlanProgress {
    std::size_t roadmapNodes = 0;
    int depthReached = 0;
    double bestQuality = 0.0;
    long evaluations = 0;
    int plan = 0;  // best-of: which plan (0-based) this progress belongs to
    int plans = 1;
};

// Tuning that is not part of the paper's method (no scene JSON key).
struct PrmOptions {
    // Even iterations work level by level along the orbit: the deepest level is widened (the
    // best node of the level before it expanded again) until it holds this many valid views,
    // then its own best view is expanded. So each keyframe is the best of several candidates
    // near a good parent, and the roadmap grows linearly with the path length, where uniform
    // picks over the high-weight list (the paper's loop) grow it exponentially.
    int levelBreadth = 8;
    // Framing refinement, past the paper, for objectives that refine framing: once a level is
    // complete, the next round's even selections give its refineCandidates best views a sibling
    // at the pitch a Newton step on the level's linear fit of the signed thirds offset puts on
    // the thirds line (within the parent's pitch delta), since random children find the line
    // only to within their spread. Without a pitch slope to fit, selection is as without it.
    bool refineFraming = true;
    int refineCandidates = 3;
    // Bounds the "keep decaying until some node qualifies" loop of the odd rule.
    int maxThresholdDecays = 10'000;
};

class PrmPlanner {
public:
    explicit PrmPlanner(PlanningProblem problem, PrmOptions options = {});

    // Called for every selection, in selection order.
    void setSelectionObserver(std::function<void(const SelectionTrace&)> observer);
    // Called after the root is chosen and after every round.
    void setProgressCallback(std::function<void(const PlanProgress&)> callback);

    // Runs until a path is complete or the evaluation count would pass the limit. May be called
    // again with a larger limit to continue.
    PlanStatus solve(const Termination& termination);

    const std::vector<RoadmapNode>& roadmap() const { return roadmap_; }
    // Node indices root -> leaf once solved, empty before.
    std::vector<int> path() const;
    long evaluations() const { return evaluations_; }
    long iterations() const { return iteration_; }
    const std::vector<int>& highWeightNodes() const { return highWeightNodes_; }
    double expansionThreshold() const { return threshold_; }
    const PlanningProblem& problem() const { return problem_; }

    // Child of `parent` one arc step further, from the expansion's own random stream.
    static CameraConfig makeChild(const CameraConfig& parent, int childDepth,
                                  const PlanningProblem& problem, Rng& rng);
    // The root candidates, in order, from the root stream of `seed`.
    static std::vector<CameraConfig> rootCandidates(const PlanningProblem& problem);
    // Random streams used by the planner, public so a reference implementation can match them.
    static constexpr std::uint64_t kRootStream = 1;
    static constexpr std::uint64_t kExpansionStreamBase = 1'000'000;

private:
    PlanStatus chooseRoot();
    // The node to expand; `refined` is set when the rule made the child itself (Refine).
    int select(Rng& rng, std::optional<CameraConfig>& refined);
    int selectEven(SelectionRule& rule, std::optional<CameraConfig>& refined);
    // A framing refinement of `level` for the round's next even selection, if one applies.
    int refineLevel(int level, std::optional<CameraConfig>& refined);
    // The level's pitch slope of the thirds offset, and its valid views with the subject seen.
    bool framingFit(int level, double& pitchSlope, std::vector<int>& members) const;
    // The first even child into the last level, aimed by its parent's level fit.
    bool aimFinal(int from, std::optional<CameraConfig>& aimed);
    int selectOdd(Rng& rng, SelectionRule& rule);
    bool expandable(const RoadmapNode& node) const;
    // Adds the node; with points of interest its quality gains pointDemandBonus for its path.
    void insert(const CameraConfig& config, int parent, const Evaluation& scored);
    void reportProgress() const;

    PlanningProblem problem_;
    PrmOptions options_;
    std::function<void(const SelectionTrace&)> observer_;
    std::function<void(const PlanProgress&)> progress_;
    std::vector<RoadmapNode> roadmap_;
    std::vector<int> highWeightNodes_;
    double highWeight_ = 0.0;
    double threshold_ = 0.0;
    long evaluations_ = 0;
    long iteration_ = 0;
    int completed_ = -1;
    int depthReached_ = 0;
    int bestNode_ = -1;
    std::vector<char> refinedLevels_;  // levels whose refinement round has been selected
    int refinementsThisRound_ = 0;
    int refiningLevel_ = -1;  // the level being refined in this round
    bool finalAimed_ = false;
    // Valid root candidates with the subject in view: (pitch, height, radius) and thirds offset.
    std::vector<std::array<double, 3>> rootPoints_;
    std::vector<double> rootOffsets_;
    std::vector<double> chainSums_;  // by node: sum of the qualities root..node
    // Per point of interest, how many keyframes on the path root..node frame it.
    std::vector<int> framedOnChain(int node) const;
    double chainMean(int node) const {
        const auto i = static_cast<std::size_t>(node);
        return chainSums_[i] / (roadmap_[i].depth + 1);
    }
};

}  // namespace flypath
