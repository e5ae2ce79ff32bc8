// Playback spline and the per-frame check, on analytic geometry.
#include "flypath/planner/spline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace flypath {
namespace {

std::vector<CameraConfig> wavyKeyframes(int count = 12) {
    std::vector<CameraConfig> keys;
    for (int k = 0; k < count; ++k) {
        CameraConfig c;
        c.angleDeg = 360.0 * k / (count - 1);
        c.radius = 25.0 + 2.5 * std::sin(k * 1.3);
        c.height = 8.0 + 3.0 * std::cos(k * 0.9);
        c.pitchDeg = 20.0 + 10.0 * std::sin(k * 0.7);
        keys.push_back(c);
    }
    return keys;
}

std::vector<CameraPose> posesOf(const std::vector<CameraConfig>& keys) {
    std::vector<CameraPose> poses;
    for (const CameraConfig& c : keys) poses.push_back(poseFromConfig(c, OrbitSettings{}, 50.0));
    return poses;
}

TEST(CameraSpline, PassesExactlyThroughEveryKeyframe) {
    const std::vector<CameraPose> keys = posesOf(wavyKeyframes());
    const CameraSpline spline(keys);
    EXPECT_EQ(spline.keyframeParameter(0), 0.0);
    EXPECT_EQ(spline.keyframeParameter(keys.size() - 1), 1.0);
    for (std::size_t k = 0; k < keys.size(); ++k) {
        const CameraPose pose = spline.poseAt(spline.keyframeParameter(k));
        EXPECT_NEAR(glm::length(pose.position - keys[k].position), 0.0, 1e-9) << k;
        EXPECT_NEAR(glm::length(pose.direction - keys[k].direction), 0.0, 1e-9) << k;
        if (k > 0) {
            EXPECT_GT(spline.keyframeParameter(k), spline.keyframeParameter(k - 1));
        }
    }
}

// A footprint track round a 40 x 6 rectangle with keyframes at varying standoff, pitch and yaw.
OrbitSettings footprintOrbit() {
    OrbitSettings orbit;
    orbit.shape = OrbitShape::Footprint;
    orbit.footprint = {{-20, -3}, {20, -3}, {20, 3}, {-20, 3}};
    orbit.axis = {{-17, 0}, {17, 0}};
    orbit.aimHeight = 2.0;
    return orbit;
}

TEST(CameraSpline, WithAimsTheViewTurnsAboutTheInterpolatedAim) {
    const OrbitSettings orbit = footprintOrbit();
    std::vector<CameraPose> keys;
    std::vector<glm::dvec3> aims;
    for (CameraConfig c : wavyKeyframes()) {
        c.radius = 8.0 + std::sin(c.angleDeg);
        c.yawDeg = 4.0 * std::cos(0.05 * c.angleDeg);
        keys.push_back(poseFromConfig(c, orbit, 50.0));
        aims.push_back(aimPoint(c, orbit));
    }
    const CameraSpline spline(keys, aims);
    ASSERT_TRUE(spline.hasAims());
    for (std::size_t k = 0; k < keys.size(); ++k) {
        const double u = spline.keyframeParameter(k);
        const CameraPose pose = spline.poseAt(u);
        EXPECT_NEAR(glm::length(pose.position - keys[k].position), 0.0, 1e-9) << k;
        EXPECT_NEAR(glm::length(pose.direction - keys[k].direction), 0.0, 1e-9) << k;
        EXPECT_NEAR(glm::length(spline.aimAt(u, glm::dvec3(0.0)) - aims[k]), 0.0, 1e-9) << k;
    }
    // Between keyframes: constant speed, and each frame looks at its own aim turned by a yaw
    // that stays between its neighbours' (no swing), the view changing smoothly.
    const int steps = 3000;
    glm::dvec3 previous = spline.poseAt(0.0).position;
    glm::dvec3 previousDirection = spline.poseAt(0.0).direction;
    for (int i = 1; i <= steps; ++i) {
        const double u = double(i) / steps;
        const CameraPose pose = spline.poseAt(u);
        EXPECT_NEAR(glm::length(pose.position - previous) / (spline.length() / steps), 1.0, 0.01);
        EXPECT_NEAR(glm::length(pose.direction), 1.0, 1e-12);
        EXPECT_LT(std::abs(poseYawFromCentreDeg(pose, spline.aimAt(u, glm::dvec3(0.0)))), 4.5);
        EXPECT_LT(glm::length(pose.direction - previousDirection), 0.01) << i;
        previous = pose.position;
        previousDirection = pose.direction;
    }
    // Without aims, the fallback.
    EXPECT_EQ(CameraSpline(keys).aimAt(0.3, glm::dvec3(1, 2, 3)), glm::dvec3(1, 2, 3));
}

TEST(CameraSpline, RepairOnAFootprintTrackMeasuresYawFromEachFramesAim) {
    const OrbitSettings orbit = footprintOrbit();
    std::vector<CameraConfig> keys;
    for (int k = 0; k < 12; ++k) keys.push_back({360.0 * k / 11, 8.0, 6.0, 15.0, 0.0});
    PlaybackSettings settings;
    settings.maxYawRateDegS = 5.0;
    const ClearanceQuery clear = [](const glm::dvec3&) { return 100.0; };
    Expected<RepairedPath> repaired = repairForPlayback(keys, orbit, 50.0, settings, clear);
    ASSERT_TRUE(repaired) << repaired.error().message;
    // The view always looks at its aim (yaw 0), so no yaw rate although it turns right round.
    EXPECT_LT(repaired->report.rates.yawDegS, 1e-6);
    EXPECT_TRUE(repaired->easedKeyframes.empty());
    // Measured from a fixed centre instead, the same frames turn fast.
    std::vector<CameraPose> poses;
    for (const CameraConfig& c : keys) poses.push_back(poseFromConfig(c, orbit, 50.0));
    const std::vector<CameraPose> played = playbackPoses(CameraSpline(poses), 30.0, 15.0);
    EXPECT_GT(measureRates(played, glm::dvec3(0.0), 30.0).yawDegS, 5.0);
}

TEST(CameraSpline, MovesAtConstantSpeed) {
    const CameraSpline spline(posesOf(wavyKeyframes()));
    const int steps = 2000;
    std::vector<double> distances;
    glm::dvec3 previous = spline.poseAt(0.0).position;
    for (int i = 1; i <= steps; ++i) {
        const glm::dvec3 p = spline.poseAt(static_cast<double>(i) / steps).position;
        distances.push_back(glm::length(p - previous));
        previous = p;
    }
    const double expected = spline.length() / steps;
    for (double d : distances) EXPECT_NEAR(d / expected, 1.0, 0.01);
    // Directions stay unit length between keyframes.
    for (int i = 0; i <= 100; ++i)
        EXPECT_NEAR(glm::length(spline.poseAt(i / 100.0).direction), 1.0, 1e-12);
}

TEST(CameraSpline, TwoKeyframesGiveAStraightLine) {
    std::vector<CameraPose> keys(2);
    keys[0].position = {0, 0, 0};
    keys[1].position = {10, 0, 0};
    const CameraSpline spline(keys);
    EXPECT_NEAR(spline.length(), 10.0, 1e-9);
    EXPECT_NEAR(spline.poseAt(0.25).position.x, 2.5, 1e-6);
    EXPECT_NEAR(spline.poseAt(0.25).position.y, 0.0, 1e-12);
}

TEST(Playback, FrameCountAndParameters) {
    EXPECT_EQ(playbackFrameCount(30.0, 15.0), 450);
    EXPECT_EQ(playbackFrameParameter(0, 450), 0.0);
    EXPECT_EQ(playbackFrameParameter(449, 450), 1.0);
    EXPECT_EQ(playbackFrameCount(30.0, 0.0), 2);
}

// A ball just under the middle of segment 3 -> 4: every keyframe is well clear of it, but the
// curve between them passes within 0.5 of its surface.
struct Obstacle {
    glm::dvec3 centre;
    double radius = 1.0;
    double operator()(const glm::dvec3& p) const {
        return std::min(glm::length(p - centre) - radius, p.y);  // ground plane at y = 0
    }
};

Obstacle obstacleUnder(const CameraSpline& spline) {
    const double u = 0.5 * (spline.keyframeParameter(3) + spline.keyframeParameter(4));
    Obstacle obstacle;
    obstacle.centre = spline.poseAt(u).position - glm::dvec3(0.0, 0.5 + obstacle.radius, 0.0);
    return obstacle;
}

TEST(Playback, DetectsAFrameDippingIntoGeometry) {
    const std::vector<CameraConfig> keys = wavyKeyframes();
    const CameraSpline spline(posesOf(keys));
    const Obstacle obstacle = obstacleUnder(spline);
    for (const CameraPose& key : spline.keyframes()) EXPECT_GT(obstacle(key.position), 1.5);
    PlaybackSettings settings;
    const PlaybackReport report = checkPlayback(spline, settings, obstacle);
    EXPECT_EQ(report.framesChecked, 450);
    EXPECT_LT(report.minClearance, 0.6);
    EXPECT_GT(report.worstFrame, 0);
    EXPECT_FALSE(report.framingChecked);
    const double u = playbackFrameParameter(report.worstFrame, report.framesChecked);
    EXPECT_EQ(spline.segmentAt(u), 3u);

    // Framing: the per-frame thirds range comes from the scorer over the frame poses.
    const PlaybackReport framed =
        checkPlayback(spline, settings, obstacle, [](const std::vector<CameraPose>& poses) {
            std::vector<double> errors;
            for (const CameraPose& pose : poses) errors.push_back(std::abs(pose.direction.y));
            return errors;
        });
    EXPECT_TRUE(framed.framingChecked);
    EXPECT_GE(framed.thirdsErrorMin, 0.0);
    EXPECT_GT(framed.thirdsErrorMax, framed.thirdsErrorMin);
}

TEST(Playback, RepairRaisesTheKeyframesAroundTheDip) {
    const std::vector<CameraConfig> keys = wavyKeyframes();
    const Obstacle obstacle = obstacleUnder(CameraSpline(posesOf(keys)));
    PlaybackSettings settings;
    Expected<RepairedPath> repaired =
        repairForPlayback(keys, OrbitSettings{}, 50.0, settings, obstacle);
    ASSERT_TRUE(repaired) << repaired.error().message;
    EXPECT_GE(repaired->attempts, 1);
    EXPECT_GE(repaired->report.minClearance, settings.minClearance);
    EXPECT_EQ(repaired->raisedKeyframes, (std::vector<int>{3, 4}));
    for (std::size_t k = 0; k < keys.size(); ++k) {
        if (k == 3 || k == 4) {
            EXPECT_GT(repaired->keyframes[k].height, keys[k].height);
        } else {
            EXPECT_EQ(repaired->keyframes[k].height, keys[k].height);
        }
    }
    // A clear path comes back untouched.
    Expected<RepairedPath> clear = repairForPlayback(keys, OrbitSettings{}, 50.0, settings,
                                                     [](const glm::dvec3& p) { return p.y; });
    ASSERT_TRUE(clear);
    EXPECT_EQ(clear->attempts, 0);
    EXPECT_TRUE(clear->raisedKeyframes.empty());
}

TEST(Playback, RejectsWhatItCannotRepair) {
    const std::vector<CameraConfig> keys = wavyKeyframes();
    const Obstacle obstacle = obstacleUnder(CameraSpline(posesOf(keys)));
    PlaybackSettings settings;
    settings.maxHeight = std::min(keys[3].height, keys[4].height);  // no room to rise
    Expected<RepairedPath> result =
        repairForPlayback(keys, OrbitSettings{}, 50.0, settings, obstacle);
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().kind, Error::Kind::Runtime);
    EXPECT_NE(result.error().message.find("frame"), std::string::npos);

    settings = PlaybackSettings{};
    settings.repairAttempts = 0;
    EXPECT_FALSE(repairForPlayback(keys, OrbitSettings{}, 50.0, settings, obstacle));
}

}  // namespace
}  // namespace flypath
