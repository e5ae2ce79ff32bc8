// The study's data and pages as a library: study.json round trip and its errors, the best plan
// of a group, the Table 2 Markdown and study.html, checked without running a study.
#include "flypath/report/study.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace flypath {
namespace {

StudyPlan okPlan(std::uint64_t seed, double quality) {
    StudyPlan plan;
    plan.seed = seed;
    plan.ok = true;
    plan.averageQuality = quality;
    plan.nodes = 12;
    plan.roadmapNodes = 100 + long(seed);
    plan.evaluations = 300 + long(seed);
    plan.seconds = 0.5;
    return plan;
}

StudyRecord sampleRecord() {
    StudyRecord record;
    record.scene.sceneFile = "/scenes/wreck/scene.json";
    record.paths = 3;
    record.firstSeed = 7;
    record.shardIndex = 1;
    record.shardCount = 2;
    StudyGroup thirds{"thirds", Criterion::Thirds, "", {okPlan(7, 0.91), okPlan(8, 0.95)}};
    StudyPlan failed;
    failed.seed = 9;
    failed.error = "no valid root";
    thirds.plans.push_back(failed);
    StudyGroup combo{"<combo>", Criterion::Combo, "pitch delta 15", {okPlan(7, 1.1)}};
    record.groups = {thirds, combo};
    return record;
}

TEST(StudyRecord, RoundTripsThroughJson) {
    const StudyRecord record = sampleRecord();
    Expected<StudyRecord> back = studyRecordFromJson(studyRecordToJson(record), "study.json");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->scene.sceneFile, record.scene.sceneFile);
    EXPECT_EQ(back->paths, 3);
    EXPECT_EQ(back->firstSeed, 7u);
    EXPECT_EQ(back->shardIndex, 1);
    EXPECT_EQ(back->shardCount, 2);
    ASSERT_EQ(back->groups.size(), 2u);
    EXPECT_EQ(back->groups[1].name, "<combo>");
    EXPECT_EQ(back->groups[1].criterion, Criterion::Combo);
    EXPECT_EQ(back->groups[1].overrides, "pitch delta 15");
    ASSERT_EQ(back->groups[0].plans.size(), 3u);
    EXPECT_FALSE(back->groups[0].plans[2].ok);
    EXPECT_EQ(back->groups[0].plans[2].error, "no valid root");
    EXPECT_DOUBLE_EQ(back->groups[0].plans[1].averageQuality, 0.95);
    EXPECT_EQ(back->groups[0].plans[1].roadmapNodes, 108);
    EXPECT_EQ(studyRecordToJson(*back), studyRecordToJson(record));
}

TEST(StudyRecord, ErrorsNameTheFileAndField) {
    nlohmann::json json = nlohmann::json::parse(studyRecordToJson(sampleRecord()));
    auto errorOf = [](const nlohmann::json& j) {
        Expected<StudyRecord> r = studyRecordFromJson(j.dump(), "s.json");
        return r.ok() ? std::string("(loaded)") : r.error().message;
    };
    EXPECT_EQ(studyRecordFromJson("{", "s.json").ok(), false);
    EXPECT_EQ(studyRecordFromJson("{", "s.json").error().message.rfind("s.json: not valid JSON", 0),
              0u);
    nlohmann::json badCriterion = json;
    badCriterion["groups"][1]["criterion"] = "prettiest";
    EXPECT_EQ(errorOf(badCriterion), "s.json: groups[1].criterion: unknown criterion");
    nlohmann::json missingSeed = json;
    missingSeed["groups"][0]["plans"][1].erase("seed");
    EXPECT_EQ(errorOf(missingSeed), "s.json: groups[0].plans[1].seed: missing");
    nlohmann::json wrongFormat = json;
    wrongFormat["format"] = "flypath-path";
    EXPECT_NE(errorOf(wrongFormat).find("s.json: format: expected \"flypath-study\""),
              std::string::npos);
}

TEST(StudyResults, BestPlanKeepsTheLowerSeedOnTies) {
    StudyGroup group{"normals", Criterion::Normals, "", {okPlan(3, 0.4), okPlan(2, 0.5)}};
    group.plans.push_back(okPlan(1, 0.5));
    ASSERT_NE(bestPlan(group), nullptr);
    EXPECT_EQ(bestPlan(group)->seed, 2u) << "first of the tied in record order";
    StudyGroup failed{"flat", Criterion::Flat, "", {StudyPlan{}}};
    EXPECT_EQ(bestPlan(failed), nullptr);
}

TEST(StudyResults, TableAndPageShowEveryGroup) {
    const StudyRecord record = sampleRecord();
    std::vector<StudyResult> results(2);
    results[0].group = &record.groups[0];
    results[0].best = bestPlan(record.groups[0]);
    results[0].path.keyframes.resize(12);
    results[0].meanThirds = 0.02;
    results[0].views.resize(2);
    results[0].views[0].evaluation.scores.thirdsError = 0.01;
    results[0].views[1].evaluation.scores.thirdsError = 0.03;
    results[0].averageWeight = criterionMeasure(results[0]);
    results[0].plansOk = 2;
    results[1].group = &record.groups[1];
    results[1].best = nullptr;  // as if every plan had failed
    EXPECT_DOUBLE_EQ(results[0].averageWeight, 0.02) << "thirds: its own measure";

    const std::string table = studyTable(record, results);
    EXPECT_NE(table.find("| criterion | nodes | avg weight | roadmap size | seconds |"),
              std::string::npos);
    EXPECT_NE(table.find("| thirds | 12 | 0.0200 | 108 | 0.50 |"), std::string::npos) << table;
    EXPECT_NE(table.find("| <combo> | - |"), std::string::npos) << table;

    const std::string page = studyHtml(record, results, table);
    EXPECT_NE(page.find("&lt;combo&gt;"), std::string::npos) << "group names are escaped";
    EXPECT_EQ(page.find("<combo>"), std::string::npos);
    EXPECT_NE(page.find("thirds.png"), std::string::npos);

    const nlohmann::json done =
        nlohmann::json::parse(studyResultsToJson(record, results, table, 3.5, 2));
    EXPECT_FALSE(done.contains("shard"));
    ASSERT_EQ(done["best"].size(), 2u);
    EXPECT_EQ(done["best"][0]["seed"], 8);
    EXPECT_EQ(done["best"][1]["ok"], false);
    EXPECT_EQ(done["table"], table);
    EXPECT_EQ(done["timing"]["threads"], 2);
}

}  // namespace
}  // namespace flypath
