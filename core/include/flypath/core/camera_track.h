#pragma once
// Camera tracks (docs/camera_track.md): the closed curves the camera flies along. A track puts a
// configuration (CameraConfig: arc position, distance out from the track's base curve, height)
// in the world and says what its view aims at; CameraTrack::pose turns the view by the yaw and
// tilts it by the pitch. EllipseTrack is the paper's orbit round the orbit centre;
// FootprintTrack runs round the subjects' footprint at a standoff and aims at the nearest
// point of the subject's long axis.
#include <memory>
#include <span>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/core/mesh.h"

namespace flypath {

struct SceneSettings;

class CameraTrack {
public:
    virtual ~CameraTrack() = default;
    // Where `config` puts the camera (world; y is config.height).
    virtual glm::dvec3 position(const CameraConfig& config) const = 0;
    // What a camera at `position` aims at before its yaw.
    virtual glm::dvec3 aim(const glm::dvec3& position) const = 0;
    // Looks from the position towards the aim (horizontally), turned counter-clockwise seen
    // from above by config.yawDeg, tilted down by config.pitchDeg; roll 0.
    CameraPose pose(const CameraConfig& config, double fovDeg) const;
};

// The paper's: x = cx + r cos(angle), z = cz + zScale r sin(angle), aiming at the centre.
class EllipseTrack final : public CameraTrack {
public:
    explicit EllipseTrack(const OrbitSettings& orbit);
    glm::dvec3 position(const CameraConfig& config) const override;
    glm::dvec3 aim(const glm::dvec3& position) const override;

private:
    glm::dvec3 centre_;
    double zScale_;
};

// The footprint's convex hull offset outward by the standoff, its corners rounded (the
// Minkowski sum with a disc of that radius): a convex loop with a continuous tangent, of
// length perimeter + 2 pi standoff, run counter-clockwise seen from above (+x right, +z up:
// the ellipse's sense) and parameterised by arc length. s = 0 is beside the middle of the long
// side, where the ray from the hull's centroid across the long axis (to the side facing +x +z)
// leaves the hull.
class FootprintTrack final : public CameraTrack {
public:
    // `hull`: convex and counter-clockwise (convexHull's output), at least one point. The axis
    // may be a single point (a compact footprint).
    FootprintTrack(std::vector<glm::dvec2> hull, glm::dvec2 axisStart, glm::dvec2 axisEnd,
                   double aimHeight);
    explicit FootprintTrack(const OrbitSettings& orbit);

    // The loop's length at `standoff`.
    double length(double standoff) const;
    // The ground point (x, z) at arc position s (a share of the loop, wrapped into [0, 1)) and
    // `standoff`; `tangent`, when given, gets the unit direction of travel there.
    glm::dvec2 ground(double s, double standoff, glm::dvec2* tangent = nullptr) const;
    // The point of the long axis nearest `ground`.
    glm::dvec2 axisPoint(const glm::dvec2& ground) const;

    // position: the ground point at s = angleDeg / 360 and standoff = radius.
    glm::dvec3 position(const CameraConfig& config) const override;
    // The nearest point of the long axis, at the aim height.
    glm::dvec3 aim(const glm::dvec3& position) const override;

private:
    // The arc length, from the start of edge 0, of the point at along `t` of edge `edge`.
    double canonicalLength(int edge, double t, double standoff) const;

    std::vector<glm::dvec2> hull_;
    std::vector<glm::dvec2> direction_;  // edge i: hull_[i] -> hull_[i + 1], unit
    std::vector<glm::dvec2> normal_;     // edge i's outward normal
    std::vector<double> edgeLength_;
    std::vector<double> turn_;  // at the end of edge i: the turn to edge i + 1's normal (rad)
    double perimeter_ = 0.0;
    int startEdge_ = 0;  // s = 0 is at startAlong_ along this edge
    double startAlong_ = 0.0;
    glm::dvec2 axisStart_, axisEnd_;
    double aimHeight_ = 0.0;
};

// The track of the orbit's shape.
std::unique_ptr<CameraTrack> makeTrack(const OrbitSettings& orbit);

// ---- Footprints.

// The convex hull of `points`, counter-clockwise from the lowest x (then z), without collinear
// or repeated points: one point for a single point, two for points on a line.
std::vector<glm::dvec2> convexHull(std::vector<glm::dvec2> points);
// The hull's area centroid (the mean of its points when it has no area).
glm::dvec2 hullCentroid(std::span<const glm::dvec2> hull);

// The hull's long axis: the centre line of its smallest-area bounding rectangle, shortened by
// half the rectangle's width at each end (a rectangle's medial axis), so a compact footprint's
// axis is its centre and a long one's runs beside its long sides.
struct LongAxis {
    glm::dvec2 start{0.0}, end{0.0};
    glm::dvec2 direction{1.0, 0.0};  // along the rectangle's long side
    double length = 0.0;             // the rectangle's long side
    double width = 0.0;              // its short side
};
LongAxis longAxis(std::span<const glm::dvec2> hull);

// Resolves a footprint track with the scene (RenderScene::fromModel, beside the orbit centre):
// unless given, the hull of all the subjects' vertices on x-z, its long axis and the subjects'
// mid height to aim at, and the standoff range from the cross-section (docs/camera_track.md):
// the nearest standoff puts the subjects' height between the upper thirds line and the bottom
// framing margin, and seen end-on their width between the side margins, at the render's aspect
// and field of view. With `fitToSubject` (a subject placed on the ground) the standoff, heights,
// deltas and clearance are all fitted so, in proportion to that standoff (docs/own_model.md
// "Scale-free surroundings"). Does nothing on an ellipse.
void resolveFootprintTrack(SceneSettings& settings, const std::vector<TriangleMesh>& meshes,
                           const Bounds& subject, bool fitToSubject, double groundHeight);

// The surroundings of a subject placed on the ground on a footprint track (docs/own_model.md
// "Scale-free surroundings"), sized by its cross-section rather than its bounding sphere, so that a
// long hull's dunes, rocks and seaweed are the size a short one's are: returns the environment's
// scale (the radius the nearest standoff stands for, over `referenceRadius`), and widens the
// seafloor and lowers its slope so that it reaches as far past the footprint, and rises as
// little along it, as the built-in scene's seafloor does past and along its wreck.
double fitFootprintSurroundings(SceneSettings& settings, const std::vector<TriangleMesh>& meshes,
                                const Bounds& subject, double referenceRadius);

}  // namespace flypath
