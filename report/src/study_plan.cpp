// Planning a study's seeds and finishing it: the groups, the path types, the per-seed plans,
// and each group's best path planned again and re-scored.
#include "flypath/report/study_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <sstream>

#include "flypath/assets/image_io.h"
#include "flypath/assets/path_file.h"
#include "flypath/core/atomic_file.h"
#include "flypath/pipeline/evaluate.h"
#include "flypath/pipeline/plan_scene.h"
#include "flypath/planner/objectives.h"
#include "flypath/planner/plan.h"
#include "flypath/report/report.h"

namespace flypath {

namespace {

// The paper's path types study (section 4.1): the combo criterion with the path's settings
// changed.
struct PathType {
    const char* name;
    const char* overrides;
    void (*apply)(SceneSettings&);
};

const PathType kPathTypes[] = {
    {"large-variation", "height_delta x2, pitch_delta x2, radius_delta x3",
     [](SceneSettings& s) {
         s.camera.heightDelta *= 2.0;
         s.camera.pitchDeltaDeg *= 2.0;
         s.orbit.radiusDelta *= 3.0;
     }},
    {"many-nodes", "nodes 24", [](SceneSettings& s) { s.planner.nodes = 24; }},
    {"small-variation", "height_delta, pitch_delta and radius_delta x0.4",
     [](SceneSettings& s) {
         s.camera.heightDelta *= 0.4;
         s.camera.pitchDeltaDeg *= 0.4;
         s.orbit.radiusDelta *= 0.4;
     }},
    {"circular", "z_scale 1, radius_delta 0",
     [](SceneSettings& s) {
         s.orbit.zScale = 1.0;
         s.orbit.radiusDelta = 0.0;
     }},
    {"largely-elliptical", "z_scale 0.5", [](SceneSettings& s) { s.orbit.zScale = 0.5; }},
};

const PathType* findPathType(const std::string& name) {
    for (const PathType& type : kPathTypes)
        if (name == type.name) return &type;
    return nullptr;
}

std::vector<std::string> splitList(const std::string& text) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    std::string part;
    while (std::getline(in, part, ','))
        if (!part.empty()) parts.push_back(part);
    return parts;
}

void startStage(const StudyHooks& hooks, const std::string& label, long total) {
    if (hooks.startStage) hooks.startStage(label, total);
}
void updateStage(const StudyHooks& hooks, long done, const std::string& detail) {
    if (hooks.updateStage) hooks.updateStage(done, detail);
}
void finishStage(const StudyHooks& hooks, const std::string& summary) {
    if (hooks.finishStage) hooks.finishStage(summary);
}

// The scenes the groups plan in: the criteria share one, built once; a path type changes the
// settings, so each gets its own, built when its group comes.
class GroupScenes {
public:
    GroupScenes(const SceneSettings& base, const StudyHooks& hooks, bool warnShared)
        : base_(base), hooks_(hooks), warnShared_(warnShared) {}

    Expected<const RenderScene*> sceneFor(const StudyGroup& group) {
        own_.reset();
        if (findPathType(group.name)) {
            Expected<RenderScene> built = hooks_.buildScene(groupSettings(base_, group), false);
            if (!built) return built.error();
            own_.emplace(std::move(built).value());
            return &*own_;
        }
        if (!shared_) {
            Expected<RenderScene> built = hooks_.buildScene(base_, warnShared_);
            if (!built) return built.error();
            shared_.emplace(std::move(built).value());
        }
        return &*shared_;
    }

private:
    const SceneSettings& base_;
    const StudyHooks& hooks_;
    bool warnShared_;
    std::optional<RenderScene> shared_;
    std::optional<RenderScene> own_;
};

StudyPlan planSeed(const RenderScene& scene, const ViewEvaluator& evaluator, Criterion criterion,
                   std::uint64_t seed) {
    const SceneSettings& settings = scene.settings();
    PlanningProblem problem;
    problem.orbit = settings.orbit;
    problem.camera = settings.camera;
    problem.planner = settings.planner;
    problem.planner.seed = seed;
    problem.criterion = criterion;
    problem.scorer = [&evaluator](const std::vector<CameraConfig>& configs) {
        return evaluator.evaluate(configs);
    };
    problem.groundHeight = [&scene](double x, double z) { return scene.groundHeight(x, z); };
    const auto start = std::chrono::steady_clock::now();
    Expected<PlannedPath> planned = planPath(problem);
    StudyPlan plan;
    plan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    plan.seed = seed;
    if (!planned) {
        plan.error = planned.error().message;
        return plan;
    }
    plan.ok = true;
    plan.averageQuality = planned->averageQuality();
    plan.nodes = int(planned->keyframes.size());
    plan.roadmapNodes = long(planned->roadmap.size());
    plan.evaluations = planned->evaluations;
    return plan;
}

std::string planDetail(const StudyGroup& group, const StudyPlan& plan) {
    if (!plan.ok) return fmt::format("{} seed {}: failed ({})", group.name, plan.seed, plan.error);
    return fmt::format("{} seed {}: quality {:.4f}, roadmap {}, {:.1f}s", group.name, plan.seed,
                       plan.averageQuality, plan.roadmapNodes, plan.seconds);
}

// The group's best seed planned again, re-scored by every measure (the combo evaluator fills
// them all in), and its path.json and contact sheet written.
Status finishGroup(StudyResult& result, const RenderScene& scene, const StudyRecord& record,
                   const std::filesystem::path& out, const StudyTiming& timing) {
    const StudyGroup& group = *result.group;
    PlanRequest request = PlanRequest::from(scene.settings());
    request.criterion = group.criterion;
    request.planner.seed = result.best->seed;
    Expected<ScenePlan> plan = planScene(scene, request);
    if (!plan) return plan.error();
    result.path = makePathFile(plan.value(), scene, record.scene, request);
    result.path.bestOf = record.paths;
    result.path.planner.seed = record.firstSeed;
    result.path.seconds = result.best->seconds;
    result.path.threads = timing.threads;
    std::error_code ec;
    std::filesystem::create_directories(out / group.name, ec);
    if (Status written = writePathFile(out / group.name / "path.json", result.path); !written)
        return written;

    std::vector<CameraConfig> configs;
    for (const PathKeyframe& key : result.path.keyframes) configs.push_back(key.config);
    result.views = scoreViews(scene, Criterion::Combo, configs);
    for (const ScoredView& view : result.views) {
        result.meanThirds += view.evaluation.scores.thirdsError;
        result.meanNormals += view.evaluation.scores.normalsFraction;
        result.meanWeight += view.evaluation.scores.weight;
    }
    const double count = double(std::max<std::size_t>(1, result.views.size()));
    result.meanThirds /= count;
    result.meanNormals /= count;
    result.meanWeight /= count;
    result.averageWeight = criterionMeasure(result);
    const ContactSheet sheet = makeContactSheet(result.views, 4, 240);
    return writePngRgb8(out / (group.name + ".png"), sheet.width, sheet.height, sheet.rgb.data());
}

}  // namespace

Expected<std::vector<StudyGroup>> studyGroups(bool variations, const std::string& only) {
    std::vector<StudyGroup> all;
    if (variations) {
        for (const PathType& type : kPathTypes)
            all.push_back({type.name, Criterion::Combo, type.overrides, {}});
    } else {
        for (const CriterionPlan& plan : criteria())
            all.push_back({criterionName(plan.criterion), plan.criterion, "", {}});
    }
    if (only.empty()) return all;
    std::vector<StudyGroup> chosen;
    for (const std::string& name : splitList(only)) {
        auto it = std::find_if(all.begin(), all.end(),
                               [&](const StudyGroup& group) { return group.name == name; });
        if (it == all.end()) {
            std::string names;
            for (const StudyGroup& group : all) names += (names.empty() ? "" : ", ") + group.name;
            return Error::badInput("--only " + only + ": no group '" + name + "' in this study (" +
                                   names + ")");
        }
        chosen.push_back(*it);
    }
    return chosen;
}

SceneSettings groupSettings(const SceneSettings& base, const StudyGroup& group) {
    SceneSettings settings = base;
    if (const PathType* type = findPathType(group.name)) type->apply(settings);
    return settings;
}

Status planStudySeeds(StudyRecord& record, const SceneSettings& base, const StudyHooks& hooks) {
    std::vector<std::uint64_t> seeds;
    for (int i = 0; i < record.paths; ++i)
        if (i % record.shardCount == record.shardIndex)
            seeds.push_back(record.firstSeed + std::uint64_t(i));
    startStage(hooks, "study", long(seeds.size() * record.groups.size()));
    long done = 0;
    GroupScenes scenes(base, hooks, true);
    for (StudyGroup& group : record.groups) {
        Expected<const RenderScene*> scene = scenes.sceneFor(group);
        if (!scene) return scene.error();
        const ViewEvaluator evaluator(**scene, group.criterion);
        for (std::uint64_t seed : seeds) {
            if (hooks.stop && hooks.stop()) return Status::success();
            group.plans.push_back(planSeed(**scene, evaluator, group.criterion, seed));
            updateStage(hooks, ++done, planDetail(group, group.plans.back()));
        }
    }
    finishStage(hooks, std::to_string(done) + " paths planned");
    return Status::success();
}

Expected<std::string> finishStudy(const StudyRecord& record, const SceneSettings& base,
                                  const std::filesystem::path& out, const StudyTiming& timing,
                                  const StudyHooks& hooks) {
    std::vector<StudyResult> results;
    startStage(hooks, "study: best paths", long(record.groups.size()));
    GroupScenes scenes(base, hooks, false);
    for (const StudyGroup& group : record.groups) {
        StudyResult result;
        result.group = &group;
        result.best = bestPlan(group);
        for (const StudyPlan& plan : group.plans) result.plansOk += plan.ok ? 1 : 0;
        std::string detail = group.name + ": every plan failed";
        if (result.best) {
            Expected<const RenderScene*> scene = scenes.sceneFor(group);
            if (!scene) return scene.error();
            if (Status done = finishGroup(result, **scene, record, out, timing); !done)
                return done.error();
            detail = group.name;
        }
        results.push_back(std::move(result));
        updateStage(hooks, long(results.size()), detail);
    }
    finishStage(hooks, "");

    const std::string table = studyTable(record, results);
    const std::string json =
        studyResultsToJson(record, results, table, timing.planningSeconds, timing.threads);
    if (Status written = writeFileAtomically(out / "study.json", json); !written)
        return written.error();
    if (Status written = writeFileAtomically(out / "study.html", studyHtml(record, results, table));
        !written)
        return written.error();
    return table;
}

}  // namespace flypath
