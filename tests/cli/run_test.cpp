// flypath run, end to end: the main job's folder (path.json, flythrough.mp4, keyframe stills,
// camera.gltf) from a small scene, with and without --preview, and bad input.
#include <gtest/gtest.h>

#include "cli/cli_fixtures.h"
#include "flypath/assets/image_io.h"

namespace flypath {
namespace {

using namespace cli_testing;

void expectMainJobFolder(const std::filesystem::path& out, int width, int height, long frames) {
    const nlohmann::json path = readJson(out / "path.json");
    EXPECT_EQ(path["format"], "flypath-path");
    const std::size_t keyframes = path["keyframes"].size();
    ASSERT_EQ(keyframes, 4u);
    std::vector<std::string> expectedStills;
    for (std::size_t k = 0; k < keyframes; ++k) {
        expectedStills.push_back((k < 10 ? "0" : "") + std::to_string(k) + ".png");
    }
    EXPECT_EQ(folderEntries(out / "keyframes"), expectedStills);
    for (const auto& name : expectedStills) {
        const auto still = readPngAsColor(out / "keyframes" / name);
        ASSERT_TRUE(still) << name << ": " << still.error().message;
        EXPECT_EQ(still->width, width) << name;
        EXPECT_EQ(still->height, height) << name;
    }
    EXPECT_GT(std::filesystem::file_size(out / "camera.gltf"), 0u);
    EXPECT_TRUE(nlohmann::json::parse(readFile(out / "camera.gltf")).contains("animations"));
    ASSERT_TRUE(std::filesystem::exists(out / "flythrough.mp4"));
    if (std::filesystem::exists("/usr/bin/ffprobe")) {
        const CommandResult probe = flypath::testing::runProgram(
            "/usr/bin/ffprobe", {"-v", "error", "-count_frames", "-select_streams", "v:0",
                                 "-show_entries", "stream=nb_read_frames,width,height", "-of",
                                 "json", (out / "flythrough.mp4").string()});
        ASSERT_EQ(probe.exitCode, 0) << describe(probe);
        const nlohmann::json stream = nlohmann::json::parse(probe.out)["streams"][0];
        EXPECT_EQ(stream["width"], width);
        EXPECT_EQ(stream["height"], height);
        EXPECT_EQ(stream["nb_read_frames"], std::to_string(frames));
    }
    // No temporaries or encoder logs left behind.
    for (const auto& name : folderEntries(out)) {
        EXPECT_NE(name.front(), '.') << name << " left in " << out;
    }
}

TEST(RunCommand, SmallSceneWritesTheWholeFolder) {
    TempDir work;
    const auto scene = writeSmallScene(work.path());
    const auto out = work / "out";
    const CommandResult result = runFlypath({"run", scene, "--out", out, "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    expectMainJobFolder(out, 64, 36, 5);  // the scene's render section: 64x36, 1 s at 5 fps
}

// --preview: 480x270, 5 s at the scene's 5 fps, 1 spp.
TEST(RunCommand, PreviewIsSmallAndShort) {
    TempDir work;
    const auto scene = writeSmallScene(work.path());
    const auto out = work / "preview";
    const CommandResult result = runFlypath({"run", scene, "--out", out, "--preview", "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    expectMainJobFolder(out, 480, 270, 25);
}

TEST(RunCommand, PlanOptionsReachThePath) {
    TempDir work;
    const auto scene = writeSmallScene(work.path());
    const auto out = work / "out";
    const CommandResult result =
        runFlypath({"run", scene, "--out", out, "--criterion", "flat", "--seed", "9", "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    const nlohmann::json path = readJson(out / "path.json");
    EXPECT_EQ(path["criterion"], "flat");
    EXPECT_EQ(path["seed"], 9);
}

TEST(RunBadInput, RejectedBeforeAnyOutput) {
    TempDir work;
    const auto scene = writeSmallScene(work.path());
    expectBadInput(runFlypath({"run", scene, "--quiet"}), "--out");
    expectBadInput(
        runFlypath({"run", scene, "--out", work / "a", "--criterion", "pretty", "--quiet"}),
        "--criterion");
    expectBadInput(
        runFlypath({"run", "--model", work / "none.glb", "--out", work / "b", "--quiet"}),
        "none.glb");
    writeText(work / "plain_file", "x");
    expectBadInput(runFlypath({"run", scene, "--out", work / "plain_file", "--quiet"}),
                   "plain_file");
    EXPECT_FALSE(std::filesystem::exists(work / "a"));
    EXPECT_FALSE(std::filesystem::exists(work / "b"));  // made, then removed with nothing in it
}

// A model of no extent cannot be framed: exit 2 before planning, and no output folder.
TEST(RunBadInput, AModelOfZeroExtentLeavesNothing) {
    TempDir work;
    const auto model = work / "point.obj";
    writeText(model, "v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1 2 3\n");
    const CommandResult result = runFlypath({"run", "--model", model.string(), "--out",
                                             (work / "out").string(), "--preview", "--quiet"});
    expectBadInput(result, "point.obj");
    EXPECT_NE(result.err.find("zero extent"), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(work / "out"));
}

}  // namespace
}  // namespace flypath
