#pragma once
// `flypath study`: the paper's comparisons. For each group (a criterion, or a path type with the
// combo criterion) N paths are planned from consecutive seeds and the best by average keyframe
// quality is kept, re-scored by all three measures, and tabulated as the paper's Table 2.
//
// The work splits into plans (one per group and seed; what `--shard I/K` distributes) and the
// finish (pick each group's best, re-plan it into a path.json, re-score, contact sheets, table,
// study.html). A study run whole and one merged from shards go through the same finish on the
// same per-seed records, so they give the same result.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common.h"
#include "flypath/assets/path_file.h"

namespace flypath::cli {

// One planned seed of one group, as study.json records it.
struct StudyPlan {
    std::uint64_t seed = 0;
    bool ok = false;
    std::string error;  // when !ok
    double averageQuality = 0.0;
    int nodes = 0;
    long roadmapNodes = 0;
    long evaluations = 0;
    double seconds = 0.0;  // roadmap generation only; the only field that varies between runs
};

struct StudyGroup {
    std::string name;  // "thirds", ..., or a path type: "large-variation", ...
    Criterion criterion = Criterion::Combo;
    std::string overrides;  // the scene-settings changes of a path type, in words
    std::vector<StudyPlan> plans;
};

struct StudyRecord {
    SceneReference scene;
    std::string kind = "criteria";  // or "variations" (the paper's path types study)
    int paths = 0;
    std::uint64_t firstSeed = 0;
    int shardIndex = 0;
    int shardCount = 1;
    std::vector<StudyGroup> groups;
};

struct StudyOptions {
    GlobalOptions global;
    SceneOptions scene;
    int paths = 30;
    std::optional<std::uint64_t> seed;
    bool variations = false;
    std::string only;   // comma-separated group names; empty: all
    std::string shard;  // "I/K"
    std::vector<std::string> merge;
    std::string output;
};

int runStudy(const StudyOptions& options);

// study.json without the finish (what a shard writes) and back; errors name the file and field.
std::string studyRecordToJson(const StudyRecord& record);
StudyRecord studyRecordFromJson(const std::string& text, const std::string& name);

}  // namespace flypath::cli
