#include "study.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "flypath/assets/image_io.h"
#include "flypath/assets/scene_file.h"
#include "flypath/core/atomic_file.h"
#include "flypath/pipeline/evaluate.h"
#include "flypath/pipeline/plan_scene.h"
#include "flypath/planner/objectives.h"
#include "flypath/planner/plan.h"
#include "flypath/report/report.h"
#include "flypath/report/study.h"
#include "interrupt.h"
#include "plan_job.h"

namespace flypath::cli {

namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// The groups.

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

std::vector<StudyGroup> studyGroups(bool variations, const std::string& only) {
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
            fail(Error::badInput("--only " + only + ": no group '" + name + "' in this study (" +
                                 names + ")"));
        }
        chosen.push_back(*it);
    }
    return chosen;
}

// The scene a group plans in: the study's scene with the path type's settings applied.
SceneSettings groupSettings(const SceneSettings& base, const StudyGroup& group) {
    SceneSettings settings = base;
    if (const PathType* type = findPathType(group.name)) type->apply(settings);
    return settings;
}

SceneSettings settingsForReference(const SceneReference& reference) {
    if (reference.isModel()) return sceneForModel(reference.model, reference.environment);
    return orFail(loadSceneFile(reference.sceneFile));
}

// ---------------------------------------------------------------------------------------------
// Planning the seeds.

PlanningProblem problemFor(const RenderScene& scene, const ViewEvaluator& evaluator,
                           Criterion criterion) {
    const SceneSettings& settings = scene.settings();
    PlanningProblem problem;
    problem.orbit = settings.orbit;
    problem.camera = settings.camera;
    problem.planner = settings.planner;
    problem.criterion = criterion;
    problem.scorer = [&evaluator](const std::vector<CameraConfig>& configs) {
        return evaluator.evaluate(configs);
    };
    problem.groundHeight = [&scene](double x, double z) { return scene.groundHeight(x, z); };
    return problem;
}

StudyPlan planSeed(const RenderScene& scene, const ViewEvaluator& evaluator, Criterion criterion,
                   std::uint64_t seed) {
    PlanningProblem problem = problemFor(scene, evaluator, criterion);
    problem.planner.seed = seed;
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

RenderScene buildGroupScene(const SceneSettings& base, const StudyGroup& group,
                            bool allowExternalFiles, bool printModelWarnings) {
    // Quiet: the scenes are built inside the study's progress bars.
    return buildScene(groupSettings(base, group), allowExternalFiles, true, printModelWarnings);
}

void planSeeds(StudyRecord& record, const SceneSettings& base, const StudyOptions& options) {
    std::vector<std::uint64_t> seeds;
    for (int i = 0; i < record.paths; ++i)
        if (i % record.shardCount == record.shardIndex)
            seeds.push_back(record.firstSeed + std::uint64_t(i));
    Progress progress("study", long(seeds.size() * record.groups.size()), options.global.quiet);
    long done = 0;
    std::optional<RenderScene> shared;
    for (StudyGroup& group : record.groups) {
        // Criteria share one scene; a path type changes the settings, so it gets its own.
        std::optional<RenderScene> own;
        if (findPathType(group.name)) {
            own.emplace(buildGroupScene(base, group, options.scene.allowExternalFiles, false));
        } else if (!shared) {
            shared.emplace(buildScene(base, options.scene.allowExternalFiles, true));
        }
        const RenderScene& scene = own ? *own : *shared;
        const ViewEvaluator evaluator(scene, group.criterion);
        for (std::uint64_t seed : seeds) {
            throwIfInterrupted("no study files were written");
            group.plans.push_back(planSeed(scene, evaluator, group.criterion, seed));
            const StudyPlan& plan = group.plans.back();
            const std::string detail =
                plan.ok ? fmt::format("{} seed {}: quality {:.4f}, roadmap {}, {:.1f}s", group.name,
                                      seed, plan.averageQuality, plan.roadmapNodes, plan.seconds)
                        : fmt::format("{} seed {}: failed ({})", group.name, seed, plan.error);
            progress.update(++done, detail);
        }
    }
    progress.finish(std::to_string(done) + " paths planned");
}

// ---------------------------------------------------------------------------------------------
// The finish: best per group, re-scored, tabulated.

void finishStudy(const StudyRecord& record, const SceneSettings& base,
                 const std::filesystem::path& out, const StudyOptions& options,
                 double planningSeconds, int threads) {
    std::vector<StudyResult> results;
    Progress progress("study: best paths", long(record.groups.size()), options.global.quiet);
    std::optional<RenderScene> shared;
    for (const StudyGroup& group : record.groups) {
        StudyResult result;
        result.group = &group;
        result.best = bestPlan(group);
        for (const StudyPlan& plan : group.plans) result.plansOk += plan.ok ? 1 : 0;
        if (!result.best) {
            results.push_back(std::move(result));
            progress.update(long(results.size()), group.name + ": every plan failed");
            continue;
        }
        std::optional<RenderScene> own;
        if (findPathType(group.name)) {
            own.emplace(buildGroupScene(base, group, options.scene.allowExternalFiles, false));
        } else if (!shared) {
            shared.emplace(buildScene(base, options.scene.allowExternalFiles, true, false));
        }
        const RenderScene& scene = own ? *own : *shared;
        // The best seed planned again, as `plan --seed` would: the playback check and repair,
        // and a path.json to render or report on.
        PlanRequest request = PlanRequest::from(scene.settings());
        request.criterion = group.criterion;
        request.planner.seed = result.best->seed;
        const ScenePlan plan = orFail(planScene(scene, request));
        result.path = makePathFile(plan, scene, record.scene, request);
        result.path.bestOf = record.paths;
        result.path.planner.seed = record.firstSeed;
        result.path.seconds = result.best->seconds;
        result.path.threads = threads;
        std::error_code ec;
        std::filesystem::create_directories(out / group.name, ec);
        orFail(writePathFile(out / group.name / "path.json", result.path));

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
        orFail(
            writePngRgb8(out / (group.name + ".png"), sheet.width, sheet.height, sheet.rgb.data()));
        results.push_back(std::move(result));
        progress.update(long(results.size()), group.name);
    }
    progress.finish();

    const std::string table = studyTable(record, results);
    orFail(writeFileAtomically(
        out / "study.json", studyResultsToJson(record, results, table, planningSeconds, threads)));
    orFail(writeFileAtomically(out / "study.html", studyHtml(record, results, table)));
    std::cout << table << std::flush;
}

std::filesystem::path studyFileIn(const std::string& name) {
    const std::filesystem::path path(name);
    std::error_code ec;
    return std::filesystem::is_directory(path, ec) ? path / "study.json" : path;
}

std::string readText(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) fail(Error::badInput(file.string() + ": cannot read the study file"));
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

StudyRecord mergeShards(const std::vector<std::string>& names) {
    std::vector<StudyRecord> shards;
    std::vector<std::string> files;
    for (const std::string& name : names) {
        const std::filesystem::path file = studyFileIn(name);
        shards.push_back(orFail(studyRecordFromJson(readText(file), file.string())));
        files.push_back(file.string());
    }
    StudyRecord merged = shards.front();
    for (StudyGroup& group : merged.groups) group.plans.clear();
    std::set<int> indices;
    for (std::size_t s = 0; s < shards.size(); ++s) {
        const StudyRecord& shard = shards[s];
        auto mismatch = [&](const std::string& what) {
            fail(Error::badInput(files[s] + ": " + what + " differs from " + files[0] +
                                 ": not a shard of the same study"));
        };
        if (shard.kind != merged.kind) mismatch("study");
        if (shard.paths != merged.paths) mismatch("paths");
        if (shard.firstSeed != merged.firstSeed) mismatch("first_seed");
        if (shard.shardCount != merged.shardCount) mismatch("shard.count");
        if (shard.scene.sceneFile != merged.scene.sceneFile ||
            shard.scene.model != merged.scene.model ||
            shard.scene.environment != merged.scene.environment)
            mismatch("scene");
        if (shard.groups.size() != merged.groups.size()) mismatch("groups");
        if (!indices.insert(shard.shardIndex).second)
            fail(Error::badInput(files[s] + ": shard " + std::to_string(shard.shardIndex) + "/" +
                                 std::to_string(shard.shardCount) + " given twice"));
        for (std::size_t g = 0; g < shard.groups.size(); ++g) {
            if (shard.groups[g].name != merged.groups[g].name)
                mismatch("groups[" + std::to_string(g) + "].name");
            for (const StudyPlan& plan : shard.groups[g].plans)
                merged.groups[g].plans.push_back(plan);
        }
    }
    if (int(indices.size()) != merged.shardCount) {
        std::string missing;
        for (int i = 0; i < merged.shardCount; ++i)
            if (!indices.count(i))
                missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" +
                           std::to_string(merged.shardCount);
        fail(Error::badInput("--merge: shards missing: " + missing));
    }
    for (StudyGroup& group : merged.groups) {
        std::sort(group.plans.begin(), group.plans.end(),
                  [](const StudyPlan& a, const StudyPlan& b) { return a.seed < b.seed; });
        for (int i = 0; i < merged.paths; ++i) {
            const std::uint64_t seed = merged.firstSeed + std::uint64_t(i);
            const auto count = std::count_if(group.plans.begin(), group.plans.end(),
                                             [seed](const StudyPlan& p) { return p.seed == seed; });
            if (count != 1)
                fail(Error::badInput("--merge: group " + group.name + " has seed " +
                                     std::to_string(seed) + " " + std::to_string(count) +
                                     " times, expected once"));
        }
    }
    merged.shardIndex = 0;
    merged.shardCount = 1;
    return merged;
}

}  // namespace

int runStudy(const StudyOptions& options) {
    ThreadLimit threads(options.global.threads);
    const std::filesystem::path out(options.output);
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec)
        fail(Error::badInput(out.string() + ": cannot create the output folder (" + ec.message() +
                             ")"));
    orFail(checkWritableFolder(out / "study.json"));
    const auto start = std::chrono::steady_clock::now();

    if (!options.merge.empty()) {
        if (!options.scene.scene.empty() || !options.scene.model.empty())
            fail(
                Error::badInput("--merge: the scene comes from the shards' study.json; give no "
                                "SCENE or --model"));
        const StudyRecord record = mergeShards(options.merge);
        const SceneSettings base = settingsForReference(record.scene);
        double seconds = 0;
        for (const StudyGroup& group : record.groups)
            for (const StudyPlan& plan : group.plans) seconds += plan.seconds;
        finishStudy(record, base, out, options, seconds, threads.threads());
        return kExitSuccess;
    }

    if (options.paths < 1) fail(Error::badInput("--paths: expected a count >= 1"));
    const SceneSettings base = resolveSceneSettings(options.scene);
    if (options.variations && !options.scene.model.empty())
        fail(
            Error::badInput("--variations needs a SCENE file: with --model the orbit and deltas "
                            "are fitted to the model, so the path types cannot change them"));
    StudyRecord record;
    record.scene = referenceFor(base);
    record.kind = options.variations ? "variations" : "criteria";
    record.paths = options.paths;
    record.firstSeed = options.seed.value_or(base.planner.seed);
    if (!options.shard.empty())
        std::tie(record.shardIndex, record.shardCount) = parseShard(options.shard);
    record.groups = studyGroups(options.variations, options.only);

    planSeeds(record, base, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (record.shardCount > 1) {
        orFail(writeFileAtomically(out / "study.json", studyRecordToJson(record)));
        if (!options.global.quiet)
            std::fprintf(stderr,
                         "study: shard %d/%d written to %s; when every shard is done, merge "
                         "them with: flypath study --merge DIR1 DIR2 ... -o DIR\n",
                         record.shardIndex, record.shardCount, (out / "study.json").c_str());
        return kExitSuccess;
    }
    finishStudy(record, base, out, options, seconds, threads.threads());
    if (!options.global.quiet) {
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "study: wrote %s (study.json, study.html, contact sheets) in %.1fs\n",
                     out.string().c_str(), wall);
    }
    return kExitSuccess;
}

}  // namespace flypath::cli
