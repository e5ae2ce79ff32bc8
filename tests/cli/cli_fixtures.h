#pragma once
// What the end-to-end command tests share: a scene small enough to plan in well under a second,
// small render settings, and checks for the "bad input" contract (exit 2, one message naming
// the culprit, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace flypath::cli_testing {

using flypath::testing::CommandResult;
using flypath::testing::readFile;
using flypath::testing::runFlypath;
using flypath::testing::TempDir;

inline std::filesystem::path wreckModel() {
    return std::filesystem::path(FLYPATH_SOURCE_SCENES_DIR) / "shipwreck" / "wreck.glb";
}

// Frames, stills and videos this small keep every render under a second.
inline const std::vector<std::string> kSmallRender = {"--size",    "64x36", "--spp", "1",
                                                      "--seconds", "1",     "--fps", "5"};

// The built-in wreck in a scene that plans in a fraction of a second: 20 root candidates,
// 4 nodes, 80x60 evaluations, and a 64x36, 1 s, 5 fps render section.
inline std::filesystem::path writeSmallScene(const std::filesystem::path& folder,
                                             const std::string& environment = "underwater") {
    nlohmann::json scene = {
        {"seed", 127},
        {"subject",
         {{"model", wreckModel().string()},
          {"translation", {0.0, -0.9, 0.0}},
          {"rotation_deg", {4.5, 35.0, 3.4}}}},
        {"environment", environment},
        {"planner", {{"nodes", 4}, {"root_candidates", 20}, {"seed", 7}}},
        {"evaluation", {{"size", {80, 60}}}},
        {"render", {{"size", {64, 36}}, {"fps", 5.0}, {"seconds", 1.0}, {"spp", 1}}}};
    const auto file = folder / "scene.json";
    std::ofstream(file) << scene.dump(2);
    return file;
}

// The built-in scene made cheap for the report and study: fewer root candidates and six
// keyframes, tiny evaluations, a 3 s playback at 10 fps; the subject is the built-in wreck.
inline std::filesystem::path writeSixKeyframeScene(const std::filesystem::path& folder) {
    nlohmann::json scene = nlohmann::json::parse(readFile(flypath::testing::builtInScene()));
    scene["subject"]["model"] = wreckModel().string();
    scene["planner"]["root_candidates"] = 20;
    scene["planner"]["nodes"] = 6;
    scene["evaluation"]["size"] = {80, 60};
    scene["render"]["fps"] = 10.0;
    scene["render"]["seconds"] = 3.0;
    const auto file = folder / "small.json";
    std::ofstream(file) << scene.dump(2);
    return file;
}

inline nlohmann::json readJson(const std::filesystem::path& file) {
    return nlohmann::json::parse(readFile(file));
}

inline void writeText(const std::filesystem::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary) << text;
}

inline std::vector<std::string> args(std::vector<std::string> first,
                                     const std::vector<std::string>& more) {
    first.insert(first.end(), more.begin(), more.end());
    return first;
}

// Every entry of a folder (hidden files too), sorted; empty when it does not exist.
inline std::vector<std::string> folderEntries(const std::filesystem::path& folder) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

inline std::string describe(const CommandResult& result) {
    return "exit " + std::to_string(result.exitCode) + "\nstdout: " + result.out +
           "\nstderr: " + result.err;
}

// A scene around `model` (placed on the ground, in the studio) that plans and renders in a
// moment: 4 nodes, 80x60 evaluations, a second of 64x36 frames at 5 fps.
inline nlohmann::json tinySceneFor(const std::filesystem::path& model) {
    return {{"subject", {{"model", model.string()}, {"place_on_ground", true}}},
            {"environment", "studio"},
            {"planner", {{"nodes", 4}, {"root_candidates", 20}, {"seed", 7}}},
            {"evaluation", {{"size", {80, 60}}}},
            {"render", {{"size", {64, 36}}, {"fps", 5.0}, {"seconds", 1.0}, {"spp", 1}}}};
}

// Plans `scene` into `folder`/path.json with `options`: the path.json, or (with a test
// failure) an empty path when the plan failed.
inline std::filesystem::path planInto(const std::filesystem::path& scene,
                                      const std::filesystem::path& folder,
                                      const std::vector<std::string>& options = {"--quiet"}) {
    const auto path = folder / "path.json";
    const CommandResult plan =
        runFlypath(args({"plan", scene.string(), "-o", path.string()}, options));
    if (plan.exitCode != 0) {
        ADD_FAILURE() << "planning " << scene << ": " << describe(plan);
        return {};
    }
    return path;
}

// The small scene written into `folder` (as scene.json) and planned there (planInto).
inline std::filesystem::path planSmallScene(const std::filesystem::path& folder) {
    return planInto(writeSmallScene(folder), folder);
}

// A suite of tests on what its SetUpTestSuite makes once, in `suiteFolder` (removed after the
// suite). A suite's own SetUpTestSuite calls this one first.
class SuiteFolderTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { suiteFolder = std::make_unique<TempDir>(); }
    static void TearDownTestSuite() { suiteFolder.reset(); }

    static inline std::unique_ptr<TempDir> suiteFolder;
};

// A suite of tests on one plan of the small scene: `path` is its path.json.
class PlannedSmallScene : public SuiteFolderTest {
protected:
    static void SetUpTestSuite() {
        SuiteFolderTest::SetUpTestSuite();
        path = planSmallScene(suiteFolder->path());
        ASSERT_FALSE(path.empty());
    }

    static inline std::filesystem::path path;
};

// Exit 2, and the first line of stderr is one message that names `culprit` (a file, flag or
// key). CLI11 usage errors may add one "Run 'flypath --help'" line.
inline void expectBadInput(const CommandResult& result, const std::string& culprit) {
    EXPECT_EQ(result.exitCode, 2) << describe(result);
    const std::string firstLine = result.err.substr(0, result.err.find('\n'));
    EXPECT_NE(firstLine.find(culprit), std::string::npos)
        << "the message should name '" << culprit << "': " << result.err;
    const long lines = std::count(result.err.begin(), result.err.end(), '\n');
    EXPECT_GE(lines, 1) << describe(result);
    EXPECT_LE(lines, 2) << describe(result);
    EXPECT_TRUE(result.out.empty()) << describe(result);
}

// path.json without its `timing` (the only part allowed to differ between runs).
inline nlohmann::json withoutTiming(nlohmann::json path) {
    path.erase("timing");
    return path;
}

}  // namespace flypath::cli_testing
