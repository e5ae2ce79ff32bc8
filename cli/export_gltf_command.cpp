// flypath export-gltf: the planned camera as a glTF animation.
#include <optional>

#include "commands.h"
#include "common.h"
#include "flypath/assets/gltf_camera.h"
#include "flypath/pipeline/playback.h"
#include "flypath/pipeline/scene_loader.h"
#include "keyframe_ref.h"

namespace flypath::cli {

namespace {

struct ExportOptions : PathCommandOptions {
    GlobalOptions global;
    std::optional<double> fps;
    std::optional<double> seconds;
    std::string size;
    bool withModel = false;
    bool modelFrame = false;
};

// The model's own frame from the scene's (--model-frame), from the origin the plan recorded.
glm::dmat4 modelFrameOf(const PathFile& path, const SceneSettings& settings,
                        const std::string& pathFile) {
    if (!path.origin || settings.subjects.size() != 1) {
        fail(Error::badInput(
            pathFile +
            ": --model-frame needs a plan of one subject placed on the ground (--model or "
            "subject.place_on_ground), whose path.json records settings.origin; a scene that "
            "keeps its positions is already in its scene file's frame"));
    }
    return modelFrameFromScene(settings.subjects[0], *path.origin);
}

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
    std::optional<glm::dmat4> root;
    if (options.modelFrame || options.withModel) {
        const SceneSettings settings = settingsForPath(path);
        if (options.modelFrame) root = modelFrameOf(path, settings, options.path);
        if (options.withModel) {
            const RenderScene scene =
                buildScene(settings, options.allowExternalFiles, options.global.quiet);
            orFail(writeCameraGltf(options.output, animation, &scene.subject(),
                                   root ? &*root : nullptr));
            return kExitSuccess;
        }
    }
    orFail(writeCameraGltf(options.output, animation, nullptr, root ? &*root : nullptr));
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
    app.add_flag("--model-frame", options.modelFrame,
                 "Place the camera (and subject) in the model file's own coordinates, under a "
                 "root node, so it lines up with the original model in Blender");
}

}  // namespace

Command addExportGltfCommand(CLI::App& root) {
    return makePathCommand(root, "export-gltf",
                           "Write the planned camera as a glTF 2.0 animation (Blender, three.js)",
                           "Output FILE.gltf or FILE.glb", addExportOptions, runExport);
}

}  // namespace flypath::cli
