#pragma once
// "PATH.json:K": keyframe K of a planned path, with the scene that path was planned in.
#include <string>

#include "flypath/renderer/camera.h"
#include "flypath/renderer/scene_settings.h"

namespace flypath::cli {

struct KeyframeView {
    SceneSettings settings;
    CameraPose pose;
};

KeyframeView loadKeyframe(const std::string& reference);

}  // namespace flypath::cli
