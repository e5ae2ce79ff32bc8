#include "flypath/pipeline/plan_scene.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "flypath/pipeline/evaluate.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/scoring/evaluation.h"

namespace flypath {

PlanRequest PlanRequest::from(const SceneSettings& settings) {
    PlanRequest request;
    request.planner = settings.planner;
    request.criterion = settings.planner.criterion;
    request.playback.fps = settings.render.fps;
    request.playback.seconds = settings.render.seconds;
    request.playback.minClearance = settings.orbit.minClearance;
    request.playback.maxHeight = settings.orbit.maxHeight;
    // The repair's extra height is in proportion to the clearance (0.25 for the built-in
    // scene's 1.5), so a model's scale does not change the repaired path.
    request.playback.repairMargin = settings.orbit.minClearance / 6.0;
    request.playback.maxPitchRateDegS = settings.camera.maxPitchRateDegS;
    request.playback.maxYawRateDegS = settings.camera.maxYawRateDegS;
    request.playback.maxHeightRate = settings.camera.maxHeightRate;
    return request;
}

namespace {

PlanningProblem planningProblem(const RenderScene& scene, const PlanRequest& request,
                                const ViewEvaluator& evaluator) {
    const SceneSettings& settings = scene.settings();
    PlanningProblem problem;
    problem.orbit = settings.orbit;
    problem.camera = settings.camera;
    problem.planner = request.planner;
    problem.criterion = request.criterion;
    problem.scorer = [&evaluator](const std::vector<CameraConfig>& configs) {
        return evaluator.evaluate(configs);
    };
    problem.groundHeight = [&scene](double x, double z) { return scene.groundHeight(x, z); };
    for (const PointOfInterest& point : settings.pointsOfInterest)
        problem.points.push_back({point.position, point.minKeyframes});
    problem.aspect = double(settings.evaluation.width) / double(settings.evaluation.height);
    problem.pointWeight = settings.evaluation.pointWeight;
    problem.pointFramedDistance = settings.evaluation.pointFramedDistance;
    problem.seconds = request.playback.seconds;
    return problem;
}

Expected<RepairedPath> repairPlayback(const RenderScene& scene, const PlanRequest& request,
                                      const PlannedPath& path) {
    const SceneSettings& settings = scene.settings();
    const ClearanceQuery clearance = [&scene](const glm::dvec3& p) {
        return std::min(scene.clearance(p), p.y - scene.groundHeight(p.x, p.z));
    };
    FrameThirdsScorer thirds;
    if (request.checkFraming) {
        thirds = [&scene, &request](const std::vector<CameraPose>& poses) {
            const int height =
                request.framingHeight > 0
                    ? request.framingHeight
                    : heightForRenderAspect(request.framingWidth, scene.settings().render);
            return frameThirdsErrors(scene, request.criterion, poses, request.framingWidth, height);
        };
    }
    std::vector<CameraConfig> configs;
    for (const RoadmapNode& node : path.keyframes) configs.push_back(node.config);
    PlaybackSettings playback = request.playback;
    playback.centre = settings.orbit.centre;
    return repairForPlayback(std::move(configs), settings.orbit, settings.camera.fovDeg, playback,
                             clearance, thirds);
}

// Raised and eased keyframes are new cameras: evaluate them so path.json reports what is flown,
// with the points bonus their place on the path gives them.
void evaluateMovedKeyframes(const RepairedPath& repaired, const ViewEvaluator& evaluator,
                            const PlanningProblem& problem, PlannedPath& path) {
    std::vector<int> changed = repaired.raisedKeyframes;
    changed.insert(changed.end(), repaired.easedKeyframes.begin(), repaired.easedKeyframes.end());
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    if (changed.empty()) return;
    std::vector<CameraConfig> moved;
    for (int k : changed) moved.push_back(repaired.keyframes[static_cast<std::size_t>(k)]);
    const std::vector<Evaluation> evaluations = evaluator.evaluate(moved);
    path.evaluations += static_cast<long>(moved.size());
    for (std::size_t i = 0; i < moved.size(); ++i) {
        const auto k = static_cast<std::size_t>(changed[i]);
        path.keyframes[k].config = moved[i];
        path.keyframes[k].evaluation = evaluations[i];
    }
    if (!problem.points.empty()) {
        std::vector<int> framed(problem.points.size(), 0);
        for (std::size_t k = 0; k < path.keyframes.size(); ++k) {
            Evaluation& evaluation = path.keyframes[k].evaluation;
            if (std::binary_search(changed.begin(), changed.end(), int(k)) && evaluation.valid)
                evaluation.quality += pointDemandBonus(evaluation.scores, framed, problem);
            for (std::size_t p = 0; p < framed.size() && p < evaluation.scores.points.size(); ++p)
                framed[p] += evaluation.scores.points[p].framed ? 1 : 0;
        }
    }
    for (int k : changed) {
        RoadmapNode& node = path.roadmap[static_cast<std::size_t>(path.pathNodes[k])];
        node.config = path.keyframes[static_cast<std::size_t>(k)].config;
        node.evaluation = path.keyframes[static_cast<std::size_t>(k)].evaluation;
    }
}

PathPlayback pathPlayback(const RepairedPath& repaired, const PlanRequest& request) {
    const PlaybackReport& report = repaired.report;
    PathPlayback playback;
    playback.minClearance = report.minClearance;
    playback.framesChecked = report.framesChecked;
    playback.worstFrame = report.worstFrame;
    playback.framingChecked = report.framingChecked;
    playback.thirdsErrorMin = report.thirdsErrorMin;
    playback.thirdsErrorMax = report.thirdsErrorMax;
    playback.fps = request.playback.fps;
    playback.seconds = request.playback.seconds;
    playback.raisedKeyframes = repaired.raisedKeyframes;
    playback.easedKeyframes = repaired.easedKeyframes;
    playback.maxPitchRateDegS = report.rates.pitchDegS;
    playback.maxYawRateDegS = report.rates.yawDegS;
    playback.maxHeightRate = report.rates.height;
    return playback;
}

}  // namespace

Expected<ScenePlan> planScene(const RenderScene& scene, const PlanRequest& request,
                              const PlanCallbacks& callbacks) {
    const ViewEvaluator evaluator(scene, request.criterion);
    const PlanningProblem problem = planningProblem(scene, request, evaluator);
    Expected<PlannedPath> planned = planBestOf(problem, request.bestOf, callbacks, request.options);
    if (!planned) return planned.error();
    PlannedPath path = std::move(planned.value());
    const Expected<RepairedPath> repaired = repairPlayback(scene, request, path);
    if (!repaired) return repaired.error();
    evaluateMovedKeyframes(*repaired, evaluator, problem, path);
    ScenePlan result;
    result.path = std::move(path);
    result.playback = pathPlayback(*repaired, request);
    return result;
}

std::vector<double> frameThirdsErrors(const RenderScene& scene, Criterion criterion,
                                      const std::vector<CameraPose>& poses, int width, int height) {
    const ViewEvaluator evaluator(scene, criterion);
    RenderOptions options = evaluator.renderOptions();
    options.width = std::max(width, 1);
    options.height = std::max(height, 1);
    options.parallel = false;  // the frames are the parallel dimension
    // The mask detector's thirds error reads only the subject's ids (its top row): no normals,
    // no hit attributes to fetch.
    options.castOnly = evaluator.scoring().detector == Detector::Mask;
    std::vector<double> errors(poses.size());
    tbb::enumerable_thread_specific<ImageBuffers> buffers;
    tbb::parallel_for(std::size_t{0}, poses.size(), [&](std::size_t f) {
        ImageBuffers& view = buffers.local();
        scene.render(poses[f], options, view);
        errors[f] = scoreView(view, evaluator.scoring()).thirdsError;
    });
    return errors;
}

PathFile makePathFile(const PlannedPath& plan, const SceneSettings& settings,
                      const SceneReference& scene, const PathPlayback& playback) {
    PathFile file;
    file.scene = scene;
    file.criterion = plan.criterion;
    file.seed = plan.seed;
    file.fovDeg = settings.camera.fovDeg;
    file.aspect = settings.render.height > 0
                      ? static_cast<double>(settings.render.width) / settings.render.height
                      : 4.0 / 3.0;
    const bool footprint = settings.orbit.shape == OrbitShape::Footprint;
    for (std::size_t k = 0; k < plan.keyframes.size(); ++k) {
        const RoadmapNode& node = plan.keyframes[k];
        PathKeyframe key;
        key.index = static_cast<int>(k);
        key.config = node.config;
        key.pose = poseFromConfig(node.config, settings.orbit, settings.camera.fovDeg);
        if (footprint) key.aim = aimPoint(node.config, settings.orbit);
        key.thirdsError = node.evaluation.scores.thirdsError;
        key.normalsFraction = node.evaluation.scores.normalsFraction;
        key.weight = node.evaluation.scores.weight;
        key.framingPenalty = node.evaluation.scores.framingPenalty;
        key.quality = node.evaluation.quality;
        key.valid = node.evaluation.valid;
        key.clearance = node.evaluation.clearance;
        const ViewScores& scores = node.evaluation.scores;
        for (std::size_t i = 0; i < scores.subjects.size() && i < settings.subjects.size(); ++i) {
            key.subjects.push_back({settings.subjects[i].name, scores.subjects[i].pixelsFraction,
                                    scores.subjects[i].thirdsError});
        }
        if (scores.subjects.empty() && settings.subjects.size() == 1) {
            // One subject: its own share is the subject's.
            const double pixels = double(std::max(1, settings.evaluation.width)) *
                                  double(std::max(1, settings.evaluation.height));
            key.subjects.push_back({settings.subjects[0].name,
                                    double(scores.subjectPixels) / pixels, scores.thirdsError});
        }
        for (std::size_t i = 0; i < scores.points.size() && i < settings.pointsOfInterest.size();
             ++i) {
            key.points.push_back({settings.pointsOfInterest[i].name, scores.points[i].framed,
                                  scores.points[i].visible, scores.points[i].thirdsDistance});
        }
        file.keyframes.push_back(key);
    }
    file.averageQuality = plan.averageQuality();
    file.roadmapNodes = static_cast<long>(plan.roadmap.size());
    file.evaluations = plan.evaluations;
    for (const RoadmapNode& node : plan.roadmap) {
        std::optional<glm::dvec3> aim;
        if (footprint) aim = aimPoint(node.config, settings.orbit);
        file.roadmap.push_back(
            {node.parent, node.depth, node.config, node.quality(), node.evaluation.valid, aim});
    }
    file.playback = playback;
    for (const SubjectSettings& subject : settings.subjects)
        file.subjectNames.push_back(subject.name);
    for (const PointOfInterest& point : settings.pointsOfInterest)
        file.points.push_back({point.name, point.position, point.minKeyframes});
    file.orbit = settings.orbit;
    file.camera = settings.camera;
    file.planner = settings.planner;
    file.evaluation = settings.evaluation;
    file.render = settings.render;
    resolveEvaluationSize(file.evaluation, file.render);  // the size the plan was scored at
    return file;
}

PathFile makePathFile(const ScenePlan& plan, const RenderScene& scene,
                      const SceneReference& reference, const PlanRequest& request) {
    PathFile file = makePathFile(plan.path, scene.settings(), reference, plan.playback);
    file.origin = modelOrigin(scene);
    file.planner = request.planner;
    file.bestOf = request.bestOf;
    return file;
}

}  // namespace flypath
