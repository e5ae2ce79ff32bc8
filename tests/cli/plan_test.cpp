// flypath plan, end to end: every path.json field of docs/file_formats.md "The path file", thread
// independence, the criteria and baselines, --best-of, --nodes, --batch, --model, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cli/cli_fixtures.h"

namespace flypath {
namespace {

using namespace cli_testing;

class PlanCommand : public ::testing::Test {
protected:
    // Plans the small scene into work/NAME.json and returns the file's JSON.
    nlohmann::json plan(const std::string& name, const std::vector<std::string>& options = {}) {
        const auto file = work / (name + ".json");
        const CommandResult result =
            runFlypath(args({"plan", scene.string(), "-o", file.string(), "--quiet"}, options));
        EXPECT_EQ(result.exitCode, 0) << describe(result);
        if (result.exitCode != 0) return {};
        return readJson(file);
    }

    TempDir work;
    std::filesystem::path scene = writeSmallScene(work.path());
};

void expectVector3(const nlohmann::json& value, const std::string& what) {
    ASSERT_TRUE(value.is_array()) << what;
    ASSERT_EQ(value.size(), 3u) << what;
    for (const auto& v : value) EXPECT_TRUE(v.is_number()) << what;
}

TEST_F(PlanCommand, PathFileHasEverySpecField) {
    const nlohmann::json path = plan("path");
    ASSERT_FALSE(path.is_null());
    EXPECT_EQ(path["format"], "flypath-path");
    EXPECT_EQ(path["version"], 2);
    EXPECT_EQ(path["scene"], std::filesystem::absolute(scene).string());
    EXPECT_EQ(path["criterion"], "combo");
    EXPECT_EQ(path["seed"], 7);
    EXPECT_DOUBLE_EQ(path["camera"]["fov_deg"].get<double>(), 50.0);
    EXPECT_NEAR(path["camera"]["aspect"].get<double>(), 64.0 / 36.0, 1e-9)
        << "the aspect of the scene's render size";

    const nlohmann::json& keyframes = path["keyframes"];
    ASSERT_TRUE(keyframes.is_array());
    ASSERT_EQ(keyframes.size(), 4u);
    double qualitySum = 0.0;
    for (std::size_t k = 0; k < keyframes.size(); ++k) {
        SCOPED_TRACE("keyframe " + std::to_string(k));
        const nlohmann::json& key = keyframes[k];
        EXPECT_EQ(key["index"], k);
        for (const char* field : {"angle_deg", "radius", "height", "pitch_deg", "thirds_error",
                                  "normals_fraction", "weight", "quality", "yaw_deg"}) {
            ASSERT_TRUE(key.contains(field) && key[field].is_number()) << field;
        }
        // Version 2: the one subject's share, and no points of interest; no free yaw by default.
        EXPECT_EQ(key["yaw_deg"], 0.0);
        ASSERT_EQ(key["subjects"].size(), 1u);
        EXPECT_EQ(key["subjects"][0]["name"], "subject");
        EXPECT_EQ(key["subjects"][0]["thirds_error"], key["thirds_error"]);
        EXPECT_TRUE(key["points_of_interest"].empty());
        expectVector3(key["position"], "position");
        expectVector3(key["direction"], "direction");
        EXPECT_EQ(key["up"], nlohmann::json({0.0, 1.0, 0.0}));
        // One step of arc_deg / (nodes - 1) per keyframe along the 360 degree orbit.
        EXPECT_NEAR(key["angle_deg"].get<double>(), 120.0 * double(k), 1e-9);
        EXPECT_GE(key["radius"].get<double>(), 25.0);
        EXPECT_LE(key["radius"].get<double>(), 30.0);
        EXPECT_NEAR(key["weight"].get<double>(),
                    1.0 - key["thirds_error"].get<double>() + key["normals_fraction"].get<double>(),
                    1e-12);
        // combo: the weight less the framing term.
        ASSERT_TRUE(key.contains("framing_penalty"));
        EXPECT_DOUBLE_EQ(
            key["quality"].get<double>(),
            std::max(0.0, key["weight"].get<double>() - key["framing_penalty"].get<double>()));
        qualitySum += key["quality"].get<double>();
    }
    EXPECT_NEAR(path["average_quality"].get<double>(), qualitySum / 4.0, 1e-12);
    // The evaluation size used is recorded (the fixture's scene gives it: 80x60).
    EXPECT_EQ(path["settings"]["evaluation"]["width"], 80);
    EXPECT_EQ(path["settings"]["evaluation"]["height"], 60);
    EXPECT_EQ(path["settings"]["evaluation"]["framing"], true);
    EXPECT_GE(path["roadmap"]["nodes"].get<long>(), 4);
    EXPECT_GE(path["roadmap"]["evaluations"].get<long>(), 20) << "the root candidates at least";
    EXPECT_TRUE(path["timing"]["seconds"].is_number());
    EXPECT_GE(path["timing"]["threads"].get<int>(), 1);
    EXPECT_TRUE(path["playback"]["min_clearance"].is_number());
    EXPECT_EQ(path["playback"]["frames_checked"], 5) << "1 s at 5 fps";
    EXPECT_GE(path["playback"]["min_clearance"].get<double>(), 1.5) << "orbit.min_clearance";
    for (const char* rate : {"max_pitch_rate_deg_s", "max_yaw_rate_deg_s", "max_height_rate"})
        EXPECT_TRUE(path["playback"][rate].is_number()) << rate;
}

// Everything but `timing` is identical whatever --threads is; strict, value for value.
TEST_F(PlanCommand, OneAndTwoThreadsGiveTheSamePath) {
    for (const std::vector<std::string>& options :
         {std::vector<std::string>{}, std::vector<std::string>{"--batch", "1"},
          std::vector<std::string>{"--criterion", "random"}}) {
        SCOPED_TRACE(::testing::PrintToString(options));
        const nlohmann::json one = plan("one", args({"--threads", "1"}, options));
        const nlohmann::json two = plan("two", args({"--threads", "2"}, options));
        ASSERT_FALSE(one.is_null());
        EXPECT_EQ(one["timing"]["threads"], 1);
        EXPECT_EQ(two["timing"]["threads"], 2);
        EXPECT_EQ(withoutTiming(one).dump(1), withoutTiming(two).dump(1));
    }
}

TEST_F(PlanCommand, SameSeedSamePathOtherSeedOtherPath) {
    const nlohmann::json first = plan("first");
    const nlohmann::json again = plan("again");
    EXPECT_EQ(withoutTiming(first), withoutTiming(again));
    const nlohmann::json other = plan("other", {"--seed", "8"});
    EXPECT_EQ(other["seed"], 8);
    EXPECT_NE(first["keyframes"], other["keyframes"]);
}

TEST_F(PlanCommand, FlatKeepsTheRootsHeightAndPitch) {
    const nlohmann::json path = plan("flat", {"--criterion", "flat"});
    EXPECT_EQ(path["criterion"], "flat");
    const nlohmann::json& keyframes = path["keyframes"];
    ASSERT_EQ(keyframes.size(), 4u);
    for (const auto& key : keyframes) {
        EXPECT_EQ(key["height"], keyframes[0]["height"]);
        EXPECT_EQ(key["pitch_deg"], keyframes[0]["pitch_deg"]);
        EXPECT_EQ(key["position"][1], keyframes[0]["position"][1]);
    }
}

TEST_F(PlanCommand, RandomWalkStaysWithinTheDeltas) {
    const nlohmann::json path = plan("random", {"--criterion", "random"});
    EXPECT_EQ(path["criterion"], "random");
    const nlohmann::json& keyframes = path["keyframes"];
    ASSERT_EQ(keyframes.size(), 4u);
    for (std::size_t k = 1; k < keyframes.size(); ++k) {
        // Deltas of the scene (paper defaults); the clearance repair may only lift heights.
        EXPECT_LE(std::abs(keyframes[k]["pitch_deg"].get<double>() -
                           keyframes[k - 1]["pitch_deg"].get<double>()),
                  7.5 + 1e-9);
        EXPECT_LE(std::abs(keyframes[k]["radius"].get<double>() -
                           keyframes[k - 1]["radius"].get<double>()),
                  1.0 + 1e-9);
    }
}

TEST_F(PlanCommand, OtherCriteria) {
    for (const std::string criterion : {"thirds", "normals"}) {
        const nlohmann::json path = plan(criterion, {"--criterion", criterion});
        EXPECT_EQ(path["criterion"], criterion);
        ASSERT_EQ(path["keyframes"].size(), 4u);
        const auto& key = path["keyframes"][1];
        // thirds loses the framing term; normals has none.
        const double expected = criterion == "thirds"
                                    ? std::max(0.0, 1.0 - key["thirds_error"].get<double>() -
                                                        key["framing_penalty"].get<double>())
                                    : key["normals_fraction"].get<double>();
        EXPECT_NEAR(key["quality"].get<double>(), expected, 1e-12) << criterion;
    }
}

TEST_F(PlanCommand, BestOfTwoIsNoWorseThanTheFirstSeed) {
    const nlohmann::json single = plan("single");
    const nlohmann::json best = plan("best", {"--best-of", "2"});
    ASSERT_EQ(best["keyframes"].size(), 4u);
    EXPECT_GE(best["average_quality"].get<double>(), single["average_quality"].get<double>());
}

TEST_F(PlanCommand, NodesAndBatch) {
    const nlohmann::json five = plan("five", {"--nodes", "5"});
    ASSERT_EQ(five["keyframes"].size(), 5u);
    EXPECT_NEAR(five["keyframes"][4]["angle_deg"].get<double>(), 360.0, 1e-9);
    const nlohmann::json sequential = plan("sequential", {"--batch", "1"});
    EXPECT_EQ(sequential["keyframes"].size(), 4u);
}

TEST(PlanWithModel, SceneIsTheModelAndItsEnvironment) {
    TempDir work;
    const auto copy = work / "copy.glb";
    std::filesystem::copy_file(wreckModel(), copy);
    const auto file = work / "path.json";
    const CommandResult result = runFlypath({"plan", "--model", copy, "--environment", "studio",
                                             "--nodes", "2", "-o", file, "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    const nlohmann::json path = readJson(file);
    EXPECT_EQ(path["scene"]["model"], copy.string());
    EXPECT_EQ(path["scene"]["environment"], "studio");
    EXPECT_EQ(path["keyframes"].size(), 2u);
}

TEST(PlanBadInput, RejectedBeforeWritingAnything) {
    TempDir work;
    const auto scene = writeSmallScene(work.path());
    TempDir out;
    const auto file = (out / "path.json").string();
    const auto plan = [&](const std::vector<std::string>& options) {
        return runFlypath(args({"plan", scene.string(), "-o", file, "--quiet"}, options));
    };
    expectBadInput(plan({"--criterion", "best"}), "--criterion");
    expectBadInput(plan({"--nodes", "1"}), "--nodes");
    expectBadInput(plan({"--nodes", "many"}), "--nodes");
    expectBadInput(plan({"--best-of", "0"}), "--best-of");
    expectBadInput(plan({"--batch", "0"}), "--batch");
    expectBadInput(plan({"--seed", "-3"}), "--seed");
    expectBadInput(runFlypath({"plan", "--model", "/nonexistent.glb", "-o", file, "--quiet"}),
                   "/nonexistent.glb");
    expectBadInput(runFlypath({"plan", scene, "--model", wreckModel(), "-o", file, "--quiet"}),
                   "--model");
    expectBadInput(runFlypath({"plan", scene, "-o", out / "missing" / "path.json", "--quiet"}),
                   "path.json");
    expectBadInput(runFlypath({"plan", scene, "-o", "/proc/flypath_path.json", "--quiet"}),
                   "/proc/flypath_path.json");
    expectBadInput(runFlypath({"plan", scene, "--quiet"}), "--output");
    EXPECT_TRUE(folderEntries(out.path()).empty());
}

}  // namespace
}  // namespace flypath
