#include "study.h"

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
#include "flypath/planner/plan.h"
#include "interrupt.h"
#include "plan_job.h"
#include "report.h"

namespace flypath::cli {

namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

constexpr const char* kStudyFormat = "flypath-study";
constexpr int kStudyVersion = 1;

// ---------------------------------------------------------------------------------------------
// The groups.

const Criterion kCriteria[] = {Criterion::Thirds, Criterion::Normals, Criterion::Combo,
                               Criterion::Flat, Criterion::Random};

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
        for (Criterion criterion : kCriteria)
            all.push_back({criterionName(criterion), criterion, "", {}});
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
                            bool allowExternalFiles, bool quiet) {
    return buildScene(groupSettings(base, group), allowExternalFiles, quiet);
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
            own.emplace(buildGroupScene(base, group, options.scene.allowExternalFiles, true));
        } else if (!shared) {
            shared.emplace(
                buildScene(base, options.scene.allowExternalFiles, options.global.quiet));
        }
        const RenderScene& scene = own ? *own : *shared;
        const ViewEvaluator evaluator(scene, group.criterion);
        for (std::uint64_t seed : seeds) {
            throwIfInterrupted("no study files were written");
            group.plans.push_back(planSeed(scene, evaluator, group.criterion, seed));
            const StudyPlan& plan = group.plans.back();
            char detail[200];
            if (plan.ok)
                std::snprintf(detail, sizeof detail,
                              "%s seed %llu: quality %.4f, roadmap %ld, %.1fs", group.name.c_str(),
                              static_cast<unsigned long long>(seed), plan.averageQuality,
                              plan.roadmapNodes, plan.seconds);
            else
                std::snprintf(detail, sizeof detail, "%s seed %llu: failed (%s)",
                              group.name.c_str(), static_cast<unsigned long long>(seed),
                              plan.error.c_str());
            progress.update(++done, detail);
        }
    }
    progress.finish(std::to_string(done) + " paths planned");
}

// ---------------------------------------------------------------------------------------------
// The finish: best per group, re-scored, tabulated.

struct GroupResult {
    const StudyGroup* group = nullptr;
    const StudyPlan* best = nullptr;
    PathFile path;
    std::vector<ScoredView> views;  // combo evaluator: every measure, comparable across groups
    double meanThirds = 0, meanNormals = 0, meanWeight = 0;
    double averageWeight = 0;  // the paper's "Avg Weight": the criterion's own measure
    int plansOk = 0;
};

// Ties keep the lower seed, as planBestOf does.
const StudyPlan* bestPlan(const StudyGroup& group) {
    const StudyPlan* best = nullptr;
    for (const StudyPlan& plan : group.plans)
        if (plan.ok && (!best || plan.averageQuality > best->averageQuality)) best = &plan;
    return best;
}

std::string tableCell(double value, int decimals) { return formatNumber(value, decimals); }

std::string markdownTable(const StudyRecord& record, const std::vector<GroupResult>& results) {
    std::ostringstream table;
    table << "| criterion | nodes | avg weight | roadmap size | seconds | mean thirds error | "
             "mean normals fraction | mean weight | best seed |\n";
    table << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const GroupResult& result : results) {
        const std::string name = record.kind == "variations"
                                     ? std::string(criterionName(result.group->criterion)) + " (" +
                                           result.group->name + ")"
                                     : result.group->name;
        if (!result.best) {
            table << "| " << name << " | - | - | - | - | - | - | - | all "
                  << result.group->plans.size() << " plans failed |\n";
            continue;
        }
        table << "| " << name << " | " << result.path.keyframes.size() << " | "
              << tableCell(result.averageWeight, 4) << " | " << result.best->roadmapNodes << " | "
              << tableCell(result.best->seconds, 2) << " | " << tableCell(result.meanThirds, 4)
              << " | " << tableCell(result.meanNormals, 4) << " | "
              << tableCell(result.meanWeight, 4) << " | " << result.best->seed << " |\n";
    }
    return table.str();
}

OrderedJson planJson(const StudyPlan& plan) {
    OrderedJson json = {{"seed", plan.seed}, {"ok", plan.ok}};
    if (!plan.ok) {
        json["error"] = plan.error;
        return json;
    }
    json["average_quality"] = plan.averageQuality;
    json["nodes"] = plan.nodes;
    json["roadmap_nodes"] = plan.roadmapNodes;
    json["evaluations"] = plan.evaluations;
    json["seconds"] = plan.seconds;
    return json;
}

OrderedJson sceneJson(const SceneReference& scene) {
    if (scene.isModel())
        return {{"model", scene.model.string()}, {"environment", scene.environment}};
    return scene.sceneFile.string();
}

OrderedJson recordJson(const StudyRecord& record) {
    OrderedJson root;
    root["format"] = kStudyFormat;
    root["version"] = kStudyVersion;
    root["scene"] = sceneJson(record.scene);
    root["study"] = record.kind;
    root["paths"] = record.paths;
    root["first_seed"] = record.firstSeed;
    root["shard"] = {{"index", record.shardIndex}, {"count", record.shardCount}};
    OrderedJson groups = OrderedJson::array();
    for (const StudyGroup& group : record.groups) {
        OrderedJson plans = OrderedJson::array();
        for (const StudyPlan& plan : group.plans) plans.push_back(planJson(plan));
        groups.push_back({{"name", group.name},
                          {"criterion", criterionName(group.criterion)},
                          {"overrides", group.overrides},
                          {"plans", std::move(plans)}});
    }
    root["groups"] = std::move(groups);
    return root;
}

std::string barChart(const std::string& title, const std::vector<GroupResult>& results,
                     double (*value)(const GroupResult&), const std::string& colour) {
    const double width = 360, rowHeight = 24, left = 150, top = 26;
    double high = 1e-9;
    for (const GroupResult& r : results)
        if (r.best) high = std::max(high, value(r));
    const double height = top + rowHeight * double(results.size()) + 10;
    std::ostringstream svg;
    svg << "<svg viewBox=\"0 0 " << width << " " << height << "\" width=\"" << width
        << "\" height=\"" << height << "\" role=\"img\" aria-label=\"" << htmlEscape(title)
        << "\"><text x=\"4\" y=\"16\" font-size=\"13\" font-weight=\"600\">" << htmlEscape(title)
        << "</text>";
    for (std::size_t i = 0; i < results.size(); ++i) {
        const GroupResult& r = results[i];
        const double y = top + rowHeight * double(i);
        svg << "<text x=\"" << left - 6 << "\" y=\"" << y + 15
            << "\" font-size=\"12\" text-anchor=\"end\">" << htmlEscape(r.group->name) << "</text>";
        if (!r.best) continue;
        const double length = (width - left - 60) * value(r) / high;
        svg << "<rect x=\"" << left << "\" y=\"" << y + 3 << "\" width=\""
            << formatNumber(length, 1) << "\" height=\"16\" fill=\"" << colour << "\"/><text x=\""
            << formatNumber(left + length + 4, 1) << "\" y=\"" << y + 15 << "\" font-size=\"11\">"
            << formatNumber(value(r), 4) << "</text>";
    }
    svg << "</svg>";
    return svg.str();
}

std::string studyHtml(const StudyRecord& record, const std::vector<GroupResult>& results,
                      const std::string& table) {
    std::ostringstream page;
    const std::string scene =
        record.scene.isModel() ? record.scene.model.string() : record.scene.sceneFile.string();
    page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         << "<title>flypath study</title>\n<style>" << reportStyle() << "</style>\n</head>\n"
         << "<body>\n<main>\n<h1>Study: "
         << (record.kind == "variations" ? "path types (combo criterion)" : "viewpoint criteria")
         << "</h1>\n<p class=\"lead\">For each "
         << (record.kind == "variations" ? "path type" : "criterion") << ", " << record.paths
         << (record.paths == 1 ? " path was" : " paths were") << " planned on <code>"
         << htmlEscape(scene) << "</code> from seeds " << record.firstSeed << "&ndash;"
         << record.firstSeed + std::uint64_t(record.paths) - 1
         << "; the path with the best average keyframe quality was kept, as the paper did with "
            "30 (its Table 2). Every kept path was then re-scored by all three measures, so the "
            "rows are comparable whatever criterion steered them.</p>\n";
    page << "<section id=\"table\">\n<h2>Best paths</h2>\n<table><tr><th>criterion</th>"
            "<th class=\"num\">nodes</th><th class=\"num\">avg weight</th><th class=\"num\">"
            "roadmap size</th><th class=\"num\">seconds</th><th class=\"num\">mean thirds "
            "error</th><th class=\"num\">mean normals fraction</th><th class=\"num\">mean "
            "weight</th><th class=\"num\">best seed</th><th>settings</th></tr>\n";
    for (const GroupResult& r : results) {
        page << "<tr><td><a href=\"#" << htmlEscape(r.group->name) << "\">"
             << htmlEscape(r.group->name) << "</a></td>";
        if (!r.best) {
            page << "<td colspan=\"9\">all plans failed</td></tr>\n";
            continue;
        }
        page << "<td class=\"num\">" << r.path.keyframes.size() << "</td><td class=\"num\">"
             << formatNumber(r.averageWeight, 4) << "</td><td class=\"num\">"
             << r.best->roadmapNodes << "</td><td class=\"num\">"
             << formatNumber(r.best->seconds, 2) << "</td><td class=\"num\">"
             << formatNumber(r.meanThirds, 4) << "</td><td class=\"num\">"
             << formatNumber(r.meanNormals, 4) << "</td><td class=\"num\">"
             << formatNumber(r.meanWeight, 4) << "</td><td class=\"num\">" << r.best->seed
             << "</td><td>"
             << htmlEscape(r.group->overrides.empty() ? "scene defaults" : r.group->overrides)
             << "</td></tr>\n";
    }
    page << "</table>\n<p class=\"caption\">avg weight is the paper's column: the mean of the "
            "criterion's own measure over the kept path's keyframes (thirds: thirds error, lower "
            "is better; normals: normals fraction; combo and the flat and random baselines: "
            "weight). roadmap size counts every node the planner rendered and scored for that "
            "path; seconds is the time to grow it. The mean columns re-score every path with "
            "all three measures: thirds error |top/H &minus; 1/3| (lower is better), normals "
            "fraction (share of the frame that is subject surface facing the camera) and weight "
            "= (1 &minus; thirds error) + normals fraction.</p>\n";
    page << "<div class=\"charts\">"
         << barChart(
                "Mean thirds error (lower is better)", results,
                [](const GroupResult& r) { return r.meanThirds; }, "#d6246e")
         << barChart(
                "Mean normals fraction", results,
                [](const GroupResult& r) { return r.meanNormals; }, "#1d5fa8")
         << barChart(
                "Mean weight", results, [](const GroupResult& r) { return r.meanWeight; },
                "#6a3d9a")
         << "</div>\n<h3>Markdown</h3>\n<pre>" << htmlEscape(table) << "</pre>\n</section>\n";
    for (const GroupResult& r : results) {
        page << "<section id=\"" << htmlEscape(r.group->name) << "\">\n<h2>"
             << htmlEscape(r.group->name) << "</h2>\n";
        if (!r.best) {
            page << "<p>Every plan failed; the first error: "
                 << htmlEscape(r.group->plans.empty() ? "no plans" : r.group->plans.front().error)
                 << "</p>\n</section>\n";
            continue;
        }
        page << "<p class=\"caption\">Best of " << r.plansOk << " plans: seed " << r.best->seed
             << ", average quality " << formatNumber(r.best->averageQuality, 4)
             << ". The keyframes in flight order (left to right, top to bottom) as the planner "
                "scored them: yellow thirds lines, green subject box with its magenta top edge, "
                "blue tint on surfaces facing the camera.</p>\n"
             << "<img style=\"max-width:100%\" alt=\"keyframes of the best "
             << htmlEscape(r.group->name) << " path\" src=\"" << htmlEscape(r.group->name)
             << ".png\">\n"
             << "<p class=\"caption\">The path: <a href=\"" << htmlEscape(r.group->name)
             << "/path.json\">" << htmlEscape(r.group->name)
             << "/path.json</a>. Plan it again, or see it in detail:</p>\n<pre>"
             << htmlEscape(planCommandLine(r.path, r.group->name + "/path.json"))
             << "\nflypath report " << htmlEscape(r.group->name) << "/path.json -o "
             << htmlEscape(r.group->name) << "/report.html</pre>\n</section>\n";
    }
    page << "</main>\n</body>\n</html>\n";
    return page.str();
}

double criterionMeasure(const GroupResult& r) {
    switch (r.group->criterion) {
        case Criterion::Thirds:
            return r.meanThirds;
        case Criterion::Normals:
            return r.meanNormals;
        default:
            return r.meanWeight;
    }
}

void finishStudy(const StudyRecord& record, const SceneSettings& base,
                 const std::filesystem::path& out, const StudyOptions& options,
                 double planningSeconds, int threads) {
    std::vector<GroupResult> results;
    Progress progress("study: best paths", long(record.groups.size()), options.global.quiet);
    std::optional<RenderScene> shared;
    for (const StudyGroup& group : record.groups) {
        GroupResult result;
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
            own.emplace(buildGroupScene(base, group, options.scene.allowExternalFiles, true));
        } else if (!shared) {
            shared.emplace(buildScene(base, options.scene.allowExternalFiles, true));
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

    const std::string table = markdownTable(record, results);
    OrderedJson root = recordJson(record);
    root.erase("shard");
    OrderedJson rows = OrderedJson::array();
    for (const GroupResult& r : results) {
        if (!r.best) {
            rows.push_back({{"name", r.group->name}, {"ok", false}});
            continue;
        }
        OrderedJson keyframes = OrderedJson::array();
        for (const ScoredView& view : r.views)
            keyframes.push_back({{"thirds_error", view.evaluation.scores.thirdsError},
                                 {"normals_fraction", view.evaluation.scores.normalsFraction},
                                 {"weight", view.evaluation.scores.weight}});
        rows.push_back({{"name", r.group->name},
                        {"ok", true},
                        {"criterion", criterionName(r.group->criterion)},
                        {"seed", r.best->seed},
                        {"nodes", r.path.keyframes.size()},
                        {"average_quality", r.best->averageQuality},
                        {"average_weight", r.averageWeight},
                        {"roadmap_nodes", r.best->roadmapNodes},
                        {"evaluations", r.best->evaluations},
                        {"seconds", r.best->seconds},
                        {"mean_thirds_error", r.meanThirds},
                        {"mean_normals_fraction", r.meanNormals},
                        {"mean_weight", r.meanWeight},
                        {"plans_ok", r.plansOk},
                        {"path", r.group->name + "/path.json"},
                        {"contact_sheet", r.group->name + ".png"},
                        {"keyframes", std::move(keyframes)}});
    }
    root["best"] = std::move(rows);
    root["table"] = table;
    root["timing"] = {{"seconds", planningSeconds}, {"threads", threads}};
    orFail(writeFileAtomically(out / "study.json", root.dump(2) + "\n"));
    orFail(writeFileAtomically(out / "study.html", studyHtml(record, results, table)));
    std::cout << table << std::flush;
}

// ---------------------------------------------------------------------------------------------
// Reading study.json back (shards).

struct FieldError {
    std::string field;
    std::string message;
};

const Json& field(const Json& object, const std::string& key, const std::string& at) {
    if (!object.is_object()) throw FieldError{at.empty() ? "(root)" : at, "expected an object"};
    auto it = object.find(key);
    if (it == object.end()) throw FieldError{at.empty() ? key : at + "." + key, "missing"};
    return *it;
}

template <class T>
T value(const Json& object, const std::string& key, const std::string& at) {
    const Json& v = field(object, key, at);
    try {
        return v.get<T>();
    } catch (const nlohmann::json::exception&) {
        throw FieldError{at.empty() ? key : at + "." + key, "wrong type: " + v.dump()};
    }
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
        shards.push_back(studyRecordFromJson(readText(file), file.string()));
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

std::pair<int, int> parseShard(const std::string& text) {
    const auto slash = text.find('/');
    try {
        if (slash == std::string::npos) throw std::invalid_argument("");
        std::size_t used = 0;
        const int index = std::stoi(text.substr(0, slash), &used);
        if (used != slash) throw std::invalid_argument("");
        const int count = std::stoi(text.substr(slash + 1), &used);
        if (used != text.size() - slash - 1) throw std::invalid_argument("");
        if (count < 1 || index < 0 || index >= count) throw std::invalid_argument("");
        return {index, count};
    } catch (const std::exception&) {
        fail(Error::badInput("--shard " + text + ": expected I/K with 0 <= I < K, e.g. 0/4"));
    }
}

}  // namespace

std::string studyRecordToJson(const StudyRecord& record) {
    return recordJson(record).dump(2) + "\n";
}

StudyRecord studyRecordFromJson(const std::string& text, const std::string& name) {
    Json root;
    try {
        root = Json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        fail(Error::badInput(name + ": not valid JSON (" + e.what() + ")"));
    }
    try {
        if (value<std::string>(root, "format", "") != kStudyFormat)
            throw FieldError{"format", std::string("expected \"") + kStudyFormat + "\""};
        StudyRecord record;
        const Json& scene = field(root, "scene", "");
        if (scene.is_string()) {
            record.scene.sceneFile = scene.get<std::string>();
        } else {
            record.scene.model = value<std::string>(scene, "model", "scene");
            record.scene.environment = value<std::string>(scene, "environment", "scene");
        }
        record.kind = value<std::string>(root, "study", "");
        if (record.kind != "criteria" && record.kind != "variations")
            throw FieldError{"study", "expected \"criteria\" or \"variations\""};
        record.paths = value<int>(root, "paths", "");
        record.firstSeed = value<std::uint64_t>(root, "first_seed", "");
        if (root.contains("shard")) {
            record.shardIndex = value<int>(root["shard"], "index", "shard");
            record.shardCount = value<int>(root["shard"], "count", "shard");
        }
        const Json& groups = field(root, "groups", "");
        if (!groups.is_array()) throw FieldError{"groups", "expected an array"};
        for (std::size_t g = 0; g < groups.size(); ++g) {
            const std::string at = "groups[" + std::to_string(g) + "]";
            StudyGroup group;
            group.name = value<std::string>(groups[g], "name", at);
            const auto criterion = parseCriterion(value<std::string>(groups[g], "criterion", at));
            if (!criterion) throw FieldError{at + ".criterion", "unknown criterion"};
            group.criterion = *criterion;
            group.overrides = value<std::string>(groups[g], "overrides", at);
            const Json& plans = field(groups[g], "plans", at);
            if (!plans.is_array()) throw FieldError{at + ".plans", "expected an array"};
            for (std::size_t p = 0; p < plans.size(); ++p) {
                const std::string pat = at + ".plans[" + std::to_string(p) + "]";
                StudyPlan plan;
                plan.seed = value<std::uint64_t>(plans[p], "seed", pat);
                plan.ok = value<bool>(plans[p], "ok", pat);
                if (!plan.ok) {
                    plan.error = value<std::string>(plans[p], "error", pat);
                } else {
                    plan.averageQuality = value<double>(plans[p], "average_quality", pat);
                    plan.nodes = value<int>(plans[p], "nodes", pat);
                    plan.roadmapNodes = value<long>(plans[p], "roadmap_nodes", pat);
                    plan.evaluations = value<long>(plans[p], "evaluations", pat);
                    plan.seconds = value<double>(plans[p], "seconds", pat);
                }
                group.plans.push_back(plan);
            }
            record.groups.push_back(std::move(group));
        }
        return record;
    } catch (const FieldError& e) {
        fail(Error::badInput(name + ": " + e.field + ": " + e.message));
    }
}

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
