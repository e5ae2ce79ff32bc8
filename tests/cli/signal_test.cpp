// SIGINT/SIGTERM during long commands: flypath stops promptly with exit code 130 and a message,
// leaves no partial or temporary file, and an interrupted render resumes to the same frames.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "flypath/assets/image_io.h"
#include "support/child_process.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using testing::readFile;
using testing::runFlypath;
using testing::TempDir;
using Clock = std::chrono::steady_clock;

constexpr int kExitInterrupted = 130;

// The built-in scene, cut down so that planning takes a fraction of a second.
std::filesystem::path writeQuickScene(const std::filesystem::path& folder) {
    nlohmann::json scene = nlohmann::json::parse(readFile(testing::builtInScene()));
    scene["subject"]["model"] =
        (testing::builtInScene().parent_path() / scene["subject"]["model"].get<std::string>())
            .string();
    scene["planner"]["root_candidates"] = 20;
    scene["evaluation"]["size"] = {80, 60};
    const auto file = folder / "scene.json";
    std::ofstream(file) << scene.dump(2);
    return file;
}

// A flypath child process whose stderr goes to a file, so the test can watch it run.
class Child : public testing::ChildProcess {
public:
    Child(const std::vector<std::string>& args, const std::filesystem::path& errFile)
        : ChildProcess(FLYPATH_BINARY, args, "/dev/null", errFile), errFile_(errFile) {}
    void signal(int number) { ::kill(pid(), number); }
    std::string err() const { return readFile(errFile_); }

private:
    std::filesystem::path errFile_;
};

// Polls until `ready` holds or the child exits; false on timeout or early exit.
template <class Ready>
bool waitUntil(Child& child, Ready ready, std::chrono::seconds limit = std::chrono::seconds(120)) {
    const auto deadline = Clock::now() + limit;
    while (Clock::now() < deadline) {
        if (ready()) return true;
        if (child.waitFor(std::chrono::seconds(0))) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
}

std::vector<std::filesystem::path> framesIn(const std::filesystem::path& folder) {
    std::vector<std::filesystem::path> frames;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
        if (entry.path().filename().string().rfind("frame_", 0) == 0) frames.push_back(entry);
    }
    std::sort(frames.begin(), frames.end());
    return frames;
}

std::vector<std::string> hiddenEntries(const std::filesystem::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind('.', 0) == 0) names.push_back(name);
    }
    return names;
}

class SignalTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        folder_ = new TempDir;
        const auto scene = writeQuickScene(folder_->path());
        const auto result =
            runFlypath({"plan", scene.string(), "-o", (*folder_ / "path.json").string(), "-q"});
        ASSERT_EQ(result.exitCode, 0) << result.err;
    }
    static void TearDownTestSuite() {
        delete folder_;
        folder_ = nullptr;
    }
    static std::string pathFile() { return (*folder_ / "path.json").string(); }
    static TempDir* folder_;
};
TempDir* SignalTest::folder_ = nullptr;

const std::vector<std::string> kRender = {"--size", "320x180", "--seconds", "4", "--fps", "10"};

std::vector<std::string> renderArgs(const std::string& path, const std::filesystem::path& out) {
    std::vector<std::string> args{"render", path, "-o", out.string()};
    args.insert(args.end(), kRender.begin(), kRender.end());
    return args;
}

TEST_F(SignalTest, SigtermDuringRenderKeepsCompleteFramesAndResumesToIdenticalOutput) {
    TempDir work;
    const auto interruptedOut = work / "interrupted";
    const auto referenceOut = work / "reference";
    {
        Child child(renderArgs(pathFile(), interruptedOut), work / "stderr");
        ASSERT_TRUE(child.started());
        ASSERT_TRUE(waitUntil(child, [&] {
            std::error_code ec;
            return std::filesystem::exists(interruptedOut / "frame_00000.png", ec);
        })) << child.err();
        child.signal(SIGTERM);
        const auto sent = Clock::now();
        const std::optional<int> code = child.waitFor(std::chrono::seconds(5));
        ASSERT_TRUE(code) << "still running 5 s after SIGTERM";
        EXPECT_LT(std::chrono::duration<double>(Clock::now() - sent).count(), 5.0);
        EXPECT_EQ(*code, kExitInterrupted) << child.err();
        EXPECT_NE(child.err().find("flypath render: interrupted (SIGTERM); complete frames are "
                                   "kept, run again to resume"),
                  std::string::npos)
            << child.err();
    }
    const auto kept = framesIn(interruptedOut);
    EXPECT_GE(kept.size(), 1u);
    EXPECT_LT(kept.size(), 40u) << "the render finished before the signal";
    for (const auto& frame : kept) {
        const auto image = readPngAsColor(frame);
        ASSERT_TRUE(image) << frame << ": " << image.error().message;
        EXPECT_EQ(image->width, 320);
        EXPECT_EQ(image->height, 180);
    }
    EXPECT_TRUE(hiddenEntries(interruptedOut).empty());

    const auto resumed = runFlypath(renderArgs(pathFile(), interruptedOut));
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("already complete, resuming"), std::string::npos) << resumed.err;
    const auto reference = runFlypath(renderArgs(pathFile(), referenceOut));
    ASSERT_EQ(reference.exitCode, 0) << reference.err;

    const auto expected = framesIn(referenceOut);
    const auto actual = framesIn(interruptedOut);
    ASSERT_EQ(expected.size(), 40u);
    ASSERT_EQ(actual.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(actual[i].filename(), expected[i].filename());
        EXPECT_TRUE(readFile(actual[i]) == readFile(expected[i])) << actual[i] << " differs";
    }
    EXPECT_TRUE(hiddenEntries(interruptedOut).empty());
}

TEST_F(SignalTest, SigintDuringPlanStopsPromptlyAndWritesNothing) {
    TempDir work;
    const auto output = work / "long.json";
    const auto scene = writeQuickScene(work.path());
    // 1000 keyframes take far longer than the test waits; the signal lands mid-plan.
    Child child({"plan", scene.string(), "--nodes", "1000", "-o", output.string()},
                work / "stderr");
    ASSERT_TRUE(child.started());
    ASSERT_TRUE(waitUntil(child, [&] { return child.err().find("plan: ") != std::string::npos; }))
        << child.err();
    child.signal(SIGINT);
    const std::optional<int> code = child.waitFor(std::chrono::seconds(5));
    ASSERT_TRUE(code) << "still running 5 s after SIGINT";
    EXPECT_EQ(*code, kExitInterrupted) << child.err();
    EXPECT_NE(child.err().find("flypath plan: interrupted (SIGINT); no path was written"),
              std::string::npos)
        << child.err();
    EXPECT_FALSE(std::filesystem::exists(output));
    EXPECT_TRUE(hiddenEntries(work.path()).empty());
}

TEST_F(SignalTest, SecondSignalExitsWithoutWaitingForTheFrame) {
    TempDir work;
    const auto out = work / "frames";
    // Frames this large take seconds each (64 samples in every pixel: adaptive sampling would
    // finish the frame within the test's 100 ms between the signals), so only the second signal
    // can end the process soon.
    Child child({"render", pathFile(), "-o", out.string(), "--size", "3840x2160", "--sampling",
                 "fixed", "--spp", "64", "--seconds", "1", "--fps", "2"},
                work / "stderr");
    ASSERT_TRUE(child.started());
    // The folder exists before the model loads, and a signal during the load stops the render
    // before its first frame, so the signals wait for the load's line: then a frame is rendering.
    ASSERT_TRUE(waitUntil(child, [&] {
        return child.err().find("load: done") != std::string::npos;
    })) << child.err();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    child.signal(SIGTERM);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    child.signal(SIGTERM);
    const std::optional<int> code = child.waitFor(std::chrono::seconds(2));
    ASSERT_TRUE(code) << "still running 2 s after the second SIGTERM";
    EXPECT_EQ(*code, kExitInterrupted) << child.err();
    EXPECT_NE(child.err().find("interrupted again, exiting now"), std::string::npos) << child.err();
    EXPECT_TRUE(framesIn(out).empty());
}

}  // namespace
}  // namespace flypath
