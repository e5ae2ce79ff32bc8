#include "flypath/core/camera_track.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

#include "flypath/core/settings.h"
#include "support/test_meshes.h"

namespace flypath {
namespace {

using testing::boxCorners;

Bounds cornerBounds(const TriangleMesh& mesh) {
    Bounds bounds;
    for (const glm::vec3& p : mesh.positions) bounds.extend(p);
    return bounds;
}

constexpr double kPi = glm::pi<double>();

// The distance from p to the convex polygon `hull` (0 inside).
double distanceToHull(const std::vector<glm::dvec2>& hull, const glm::dvec2& p) {
    double best = INFINITY;
    bool inside = true;
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const glm::dvec2 a = hull[i], b = hull[(i + 1) % hull.size()];
        const glm::dvec2 ab = b - a;
        const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
        best = std::min(best, glm::length(p - (a + t * ab)));
        inside = inside && (ab.x * (p.y - a.y) - ab.y * (p.x - a.x)) >= 0.0;
    }
    return inside ? 0.0 : best;
}

// A 10 x 4 rectangle centred on the origin, long along x, with points inside and repeated.
std::vector<glm::dvec2> rectanglePoints() {
    return {{-5, -2}, {5, -2}, {5, 2}, {-5, 2}, {0, 0}, {1, 1}, {5, 2}, {-5, 0}, {2, -2}};
}

OrbitSettings footprintOrbit(const std::vector<glm::dvec2>& points, double aimHeight) {
    OrbitSettings orbit;
    orbit.shape = OrbitShape::Footprint;
    orbit.footprint = convexHull(points);
    const LongAxis axis = longAxis(orbit.footprint);
    orbit.axis = {axis.start, axis.end};
    orbit.aimHeight = aimHeight;
    return orbit;
}

// Walks the loop at `standoff` in small steps: every point is `standoff` from the hull, equal
// steps of s are equal distances (arc length), and the tangent turns smoothly.
void expectSmoothLoop(const FootprintTrack& track, const std::vector<glm::dvec2>& hull,
                      double standoff) {
    constexpr int kSteps = 4000;
    const double step = track.length(standoff) / kSteps;
    glm::dvec2 previousTangent;
    glm::dvec2 previous = track.ground(0.0, standoff, &previousTangent);
    for (int i = 1; i <= kSteps; ++i) {
        glm::dvec2 tangent;
        const glm::dvec2 p = track.ground(double(i) / kSteps, standoff, &tangent);
        EXPECT_NEAR(distanceToHull(hull, p), standoff, 1e-9) << "step " << i;
        // A chord of an arc of radius `standoff` is a little shorter than the arc.
        EXPECT_NEAR(glm::length(p - previous), step, step * step / standoff) << "step " << i;
        EXPECT_NEAR(glm::length(tangent), 1.0, 1e-12);
        // The tangent turns by at most step / standoff between samples: no corners.
        const double turn = std::acos(std::clamp(glm::dot(tangent, previousTangent), -1.0, 1.0));
        EXPECT_LE(turn, step / standoff + 1e-9) << "step " << i;
        // Counter-clockwise: the tangent turns left (or not at all).
        const double cross = previousTangent.x * tangent.y - previousTangent.y * tangent.x;
        EXPECT_GE(cross, -1e-12) << "step " << i;
        // The direction of travel is along the chord just flown.
        EXPECT_GT(glm::dot(tangent, p - previous), 0.0);
        previous = p;
        previousTangent = tangent;
    }
}

TEST(ConvexHull, KeepsTheCornersCounterClockwiseWithoutRepeatsOrCollinearPoints) {
    const std::vector<glm::dvec2> hull = convexHull(rectanglePoints());
    ASSERT_EQ(hull.size(), 4u);
    EXPECT_EQ(hull[0], glm::dvec2(-5, -2));
    EXPECT_EQ(hull[1], glm::dvec2(5, -2));
    EXPECT_EQ(hull[2], glm::dvec2(5, 2));
    EXPECT_EQ(hull[3], glm::dvec2(-5, 2));
    EXPECT_EQ(convexHull({{1, 1}, {1, 1}}).size(), 1u);
    EXPECT_EQ(convexHull({{0, 0}, {1, 1}, {3, 3}, {2, 2}}).size(), 2u);
    EXPECT_TRUE(convexHull({}).empty());
}

TEST(ConvexHull, ManyPointsInsideAreFilteredWithoutChangingTheHull) {
    std::vector<glm::dvec2> points;
    for (int i = 0; i < 20000; ++i) {
        const double a = 0.001 * i * 7.0, r = 1.9 * std::fmod(0.618 * i, 1.0);
        points.push_back({r * std::cos(a), r * std::sin(a)});
    }
    for (const glm::dvec2& corner : rectanglePoints()) points.push_back(corner);
    EXPECT_EQ(convexHull(points), convexHull(rectanglePoints()));
}

TEST(LongAxis, IsTheMedialSegmentOfTheSmallestRectangle) {
    const LongAxis axis = longAxis(convexHull(rectanglePoints()));
    EXPECT_NEAR(axis.length, 10.0, 1e-12);
    EXPECT_NEAR(axis.width, 4.0, 1e-12);
    EXPECT_NEAR(axis.start.x, -3.0, 1e-12);
    EXPECT_NEAR(axis.end.x, 3.0, 1e-12);
    EXPECT_NEAR(axis.start.y, 0.0, 1e-12);
    // Turned 30 degrees, the axis turns with it.
    std::vector<glm::dvec2> turned;
    const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
    for (const glm::dvec2& p : rectanglePoints())
        turned.push_back({c * p.x - s * p.y, s * p.x + c * p.y});
    const LongAxis tilted = longAxis(convexHull(turned));
    EXPECT_NEAR(tilted.length, 10.0, 1e-9);
    EXPECT_NEAR(tilted.width, 4.0, 1e-9);
    EXPECT_NEAR(tilted.direction.x, c, 1e-9);
    EXPECT_NEAR(tilted.direction.y, s, 1e-9);
    EXPECT_NEAR(glm::length(tilted.end - tilted.start), 6.0, 1e-9);
    // A square's axis is its centre.
    const LongAxis square = longAxis(convexHull({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}));
    EXPECT_NEAR(glm::length(square.end - square.start), 0.0, 1e-12);
}

TEST(FootprintTrack, RectangleLoopHasTheKnownLengthPointsAndTangents) {
    const OrbitSettings orbit = footprintOrbit(rectanglePoints(), 1.0);
    const FootprintTrack track(orbit);
    const double d = 2.0;
    const double total = 28.0 + 2.0 * kPi * d;
    EXPECT_NEAR(track.length(d), total, 1e-12);
    // s = 0 is beside the middle of a long side (+z: the axis runs along x), heading -x.
    glm::dvec2 tangent;
    const glm::dvec2 start = track.ground(0.0, d, &tangent);
    EXPECT_NEAR(start.x, 0.0, 1e-12);
    EXPECT_NEAR(start.y, 4.0, 1e-12);
    EXPECT_NEAR(tangent.x, -1.0, 1e-12);
    // 5 along: the end of the long side; a quarter circle (pi d / 2) on: beside the short side.
    const glm::dvec2 corner = track.ground(5.0 / total, d);
    EXPECT_NEAR(corner.x, -5.0, 1e-9);
    EXPECT_NEAR(corner.y, 4.0, 1e-9);
    const glm::dvec2 side = track.ground((5.0 + 0.5 * kPi * d) / total, d, &tangent);
    EXPECT_NEAR(side.x, -7.0, 1e-9);
    EXPECT_NEAR(side.y, 2.0, 1e-9);
    EXPECT_NEAR(tangent.y, -1.0, 1e-9);
    // Half way round: the middle of the other long side; s wraps.
    const glm::dvec2 half = track.ground(0.5, d);
    EXPECT_NEAR(half.x, 0.0, 1e-9);
    EXPECT_NEAR(half.y, -4.0, 1e-9);
    EXPECT_EQ(track.ground(1.0, d), track.ground(0.0, d));
    EXPECT_NEAR(track.ground(1.25, d).x, track.ground(0.25, d).x, 1e-12);
    expectSmoothLoop(track, orbit.footprint, d);
    expectSmoothLoop(track, orbit.footprint, 0.5);
}

TEST(FootprintTrack, LShapedPairOfSubjectsRunsRoundTheirJointHull) {
    // Two boxes, a 10 x 2 bar along x and a 2 x 8 bar along z, meeting in an L: the footprint
    // of both is the pentagon (0,0) (10,0) (10,2) (2,8) (0,8).
    const auto box = [](glm::vec3 lo, glm::vec3 hi, int subject) {
        TriangleMesh mesh = boxCorners(lo, hi);
        mesh.triangles.push_back({0, 1, 2});
        mesh.subject = subject;
        return mesh;
    };
    const std::vector<TriangleMesh> meshes{box({0, 0, 0}, {10, 3, 2}, 0),
                                           box({0, 0, 0}, {2, 3, 8}, 1)};
    SceneSettings settings;
    settings.orbit.shape = OrbitShape::Footprint;
    Bounds bounds;
    for (const TriangleMesh& mesh : meshes)
        for (const glm::vec3& p : mesh.positions) bounds.extend(p);
    resolveFootprintTrack(settings, meshes, bounds, false, 0.0);
    const std::vector<glm::dvec2> expected{{0, 0}, {10, 0}, {10, 2}, {2, 8}, {0, 8}};
    EXPECT_EQ(settings.orbit.footprint, expected);
    EXPECT_DOUBLE_EQ(settings.orbit.aimHeight, 1.5);
    const FootprintTrack track(settings.orbit);
    const double d = settings.orbit.standoffMin;
    EXPECT_NEAR(track.length(d), 32.0 + 2.0 * kPi * d, 1e-9);
    expectSmoothLoop(track, expected, d);
    expectSmoothLoop(track, expected, settings.orbit.standoffMax);
}

TEST(FootprintTrack, AimsAtTheNearestPointOfTheLongAxisAtTheAimHeight) {
    const OrbitSettings orbit = footprintOrbit(rectanglePoints(), 1.5);
    const FootprintTrack track(orbit);
    const glm::dvec3 beside = track.aim({1.0, 9.0, 4.0});
    EXPECT_NEAR(beside.x, 1.0, 1e-12);
    EXPECT_NEAR(beside.y, 1.5, 1e-12);
    EXPECT_NEAR(beside.z, 0.0, 1e-12);
    const glm::dvec3 end = track.aim({-7.0, 9.0, 2.0});  // past the axis' end: its end
    EXPECT_NEAR(end.x, -3.0, 1e-12);
    EXPECT_NEAR(end.z, 0.0, 1e-12);
    // The pose looks from its place on the track towards that aim, pitched down, with yaw
    // turning it counter-clockwise seen from above.
    const CameraConfig config{0.0, 2.0, 5.0, 30.0};
    const CameraPose pose = poseFromConfig(config, orbit, 50.0);
    EXPECT_NEAR(pose.position.x, 0.0, 1e-12);
    EXPECT_NEAR(pose.position.y, 5.0, 1e-12);
    EXPECT_NEAR(pose.position.z, 4.0, 1e-12);
    EXPECT_NEAR(pose.direction.x, 0.0, 1e-12);
    EXPECT_NEAR(pose.direction.y, -0.5, 1e-12);
    EXPECT_NEAR(pose.direction.z, -std::cos(kPi / 6), 1e-12);
    const glm::dvec3 aim = aimPoint(config, orbit);
    EXPECT_NEAR(aim.x, 0.0, 1e-12);
    EXPECT_NEAR(aim.z, 0.0, 1e-12);
    CameraConfig turned = config;
    turned.yawDeg = 90.0;
    const CameraPose left = poseFromConfig(turned, orbit, 50.0);
    EXPECT_NEAR(left.direction.x, -std::cos(kPi / 6), 1e-12);  // -z turned left is -x
    EXPECT_NEAR(poseYawFromCentreDeg(left, aim), 90.0, 1e-9);
    EXPECT_EQ(orbitPosition(config, orbit), pose.position);
}

TEST(FootprintTrack, DistanceRangeIsTheStandoffOnAFootprintAndTheRadiusOnTheEllipse) {
    OrbitSettings orbit;
    orbit.standoffMin = 3.0, orbit.standoffMax = 5.0, orbit.standoffDelta = 0.5;
    EXPECT_EQ(distanceRange(orbit).min, orbit.radiusMin);
    EXPECT_EQ(distanceRange(orbit).delta, orbit.radiusDelta);
    orbit.shape = OrbitShape::Footprint;
    EXPECT_EQ(distanceRange(orbit).min, 3.0);
    EXPECT_EQ(distanceRange(orbit).max, 5.0);
    EXPECT_EQ(distanceRange(orbit).delta, 0.5);
}

TEST(FootprintTrack, DefaultStandoffFitsTheCrossSectionBetweenTheThirdsLineAndTheMargins) {
    // A 40 x 3 x 10 bar (x, y, z): 3 tall, 10 wide seen end-on.
    const TriangleMesh bar = boxCorners({-20, 0, -5}, {20, 3, 5});
    const Bounds bounds = cornerBounds(bar);
    SceneSettings settings;
    settings.orbit.shape = OrbitShape::Footprint;
    const double tanHalf = std::tan(glm::radians(25.0));
    const double margin = settings.evaluation.framingMargin;
    const double tall = 3.0 / (2.0 * tanHalf * (2.0 / 3.0 - margin));
    const double wide = 10.0 / (2.0 * tanHalf * (16.0 / 9.0) * (1.0 - 2.0 * margin));
    ASSERT_GT(wide, tall);  // seen end-on, the width decides
    SceneSettings scene = settings;
    resolveFootprintTrack(scene, {bar}, bounds, false, 0.0);
    EXPECT_NEAR(scene.orbit.standoffMin, wide, 1e-9);
    EXPECT_NEAR(scene.orbit.standoffMax, wide * 1.3 / 0.9, 1e-9);
    // What a scene file gives stands.
    SceneSettings given = settings;
    given.orbit.standoffMax = 40.0;
    given.orbit.standoffMaxGiven = true;
    resolveFootprintTrack(given, {bar}, bounds, false, 0.0);
    EXPECT_EQ(given.orbit.standoffMax, 40.0);
    EXPECT_NEAR(given.orbit.standoffMin, 40.0 * 0.9 / 1.3, 1e-9);
    // Placed on the ground: heights and clearance in proportion to the same standoff.
    SceneSettings placed = settings;
    resolveFootprintTrack(placed, {bar}, bounds, true, 0.0);
    const double r = wide / 0.9;
    EXPECT_NEAR(placed.orbit.minClearance, 0.11 * r, 1e-9);
    EXPECT_NEAR(placed.camera.heightMax, 1.5 + 0.8 * r, 1e-6);
    EXPECT_NEAR(placed.orbit.standoffDelta, 0.077 * r, 1e-9);
    // An ellipse is left alone.
    SceneSettings ellipse;
    resolveFootprintTrack(ellipse, {bar}, bounds, true, 0.0);
    EXPECT_TRUE(ellipse.orbit.footprint.empty());
    EXPECT_EQ(ellipse.camera.heightMax, 12.0);
}

TEST(FootprintTrack, SurroundingsFollowTheCrossSectionAndReachPastTheFootprint) {
    const TriangleMesh bar = boxCorners({-100, 0, -3}, {100, 3, 3});
    const Bounds bounds = cornerBounds(bar);
    SceneSettings settings;
    settings.orbit.shape = OrbitShape::Footprint;
    const double scale = fitFootprintSurroundings(settings, {bar}, bounds, 13.0);
    SceneSettings nearest = settings;
    resolveFootprintTrack(nearest, {bar}, bounds, true, 0.0);
    EXPECT_NEAR(scale, nearest.orbit.standoffMin / 0.9 / 13.0, 1e-12);
    // 107 reference units past the footprint's end, as 120 is past the 13 of the reference.
    EXPECT_NEAR(settings.underwater.seafloorExtent * scale, 100.0 + 107.0 * scale, 1e-9);
    const double rise = 0.08 * 13.0 * scale;  // the reference's rise along its wreck
    EXPECT_NEAR(settings.underwater.slope.x * 100.0, rise, 1e-9);
}

TEST(EllipseTrack, MatchesTheOrbitFormulaAndLooksAtTheCentre) {
    OrbitSettings orbit;
    orbit.centre = {1.0, 2.0, 3.0};
    const EllipseTrack track(orbit);
    const CameraConfig config{30.0, 10.0, 4.0, 0.0};
    const glm::dvec3 p = track.position(config);
    EXPECT_DOUBLE_EQ(p.x, 1.0 + 10.0 * std::cos(glm::radians(30.0)));
    EXPECT_DOUBLE_EQ(p.z, 3.0 + 0.75 * 10.0 * std::sin(glm::radians(30.0)));
    EXPECT_EQ(track.aim(p), orbit.centre);
    const CameraPose pose = track.pose(config, 50.0);
    EXPECT_EQ(pose.direction, poseFromConfig(config, orbit, 50.0).direction);
    EXPECT_NEAR(poseYawFromCentreDeg(pose, orbit.centre), 0.0, 1e-12);
}

}  // namespace
}  // namespace flypath
