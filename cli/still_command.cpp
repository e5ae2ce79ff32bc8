// flypath still: one view of the scene, as a PNG or a multi-channel EXR.
#include <optional>

#include "commands.h"
#include "common.h"
#include "flypath/assets/image_io.h"
#include "keyframe_ref.h"

namespace flypath::cli {

namespace {

struct StillOptions {
    GlobalOptions global;
    SceneOptions scene;
    std::string camera;
    std::string keyframe;
    std::string output;
    std::string size = "1280x720";
    std::optional<int> spp;
    std::string sampling;
    double time = 0.0;
};

int runStill(const StillOptions& options) {
    ThreadLimit threads(options.global.threads);
    const auto [width, height] = parseSize(options.size, "--size");
    checkOutputFile(options.output, {".png", ".exr"});
    if (options.camera.empty() == options.keyframe.empty()) {
        fail(
            Error::badInput("give exactly one of --camera ANGLE,RADIUS,HEIGHT,PITCH or "
                            "--keyframe PATH.json:K"));
    }
    SceneSettings settings;
    CameraPose pose;
    if (!options.keyframe.empty()) {
        if (!options.scene.scene.empty() || !options.scene.model.empty()) {
            fail(
                Error::badInput("--keyframe takes the scene from the path file; "
                                "give no SCENE or --model"));
        }
        KeyframeView view = loadKeyframe(options.keyframe);
        settings = std::move(view.settings);
        pose = view.pose;
    } else {
        settings = resolveSceneSettings(options.scene);
        parseCameraSpec(options.camera, settings);  // a mistyped --camera fails before the build
    }
    RenderScene scene =
        buildScene(settings, options.scene.allowExternalFiles, options.global.quiet);
    if (options.keyframe.empty()) {
        pose = poseFromConfig(parseCameraSpec(options.camera, scene.settings()),
                              scene.settings().orbit, scene.settings().camera.fovDeg);
    }
    orFail(scene.setTime(options.time));
    RenderSettings frame = scene.settings().render;
    frame.width = width;
    frame.height = height;
    frame.spp = options.spp.value_or(frame.spp);
    if (!options.sampling.empty()) frame.sampling = *parseEnum<Sampling>(options.sampling);
    ImageBuffers image;
    const RenderOptions render = frameRenderOptions(frame);
    scene.render(pose, render, image);
    orFail(writeImage(options.output, image));
    return kExitSuccess;
}

void addStillOptions(CLI::App& app, StillOptions& options) {
    addSceneOptions(app, options.scene);
    app.add_option("--camera", options.camera,
                   "ANGLE,RADIUS,HEIGHT,PITCH (degrees, scene units; each may be auto; on a "
                   "footprint track the arc position in degrees and the standoff)");
    app.add_option("--keyframe", options.keyframe, "PATH.json:K, keyframe K of a planned path");
    app.add_option("-o,--output", options.output, "Output FILE.png or FILE.exr")->required();
    app.add_option("--size", options.size, "Image size WxH")->capture_default_str();
    app.add_option("--spp", options.spp,
                   "Samples per pixel: the most a pixel gets with adaptive sampling, every "
                   "pixel's with fixed (default: the scene's render.spp, 16)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--sampling", options.sampling,
                   "adaptive or fixed (default: the scene's render.sampling, adaptive)")
        ->check(CLI::IsMember({"adaptive", "fixed"}));
    app.add_option("--time", options.time, "Scene time in seconds (seaweed, bubbles, caustics)")
        ->check(CLI::Range(0.0, 1e6));
}

}  // namespace

Command addStillCommand(CLI::App& root) {
    return makeCommand(root, "still",
                       "Render one view as PNG (8-bit sRGB) or EXR "
                       "(R,G,B,A,N.X,N.Y,N.Z,Z,id,subject)",
                       addStillOptions, runStill);
}

}  // namespace flypath::cli
