#include "plan_job.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string_view>

#include "common.h"
#include "flypath/pipeline/plan_scene.h"
#include "interrupt.h"

namespace flypath::cli {

namespace {

// Digits only, within 64 bits: CLI11's strtoull would quietly wrap "-3" to 2^64-3 and clamp
// larger numbers.
const CLI::Validator kSeedValidator(
    [](std::string& text) {
        constexpr std::string_view kMax = "18446744073709551615";
        const bool digits = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
            return c >= '0' && c <= '9';
        });
        const bool fits = text.size() < kMax.size() || (text.size() == kMax.size() && text <= kMax);
        return digits && fits ? std::string()
                              : "'" + text + "' is not a whole number 0.." + std::string(kMax);
    },
    "UINT64");

}  // namespace

void addPlanOptions(CLI::App& app, PlanOptions& options) {
    app.add_option("--criterion", options.criterion, "Viewpoint criterion or baseline")
        ->check(CLI::IsMember(enumNameList<Criterion>()));
    app.add_option("--seed", options.seed, "Random seed (default: the scene's planner.seed)")
        ->check(kSeedValidator);
    app.add_option("--nodes", options.nodes, "Keyframes on the path")->check(CLI::Range(2, 1000));
    app.add_option("--best-of", options.bestOf,
                   "Plan N paths (seeds seed..seed+N-1), keep the best")
        ->check(CLI::Range(1, 10000));
    app.add_option("--batch", options.batch, "Expansions evaluated together per round")
        ->check(CLI::Range(1, 4096));
}

PathFile planToFile(const RenderScene& scene, const SceneReference& reference,
                    const PlanOptions& options, int threads, bool quiet) {
    PlanRequest request = PlanRequest::from(scene.settings());
    if (!options.criterion.empty()) request.criterion = *parseCriterion(options.criterion);
    if (options.seed) request.planner.seed = *options.seed;
    if (options.nodes) request.planner.nodes = *options.nodes;
    if (options.batch) request.planner.batch = *options.batch;
    request.bestOf = options.bestOf;

    Progress progress("plan", std::max<long>(1, long(request.planner.nodes - 1) * request.bestOf),
                      quiet);
    const auto start = std::chrono::steady_clock::now();
    PlanCallbacks callbacks;
    callbacks.progress = [&](const PlanProgress& p) {
        // Called on this thread between rounds, so the exception leaves the planner cleanly.
        throwIfInterrupted("no path was written");
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const std::string detail =
            fmt::format("path {}/{}, {} nodes, depth {}, best {:.3f}, {:.0f} eval/s", p.plan + 1,
                        p.plans, p.roadmapNodes, p.depthReached, p.bestQuality,
                        elapsed > 0 ? double(p.evaluations) / elapsed : 0.0);
        progress.update(long(p.plan) * (request.planner.nodes - 1) + p.depthReached, detail);
    };
    ScenePlan plan = orFail(planScene(scene, request, callbacks));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    PathFile file = makePathFile(plan, scene, reference, request);
    file.seconds = seconds;
    file.threads = threads;
    progress.finish(fmt::format("{} keyframes, average quality {:.4f}, roadmap {} nodes",
                                file.keyframes.size(), file.averageQuality, file.roadmapNodes));
    // Points the scene did not let the planner frame often enough: a warning, even with
    // --quiet, as model warnings are.
    for (std::size_t p = 0; p < file.points.size(); ++p) {
        long framed = 0;
        for (const PathKeyframe& key : file.keyframes)
            framed += p < key.points.size() && key.points[p].framed ? 1 : 0;
        if (framed < file.points[p].minKeyframes) {
            std::fprintf(stderr,
                         "flypath plan: warning: point of interest \"%s\" is framed in %ld of "
                         "the %d keyframes it asks for (hidden or out of reach from the rest "
                         "of the orbit)\n",
                         file.points[p].name.c_str(), framed, file.points[p].minKeyframes);
        }
    }
    return file;
}

SceneReference referenceFor(const SceneSettings& settings) {
    SceneReference reference;
    if (settings.file.empty()) {
        reference.model = settings.subjects.front().model;
        reference.environment = settings.environment;
        reference.up = settings.subjects.front().up;
        reference.lighting = settings.subjects.front().lighting;
    } else {
        reference.sceneFile = settings.file;
    }
    return reference;
}

}  // namespace flypath::cli
