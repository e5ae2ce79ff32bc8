#pragma once
// Camera configurations on the orbit (README "Commands", --camera) and the poses they give.
#include <glm/glm.hpp>
#include <optional>
#include <vector>

namespace flypath {

// A point of the planner's configuration space. On a footprint track (docs/camera_track.md)
// angleDeg is the arc position in degrees of 360 and radius the standoff.
struct CameraConfig {
    double angleDeg = 0.0;  // position on the orbit
    double radius = 0.0;    // x radius of the orbit ellipse, or the standoff
    double height = 0.0;    // world y of the camera
    double pitchDeg = 0.0;  // degrees below the horizon
    double yawDeg = 0.0;    // turn from the orbit centre, counter-clockwise seen from above
};

// The track the camera flies along (camera_track.h): the paper's ellipse round the orbit
// centre, or a track round the subjects' footprint.
enum class OrbitShape { Ellipse, Footprint };

struct OrbitSettings {
    // Resolved with the scene: "ellipse" for scene files unless given, "footprint" for
    // subjects placed on the ground (--model).
    OrbitShape shape = OrbitShape::Ellipse;
    bool shapeGiven = false;
    glm::dvec3 centre{0.0};  // resolved: the subject's bounding-box centre unless given
    bool centreGiven = false;
    double radiusMin = 25.0;
    double radiusMax = 30.0;
    double radiusDelta = 1.0;
    double zScale = 0.75;  // z radius = zScale * x radius
    double arcDeg = 360.0;
    double maxHeight = 20.0;
    double minClearance = 1.5;
    // Footprint track: the standoff range (how far out from the footprint), from the subject's
    // cross-section unless given.
    double standoffMin = 0.0;
    double standoffMax = 0.0;
    double standoffDelta = 0.0;
    bool standoffMinGiven = false, standoffMaxGiven = false, standoffDeltaGiven = false;
    // Resolved from the subjects' vertices unless given: the footprint's convex hull (x, z,
    // counter-clockwise seen with +x right and +z up), its long axis (two ends) and the height
    // the view aims at.
    std::vector<glm::dvec2> footprint;
    std::vector<glm::dvec2> axis;
    double aimHeight = 0.0;
    bool aimHeightGiven = false;
};

// The planner's distance dimension (CameraConfig::radius): the x radius of the ellipse, or
// the standoff on a footprint track.
struct DistanceRange {
    double min = 0.0;
    double max = 0.0;
    double delta = 0.0;
};
DistanceRange distanceRange(const OrbitSettings& orbit);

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

// The camera's place on the orbit's track (camera_track.h) and the pose there. On the ellipse,
// x = cx + r cos(angle), z = cz + zScale r sin(angle), y = height; the view looks at the orbit
// centre (on a footprint track: at the aim point) turned by yawDeg about the world up axis,
// pitch tilts down from the horizon.
glm::dvec3 orbitPosition(const CameraConfig& config, const OrbitSettings& orbit);
CameraPose poseFromConfig(const CameraConfig& config, const OrbitSettings& orbit, double fovDeg);
// What the view of `config` aims at before its yaw: the orbit centre, or on a footprint track
// the nearest point of the subject's long axis at the aim height.
glm::dvec3 aimPoint(const CameraConfig& config, const OrbitSettings& orbit);

// The view from `position` towards `target` (horizontally), turned counter-clockwise seen from
// above by yawDeg, tilted down by pitchDeg: a unit vector.
glm::dvec3 viewDirection(const glm::dvec3& position, const glm::dvec3& target, double yawDeg,
                         double pitchDeg);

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
