#pragma once
// The camera `--camera auto,auto,auto,auto` gives a scene: the middle of every range.
#include "flypath/core/camera.h"
#include "flypath/core/settings.h"

namespace flypath::testing {

inline CameraPose autoPose(const SceneSettings& s) {
    const DistanceRange distances = distanceRange(s.orbit);
    const CameraConfig config{0.5 * s.orbit.arcDeg, 0.5 * (distances.min + distances.max),
                              0.5 * (s.camera.heightMin + s.camera.heightMax),
                              0.5 * (s.camera.pitchMinDeg + s.camera.pitchMaxDeg)};
    return poseFromConfig(config, s.orbit, s.camera.fovDeg);
}

}  // namespace flypath::testing
