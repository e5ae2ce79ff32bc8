// flypath encode, end to end: a complete folder becomes the MP4; missing frames are listed as
// ranges (exit 1, nothing rendered); folders without a manifest, EXR folders and frames of other
// settings or another ISA are refused (exit 2).
#include <gtest/gtest.h>

#include <memory>

#include "cli/cli_fixtures.h"
#include "flypath/renderer/render_scene.h"

namespace flypath {
namespace {

using namespace cli_testing;

// 6 frames of 64x36 at 1 spp: 1 s at 6 fps.
const std::vector<std::string> kSixFrames = {"--size", "64x36", "--spp", "1",      "--seconds",
                                             "1",      "--fps", "6",     "--quiet"};

class EncodeCommand : public PlannedSmallScene {
protected:
    static CommandResult render(const std::filesystem::path& folder,
                                const std::vector<std::string>& options = {}) {
        return runFlypath(
            args(args({"render", path.string(), "-o", folder.string()}, kSixFrames), options));
    }
    static CommandResult encode(const std::filesystem::path& folder,
                                const std::filesystem::path& video) {
        return runFlypath({"encode", folder.string(), "-o", video.string(), "--quiet"});
    }

    TempDir out;
};

TEST_F(EncodeCommand, EncodesTheFramesOfEveryShard) {
    ASSERT_EQ(render(out / "frames", {"--shard", "0/2"}).exitCode, 0);
    ASSERT_EQ(render(out / "frames", {"--shard", "1/2"}).exitCode, 0);
    const CommandResult result = encode(out / "frames", out / "fly.mp4");
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    ASSERT_TRUE(std::filesystem::exists(out / "fly.mp4"));
    if (std::filesystem::exists("/usr/bin/ffprobe")) {
        const CommandResult probe = flypath::testing::runProgram(
            "/usr/bin/ffprobe",
            {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
             "stream=nb_read_frames,width,height", "-of", "json", (out / "fly.mp4").string()});
        ASSERT_EQ(probe.exitCode, 0) << describe(probe);
        const nlohmann::json stream = nlohmann::json::parse(probe.out)["streams"][0];
        EXPECT_EQ(stream["width"], 64);
        EXPECT_EQ(stream["height"], 36);
        EXPECT_EQ(stream["nb_read_frames"], "6");
    }
    // The same video as a one-process render --video makes.
    ASSERT_EQ(render(out / "one", {"--video", (out / "one.mp4").string()}).exitCode, 0);
    EXPECT_TRUE(readFile(out / "one.mp4") == readFile(out / "fly.mp4"));
}

TEST_F(EncodeCommand, ListsTheMissingFramesAndRendersNone) {
    ASSERT_EQ(render(out / "frames", {"--frames", "0:2"}).exitCode, 0);
    ASSERT_EQ(render(out / "frames", {"--frames", "4:5"}).exitCode, 0);
    const std::vector<std::string> before = folderEntries(out / "frames");
    const CommandResult result = encode(out / "frames", out / "fly.mp4");
    EXPECT_EQ(result.exitCode, 1) << describe(result);
    EXPECT_NE(result.err.find("3 of 6 frames missing: 2-3, 5"), std::string::npos) << result.err;
    EXPECT_EQ(folderEntries(out / "frames"), before);
    EXPECT_FALSE(std::filesystem::exists(out / "fly.mp4"));
}

TEST_F(EncodeCommand, NeedsAFolderThatRenderWrote) {
    expectBadInput(encode(out / "nothere", out / "fly.mp4"), "nothere");
    std::filesystem::create_directories(out / "plain");
    writeText(out / "plain" / "frame_00000.png", "not really");
    expectBadInput(encode(out / "plain", out / "fly.mp4"), "flypath-frames.json");
    writeText(out / "plain" / "flypath-frames.json", "{\"format\": \"flypath-frames\"}");
    expectBadInput(encode(out / "plain", out / "fly.mp4"), "flypath-frames.json");
    EXPECT_FALSE(std::filesystem::exists(out / "fly.mp4"));
}

TEST_F(EncodeCommand, RefusesExrFramesAndOtherVideoFormats) {
    ASSERT_EQ(render(out / "exr", {"--format", "exr"}).exitCode, 0);
    const CommandResult exr = encode(out / "exr", out / "fly.mp4");
    expectBadInput(exr, "flypath-frames.json");
    EXPECT_NE(exr.err.find("PNG"), std::string::npos) << exr.err;
    ASSERT_EQ(render(out / "png").exitCode, 0);
    expectBadInput(encode(out / "png", out / "fly.avi"), "fly.avi");
}

TEST_F(EncodeCommand, RefusesFramesOfAnotherIsa) {
    if (!cpuSupports(RayIsa::avx2)) GTEST_SKIP() << "this CPU has no AVX2";
    ASSERT_EQ(render(out / "avx2", {"--isa", "avx2"}).exitCode, 0);
    ASSERT_EQ(render(out / "sse", {"--isa", "sse4.2"}).exitCode, 0);
    // Frames of the two ISAs differ (in a few edge pixels), so mixing them would show.
    int differing = 0;
    for (int f = 0; f < 6; ++f) {
        const std::string name = "frame_0000" + std::to_string(f) + ".png";
        differing += readFile(out / "avx2" / name) != readFile(out / "sse" / name);
    }
    EXPECT_GT(differing, 0);
    // A frame copied in from the SSE folder (as a task on another CPU might have written it).
    std::filesystem::copy_file(out / "sse" / "frame_00003.png", out / "avx2" / "frame_00003.png",
                               std::filesystem::copy_options::overwrite_existing);
    const CommandResult result = encode(out / "avx2", out / "fly.mp4");
    expectBadInput(result, "frames 3");
    EXPECT_NE(result.err.find("ISA sse4.2"), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(out / "fly.mp4"));
}

}  // namespace
}  // namespace flypath
