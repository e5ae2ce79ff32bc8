// flypath study: the paper's comparisons (its Table 2) on any scene.
#include "commands.h"
#include "common.h"
#include "study.h"

namespace flypath::cli {

namespace {

void addStudyOptions(CLI::App& app, StudyOptions& options) {
    addSceneOptions(app, options.scene);
    app.add_option("--paths", options.paths, "Paths planned per criterion (the paper: 30)")
        ->check(CLI::Range(1, 100000));
    app.add_option("--seed", options.seed,
                   "First seed; paths use seed..seed+N-1 (default: the scene's planner.seed)");
    app.add_flag("--variations", options.variations,
                 "The paper's path types study instead (combo criterion): large-variation, "
                 "many-nodes, small-variation, circular, largely-elliptical");
    app.add_option("--only", options.only,
                   "Comma-separated subset of the criteria (or, with --variations, path types)");
    app.add_option("--shard", options.shard,
                   "I/K: plan only the seeds with index i % K == I and write a partial "
                   "study.json; combine the K folders with --merge");
    app.add_option("--merge", options.merge,
                   "Merge shard folders (or their study.json files) into the full study")
        ->expected(1, -1);
    app.add_option("-o,--output", options.output, "Output folder")->required();
}

}  // namespace

Command addStudyCommand(CLI::App& root) {
    return makeCommand(
        root, "study",
        "The paper's comparisons: best of N paths per criterion (or path type), re-scored, as a "
        "table, study.json, contact sheets and study.html",
        addStudyOptions, runStudy);
}

}  // namespace flypath::cli
