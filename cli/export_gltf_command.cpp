// flypath export-gltf: the planned camera as a glTF animation.
#include <optional>

#include "commands.h"
#include "common.h"
#include "flypath/assets/gltf_camera.h"
#include "flypath/pipeline/playback.h"
#include "keyframe_ref.h"

namespace flypath::cli {

namespace {

struct ExportOptions : PathCommandOptions {
    GlobalOptions global;
    std::optional<double> fps;
    std::optional<double> seconds;
    std::string size;
    bool withModel = false;
};

int runExport(const ExportOptions& options) {
    ThreadLimit threads(options.global.threads);
    const PathFile path = orFail(readPathFile(options.path));
    checkOutputFile(options.output, {".gltf", ".glb"});
    RenderSettings frames;
    frames.width = path.render.width;
    frames.height = path.render.height;
    frames.fps = options.fps.value_or(path.render.fps);
    frames.seconds = options.seconds.value_or(path.render.seconds);
    if (!options.size.empty())
        std::tie(frames.width, frames.height) = parseSize(options.size, "--size");
    // One animation key a frame, as render has frames: the same limit.
    checkedFrameCount(frames.fps, frames.seconds, "");
    const CameraAnimation animation = cameraAnimation(path, frames);
    if (options.withModel) {
        const RenderScene scene =
            buildScene(settingsForPath(path), options.allowExternalFiles, options.global.quiet);
        orFail(writeCameraGltf(options.output, animation, &scene.subject()));
    } else {
        orFail(writeCameraGltf(options.output, animation, nullptr));
    }
    return kExitSuccess;
}

void addExportOptions(CLI::App& app, ExportOptions& options) {
    app.add_option("--fps", options.fps, "Animation keys per second (default: the path's)")
        ->check(CLI::Range(1.0, 240.0));
    app.add_option("--seconds", options.seconds, "Duration (default: the path's)")
        ->check(CLI::Range(0.05, 36000.0));
    app.add_option("--size", options.size, "Frame size WxH, for the camera's aspect ratio");
    app.add_flag("--with-model", options.withModel,
                 "Embed the subject too, so the file opens as a complete scene");
}

}  // namespace

Command addExportGltfCommand(CLI::App& root) {
    return makePathCommand(root, "export-gltf",
                           "Write the planned camera as a glTF 2.0 animation (Blender, three.js)",
                           "Output FILE.gltf or FILE.glb", addExportOptions, runExport);
}

}  // namespace flypath::cli
