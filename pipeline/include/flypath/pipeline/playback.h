#pragma once
// A planned path (path.json) played back: its keyframe poses, the constant-speed spline
// through them, and the pose of every video frame.
#include <cstddef>
#include <vector>

#include "flypath/assets/gltf_camera.h"
#include "flypath/assets/path_file.h"
#include "flypath/core/camera.h"
#include "flypath/core/settings.h"
#include "flypath/planner/spline.h"

namespace flypath {

// The pose of keyframe k as flown (position and direction from the file, its field of view).
CameraPose keyframePose(const PathFile& path, std::size_t k);
// The constant-speed spline through the path's keyframes.
CameraSpline splineFor(const PathFile& path);
// One pose per frame at settings.fps for settings.seconds; frame f is at u = f / (count - 1).
std::vector<CameraPose> framePoses(const PathFile& path, const RenderSettings& settings);
// The frames' poses as a camera animation, with the path's field of view and the frames' aspect.
CameraAnimation cameraAnimation(const PathFile& path, const RenderSettings& settings);
// What each of those frames aims at (the orbit centre on the ellipse): the motion limits'
// yaw is measured from it.
std::vector<glm::dvec3> frameAims(const PathFile& path, const RenderSettings& settings);

}  // namespace flypath
