// Renders that share one folder (docs/scale_out.md "Splitting a render over many machines"): a
// render starting beside a running one must not delete or overwrite its files (the late task of a
// throttled job array, a requeued task), and tasks starting together agree on one manifest.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "cli/cli_fixtures.h"
#include "support/child_process.h"

namespace flypath {
namespace {

using namespace cli_testing;
using flypath::testing::ChildProcess;
using Clock = std::chrono::steady_clock;

// 48 frames of 160x90 at 1 spp: long enough (a second or more) to start others beside it.
const std::vector<std::string> kFrames = {"--size",    "160x90", "--spp", "1",
                                          "--seconds", "4",      "--fps", "12"};

class RenderRace : public PlannedSmallScene {
protected:
    static void SetUpTestSuite() {
        PlannedSmallScene::SetUpTestSuite();
        if (path.empty()) return;
        reference = *suiteFolder / "reference";
        const CommandResult full = runFlypath(
            args({"render", path.string(), "-o", reference.string(), "--quiet"}, kFrames));
        ASSERT_EQ(full.exitCode, 0) << describe(full);
    }

    std::unique_ptr<ChildProcess> start(const std::filesystem::path& folder,
                                        const std::vector<std::string>& options,
                                        const std::string& log) {
        return std::make_unique<ChildProcess>(
            FLYPATH_BINARY,
            args(args({"render", path.string(), "-o", folder.string()}, kFrames), options),
            out / (log + ".out"), out / (log + ".err"));
    }

    void expectTheReferenceFrames(const std::filesystem::path& folder) {
        const std::vector<std::string> names = folderEntries(reference);
        EXPECT_EQ(folderEntries(folder), names) << "missing frames or temporaries left behind";
        for (const auto& name : names) {
            EXPECT_TRUE(readFile(folder / name) == readFile(reference / name)) << name;
        }
    }

    static inline std::filesystem::path reference;
    TempDir out;
};

TEST_F(RenderRace, ASecondRenderStartingBesideARunningOneLosesNoWork) {
    const auto shared = out / "shared";
    auto first = start(shared, {"--threads", "1"}, "first");
    ASSERT_TRUE(first->started());
    // Wait until the first is writing frames, then start the others beside it: the whole
    // sequence again, and one shard of it.
    const auto deadline = Clock::now() + std::chrono::seconds(120);
    while (Clock::now() < deadline && first->running() &&
           !std::filesystem::exists(shared / "frame_00001.png")) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_TRUE(first->running()) << "the first render ended before the others could start: "
                                  << readFile(out / "first.err");
    auto second = start(shared, {"--threads", "1"}, "second");
    auto third = start(shared, {"--threads", "1", "--shard", "1/3"}, "third");
    const bool overlapped = first->running();
    for (auto* child : {first.get(), second.get(), third.get()}) {
        const auto code = child->waitFor(std::chrono::seconds(300));
        ASSERT_TRUE(code) << "a render did not finish";
        EXPECT_EQ(*code, 0) << readFile(out / "first.err") << readFile(out / "second.err")
                            << readFile(out / "third.err");
    }
    EXPECT_TRUE(overlapped) << "the renders did not overlap; the test proved nothing";
    expectTheReferenceFrames(shared);
}

TEST_F(RenderRace, TasksStartingTogetherAgreeOnOneManifest) {
    const auto shared = out / "shared";
    std::vector<std::unique_ptr<ChildProcess>> tasks;
    for (int i = 0; i < 4; ++i) {
        tasks.push_back(start(shared, {"--threads", "1", "--shard", std::to_string(i) + "/4"},
                              "task" + std::to_string(i)));
    }
    for (int i = 0; i < 4; ++i) {
        const auto code = tasks[std::size_t(i)]->waitFor(std::chrono::seconds(300));
        ASSERT_TRUE(code);
        EXPECT_EQ(*code, 0) << readFile(out / ("task" + std::to_string(i) + ".err"));
    }
    expectTheReferenceFrames(shared);
}

}  // namespace
}  // namespace flypath
