#pragma once
// Planning a study (`flypath study`, docs/report.md "The report and the study"): its groups (every
// criterion, or the paper's path types with the combo criterion), N seeds planned for each (or
// one shard's share of them), and the finish: each group's best seed planned again into a
// path.json, re-scored by all three measures, and tabulated as the paper's Table 2. A study run
// whole and one merged from shards (study_merge.h) go through the same finish on the same
// per-seed records, so they give the same result.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "flypath/core/expected.h"
#include "flypath/core/settings.h"
#include "flypath/renderer/render_scene.h"
#include "flypath/report/study.h"

namespace flypath {

// What the command lends a study: how a scene is built (its model limits and messages), a
// progress display for each stage, and whether to stop early (a signal arrived).
struct StudyHooks {
    // Required. printModelWarnings is false for a model already warned about.
    std::function<Expected<RenderScene>(const SceneSettings& settings, bool printModelWarnings)>
        buildScene;
    std::function<void(const std::string& label, long total)> startStage;
    std::function<void(long done, const std::string& detail)> updateStage;
    std::function<void(const std::string& summary)> finishStage;
    // Asked before each seed; planning stops when it says so, leaving the record incomplete.
    std::function<bool()> stop;
};

// The study's groups, each with no plans yet: the criteria, or with `variations` the path
// types. `only` lists the names to keep, comma-separated (empty: all); an unknown name is an
// error that lists the names there are.
Expected<std::vector<StudyGroup>> studyGroups(bool variations, const std::string& only);

// The scene settings a group plans in: the study's, with a path type's changes applied.
SceneSettings groupSettings(const SceneSettings& base, const StudyGroup& group);

// Plans the seeds of record.shardIndex (seed firstSeed + i for i % shardCount == shardIndex)
// for every group into its plans. A failed plan is recorded, not an error; a scene that does
// not build is.
Status planStudySeeds(StudyRecord& record, const SceneSettings& base, const StudyHooks& hooks);

// How long the planning took and on how many threads, for study.json.
struct StudyTiming {
    double planningSeconds = 0.0;
    int threads = 1;
};

// The finish, into `out`: per group GROUP/path.json (its best seed planned again, as
// `plan --seed` would) and GROUP.png (the keyframes' contact sheet), then study.json and
// study.html. Returns the Markdown table.
Expected<std::string> finishStudy(const StudyRecord& record, const SceneSettings& base,
                                  const std::filesystem::path& out, const StudyTiming& timing,
                                  const StudyHooks& hooks);

}  // namespace flypath
