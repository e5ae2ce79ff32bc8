#include "flypath/core/camera.h"

#include <cmath>
#include <glm/gtc/constants.hpp>

namespace flypath {

glm::dvec3 orbitPosition(const CameraConfig& config, const OrbitSettings& orbit) {
    const double angle = glm::radians(config.angleDeg);
    return {orbit.centre.x + config.radius * std::cos(angle), config.height,
            orbit.centre.z + orbit.zScale * config.radius * std::sin(angle)};
}

CameraPose poseFromConfig(const CameraConfig& config, const OrbitSettings& orbit, double fovDeg) {
    CameraPose pose;
    pose.position = orbitPosition(config, orbit);
    glm::dvec2 toCentre{orbit.centre.x - pose.position.x, orbit.centre.z - pose.position.z};
    const double len = glm::length(toCentre);
    // On the centre itself (radius 0) there is no yaw to derive: look along -x.
    toCentre = len > 1e-12 ? toCentre / len : glm::dvec2(-1.0, 0.0);
    const double pitch = glm::radians(config.pitchDeg);
    pose.direction = {std::cos(pitch) * toCentre.x, -std::sin(pitch), std::cos(pitch) * toCentre.y};
    pose.up = {0.0, 1.0, 0.0};
    pose.fovDeg = fovDeg;
    return pose;
}

glm::dmat3 eyeFromWorld(const CameraPose& pose) {
    const glm::dvec3 back = -glm::normalize(pose.direction);
    glm::dvec3 right = glm::cross(pose.up, back);
    if (glm::length(right) < 1e-9) {
        // Looking straight up or down: any right vector perpendicular to the view will do.
        right = glm::cross(glm::dvec3(0.0, 0.0, 1.0), back);
    }
    right = glm::normalize(right);
    const glm::dvec3 up = glm::cross(back, right);
    // GLM is column-major: build worldFromEye from columns, then transpose.
    return glm::transpose(glm::dmat3(right, up, back));
}

}  // namespace flypath
