#include "flypath/core/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

#include "flypath/core/camera_track.h"

namespace flypath {

DistanceRange distanceRange(const OrbitSettings& orbit) {
    if (orbit.shape == OrbitShape::Footprint)
        return {orbit.standoffMin, orbit.standoffMax, orbit.standoffDelta};
    return {orbit.radiusMin, orbit.radiusMax, orbit.radiusDelta};
}

glm::dvec3 orbitPosition(const CameraConfig& config, const OrbitSettings& orbit) {
    return makeTrack(orbit)->position(config);
}

CameraPose poseFromConfig(const CameraConfig& config, const OrbitSettings& orbit, double fovDeg) {
    return makeTrack(orbit)->pose(config, fovDeg);
}

glm::dvec3 aimPoint(const CameraConfig& config, const OrbitSettings& orbit) {
    const std::unique_ptr<CameraTrack> track = makeTrack(orbit);
    return track->aim(track->position(config));
}

glm::dvec3 viewDirection(const glm::dvec3& position, const glm::dvec3& target, double yawDeg,
                         double pitchDeg) {
    glm::dvec2 toTarget{target.x - position.x, target.z - position.z};
    const double len = glm::length(toTarget);
    // On the target itself (radius 0) there is no yaw to derive: look along -x.
    toTarget = len > 1e-12 ? toTarget / len : glm::dvec2(-1.0, 0.0);
    if (yawDeg != 0.0) {
        const double yaw = glm::radians(yawDeg);
        // Counter-clockwise seen from above (+y): x' = x cos + z sin, z' = -x sin + z cos.
        toTarget = {toTarget.x * std::cos(yaw) + toTarget.y * std::sin(yaw),
                    -toTarget.x * std::sin(yaw) + toTarget.y * std::cos(yaw)};
    }
    const double pitch = glm::radians(pitchDeg);
    return {std::cos(pitch) * toTarget.x, -std::sin(pitch), std::cos(pitch) * toTarget.y};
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

double posePitchDeg(const CameraPose& pose) {
    const glm::dvec3 d = glm::normalize(pose.direction);
    return glm::degrees(std::asin(std::clamp(-d.y, -1.0, 1.0)));
}

double poseYawFromCentreDeg(const CameraPose& pose, const glm::dvec3& centre) {
    const glm::dvec2 view{pose.direction.x, pose.direction.z};
    const glm::dvec2 toCentre{centre.x - pose.position.x, centre.z - pose.position.z};
    if (glm::length(view) < 1e-12 || glm::length(toCentre) < 1e-12) return 0.0;
    // The angle that turns toCentre onto view, with poseFromConfig's sign.
    const double cross = toCentre.y * view.x - toCentre.x * view.y;
    const double dot = toCentre.x * view.x + toCentre.y * view.y;
    return glm::degrees(std::atan2(cross, dot));
}

std::optional<ScreenPoint> projectPoint(const CameraPose& pose, const glm::dvec3& point, int width,
                                        int height) {
    const glm::dvec3 eye = eyeFromWorld(pose) * (point - pose.position);
    if (eye.z >= -1e-9) return std::nullopt;
    const double focal = 0.5 * double(height) / std::tan(0.5 * glm::radians(pose.fovDeg));
    return ScreenPoint{0.5 * double(width) + focal * eye.x / -eye.z,
                       0.5 * double(height) - focal * eye.y / -eye.z};
}

double thirdsIntersectionDistance(const ScreenPoint& point, int width, int height) {
    const double u = point.x / double(width), v = point.y / double(height);
    double best = INFINITY;
    for (const double x : {1.0 / 3.0, 2.0 / 3.0})
        for (const double y : {1.0 / 3.0, 2.0 / 3.0})
            best = std::min(best, std::hypot(u - x, v - y));
    return best;
}

}  // namespace flypath
