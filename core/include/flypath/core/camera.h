#pragma once
// Camera configurations on the orbit (README "Commands", --camera) and the poses they give.
#include <glm/glm.hpp>
#include <optional>

namespace flypath {

// A point of the planner's configuration space.
struct CameraConfig {
    double angleDeg = 0.0;  // position on the orbit
    double radius = 0.0;    // x radius of the orbit ellipse
    double height = 0.0;    // world y of the camera
    double pitchDeg = 0.0;  // degrees below the horizon
    double yawDeg = 0.0;    // turn from the orbit centre, counter-clockwise seen from above
};

struct OrbitSettings {
    glm::dvec3 centre{0.0};  // resolved: the subject's bounding-box centre unless given
    bool centreGiven = false;
    double radiusMin = 25.0;
    double radiusMax = 30.0;
    double radiusDelta = 1.0;
    double zScale = 0.75;  // z radius = zScale * x radius
    double arcDeg = 360.0;
    double maxHeight = 20.0;
    double minClearance = 1.5;
};

// Where a camera is and where it looks. `up` is the world up hint (0,1,0); the camera's own up
// vector is derived from it so roll is 0.
struct CameraPose {
    glm::dvec3 position{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fovDeg = 50.0;  // vertical field of view
};

// A rectangle in pixel coordinates (x right, y down, the image spans [0, width] x [0, height]),
// not clipped to the image: where the subject's bounding boxes project. Unbounded when part of
// the subject lies beside or behind the camera, where the projection has no finite extent.
struct ScreenRect {
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
    bool bounded = true;
    bool empty() const { return bounded && !(x1 > x0 && y1 > y0); }
};

// x = cx + r cos(angle), z = cz + zScale r sin(angle), y = height; the view looks at the orbit
// centre turned by yawDeg about the world up axis, pitch tilts down from the horizon.
glm::dvec3 orbitPosition(const CameraConfig& config, const OrbitSettings& orbit);
CameraPose poseFromConfig(const CameraConfig& config, const OrbitSettings& orbit, double fovDeg);

// The camera frame: rows are right, up and back (+z points away from the view direction), so
// eyeFromWorld * (p - position) gives eye-space coordinates with the camera looking down -z.
glm::dmat3 eyeFromWorld(const CameraPose& pose);

// A pose's pitch (degrees below the horizon) and its yaw relative to the direction towards
// `centre` (degrees, as CameraConfig::yawDeg): what the motion limits measure on played frames.
double posePitchDeg(const CameraPose& pose);
double poseYawFromCentreDeg(const CameraPose& pose, const glm::dvec3& centre);

// Where `point` projects in a width x height view (pixels, y down); nullopt behind the camera.
struct ScreenPoint {
    double x = 0.0, y = 0.0;
};
std::optional<ScreenPoint> projectPoint(const CameraPose& pose, const glm::dvec3& point, int width,
                                        int height);
// The distance from (x/width, y/height) to the nearest of the four thirds intersections, in
// those normalized units.
double thirdsIntersectionDistance(const ScreenPoint& point, int width, int height);

}  // namespace flypath
