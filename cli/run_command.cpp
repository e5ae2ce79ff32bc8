// flypath run: the main job. Plan, render the video and keyframe stills, export the camera,
// and write the report, all into one folder.
#include <fmt/format.h>

#include <cstdio>

#include "commands.h"
#include "common.h"
#include "flypath/assets/gltf_camera.h"
#include "flypath/assets/image_io.h"
#include "flypath/core/atomic_file.h"
#include "flypath/report/report.h"
#include "keyframe_ref.h"
#include "plan_job.h"
#include "render_job.h"

namespace flypath::cli {

namespace {

struct RunOptions {
    GlobalOptions global;
    SceneOptions scene;
    PlanOptions plan;
    std::string out;
    bool preview = false;
};

// --preview: small and short, for a quick look.
constexpr int kPreviewWidth = 480;
constexpr int kPreviewHeight = 270;
constexpr double kPreviewSeconds = 5.0;

int runRun(const RunOptions& options) {
    ThreadLimit threads(options.global.threads);
    const std::filesystem::path out(options.out);
    CreatedOutputs created;  // removed again if the scene does not load
    created.folder(out / "keyframes");
    orFail(checkWritableFolder(out / "path.json"));

    const SceneSettings settings = resolveSceneSettings(options.scene);
    RenderScene scene =
        buildScene(settings, options.scene.allowExternalFiles, options.global.quiet);
    created.keep();
    const PathFile path = planToFile(scene, referenceFor(settings), options.plan, threads.threads(),
                                     options.global.quiet);
    orFail(writePathFile(out / "path.json", path));

    FrameSettings frames = scene.settings().render;
    if (options.preview) {
        frames.width = kPreviewWidth;
        frames.height = kPreviewHeight;
        frames.seconds = kPreviewSeconds;
        frames.spp = 1;
    }

    // Keyframe stills at the video's size, at the time each keyframe is flown past.
    const CameraSpline spline = splineFor(path);
    const long frameCount = playbackFrameCount(frames.fps, frames.seconds);
    ImageBuffers image;
    for (std::size_t k = 0; k < path.keyframes.size(); ++k) {
        const long frame =
            std::lround(spline.keyframeParameter(k) * double(std::max(1L, frameCount - 1)));
        renderFrame(scene, keyframePose(path, k), frame, frames, image);
        orFail(writePng(out / "keyframes" / fmt::format("{:02}.png", k), image));
    }

    renderVideo(scene, path, frames, out / "flythrough.mp4", options.global.quiet);
    orFail(writeCameraGltf(out / "camera.gltf", cameraAnimation(path, frames), nullptr));
    orFail(scene.setTime(0.0));  // the report shows the keyframes as the planner scored them
    ReportOptions report;
    report.quiet = options.global.quiet;
    writeReportFile(scene, path, out / "report.html", report);
    if (!options.global.quiet) {
        std::fprintf(stderr,
                     "run: wrote %s (path.json, flythrough.mp4, keyframes/, camera.gltf, "
                     "report.html)\n",
                     out.string().c_str());
    }
    return kExitSuccess;
}

void addRunOptions(CLI::App& app, RunOptions& options) {
    addSceneOptions(app, options.scene);
    app.add_option("--out", options.out, "Output folder")->required();
    addPlanOptions(app, options.plan);
    app.add_flag("--preview", options.preview, "Small and short (480x270, 5 s, 1 spp)");
}

}  // namespace

Command addRunCommand(CLI::App& root) {
    return makeCommand(
        root, "run", "The main job: plan, render the video and keyframe stills, export the camera",
        addRunOptions, runRun);
}

}  // namespace flypath::cli
