#pragma once
// Reading back what a path file names: its scene, and "PATH.json:K" keyframe references.
#include <string>

#include "flypath/assets/path_file.h"
#include "flypath/core/camera.h"
#include "flypath/core/settings.h"
#include "flypath/pipeline/playback.h"

namespace flypath::cli {

// The scene a path was planned in, from path.json's `scene`.
SceneSettings settingsForPath(const PathFile& path);

struct KeyframeView {
    SceneSettings settings;
    CameraPose pose;
};

// "PATH.json:K": keyframe K of a planned path, with the scene that path was planned in.
KeyframeView loadKeyframe(const std::string& reference);

}  // namespace flypath::cli
