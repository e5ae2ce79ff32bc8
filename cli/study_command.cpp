// flypath study: the paper's comparisons (its Table 2) on any scene. The planning, finishing and
// merging are the report module's (report/study_plan.h, report/study_merge.h); this is the
// command line and the wiring.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "common.h"
#include "flypath/core/atomic_file.h"
#include "flypath/report/study_merge.h"
#include "flypath/report/study_plan.h"
#include "interrupt.h"
#include "plan_job.h"

namespace flypath::cli {

namespace {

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

// The command's scenes (its model limits, quiet loads) and progress bars, lent to the study.
class StudyWiring {
public:
    explicit StudyWiring(const StudyOptions& options) {
        // The failure comes back as a value: no exception crosses the report module.
        hooks.buildScene = [&options](const SceneSettings& settings,
                                      bool printModelWarnings) -> Expected<RenderScene> {
            try {
                return buildScene(settings, options.scene.allowExternalFiles, true,
                                  printModelWarnings);
            } catch (const CommandError& failure) {
                return failure.error;
            }
        };
        hooks.startStage = [this, quiet = options.global.quiet](const std::string& label,
                                                                long total) {
            progress_.emplace(label, total, quiet);
        };
        hooks.updateStage = [this](long done, const std::string& detail) {
            progress_->update(done, detail);
        };
        hooks.finishStage = [this](const std::string& summary) { progress_->finish(summary); };
        hooks.stop = [] { return interrupted(); };
    }
    StudyWiring(const StudyWiring&) = delete;
    StudyWiring& operator=(const StudyWiring&) = delete;

    StudyHooks hooks;

private:
    std::optional<Progress> progress_;
};

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int mergeStudy(const StudyOptions& options, const StudyWiring& wiring, int threads) {
    if (!options.scene.scene.empty() || !options.scene.model.empty())
        fail(
            Error::badInput("--merge: the scene comes from the shards' study.json; give no "
                            "SCENE or --model"));
    const StudyRecord record = orFail(mergeStudyShards(options.merge));
    const SceneSettings base = orFail(settingsForReference(record.scene));
    StudyTiming timing{0.0, threads};
    for (const StudyGroup& group : record.groups)
        for (const StudyPlan& plan : group.plans) timing.planningSeconds += plan.seconds;
    std::cout << orFail(finishStudy(record, base, options.output, timing, wiring.hooks))
              << std::flush;
    return kExitSuccess;
}

int runStudy(const StudyOptions& options) {
    ThreadLimit threads(options.global.threads);
    const std::filesystem::path out(options.output);
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec)
        fail(Error::badInput(out.string() + ": cannot create the output folder (" + ec.message() +
                             ")"));
    orFail(checkWritableFolder(out / "study.json"));
    const auto start = std::chrono::steady_clock::now();
    const StudyWiring wiring(options);
    if (!options.merge.empty()) return mergeStudy(options, wiring, threads.threads());

    if (options.paths < 1) fail(Error::badInput("--paths: expected a count >= 1"));
    const SceneSettings base = resolveSceneSettings(options.scene);
    if (options.variations && !options.scene.model.empty())
        fail(
            Error::badInput("--variations needs a SCENE file: with --model the orbit and deltas "
                            "are fitted to the model, so the path types cannot change them"));
    StudyRecord record;
    record.scene = referenceFor(base);
    record.kind = options.variations ? "variations" : "criteria";
    record.paths = options.paths;
    record.firstSeed = options.seed.value_or(base.planner.seed);
    if (!options.shard.empty())
        std::tie(record.shardIndex, record.shardCount) = parseShard(options.shard);
    record.groups = orFail(studyGroups(options.variations, options.only));

    orFail(planStudySeeds(record, base, wiring.hooks));
    throwIfInterrupted("no study files were written");
    const StudyTiming timing{secondsSince(start), threads.threads()};
    if (record.shardCount > 1) {
        orFail(writeFileAtomically(out / "study.json", studyRecordToJson(record)));
        if (!options.global.quiet)
            std::fprintf(stderr,
                         "study: shard %d/%d written to %s; when every shard is done, merge "
                         "them with: flypath study --merge DIR1 DIR2 ... -o DIR\n",
                         record.shardIndex, record.shardCount, (out / "study.json").c_str());
        return kExitSuccess;
    }
    std::cout << orFail(finishStudy(record, base, out, timing, wiring.hooks)) << std::flush;
    if (!options.global.quiet)
        std::fprintf(stderr, "study: wrote %s (study.json, study.html, contact sheets) in %.1fs\n",
                     out.string().c_str(), secondsSince(start));
    return kExitSuccess;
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
