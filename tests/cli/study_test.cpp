// flypath study: one best path per criterion in a table, and shards that merge into exactly the
// unsharded result.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_fixtures.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using cli_testing::SuiteFolderTest;
using cli_testing::writeSixKeyframeScene;

using testing::readFile;
using testing::runFlypath;
using testing::TempDir;

// Timing is the one thing allowed to differ between runs.
nlohmann::json withoutTiming(nlohmann::json json) {
    if (json.is_object()) {
        json.erase("seconds");
        json.erase("timing");
        json.erase("table");  // holds the seconds column
        for (auto& [key, value] : json.items()) value = withoutTiming(value);
    } else if (json.is_array()) {
        for (auto& value : json) value = withoutTiming(value);
    }
    return json;
}

std::vector<std::string> tableRows(const std::string& out) {
    std::vector<std::string> rows;
    std::stringstream in(out);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("| ", 0) == 0 && line.rfind("| criterion", 0) != 0) rows.push_back(line);
    return rows;
}

class StudyTest : public SuiteFolderTest {
protected:
    static void SetUpTestSuite() {
        SuiteFolderTest::SetUpTestSuite();
        scene_ = writeSixKeyframeScene(suiteFolder->path());
        const auto whole = suiteFolder->path() / "whole";
        result_ = runFlypath({"study", scene_.string(), "--paths", "2", "--seed", "3", "-o",
                              whole.string(), "--threads", "2", "--quiet"});
    }

    static inline std::filesystem::path scene_;
    static inline testing::CommandResult result_;
};

TEST_F(StudyTest, PrintsTableWithOneBestPathPerCriterion) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    EXPECT_NE(result_.out.find("| criterion | nodes | avg weight | roadmap size | seconds |"),
              std::string::npos)
        << result_.out;
    const auto rows = tableRows(result_.out);
    ASSERT_EQ(rows.size(), 5u) << result_.out;  // one row per criterion
    for (const char* criterion : {"thirds", "normals", "combo", "flat", "random"}) {
        EXPECT_NE(result_.out.find(std::string("| ") + criterion + " | 6 |"), std::string::npos)
            << criterion << "\n"
            << result_.out;
    }
    const auto whole = suiteFolder->path() / "whole";
    const auto study = nlohmann::json::parse(readFile(whole / "study.json"));
    EXPECT_EQ(study["format"], "flypath-study");
    ASSERT_EQ(study["best"].size(), 5u);
    for (const auto& best : study["best"]) {
        ASSERT_TRUE(best["ok"].get<bool>()) << best.dump();
        const auto seed = best["seed"].get<int>();
        EXPECT_TRUE(seed == 3 || seed == 4) << best.dump();
        EXPECT_EQ(best["keyframes"].size(), 6u);
        const std::string name = best["name"];
        EXPECT_TRUE(std::filesystem::exists(whole / (name + ".png"))) << name;
        const auto path = nlohmann::json::parse(readFile(whole / name / "path.json"));
        EXPECT_EQ(path["seed"].get<int>(), seed);
        EXPECT_EQ(path["criterion"], best["criterion"]);
        // The best of the group's plans by average quality.
        for (const auto& group : study["groups"]) {
            if (group["name"] != name) continue;
            for (const auto& plan : group["plans"]) {
                EXPECT_LE(plan["average_quality"].get<double>(),
                          best["average_quality"].get<double>());
            }
        }
    }
    EXPECT_NE(readFile(whole / "study.html").find("<table>"), std::string::npos);
}

TEST_F(StudyTest, ShardsMergeIntoTheUnshardedResult) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    TempDir out;
    for (const char* shard : {"0/2", "1/2"}) {
        const auto dir = out / (std::string("shard") + shard[0]);
        const auto result =
            runFlypath({"study", scene_.string(), "--paths", "2", "--seed", "3", "--shard", shard,
                        "-o", dir.string(), "--threads", "2", "--quiet"});
        ASSERT_EQ(result.exitCode, 0) << result.err;
        const auto partial = nlohmann::json::parse(readFile(dir / "study.json"));
        EXPECT_EQ(partial["groups"][0]["plans"].size(), 1u);
    }
    // A shard alone is not the whole study.
    const auto lonely = runFlypath({"study", "--merge", (out / "shard0").string(), "-o",
                                    (out / "lonely").string(), "--quiet"});
    EXPECT_EQ(lonely.exitCode, 2);
    EXPECT_NE(lonely.err.find("1/2"), std::string::npos) << lonely.err;

    const auto merged =
        runFlypath({"study", "--merge", (out / "shard1").string(), (out / "shard0").string(), "-o",
                    (out / "merged").string(), "--threads", "2", "--quiet"});
    ASSERT_EQ(merged.exitCode, 0) << merged.err;
    EXPECT_EQ(tableRows(merged.out).size(), 5u) << merged.out;
    const auto whole =
        nlohmann::json::parse(readFile(suiteFolder->path() / "whole" / "study.json"));
    const auto combined = nlohmann::json::parse(readFile(out / "merged" / "study.json"));
    EXPECT_EQ(withoutTiming(whole), withoutTiming(combined));
    for (const char* name : {"thirds", "combo"}) {
        EXPECT_EQ(readFile(suiteFolder->path() / "whole" / (std::string(name) + ".png")),
                  readFile(out / "merged" / (std::string(name) + ".png")))
            << name;
    }
}

TEST(StudyVariations, PathTypesChangeTheSettings) {
    TempDir out;
    const auto scene = writeSixKeyframeScene(out.path());
    const auto result =
        runFlypath({"study", scene.string(), "--variations", "--only", "circular,many-nodes",
                    "--paths", "1", "-o", (out / "types").string(), "--threads", "2", "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_NE(result.out.find("| combo (circular) | 6 |"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("| combo (many-nodes) | 24 |"), std::string::npos) << result.out;
    const auto circular = nlohmann::json::parse(readFile(out / "types" / "circular" / "path.json"));
    EXPECT_EQ(circular["settings"]["orbit"]["z_scale"].get<double>(), 1.0) << circular["settings"];
}

TEST(StudyOptions, BadShardAndUnknownGroupAreBadInput) {
    TempDir out;
    auto result =
        runFlypath({"study", "--paths", "2", "--shard", "2/2", "-o", out.path().string()});
    EXPECT_EQ(result.exitCode, 2);
    EXPECT_NE(result.err.find("--shard"), std::string::npos) << result.err;
    result = runFlypath({"study", "--paths", "2", "--only", "pretty", "-o", out.path().string()});
    EXPECT_EQ(result.exitCode, 2);
    EXPECT_NE(result.err.find("pretty"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace flypath
