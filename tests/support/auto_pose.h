#pragma once
// The camera `--camera auto,auto,auto,auto` gives a scene (the middle of every range), and a
// small render from it.
#include "flypath/core/camera.h"
#include "flypath/core/settings.h"
#include "flypath/renderer/render_scene.h"

namespace flypath::testing {

inline CameraPose autoPose(const SceneSettings& s) {
    const DistanceRange distances = distanceRange(s.orbit);
    const CameraConfig config{0.5 * s.orbit.arcDeg, 0.5 * (distances.min + distances.max),
                              0.5 * (s.camera.heightMin + s.camera.heightMax),
                              0.5 * (s.camera.pitchMinDeg + s.camera.pitchMaxDeg)};
    return poseFromConfig(config, s.orbit, s.camera.fovDeg);
}

inline ImageBuffers renderFromAutoPose(const RenderScene& scene, int width, int height,
                                       int spp = 2) {
    RenderOptions options;
    options.width = width;
    options.height = height;
    options.spp = spp;
    ImageBuffers image;
    scene.render(autoPose(scene.settings()), options, image);
    return image;
}

}  // namespace flypath::testing
