// flypath plan: the PRM camera planner (the paper's Algorithm 1) writing path.json.
#include "commands.h"
#include "common.h"
#include "flypath/assets/path_file.h"
#include "plan_job.h"

namespace flypath::cli {

namespace {

struct PlanCommandOptions {
    GlobalOptions global;
    SceneOptions scene;
    PlanOptions plan;
    std::string output;
};

int runPlan(const PlanCommandOptions& options) {
    ThreadLimit threads(options.global.threads);
    checkOutputFile(options.output, {});
    const SceneSettings settings = resolveSceneSettings(options.scene);
    RenderScene scene =
        buildScene(settings, options.scene.allowExternalFiles, options.global.quiet);
    const PathFile planned = planToFile(scene, referenceFor(settings), options.plan,
                                        threads.threads(), options.global.quiet);
    orFail(writePathFile(options.output, planned));
    return kExitSuccess;
}

void addPlanOptions(CLI::App& app, PlanCommandOptions& options) {
    addSceneOptions(app, options.scene);
    app.add_option("-o,--output", options.output, "Output PATH.json")->required();
    addPlanOptions(app, options.plan);
}

}  // namespace

Command addPlanCommand(CLI::App& root) {
    return makeCommand(root, "plan", "Plan camera keyframes around the subject (PRM)",
                       addPlanOptions, runPlan);
}

}  // namespace flypath::cli
