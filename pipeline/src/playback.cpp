#include "flypath/pipeline/playback.h"

#include <utility>

namespace flypath {

CameraPose keyframePose(const PathFile& path, std::size_t k) {
    CameraPose pose = path.keyframes.at(k).pose;
    pose.fovDeg = path.fovDeg;
    return pose;
}

CameraSpline splineFor(const PathFile& path) {
    std::vector<CameraPose> keys;
    for (std::size_t k = 0; k < path.keyframes.size(); ++k) keys.push_back(keyframePose(path, k));
    return CameraSpline(std::move(keys));
}

std::vector<CameraPose> framePoses(const PathFile& path, const RenderSettings& settings) {
    std::vector<CameraPose> poses = playbackPoses(splineFor(path), settings.fps, settings.seconds);
    for (auto& pose : poses) pose.fovDeg = path.fovDeg;
    return poses;
}

CameraAnimation cameraAnimation(const PathFile& path, const RenderSettings& settings) {
    CameraAnimation animation;
    animation.poses = framePoses(path, settings);
    animation.fps = settings.fps;
    animation.fovDeg = path.fovDeg;
    animation.aspectRatio = double(settings.width) / double(settings.height);
    return animation;
}

}  // namespace flypath
