// Planning a study as a library: its groups, the path types' settings, the seeds a shard plans,
// and the finish's files, on a small studio scene without the flypath binary.
#include "flypath/report/study_plan.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flypath/planner/objectives.h"
#include "support/test_support.h"

namespace flypath {
namespace {

std::vector<std::string> namesOf(const std::vector<StudyGroup>& groups) {
    std::vector<std::string> names;
    for (const StudyGroup& group : groups) names.push_back(group.name);
    return names;
}

TEST(StudyGroups, EveryCriterionInTheTablesOrder) {
    Expected<std::vector<StudyGroup>> groups = studyGroups(false, "");
    ASSERT_TRUE(groups);
    ASSERT_EQ(groups->size(), criteria().size());
    for (std::size_t i = 0; i < groups->size(); ++i) {
        EXPECT_EQ((*groups)[i].criterion, criteria()[i].criterion);
        EXPECT_EQ((*groups)[i].name, criterionName(criteria()[i].criterion));
        EXPECT_TRUE((*groups)[i].plans.empty());
    }
    EXPECT_EQ(namesOf(*groups),
              (std::vector<std::string>{"thirds", "normals", "combo", "flat", "random"}));
}

TEST(StudyGroups, PathTypesPlanByComboAndSayWhatTheyChange) {
    Expected<std::vector<StudyGroup>> groups = studyGroups(true, "");
    ASSERT_TRUE(groups);
    EXPECT_EQ(namesOf(*groups),
              (std::vector<std::string>{"large-variation", "many-nodes", "small-variation",
                                        "circular", "largely-elliptical"}));
    for (const StudyGroup& group : *groups) {
        EXPECT_EQ(group.criterion, Criterion::Combo) << group.name;
        EXPECT_FALSE(group.overrides.empty()) << group.name;
    }
}

TEST(StudyGroups, OnlyKeepsTheNamedInTheirOrderAndNamesAnUnknownOne) {
    Expected<std::vector<StudyGroup>> groups = studyGroups(false, "random,thirds");
    ASSERT_TRUE(groups);
    EXPECT_EQ(namesOf(*groups), (std::vector<std::string>{"random", "thirds"}));
    Expected<std::vector<StudyGroup>> unknown = studyGroups(true, "circular,pretty");
    ASSERT_FALSE(unknown);
    EXPECT_EQ(unknown.error().kind, Error::Kind::BadInput);
    EXPECT_NE(unknown.error().message.find("no group 'pretty'"), std::string::npos);
    EXPECT_NE(unknown.error().message.find("large-variation, many-nodes"), std::string::npos)
        << unknown.error().message;
}

TEST(StudyGroups, APathTypeChangesItsSettingsAndACriterionNone) {
    SceneSettings base;
    base.orbit.zScale = 0.7;
    base.orbit.radiusDelta = 2.0;
    const SceneSettings circular = groupSettings(base, {"circular", Criterion::Combo, "", {}});
    EXPECT_EQ(circular.orbit.zScale, 1.0);
    EXPECT_EQ(circular.orbit.radiusDelta, 0.0);
    EXPECT_EQ(groupSettings(base, {"many-nodes", Criterion::Combo, "", {}}).planner.nodes, 24);
    const SceneSettings thirds = groupSettings(base, {"thirds", Criterion::Thirds, "", {}});
    EXPECT_EQ(thirds.orbit.zScale, 0.7);
    EXPECT_EQ(thirds.planner.nodes, base.planner.nodes);
}

// A small studio scene around the test box, and hooks that build it and count what they see.
struct SmallStudy {
    SceneSettings base;
    StudyHooks hooks;
    int scenesBuilt = 0;
    std::vector<std::string> stages;
    long lastDone = 0;

    SmallStudy() {
        base = testing::studioBoxSettings();
        base.orbit.maxHeight = 8.0;
        base.camera.heightMin = 2.0;
        base.camera.heightMax = 5.0;
        base.camera.heightDelta = 0.8;
        base.evaluation.width = 80;
        base.evaluation.height = 60;
        base.planner.nodes = 4;
        base.planner.rootCandidates = 16;
        base.render.seconds = 2.0;
        base.render.fps = 10.0;
        hooks.buildScene = [this](const SceneSettings& settings, bool) {
            ++scenesBuilt;
            return RenderScene::fromModel(testing::boxModel(), settings);
        };
        hooks.startStage = [this](const std::string& label, long total) {
            stages.push_back(label + " " + std::to_string(total));
        };
        hooks.updateStage = [this](long done, const std::string&) { lastDone = done; };
    }

    StudyRecord record(int paths, int shardIndex, int shardCount, const std::string& only) {
        StudyRecord record;
        record.scene.model = "/models/box.glb";
        record.scene.environment = EnvironmentType::Studio;
        record.paths = paths;
        record.firstSeed = 3;
        record.shardIndex = shardIndex;
        record.shardCount = shardCount;
        record.groups = studyGroups(false, only).value();
        return record;
    }
};

TEST(StudySeeds, AShardPlansItsSeedsOfEveryGroupInOneScene) {
    SmallStudy study;
    StudyRecord record = study.record(3, 1, 2, "thirds,flat");
    ASSERT_TRUE(planStudySeeds(record, study.base, study.hooks));
    EXPECT_EQ(study.scenesBuilt, 1) << "the criteria share one scene";
    EXPECT_EQ(study.stages, (std::vector<std::string>{"study 2"}));
    EXPECT_EQ(study.lastDone, 2);
    for (const StudyGroup& group : record.groups) {
        ASSERT_EQ(group.plans.size(), 1u) << group.name;
        EXPECT_EQ(group.plans[0].seed, 4u) << "index 1 of seeds 3, 4, 5";
        EXPECT_TRUE(group.plans[0].ok) << group.plans[0].error;
        EXPECT_EQ(group.plans[0].nodes, 4);
    }
}

TEST(StudySeeds, StopsBeforeTheNextSeedWhenAsked) {
    SmallStudy study;
    int asked = 0;
    study.hooks.stop = [&] { return ++asked > 1; };
    StudyRecord record = study.record(2, 0, 1, "combo");
    ASSERT_TRUE(planStudySeeds(record, study.base, study.hooks));
    EXPECT_EQ(record.groups[0].plans.size(), 1u);
}

TEST(StudySeeds, ASceneThatDoesNotBuildIsTheError) {
    SmallStudy study;
    study.hooks.buildScene = [](const SceneSettings&, bool) -> Expected<RenderScene> {
        return Error::badInput("model.glb: not a model");
    };
    StudyRecord record = study.record(1, 0, 1, "");
    const Status status = planStudySeeds(record, study.base, study.hooks);
    ASSERT_FALSE(status);
    EXPECT_EQ(status.error().message, "model.glb: not a model");
}

TEST(StudyFinish, WritesEachGroupsPathSheetAndTheStudyFiles) {
    SmallStudy study;
    StudyRecord record = study.record(2, 0, 1, "normals,random");
    ASSERT_TRUE(planStudySeeds(record, study.base, study.hooks));
    record.groups[1].plans = {StudyPlan{}};  // as if every random plan had failed
    testing::TempDir out;
    Expected<std::string> table =
        finishStudy(record, study.base, out.path(), {1.5, 2}, study.hooks);
    ASSERT_TRUE(table) << table.error().message;
    EXPECT_NE(table->find("| normals | 4 |"), std::string::npos) << *table;
    EXPECT_NE(table->find("| random | - |"), std::string::npos) << *table;
    const auto path = nlohmann::json::parse(testing::readFile(out / "normals/path.json"));
    EXPECT_EQ(path["criterion"], "normals");
    EXPECT_TRUE(std::filesystem::exists(out / "normals.png"));
    EXPECT_FALSE(std::filesystem::exists(out / "random.png"));
    const auto json = nlohmann::json::parse(testing::readFile(out / "study.json"));
    EXPECT_EQ(json["table"], *table);
    EXPECT_EQ(json["timing"]["threads"], 2);
    EXPECT_NE(testing::readFile(out / "study.html").find("normals/path.json"), std::string::npos);
}

}  // namespace
}  // namespace flypath
