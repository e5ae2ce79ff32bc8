// The command line itself: help for every command, and usage errors (exit 2 with a message on
// stderr that names what was wrong).
#include <gtest/gtest.h>

#include <filesystem>

#include "cli/cli_fixtures.h"

namespace flypath {
namespace {

using namespace cli_testing;

const std::vector<std::string> kCommands = {"run",   "plan",  "render",     "encode",
                                            "still", "score", "export-gltf"};

TEST(Usage, NoCommandIsAUsageError) {
    const CommandResult result = runFlypath({});
    EXPECT_EQ(result.exitCode, 2) << describe(result);
    EXPECT_FALSE(result.err.empty());
    EXPECT_TRUE(result.out.empty());
}

TEST(Usage, UnknownCommandIsNamed) {
    const CommandResult result = runFlypath({"fly"});
    expectBadInput(result, "fly");
    EXPECT_NE(result.err.find("unknown command"), std::string::npos) << result.err;
}

TEST(Usage, UnknownFlagIsNamedEvenWhenRequiredOptionsAreMissing) {
    expectBadInput(runFlypath({"still", "--colour", "red"}), "--colour");
    expectBadInput(runFlypath({"plan", "--nodez", "5"}), "--nodez");
    expectBadInput(runFlypath({"render", "path.json", "-o", "frames", "--fast"}), "--fast");
    expectBadInput(runFlypath({"--threads", "2"}), "--threads");
}

TEST(Usage, UpGoesWithModelAndTakesYOrZ) {
    expectBadInput(runFlypath({"still", "--up", "z", "--camera", "30,auto,auto,15", "-o",
                               "never.png", "--quiet"}),
                   "--up");
    expectBadInput(runFlypath({"plan", "--model", "any.glb", "--up", "x", "--quiet"}), "--up");
    EXPECT_FALSE(std::filesystem::exists("never.png"));
}

TEST(Usage, HelpForTheProgramAndEveryCommand) {
    const CommandResult top = runFlypath({"--help"});
    EXPECT_EQ(top.exitCode, 0) << describe(top);
    for (const auto& command : kCommands) {
        EXPECT_NE(top.out.find(command), std::string::npos) << command << " missing from --help";
    }
    for (const auto& command : kCommands) {
        SCOPED_TRACE(command);
        const CommandResult help = runFlypath({command, "--help"});
        EXPECT_EQ(help.exitCode, 0) << describe(help);
        EXPECT_NE(help.out.find("--threads"), std::string::npos) << help.out;
        EXPECT_NE(help.out.find("--help"), std::string::npos) << help.out;
        EXPECT_NE(help.out.find(command), std::string::npos) << help.out;
    }
}

TEST(Usage, HelpWinsOverMissingRequiredOptions) {
    const CommandResult help = runFlypath({"render", "--help"});
    EXPECT_EQ(help.exitCode, 0) << describe(help);
    EXPECT_NE(help.out.find("--frames"), std::string::npos);
}

TEST(Usage, BadThreadCounts) {
    TempDir out;
    for (const std::string threads : {"-1", "two", "100000"}) {
        SCOPED_TRACE(threads);
        expectBadInput(runFlypath({"still", "--camera", "0,auto,auto,10", "-o", out / "view.png",
                                   "--threads", threads}),
                       "--threads");
    }
    for (const auto& command : kCommands) {
        const CommandResult result = runFlypath({command, "--threads", "-1"});
        EXPECT_EQ(result.exitCode, 2) << command << describe(result);
        EXPECT_FALSE(result.err.empty()) << command;
    }
    EXPECT_TRUE(folderEntries(out.path()).empty());
}

TEST(Usage, QuietSilencesProgress) {
    TempDir out;
    const CommandResult quiet =
        runFlypath({"still", "--camera", "0,auto,auto,10", "-o", out / "view.png", "--size",
                    "64x36", "--spp", "1", "--quiet"});
    EXPECT_EQ(quiet.exitCode, 0) << describe(quiet);
    EXPECT_TRUE(quiet.err.empty()) << quiet.err;
    EXPECT_TRUE(quiet.out.empty()) << quiet.out;
}

// Without --quiet, the load reports the subject's triangles and the memory it took; the bytes a
// triangle only for models of a million triangles or more.
TEST(Usage, LoadReportsTrianglesAndMemory) {
    TempDir out;
    const CommandResult still = runFlypath({"still", "--camera", "0,auto,auto,10", "-o",
                                            out / "view.png", "--size", "64x36", "--spp", "1"});
    ASSERT_EQ(still.exitCode, 0) << describe(still);
    EXPECT_NE(still.err.find("load: done in "), std::string::npos) << still.err;
    EXPECT_NE(still.err.find(" subject triangles"), std::string::npos) << still.err;
    EXPECT_NE(still.err.find("peak memory "), std::string::npos) << still.err;
    // The wreck's 33424 triangles are too few for the rise to be theirs.
    EXPECT_EQ(still.err.find("bytes a triangle"), std::string::npos) << still.err;
}

TEST(Usage, ProgressIsPlainLinesWhenNotATerminal) {
    TempDir work;
    const auto scene = writeSmallScene(work.path());
    const CommandResult plan = runFlypath({"plan", scene, "-o", work / "path.json"});
    ASSERT_EQ(plan.exitCode, 0) << describe(plan);
    EXPECT_NE(plan.err.find("plan"), std::string::npos) << plan.err;
    EXPECT_EQ(plan.err.find('\r'), std::string::npos) << "no bar redraws off a terminal";
}

}  // namespace
}  // namespace flypath
