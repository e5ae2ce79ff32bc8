// Merging a study's shards: the merged record is the whole study's, and shards that do not make
// one study are bad input naming the file or the seed.
#include "flypath/report/study_merge.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/test_support.h"

namespace flypath {
namespace {

StudyPlan okPlan(std::uint64_t seed) {
    StudyPlan plan;
    plan.seed = seed;
    plan.ok = true;
    plan.averageQuality = 0.1 * double(seed);
    return plan;
}

// Shard `index` of a 2-path study from seed 5 in `count` shards, with groups thirds and flat.
StudyRecord shard(int index, int count) {
    StudyRecord record;
    record.scene.sceneFile = "/scenes/wreck/scene.json";
    record.paths = 4;
    record.firstSeed = 5;
    record.shardIndex = index;
    record.shardCount = count;
    record.groups = {{"thirds", Criterion::Thirds, "", {}}, {"flat", Criterion::Flat, "", {}}};
    for (StudyGroup& group : record.groups)
        for (int i = index; i < record.paths; i += count)
            group.plans.push_back(okPlan(record.firstSeed + std::uint64_t(i)));
    return record;
}

class StudyMerge : public ::testing::Test {
protected:
    // Writes the record as DIR/NAME/study.json and returns the folder.
    std::string write(const std::string& name, const StudyRecord& record) {
        const auto folder = dir_ / name;
        std::filesystem::create_directories(folder);
        testing::writeText(folder / "study.json", studyRecordToJson(record));
        return folder.string();
    }
    std::string errorOf(const std::vector<std::string>& names) {
        Expected<StudyRecord> merged = mergeStudyShards(names);
        if (merged) return "";
        EXPECT_EQ(merged.error().kind, Error::Kind::BadInput);
        return merged.error().message;
    }
    testing::TempDir dir_;
};

TEST_F(StudyMerge, ShardsInAnyOrderMakeTheWholeRecord) {
    const std::string b = write("b", shard(1, 2));
    const std::string a = write("a", shard(0, 2));
    Expected<StudyRecord> merged = mergeStudyShards({b, a + "/study.json"});
    ASSERT_TRUE(merged) << merged.error().message;
    EXPECT_EQ(merged->shardIndex, 0);
    EXPECT_EQ(merged->shardCount, 1);
    ASSERT_EQ(merged->groups.size(), 2u);
    for (const StudyGroup& group : merged->groups) {
        ASSERT_EQ(group.plans.size(), 4u) << group.name;
        for (std::size_t i = 0; i < group.plans.size(); ++i)
            EXPECT_EQ(group.plans[i].seed, 5 + i) << "sorted by seed";
    }
    EXPECT_EQ(merged->groups[1].criterion, Criterion::Flat);
}

TEST_F(StudyMerge, MissingOrRepeatedShardsAreNamed) {
    const std::string a = write("a", shard(0, 3));
    const std::string c = write("c", shard(2, 3));
    EXPECT_EQ(errorOf({a, c}), "--merge: shards missing: 1/3");
    const std::string message = errorOf({a, a, c});
    EXPECT_NE(message.find("shard 0/3 given twice"), std::string::npos) << message;
}

TEST_F(StudyMerge, AShardOfAnotherStudyNamesTheField) {
    const std::string a = write("a", shard(0, 2));
    StudyRecord other = shard(1, 2);
    other.paths = 6;
    const std::string b = write("b", other);
    std::string message = errorOf({a, b});
    EXPECT_NE(message.find(b + "/study.json: paths differs from " + a + "/study.json"),
              std::string::npos)
        << message;
    other = shard(1, 2);
    other.groups[1].name = "random";
    message = errorOf({a, write("c", other)});
    EXPECT_NE(message.find("groups[1].name differs"), std::string::npos) << message;
}

TEST_F(StudyMerge, ASeedPlannedTwiceOrNeverIsAnError) {
    const std::string a = write("a", shard(0, 2));
    StudyRecord twice = shard(1, 2);
    twice.groups[0].plans[0].seed = 5;  // seed 6 becomes a second seed 5
    EXPECT_EQ(errorOf({a, write("b", twice)}),
              "--merge: group thirds has seed 5 2 times, expected once");
}

TEST_F(StudyMerge, AnUnreadableFileIsNamed) {
    const std::string missing = (dir_ / "nowhere" / "study.json").string();
    EXPECT_EQ(errorOf({missing}), missing + ": cannot read the study file");
    testing::writeText(dir_ / "bad.json", "{");
    EXPECT_NE(errorOf({(dir_ / "bad.json").string()}).find("not valid JSON"), std::string::npos);
}

TEST(StudyScene, AMissingSceneFileIsAnError) {
    SceneReference reference;
    reference.sceneFile = "/nowhere/scene.json";
    Expected<SceneSettings> settings = settingsForReference(reference);
    ASSERT_FALSE(settings);
    EXPECT_NE(settings.error().message.find("/nowhere/scene.json"), std::string::npos)
        << settings.error().message;
}

}  // namespace
}  // namespace flypath
