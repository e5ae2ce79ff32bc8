#include "flypath/report/study.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "flypath/planner/objectives.h"
#include "flypath/report/report.h"

namespace flypath {

namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

constexpr const char* kStudyFormat = "flypath-study";
constexpr int kStudyVersion = 1;

std::string tableCell(double value, int decimals) { return formatNumber(value, decimals); }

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
    if (!scene.isModel()) return scene.sceneFile.string();
    OrderedJson json = {{"model", scene.model.string()},
                        {"environment", enumName(scene.environment)}};
    if (scene.up != UpAxis::Y) json["up"] = enumName(scene.up);
    return json;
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

std::string barChart(const std::string& title, const std::vector<StudyResult>& results,
                     double (*value)(const StudyResult&), const std::string& colour) {
    const double width = 360, rowHeight = 24, left = 150, top = 26;
    double high = 1e-9;
    for (const StudyResult& r : results)
        if (r.best) high = std::max(high, value(r));
    const double height = top + rowHeight * double(results.size()) + 10;
    std::ostringstream svg;
    svg << "<svg viewBox=\"0 0 " << width << " " << height << "\" width=\"" << width
        << "\" height=\"" << height << "\" role=\"img\" aria-label=\"" << htmlEscape(title)
        << "\"><text x=\"4\" y=\"16\" font-size=\"13\" font-weight=\"600\">" << htmlEscape(title)
        << "</text>";
    for (std::size_t i = 0; i < results.size(); ++i) {
        const StudyResult& r = results[i];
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

}  // namespace

// Ties keep the lower seed, as planBestOf does.
const StudyPlan* bestPlan(const StudyGroup& group) {
    const StudyPlan* best = nullptr;
    for (const StudyPlan& plan : group.plans)
        if (plan.ok && (!best || plan.averageQuality > best->averageQuality)) best = &plan;
    return best;
}

std::string studyTable(const StudyRecord& record, const std::vector<StudyResult>& results) {
    std::ostringstream table;
    table << "| criterion | nodes | avg weight | roadmap size | seconds | mean thirds error | "
             "mean normals fraction | mean weight | best seed |\n";
    table << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const StudyResult& result : results) {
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

namespace {

// The best paths table's row of one group.
std::string tableRow(const StudyResult& r) {
    std::ostringstream page;
    page << "<tr><td><a href=\"#" << htmlEscape(r.group->name) << "\">" << htmlEscape(r.group->name)
         << "</a></td>";
    if (!r.best) {
        page << "<td colspan=\"9\">all plans failed</td></tr>\n";
        return page.str();
    }
    page << "<td class=\"num\">" << r.path.keyframes.size() << "</td><td class=\"num\">"
         << formatNumber(r.averageWeight, 4) << "</td><td class=\"num\">" << r.best->roadmapNodes
         << "</td><td class=\"num\">" << formatNumber(r.best->seconds, 2)
         << "</td><td class=\"num\">" << formatNumber(r.meanThirds, 4) << "</td><td class=\"num\">"
         << formatNumber(r.meanNormals, 4) << "</td><td class=\"num\">"
         << formatNumber(r.meanWeight, 4) << "</td><td class=\"num\">" << r.best->seed
         << "</td><td>"
         << htmlEscape(r.group->overrides.empty() ? "scene defaults" : r.group->overrides)
         << "</td></tr>\n";
    return page.str();
}

// A group's section: its contact sheet, its path and how to plan it again.
std::string groupSection(const StudyResult& r) {
    std::ostringstream page;
    page << "<section id=\"" << htmlEscape(r.group->name) << "\">\n<h2>"
         << htmlEscape(r.group->name) << "</h2>\n";
    if (!r.best) {
        page << "<p>Every plan failed; the first error: "
             << htmlEscape(r.group->plans.empty() ? "no plans" : r.group->plans.front().error)
             << "</p>\n</section>\n";
        return page.str();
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
         << htmlEscape(planCommandLine(r.path, r.group->name + "/path.json")) << "\nflypath report "
         << htmlEscape(r.group->name) << "/path.json -o " << htmlEscape(r.group->name)
         << "/report.html</pre>\n</section>\n";
    return page.str();
}

}  // namespace

std::string studyHtml(const StudyRecord& record, const std::vector<StudyResult>& results,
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
    for (const StudyResult& r : results) page << tableRow(r);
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
                [](const StudyResult& r) { return r.meanThirds; }, "#d6246e")
         << barChart(
                "Mean normals fraction", results,
                [](const StudyResult& r) { return r.meanNormals; }, "#1d5fa8")
         << barChart(
                "Mean weight", results, [](const StudyResult& r) { return r.meanWeight; },
                "#6a3d9a")
         << "</div>\n<h3>Markdown</h3>\n<pre>" << htmlEscape(table) << "</pre>\n</section>\n";
    for (const StudyResult& r : results) page << groupSection(r);
    page << "</main>\n</body>\n</html>\n";
    return page.str();
}

double criterionMeasure(const StudyResult& result) {
    const Objective& objective = objectiveOf(result.group->criterion);
    double sum = 0.0;
    for (const ScoredView& view : result.views) sum += objective.measure(view.evaluation.scores);
    return sum / double(std::max<std::size_t>(1, result.views.size()));
}

std::string studyRecordToJson(const StudyRecord& record) {
    return recordJson(record).dump(2) + "\n";
}

Expected<StudyRecord> studyRecordFromJson(const std::string& text, const std::string& name) {
    Json root;
    try {
        root = Json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        return Error::badInput(name + ": not valid JSON (" + e.what() + ")");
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
            const auto environment =
                parseEnum<EnvironmentType>(value<std::string>(scene, "environment", "scene"));
            if (!environment)
                throw FieldError{"scene.environment", "expected " + enumChoices<EnvironmentType>()};
            record.scene.environment = *environment;
            if (scene.contains("up")) {
                const auto up = parseEnum<UpAxis>(value<std::string>(scene, "up", "scene"));
                if (!up) throw FieldError{"scene.up", "expected " + enumChoices<UpAxis>()};
                record.scene.up = *up;
            }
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
        return Error::badInput(name + ": " + e.field + ": " + e.message);
    }
}

std::string studyResultsToJson(const StudyRecord& record, const std::vector<StudyResult>& results,
                               const std::string& table, double planningSeconds, int threads) {
    OrderedJson root = recordJson(record);
    root.erase("shard");
    OrderedJson rows = OrderedJson::array();
    for (const StudyResult& r : results) {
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
    return root.dump(2) + "\n";
}

}  // namespace flypath
