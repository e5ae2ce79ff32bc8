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
    if (path.orbit.shape == OrbitShape::Ellipse) return CameraSpline(std::move(keys));
    std::vector<glm::dvec3> aims;
    for (const PathKeyframe& key : path.keyframes)
        aims.push_back(key.aim.value_or(path.orbit.centre));
    return CameraSpline(std::move(keys), std::move(aims));
}

std::vector<glm::dvec3> frameAims(const PathFile& path, const RenderSettings& settings) {
    return playbackAims(splineFor(path), settings.fps, settings.seconds, path.orbit.centre);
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
