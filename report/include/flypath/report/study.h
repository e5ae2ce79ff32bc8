#pragma once
// The study's data and pages (`flypath study`, docs/report.md "The report and the study"): the
// per-seed records a study or a shard of one writes (study.json), each group's best path re-scored,
// the paper's Table 2 as Markdown, and study.html. Planning and finishing a study is
// study_plan.h's.
#include <cstdint>
#include <string>
#include <vector>

#include "flypath/assets/path_file.h"
#include "flypath/core/expected.h"
#include "flypath/core/settings.h"
#include "flypath/report/report.h"

namespace flypath {

// One planned seed of one group, as study.json records it.
struct StudyPlan {
    std::uint64_t seed = 0;
    bool ok = false;
    std::string error;  // when !ok
    double averageQuality = 0.0;
    int nodes = 0;
    long roadmapNodes = 0;
    long evaluations = 0;
    double seconds = 0.0;  // roadmap generation only; the only field that varies between runs
};

struct StudyGroup {
    std::string name;  // "thirds", ..., or a path type: "large-variation", ...
    Criterion criterion = Criterion::Combo;
    std::string overrides;  // the scene-settings changes of a path type, in words
    std::vector<StudyPlan> plans;
};

struct StudyRecord {
    SceneReference scene;
    std::string kind = "criteria";  // or "variations" (the paper's path types study)
    int paths = 0;
    std::uint64_t firstSeed = 0;
    int shardIndex = 0;
    int shardCount = 1;
    std::vector<StudyGroup> groups;
};

// A group's best plan, planned again and re-scored by every measure.
struct StudyResult {
    const StudyGroup* group = nullptr;
    const StudyPlan* best = nullptr;
    PathFile path;
    std::vector<ScoredView> views;  // combo evaluator: every measure, comparable across groups
    double meanThirds = 0, meanNormals = 0, meanWeight = 0;
    double averageWeight = 0;  // the paper's "Avg Weight": the criterion's own measure
    int plansOk = 0;
};

// The group's best successful plan by average quality; ties keep the lower seed. Null when
// every plan failed.
const StudyPlan* bestPlan(const StudyGroup& group);
// The paper's "Avg Weight" of a result: the mean over its views of its criterion's objective's
// measure (thirds error, normals fraction, or weight for combo and the baselines).
double criterionMeasure(const StudyResult& result);

// The paper's Table 2 columns (and three more), one row a group, in Markdown.
std::string studyTable(const StudyRecord& record, const std::vector<StudyResult>& results);
// study.html: the table, bar charts and each group's contact sheet (GROUP.png beside it).
std::string studyHtml(const StudyRecord& record, const std::vector<StudyResult>& results,
                      const std::string& table);

// study.json without the finish (what a shard writes) and back; errors name the file and field.
std::string studyRecordToJson(const StudyRecord& record);
Expected<StudyRecord> studyRecordFromJson(const std::string& text, const std::string& name);
// The finished study.json: the record (without its shard), each group's best, the table.
std::string studyResultsToJson(const StudyRecord& record, const std::vector<StudyResult>& results,
                               const std::string& table, double planningSeconds, int threads);

}  // namespace flypath
