#pragma once
// The production wiring: a RenderScene and a ViewEvaluator plugged into the planner, then the
// playback check (clearance at every frame, with repair; per-frame thirds error). This is what
// `flypath plan` and `flypath run` call; everything else in the planner is rendering-free.
#include "flypath/assets/path_file.h"
#include "flypath/planner/plan.h"
#include "flypath/planner/spline.h"
#include "flypath/renderer/render_scene.h"

namespace flypath {

struct PlanRequest {
    PlannerSettings planner;  // the scene's, with command-line overrides applied
    Criterion criterion = Criterion::Combo;
    int bestOf = 1;
    // Per-frame thirds error over every playback frame, rendered small because it is only
    // reported. Height 0: the render's aspect at framingWidth (heightForRenderAspect).
    bool checkFraming = true;
    int framingWidth = kFramingCheckWidth;
    int framingHeight = 0;
    PrmOptions options;
    PlaybackSettings playback;  // fps/seconds/min_clearance/max_height from the scene by from()

    // Planner, criterion (planner.criterion) and playback from the scene.
    static PlanRequest from(const SceneSettings& settings);
};

struct ScenePlan {
    PlannedPath path;       // keyframes after the clearance repair, re-evaluated where raised
    PathPlayback playback;  // for path.json
};

// Plans (best of request.bestOf seeds), then checks and if needed repairs the playback.
// Errors: bad settings (Error::badInput), no valid root, evaluation limit, or a playback the
// repair cannot clear (Error::runtime). The result depends on the scene, request and seed only.
Expected<ScenePlan> planScene(const RenderScene& scene, const PlanRequest& request,
                              const PlanCallbacks& callbacks = {});

// The thirds error of every pose, each rendered width x height the way the criterion's
// evaluations are (the playback framing check, and the report's chart of it). Parallel over
// the poses; the result does not depend on the thread count.
std::vector<double> frameThirdsErrors(const RenderScene& scene, Criterion criterion,
                                      const std::vector<CameraPose>& poses, int width, int height);

// Assembles the file contents from a plan (keyframes possibly raised by the playback repair,
// with their evaluations) and the scene's settings.
PathFile makePathFile(const PlannedPath& plan, const SceneSettings& settings,
                      const SceneReference& scene, const PathPlayback& playback);

// path.json contents for a scene plan (timing left for the caller to fill in).
PathFile makePathFile(const ScenePlan& plan, const RenderScene& scene,
                      const SceneReference& reference, const PlanRequest& request);

}  // namespace flypath
