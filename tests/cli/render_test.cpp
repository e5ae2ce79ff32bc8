// flypath render, end to end: frame numbering and size, shards (--frames, --shard) that add up
// to the full render, the frame manifest, resume after an interruption, temporaries of other
// renders, thread independence, EXR frames, the MP4, and bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <memory>

#include "cli/cli_fixtures.h"
#include "flypath/assets/image_io.h"
#include "flypath/core/atomic_file.h"
#include "flypath/renderer/render_scene.h"

namespace flypath {
namespace {

using namespace cli_testing;

// 6 frames of 64x36 at 1 spp: 1 s at 6 fps.
const std::vector<std::string> kSixFrames = {"--size", "64x36", "--spp", "1",      "--seconds",
                                             "1",      "--fps", "6",     "--quiet"};
const std::vector<std::string> kSixFrameNames = {"frame_00000.png", "frame_00001.png",
                                                 "frame_00002.png", "frame_00003.png",
                                                 "frame_00004.png", "frame_00005.png"};
const std::string kManifest = "flypath-frames.json";

// A render folder's entries: the manifest, then the frames.
std::vector<std::string> withManifest(std::vector<std::string> frames) {
    frames.insert(frames.begin(), kManifest);
    return frames;
}

using flypath::testing::exitedProcessId;

class RenderCommand : public PlannedSmallScene {
protected:
    // kSixFrames with `options`: a setting of kSixFrames given again replaces its value.
    static CommandResult render(const std::filesystem::path& folder,
                                const std::vector<std::string>& options = {}) {
        std::vector<std::string> settings = kSixFrames, extra;
        for (std::size_t i = 0; i < options.size(); ++i) {
            const auto known = std::find(settings.begin(), settings.end(), options[i]);
            if (options[i].rfind("--", 0) == 0 && known != settings.end() &&
                known + 1 != settings.end() && i + 1 < options.size()) {
                *(known + 1) = options[++i];
            } else {
                extra.push_back(options[i]);
            }
        }
        return runFlypath(
            args(args({"render", path.string(), "-o", folder.string()}, settings), extra));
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

    TempDir out;
};

TEST_F(RenderCommand, NumbersEveryFrameAtTheRequestedSize) {
    const CommandResult result = render(out / "frames");
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    EXPECT_EQ(folderEntries(out / "frames"), withManifest(kSixFrameNames));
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
    EXPECT_EQ(folderEntries(out / "frames").size(), 6u);  // 5 frames and the manifest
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
    EXPECT_EQ(
        folderEntries(out / "shards"),
        withManifest(std::vector<std::string>(kSixFrameNames.begin(), kSixFrameNames.begin() + 3)));
    const CommandResult second = render(out / "shards", {"--frames", "3:6"});
    ASSERT_EQ(second.exitCode, 0) << describe(second);
    expectSameFiles(out / "full", out / "shards");
}

TEST_F(RenderCommand, OpenEndedShards) {
    ASSERT_EQ(render(out / "shards", {"--frames", ":2"}).exitCode, 0);
    ASSERT_EQ(render(out / "shards", {"--frames", "2:"}).exitCode, 0);
    EXPECT_EQ(folderEntries(out / "shards"), withManifest(kSixFrameNames));
}

TEST_F(RenderCommand, ShardIOfKRendersEveryKthFrameAndTheShardsAddUp) {
    ASSERT_EQ(render(out / "full").exitCode, 0);
    const CommandResult first = render(out / "shards", {"--shard", "1/4"});
    ASSERT_EQ(first.exitCode, 0) << describe(first);
    EXPECT_EQ(folderEntries(out / "shards"), withManifest({"frame_00001.png", "frame_00005.png"}));
    for (const std::string shard : {"3/4", "0/4", "2/4"}) {
        const CommandResult result = render(out / "shards", {"--shard", shard});
        ASSERT_EQ(result.exitCode, 0) << describe(result);
    }
    expectSameFiles(out / "full", out / "shards");
    // With --frames: shard I of K of those frames, numbered as in the full render.
    ASSERT_EQ(render(out / "part", {"--frames", "2:6", "--shard", "0/2"}).exitCode, 0);
    EXPECT_EQ(folderEntries(out / "part"), withManifest({"frame_00002.png", "frame_00004.png"}));
    EXPECT_TRUE(readFile(out / "part" / "frame_00004.png") ==
                readFile(out / "full" / "frame_00004.png"));
}

TEST_F(RenderCommand, TheManifestRecordsThePixelSettings) {
    ASSERT_EQ(render(out / "frames", {"--shard", "0/3"}).exitCode, 0);
    const nlohmann::json manifest = readJson(out / "frames" / kManifest);
    EXPECT_EQ(manifest["format"], "flypath-frames");
    EXPECT_EQ(manifest["frames"], 6);
    EXPECT_EQ(manifest["size"], nlohmann::json({64, 36}));
    EXPECT_EQ(manifest["spp"], 1);
    EXPECT_EQ(manifest["sampling"], "centred-adaptive");  // the default sampling
    EXPECT_EQ(manifest["frame_format"], "png");
    EXPECT_EQ(manifest["fps"], 6.0);
    EXPECT_EQ(manifest["seconds"], 1.0);
    EXPECT_EQ(manifest["path_sha256"].get<std::string>().size(), 64u);
    EXPECT_FALSE(manifest["flypath_version"].get<std::string>().empty());
    const std::string isa = manifest["isa"];
    EXPECT_TRUE(isa == "sse2" || isa == "sse4.2" || isa == "avx" || isa == "avx2") << isa;
    // Every frame carries the manifest's ISA in its header.
    const auto header = readImageHeader(out / "frames" / "frame_00003.png");
    ASSERT_TRUE(header) << header.error().message;
    EXPECT_EQ(header->text.at("flypath:isa"), isa);
    EXPECT_EQ(header->text.at("flypath:frames").size(), 16u);
}

TEST_F(RenderCommand, OtherSettingsIntoTheSameFolderAreRefusedNamingTheDifference) {
    ASSERT_EQ(render(out / "frames", {"--shard", "0/2"}).exitCode, 0);
    const std::string manifest = readFile(out / "frames" / kManifest);
    const std::vector<std::string> before = folderEntries(out / "frames");
    struct Case {
        std::vector<std::string> options;
        std::string named;
    };
    const std::vector<Case> cases = {
        {{"--size", "32x18"}, "size 64x36 (this render: 32x18)"},
        {{"--spp", "2"}, "spp 1 (this render: 2)"},
        {{"--sampling", "fixed"}, "sampling centred-adaptive (this render: centred)"},
        {{"--fps", "12"}, "fps 6 (this render: 12)"},
        {{"--seconds", "2"}, "seconds 1 (this render: 2)"},
        {{"--format", "exr"}, "format png (this render: exr)"}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.named);
        const CommandResult result = render(out / "frames", args({"--shard", "1/2"}, c.options));
        expectBadInput(result, kManifest);
        EXPECT_NE(result.err.find(c.named), std::string::npos) << result.err;
    }
    // Another path file (the same path with one more space) is another render too.
    writeText(out / "other.json", readFile(path) + " ");
    const CommandResult other = runFlypath(args({"render", (out / "other.json").string(), "-o",
                                                 (out / "frames").string(), "--shard", "1/2"},
                                                kSixFrames));
    expectBadInput(other, kManifest);
    EXPECT_NE(other.err.find("path file sha256"), std::string::npos) << other.err;
    EXPECT_EQ(folderEntries(out / "frames"), before) << "a refused render wrote files";
    EXPECT_EQ(readFile(out / "frames" / kManifest), manifest);
}

TEST_F(RenderCommand, FramesOfOtherSettingsAreNotTakenForComplete) {
    // A folder whose manifest was removed by hand and rendered again at another size: the old
    // frames do not carry the new manifest's id, so they are rendered again.
    ASSERT_EQ(render(out / "frames").exitCode, 0);
    std::filesystem::remove(out / "frames" / kManifest);
    const CommandResult again = render(out / "frames", {"--size", "32x18"});
    ASSERT_EQ(again.exitCode, 0) << describe(again);
    for (const auto& name : kSixFrameNames) {
        const auto image = readPngAsColor(out / "frames" / name);
        ASSERT_TRUE(image) << image.error().message;
        EXPECT_EQ(image->width, 32) << name;
    }
}

TEST_F(RenderCommand, TheFolderKeepsItsIsa) {
    if (!cpuSupports(RayIsa::avx2)) GTEST_SKIP() << "this CPU has no AVX2";
    ASSERT_EQ(render(out / "sse", {"--isa", "sse4.2", "--shard", "0/2"}).exitCode, 0);
    EXPECT_EQ(readJson(out / "sse" / kManifest)["isa"], "sse4.2");
    // A later task without --isa takes the folder's, though this CPU runs wider kernels.
    ASSERT_EQ(render(out / "sse", {"--shard", "1/2"}).exitCode, 0);
    ASSERT_EQ(render(out / "reference", {"--isa", "sse4.2"}).exitCode, 0);
    expectSameFiles(out / "reference", out / "sse");
    const CommandResult wider = render(out / "sse", {"--isa", "avx2"});
    expectBadInput(wider, kManifest);
    EXPECT_NE(wider.err.find("isa sse4.2 (this render: avx2)"), std::string::npos) << wider.err;
}

TEST_F(RenderCommand, SseAndAvx2KernelsBothRenderTheFrames) {
    // The unused lanes of a shadow packet once held garbage that Embree's SSE path (no 8-wide
    // kernels) traced, failing its ray-validity assertion; the SSE kernels must render.
    if (!cpuSupports(RayIsa::avx2)) GTEST_SKIP() << "this CPU has no AVX2";
    for (const std::string isa : {"sse2", "sse4.2", "avx", "avx2"}) {
        SCOPED_TRACE(isa);
        const CommandResult result = render(out / isa, {"--isa", isa, "--spp", "2"});
        ASSERT_EQ(result.exitCode, 0) << describe(result);
        EXPECT_EQ(folderEntries(out / isa), withManifest(kSixFrameNames));
    }
}

TEST_F(RenderCommand, ResumeRendersOnlyTheMissingFrameAndRemovesTemporariesOfTheDead) {
    const auto frames = out / "frames";
    ASSERT_EQ(render(frames).exitCode, 0);
    const std::string missingBytes = readFile(frames / "frame_00002.png");
    std::filesystem::remove(frames / "frame_00002.png");
    // A temporary of a render on this host that died (its process is gone) is removed; one of a
    // live process (this test) and one of another host are kept: they may still be writing.
    const std::string dead = ".frame_00002.png.tmp-" + temporaryHostTag() + "-" +
                             std::to_string(exitedProcessId()) + ".png";
    const std::string alive =
        ".frame_00004.png.tmp-" + temporaryHostTag() + "-" + std::to_string(::getpid()) + ".png";
    const std::string remote = ".frame_00001.png.tmp-node17_4026531836-4242.png";
    writeText(frames / dead, "half a frame");
    writeText(frames / alive, "half a frame");
    writeText(frames / remote, "half a frame");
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
    std::vector<std::string> expected = withManifest(kSixFrameNames);
    expected.insert(expected.begin(), {remote, alive});
    EXPECT_EQ(folderEntries(frames), expected) << "only the dead render's temporary must go";
    EXPECT_TRUE(readFile(frames / "frame_00002.png") == missingBytes);
    std::size_t i = 0;
    for (const auto& name : kSixFrameNames) {
        if (name == "frame_00002.png") continue;
        EXPECT_EQ(std::filesystem::last_write_time(frames / name), before[i++])
            << name << " was rendered again";
    }
    // --clean removes every temporary (the user says no other render runs).
    const CommandResult cleaned = render(frames, {"--clean"});
    ASSERT_EQ(cleaned.exitCode, 0) << describe(cleaned);
    EXPECT_EQ(folderEntries(frames), withManifest(kSixFrameNames));
}

TEST_F(RenderCommand, OneAndTwoThreadsGiveIdenticalPngFrames) {
    ASSERT_EQ(render(out / "one", {"--threads", "1"}).exitCode, 0);
    ASSERT_EQ(render(out / "two", {"--threads", "2"}).exitCode, 0);
    expectSameFiles(out / "one", out / "two");
}

TEST_F(RenderCommand, AdaptiveFramesAreTheSameBytesOnAnyThreadCountAndShard) {
    // Up to 8 samples a pixel, where the first pass sees edges or detail.
    const std::vector<std::string> adaptive = {"--spp", "8", "--size", "160x90"};
    ASSERT_EQ(render(out / "one", args(adaptive, {"--threads", "1"})).exitCode, 0);
    ASSERT_EQ(render(out / "two", args(adaptive, {"--threads", "2"})).exitCode, 0);
    expectSameFiles(out / "one", out / "two");
    ASSERT_EQ(render(out / "shards", args(adaptive, {"--shard", "0/2", "--threads", "2"})).exitCode,
              0);
    ASSERT_EQ(render(out / "shards", args(adaptive, {"--shard", "1/2", "--threads", "1"})).exitCode,
              0);
    expectSameFiles(out / "one", out / "shards");
    // More samples than one where they are needed: not the 1-sample frames.
    ASSERT_EQ(render(out / "single", {"--size", "160x90"}).exitCode, 0);
    EXPECT_NE(readFile(out / "one" / "frame_00003.png"),
              readFile(out / "single" / "frame_00003.png"));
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
    ASSERT_EQ(names.size(), 7u);  // 6 frames and the manifest
    EXPECT_EQ(names.front(), kManifest);
    EXPECT_EQ(names[1], "frame_00000.exr");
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
    EXPECT_NE(partial.err.find("3 of 6 frames missing: 3-5"), std::string::npos) << partial.err;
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

TEST(RenderBrokenModel, LeavesNoFolderOrManifest) {
    // The model breaks between plan and render: found only once the folder is claimed; the
    // folder the render made and the manifest it wrote go again (README "Commands").
    TempDir work;
    std::filesystem::copy_file(wreckModel(), work / "wreck.glb");
    const auto sceneFile = writeSmallScene(work.path());
    nlohmann::json scene = readJson(sceneFile);
    scene["subject"]["model"] = "wreck.glb";
    writeText(sceneFile, scene.dump(2));
    const auto path = planInto(sceneFile, work.path());
    ASSERT_FALSE(path.empty());
    writeText(work / "wreck.glb", "not a model");
    expectBadInput(
        runFlypath(
            args({"render", path.string(), "-o", (work / "new" / "frames").string()}, kSixFrames)),
        "wreck.glb");
    EXPECT_FALSE(std::filesystem::exists(work / "new"));
    std::filesystem::create_directory(work / "existing");
    expectBadInput(
        runFlypath(args({"render", path.string(), "-o", (work / "existing").string()}, kSixFrames)),
        "wreck.glb");
    EXPECT_TRUE(folderEntries(work / "existing").empty());
    // run too: the output folder it made goes.
    expectBadInput(runFlypath({"run", "--model", (work / "wreck.glb").string(), "--out",
                               (work / "run").string(), "--quiet"}),
                   "wreck.glb");
    EXPECT_FALSE(std::filesystem::exists(work / "run"));
}

TEST_F(RenderBadInput, PathFileThatIsNotJson) {
    writeText(in / "notjson.json", "frames please");
    expectRejected(renderFile(in / "notjson.json"), "notjson.json");
}

// Planned path files with one thing wrong: each is refused, naming the file and the key.
TEST_F(RenderBadInput, BrokenPathFiles) {
    struct Case {
        std::string file, key;
        std::function<void(nlohmann::json&)> edit;
    };
    const std::vector<Case> cases = {
        {"wrong.json", "format", [](nlohmann::json& p) { p["format"] = "flypath-scene"; }},
        {"nokeys.json", "keyframes", [](nlohmann::json& p) { p.erase("keyframes"); }},
        {"broken.json", "keyframes[1]",
         [](nlohmann::json& p) {
             p["keyframes"][1]["position"] = {1.0, 2.0};
         }},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file);
        nlohmann::json edited = plannedPath();
        c.edit(edited);
        writeText(in / c.file, edited.dump());
        const CommandResult result = renderFile(in / c.file);
        expectRejected(result, c.file);
        EXPECT_NE(result.err.find(c.key), std::string::npos) << result.err;
    }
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

TEST_F(RenderBadInput, Shards) {
    for (const std::string shard :
         {"2/2", "-1/2", "1/0", "0/0", "a/b", "1", "0/2/3", "0/", "/2", "1.5/3"}) {
        SCOPED_TRACE(shard);
        expectRejected(render(out / "frames", {"--shard", shard}), "--shard");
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
