// flypath render, end to end: frame numbering and size, shards that add up to the full render,
// resume after an interruption, thread independence, EXR frames, the MP4, and bad input.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "cli/cli_fixtures.h"
#include "flypath/assets/image_io.h"

namespace flypath {
namespace {

using namespace cli_testing;

// 6 frames of 64x36 at 1 spp: 1 s at 6 fps.
const std::vector<std::string> kSixFrames = {"--size", "64x36", "--spp", "1",      "--seconds",
                                             "1",      "--fps", "6",     "--quiet"};
const std::vector<std::string> kSixFrameNames = {"frame_00000.png", "frame_00001.png",
                                                 "frame_00002.png", "frame_00003.png",
                                                 "frame_00004.png", "frame_00005.png"};

class RenderCommand : public ::testing::Test {
protected:
    // One plan of the small scene for the whole suite.
    static void SetUpTestSuite() {
        planFolder = std::make_unique<TempDir>();
        const auto scene = writeSmallScene(planFolder->path());
        path = *planFolder / "path.json";
        const CommandResult plan = runFlypath({"plan", scene, "-o", path, "--quiet"});
        ASSERT_EQ(plan.exitCode, 0) << describe(plan);
    }
    static void TearDownTestSuite() { planFolder.reset(); }

    static CommandResult render(const std::filesystem::path& folder,
                                const std::vector<std::string>& options = {}) {
        return runFlypath(
            args(args({"render", path.string(), "-o", folder.string()}, kSixFrames), options));
    }

    static void expectSameFiles(const std::filesystem::path& a, const std::filesystem::path& b) {
        const std::vector<std::string> names = folderEntries(a);
        ASSERT_EQ(names, folderEntries(b));
        for (const auto& name : names) {
            const std::string bytes = readFile(a / name);
            EXPECT_FALSE(bytes.empty()) << name;
            EXPECT_TRUE(bytes == readFile(b / name)) << name << " differs";
        }
    }

    static inline std::unique_ptr<TempDir> planFolder;
    static inline std::filesystem::path path;
    TempDir out;
};

TEST_F(RenderCommand, NumbersEveryFrameAtTheRequestedSize) {
    const CommandResult result = render(out / "frames");
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    EXPECT_EQ(folderEntries(out / "frames"), kSixFrameNames);
    for (const auto& name : kSixFrameNames) {
        const auto image = readPngAsColor(out / "frames" / name);
        ASSERT_TRUE(image) << image.error().message;
        EXPECT_EQ(image->width, 64);
        EXPECT_EQ(image->height, 36);
    }
    // Frames along the path differ: the camera moves.
    EXPECT_NE(readFile(out / "frames" / kSixFrameNames[0]),
              readFile(out / "frames" / kSixFrameNames[3]));
}

TEST_F(RenderCommand, PathSettingsAreTheDefault) {
    // The small scene's render section: 64x36, 1 s at 5 fps.
    const CommandResult result = runFlypath({"render", path, "-o", out / "frames", "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    EXPECT_EQ(folderEntries(out / "frames").size(), 5u);
    const auto image = readPngAsColor(out / "frames" / "frame_00004.png");
    ASSERT_TRUE(image) << image.error().message;
    EXPECT_EQ(image->width, 64);
    EXPECT_EQ(image->height, 36);
}

TEST_F(RenderCommand, ShardsAddUpToTheFullRender) {
    const CommandResult full = render(out / "full");
    ASSERT_EQ(full.exitCode, 0) << describe(full);
    const CommandResult first = render(out / "shards", {"--frames", "0:3"});
    ASSERT_EQ(first.exitCode, 0) << describe(first);
    EXPECT_EQ(folderEntries(out / "shards"),
              std::vector<std::string>(kSixFrameNames.begin(), kSixFrameNames.begin() + 3));
    const CommandResult second = render(out / "shards", {"--frames", "3:6"});
    ASSERT_EQ(second.exitCode, 0) << describe(second);
    expectSameFiles(out / "full", out / "shards");
}

TEST_F(RenderCommand, OpenEndedShards) {
    ASSERT_EQ(render(out / "shards", {"--frames", ":2"}).exitCode, 0);
    ASSERT_EQ(render(out / "shards", {"--frames", "2:"}).exitCode, 0);
    EXPECT_EQ(folderEntries(out / "shards"), kSixFrameNames);
}

TEST_F(RenderCommand, ResumeRendersOnlyTheMissingFrameAndRemovesTemporaries) {
    const auto frames = out / "frames";
    ASSERT_EQ(render(frames).exitCode, 0);
    const std::string missingBytes = readFile(frames / "frame_00002.png");
    std::filesystem::remove(frames / "frame_00002.png");
    writeText(frames / ".frame_00002.png.tmp-123.png", "half a frame");
    // Back-date the complete frames so any rewrite shows in their times.
    const auto past = std::filesystem::file_time_type::clock::now() - std::chrono::hours(1);
    std::vector<std::filesystem::file_time_type> before;
    for (const auto& name : kSixFrameNames) {
        if (name == "frame_00002.png") continue;
        std::filesystem::last_write_time(frames / name, past);
        before.push_back(std::filesystem::last_write_time(frames / name));
    }

    const CommandResult resumed = render(frames);
    ASSERT_EQ(resumed.exitCode, 0) << describe(resumed);
    EXPECT_EQ(folderEntries(frames), kSixFrameNames) << "the stale temporary must be gone";
    EXPECT_TRUE(readFile(frames / "frame_00002.png") == missingBytes);
    std::size_t i = 0;
    for (const auto& name : kSixFrameNames) {
        if (name == "frame_00002.png") continue;
        EXPECT_EQ(std::filesystem::last_write_time(frames / name), before[i++])
            << name << " was rendered again";
    }
}

TEST_F(RenderCommand, OneAndTwoThreadsGiveIdenticalPngFrames) {
    ASSERT_EQ(render(out / "one", {"--threads", "1"}).exitCode, 0);
    ASSERT_EQ(render(out / "two", {"--threads", "2"}).exitCode, 0);
    expectSameFiles(out / "one", out / "two");
}

TEST_F(RenderCommand, OneAndTwoThreadsGiveIdenticalExrFrames) {
    ASSERT_EQ(render(out / "one", {"--threads", "1", "--format", "exr"}).exitCode, 0);
    ASSERT_EQ(render(out / "two", {"--threads", "2", "--format", "exr"}).exitCode, 0);
    expectSameFiles(out / "one", out / "two");
}

TEST_F(RenderCommand, ExrFrames) {
    const CommandResult result = render(out / "exr", {"--format", "exr"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    const std::vector<std::string> names = folderEntries(out / "exr");
    ASSERT_EQ(names.size(), 6u);
    EXPECT_EQ(names.front(), "frame_00000.exr");
    EXPECT_EQ(names.back(), "frame_00005.exr");
    const auto image = readExr(out / "exr" / "frame_00003.exr");
    ASSERT_TRUE(image) << image.error().message;
    EXPECT_EQ(image->width, 64);
    EXPECT_EQ(image->height, 36);
    EXPECT_EQ(image->id.size(), image->pixelCount());
}

TEST_F(RenderCommand, VideoHasEveryFrameAtTheFrameSize) {
    if (!std::filesystem::exists("/usr/bin/ffprobe")) GTEST_SKIP() << "ffprobe not installed";
    const auto video = out / "fly.mp4";
    const CommandResult result = render(out / "frames", {"--video", video});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    const CommandResult probe = flypath::testing::runProgram(
        "/usr/bin/ffprobe",
        {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
         "stream=nb_read_frames,width,height,codec_name", "-of", "json", video});
    ASSERT_EQ(probe.exitCode, 0) << describe(probe);
    const nlohmann::json stream = nlohmann::json::parse(probe.out)["streams"][0];
    EXPECT_EQ(stream["width"], 64);
    EXPECT_EQ(stream["height"], 36);
    EXPECT_EQ(stream["nb_read_frames"], "6");
    EXPECT_EQ(stream["codec_name"], "h264");
    // Only the frames and the video: no encoder log or temporary left behind.
    EXPECT_EQ(folderEntries(out.path()), (std::vector<std::string>{"fly.mp4", "frames"}));
}

TEST_F(RenderCommand, VideoFromShardsWaitsForTheWholeSequence) {
    const auto video = out / "fly.mp4";
    const CommandResult partial = render(out / "frames", {"--frames", "0:3", "--video", video});
    EXPECT_EQ(partial.exitCode, 1) << describe(partial);
    EXPECT_NE(partial.err.find("frame 3"), std::string::npos) << partial.err;
    EXPECT_FALSE(std::filesystem::exists(video));
    const CommandResult rest = render(out / "frames", {"--frames", "3:6", "--video", video});
    EXPECT_EQ(rest.exitCode, 0) << describe(rest);
    EXPECT_TRUE(std::filesystem::exists(video));
}

class RenderBadInput : public RenderCommand {
protected:
    void expectRejected(const CommandResult& result, const std::string& culprit) {
        expectBadInput(result, culprit);
        EXPECT_FALSE(std::filesystem::exists(out / "frames")) << "a rejected render wrote files";
        EXPECT_TRUE(folderEntries(out.path()).empty());
    }
    CommandResult renderFile(const std::filesystem::path& file) {
        return runFlypath(
            args({"render", file.string(), "-o", (out / "frames").string()}, kSixFrames));
    }
    nlohmann::json plannedPath() const { return readJson(path); }
    TempDir in;
};

TEST_F(RenderBadInput, PathFileThatIsNotJson) {
    writeText(in / "notjson.json", "frames please");
    expectRejected(renderFile(in / "notjson.json"), "notjson.json");
}

TEST_F(RenderBadInput, PathFileOfTheWrongFormat) {
    nlohmann::json wrong = plannedPath();
    wrong["format"] = "flypath-scene";
    writeText(in / "wrong.json", wrong.dump());
    const CommandResult result = renderFile(in / "wrong.json");
    expectRejected(result, "wrong.json");
    EXPECT_NE(result.err.find("format"), std::string::npos) << result.err;
}

TEST_F(RenderBadInput, PathFileWithoutKeyframes) {
    nlohmann::json missing = plannedPath();
    missing.erase("keyframes");
    writeText(in / "nokeys.json", missing.dump());
    const CommandResult result = renderFile(in / "nokeys.json");
    expectRejected(result, "nokeys.json");
    EXPECT_NE(result.err.find("keyframes"), std::string::npos) << result.err;
}

TEST_F(RenderBadInput, PathFileWithABrokenKeyframe) {
    nlohmann::json broken = plannedPath();
    broken["keyframes"][1]["position"] = {1.0, 2.0};
    writeText(in / "broken.json", broken.dump());
    const CommandResult result = renderFile(in / "broken.json");
    expectRejected(result, "broken.json");
    EXPECT_NE(result.err.find("keyframes[1]"), std::string::npos) << result.err;
}

TEST_F(RenderBadInput, MissingPathFile) {
    expectRejected(renderFile(in / "nothere.json"), "nothere.json");
}

TEST_F(RenderBadInput, Frames) {
    for (const std::string frames : {"5:2", "a:b", "3", "0:7", "6:6", "-1:3", "1:2:3", "1.5:3"}) {
        SCOPED_TRACE(frames);
        expectRejected(render(out / "frames", {"--frames", frames}), "--frames");
    }
}

TEST_F(RenderBadInput, Sizes) {
    for (const std::string size : {"0x0", "10", "abc", "64x0"}) {
        SCOPED_TRACE(size);
        expectRejected(render(out / "frames", {"--size", size}), "--size");
    }
}

TEST_F(RenderBadInput, FormatAndVideo) {
    expectRejected(render(out / "frames", {"--format", "jpg"}), "--format");
    expectRejected(render(out / "frames", {"--video", (out / "fly.avi").string()}), "fly.avi");
    expectRejected(render(out / "frames", {"--video", (out / "no" / "fly.mp4").string()}),
                   "fly.mp4");
    expectRejected(
        render(out / "frames", {"--format", "exr", "--video", (out / "fly.mp4").string()}),
        "--video");
}

TEST_F(RenderBadInput, OutputFolderThatCannotBeMade) {
    writeText(in / "plain_file", "x");
    expectBadInput(
        runFlypath(args({"render", path.string(), "-o", (in / "plain_file").string()}, kSixFrames)),
        "plain_file");
    expectBadInput(
        runFlypath(args({"render", path.string(), "-o", "/proc/flypath_frames"}, kSixFrames)),
        "/proc/flypath_frames");
}

}  // namespace
}  // namespace flypath
