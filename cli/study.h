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
#include "flypath/report/study.h"

namespace flypath::cli {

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

}  // namespace flypath::cli
