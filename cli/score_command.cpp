// flypath score: one view's scores as JSON, and an overlay that shows why.
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "flypath/assets/image_io.h"
#include "flypath/pipeline/evaluate.h"
#include "flypath/scoring/evaluation.h"
#include "flypath/scoring/overlay.h"
#include "flypath/scoring/scores.h"

namespace flypath::cli {

namespace {

struct ScoreOptions {
    GlobalOptions global;
    SceneOptions scene;
    std::string camera;
    std::string overlay;
    std::string detector;
    std::string criterion;
};

int runScore(const ScoreOptions& options) {
    ThreadLimit threads(options.global.threads);
    if (!options.overlay.empty()) checkOutputFile(options.overlay, {".png"});
    SceneSettings settings = resolveSceneSettings(options.scene);
    parseCameraSpec(options.camera, settings);  // a mistyped --camera fails before the build
    if (!options.detector.empty())
        settings.evaluation.subjectDetector = *parseEnum<Detector>(options.detector);
    RenderScene scene =
        buildScene(settings, options.scene.allowExternalFiles, options.global.quiet);
    const SceneSettings& resolved = scene.settings();
    const Criterion criterion = options.criterion.empty()
                                    ? resolved.planner.criterion
                                    : *parseEnum<Criterion>(options.criterion);
    const CameraConfig config = parseCameraSpec(options.camera, resolved);

    const ViewEvaluator evaluator(scene, criterion);
    ImageBuffers view;
    const Evaluation evaluation = evaluator.evaluateOne(config, view);
    const ViewScores& scores = evaluation.scores;
    nlohmann::ordered_json out;
    out["thirds_error"] = scores.thirdsError;
    out["normals_fraction"] = scores.normalsFraction;
    out["weight"] = scores.weight;
    out["framing_penalty"] = scores.framingPenalty;
    out["quality"] = evaluation.quality;
    out["detector"] = detectorName(evaluator.scoring().detector);
    out["bbox"] = {scores.bbox.x, scores.bbox.y, scores.bbox.width, scores.bbox.height};
    out["subject_pixels"] = scores.subjectPixels;
    out["criterion"] = criterionName(criterion);
    out["valid"] = evaluation.valid;
    out["clearance"] = evaluation.clearance;
    out["size"] = {resolved.evaluation.width, resolved.evaluation.height};
    out["camera"] = {config.angleDeg, config.radius, config.height, config.pitchDeg};
    // Per subject (docs/sites.md "Several subjects"): one entry each; one subject is the whole.
    nlohmann::ordered_json subjects = nlohmann::ordered_json::array();
    const double pixels = double(std::max<std::size_t>(1, view.pixelCount()));
    for (std::size_t i = 0; i < resolved.subjects.size(); ++i) {
        const bool several = i < scores.subjects.size();
        subjects.push_back(
            {{"name", resolved.subjects[i].name},
             {"pixels", several ? scores.subjects[i].pixels : scores.subjectPixels},
             {"pixels_fraction",
              several ? scores.subjects[i].pixelsFraction : double(scores.subjectPixels) / pixels},
             {"thirds_error", several ? scores.subjects[i].thirdsError : scores.thirdsError},
             {"seen", several ? scores.subjects[i].seen : scores.subjectSeen}});
    }
    out["subjects"] = std::move(subjects);
    out["coverage"] = scores.coverage;
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < scores.points.size() && i < resolved.pointsOfInterest.size(); ++i) {
        points.push_back({{"name", resolved.pointsOfInterest[i].name},
                          {"visible", scores.points[i].visible},
                          {"thirds_distance", scores.points[i].thirdsDistance},
                          {"framed", scores.points[i].framed}});
    }
    out["points_of_interest"] = std::move(points);

    if (!options.overlay.empty()) {
        // The overlay shows the view in colour, whatever the detector needed.
        RenderOptions render = evaluator.renderOptions();
        render.shade = true;
        render.subjectOnly = false;  // and in full
        render.parallel = true;
        ImageBuffers shaded;
        scene.render(poseFromConfig(config, resolved.orbit, resolved.camera.fovDeg), render,
                     shaded);
        const Rgb8Image overlay = drawOverlay(shaded, scores, evaluator.scoring());
        orFail(writePngRgb8(options.overlay, overlay.width, overlay.height, overlay.rgb.data()));
    }
    std::cout << out.dump() << "\n";
    return kExitSuccess;
}

void addScoreOptions(CLI::App& app, ScoreOptions& options) {
    addSceneOptions(app, options.scene);
    app.add_option("--camera", options.camera,
                   "ANGLE,RADIUS,HEIGHT,PITCH (degrees, scene units; each may be auto; on a "
                   "footprint track the arc position in degrees and the standoff)")
        ->required();
    app.add_option("--overlay", options.overlay,
                   "Also write FILE.png: the view with bounding box, thirds lines, facing pixels");
    app.add_option("--detector", options.detector, "Subject detector (default: the scene's)")
        ->check(CLI::IsMember(enumNameList<Detector>()));
    app.add_option("--criterion", options.criterion, "Which score is the quality")
        ->check(CLI::IsMember(enumNameList<Criterion>()));
}

}  // namespace

Command addScoreCommand(CLI::App& root) {
    return makeCommand(root, "score",
                       "Score one view (rule of thirds, camera-facing normals) and print JSON",
                       addScoreOptions, runScore);
}

}  // namespace flypath::cli
