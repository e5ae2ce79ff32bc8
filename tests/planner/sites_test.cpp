// Past the paper's one-subject limit, without rendering: free yaw, aiming at a point of
// interest, the points term, and the motion limits over the played frames.
#include <gtest/gtest.h>

#include <cmath>

#include "flypath/planner/plan.h"
#include "flypath/planner/prm.h"
#include "flypath/planner/spline.h"

namespace flypath {
namespace {

// An orbit around the origin at 16:9; yaw range and the yaw and pitch deltas as given.
PlanningProblem openProblem(double yawRange = 0.0, double yawDelta = 5.0, double pitchDelta = 7.5) {
    PlanningProblem problem;
    problem.orbit.centre = {0.0, 0.0, 0.0};
    problem.aspect = 16.0 / 9.0;
    problem.camera.yawRangeDeg = yawRange;
    problem.camera.yawDeltaDeg = yawDelta;
    problem.camera.pitchDeltaDeg = pitchDelta;
    return problem;
}

double distanceToThirds(const CameraConfig& config, const glm::dvec3& point,
                        const PlanningProblem& problem) {
    const CameraPose pose = poseFromConfig(config, problem.orbit, problem.camera.fovDeg);
    const int width = 1600, height = 900;
    const auto screen = projectPoint(pose, point, width, height);
    EXPECT_TRUE(screen);
    return screen ? thirdsIntersectionDistance(*screen, width, height) : 1.0;
}

TEST(Sites, YawTurnsTheViewCounterClockwiseSeenFromAbove) {
    OrbitSettings orbit;
    CameraConfig config{0.0, 20.0, 5.0, 0.0, 90.0};
    // At angle 0 the camera sits at +x looking towards -x; 90 deg to the left is +z.
    const CameraPose pose = poseFromConfig(config, orbit, 50.0);
    EXPECT_NEAR(pose.direction.x, 0.0, 1e-12);
    EXPECT_NEAR(pose.direction.z, 1.0, 1e-12);
    EXPECT_NEAR(poseYawFromCentreDeg(pose, orbit.centre), 90.0, 1e-9);
    config.yawDeg = -30.0;
    config.pitchDeg = 12.0;
    const CameraPose turned = poseFromConfig(config, orbit, 50.0);
    EXPECT_NEAR(poseYawFromCentreDeg(turned, orbit.centre), -30.0, 1e-9);
    EXPECT_NEAR(posePitchDeg(turned), 12.0, 1e-9);
}

TEST(Sites, ProjectionAndThirdsDistanceHaveKnownAnswers) {
    CameraPose pose;  // at the origin looking down -z, 50 deg vertical field
    const int width = 300, height = 200;
    const auto centre = projectPoint(pose, {0.0, 0.0, -10.0}, width, height);
    ASSERT_TRUE(centre);
    EXPECT_NEAR(centre->x, 150.0, 1e-9);
    EXPECT_NEAR(centre->y, 100.0, 1e-9);
    // The middle of the frame is sqrt(2) / 6 from every thirds intersection.
    EXPECT_NEAR(thirdsIntersectionDistance(*centre, width, height), std::sqrt(2.0) / 6.0, 1e-12);
    // Up by tan(25 deg) x 10 / 3 is a third of the way from the middle to the top edge.
    const double up = 10.0 * std::tan(glm::radians(25.0)) / 3.0;
    const auto third = projectPoint(pose, {0.0, up, -10.0}, width, height);
    ASSERT_TRUE(third);
    EXPECT_NEAR(third->y, 200.0 / 3.0, 1e-9);
    EXPECT_FALSE(projectPoint(pose, {0.0, 0.0, 5.0}, width, height));  // behind the camera
}

TEST(Sites, AimingWithYawPutsThePointOnAThirdsIntersection) {
    const PlanningProblem problem = openProblem(40.0, 40.0, 40.0);
    const glm::dvec3 point{3.0, 1.0, 8.0};
    const CameraConfig start{30.0, 26.0, 8.0, 15.0, 0.0};
    ASSERT_GT(distanceToThirds(start, point, problem), 0.04);
    const CameraConfig aimed = aimAt(start, point, problem, start, 0.0);
    EXPECT_LT(distanceToThirds(aimed, point, problem), 0.005);
    EXPECT_NE(aimed.yawDeg, 0.0);
    EXPECT_EQ(aimed.radius, start.radius);
    EXPECT_EQ(aimed.height, start.height);
}

TEST(Sites, AimingStaysWithinTheStepFromItsParent) {
    const PlanningProblem problem = openProblem(10.0, 2.0, 1.0);
    const CameraConfig parent{30.0, 26.0, 8.0, 15.0, 9.0};
    const CameraConfig aimed = aimAt(parent, {-6.0, 0.0, -9.0}, problem, parent, 0.0);
    EXPECT_LE(std::abs(aimed.pitchDeg - parent.pitchDeg), 1.0 + 1e-12);
    EXPECT_LE(std::abs(aimed.yawDeg - parent.yawDeg), 2.0 + 1e-12);
    EXPECT_LE(aimed.yawDeg, 10.0 + 1e-12);
}

TEST(Sites, WithoutYawAimingUsesTheRadiusAndPitch) {
    PlanningProblem problem = openProblem(0.0, 5.0, 30.0);
    problem.orbit.radiusMin = 10.0;
    problem.orbit.radiusMax = 40.0;
    const glm::dvec3 point{0.0, 0.0, 7.0};
    const CameraConfig start{40.0, 25.0, 8.0, 10.0, 0.0};
    const CameraConfig aimed = aimAt(start, point, problem, start, 8.0);
    EXPECT_EQ(aimed.yawDeg, 0.0);
    EXPECT_LT(distanceToThirds(aimed, point, problem), distanceToThirds(start, point, problem));
    EXPECT_LT(distanceToThirds(aimed, point, problem), 0.04);
}

TEST(Sites, ThePointsTermCountsOnlyPointsThePathStillNeeds) {
    PlanningProblem problem = openProblem();
    problem.points = {{{0.0, 0.0, 0.0}, 2}, {{1.0, 0.0, 0.0}, 1}};
    problem.pointWeight = 0.5;
    problem.pointFramedDistance = 0.04;
    ViewScores scores;
    scores.points = {{true, 0.01, true}, {true, 0.5, false}};
    // Point 0 framed (1), point 1 visible but far (0): mean 0.5 over two needed points.
    EXPECT_NEAR(pointDemandBonus(scores, {0, 0}, problem), 0.5 * 0.5, 1e-12);
    // Point 0 already framed twice on the path: only point 1 is needed, and it is not framed.
    EXPECT_NEAR(pointDemandBonus(scores, {2, 0}, problem), 0.0, 1e-12);
    // Near an intersection it earns part of a framing, so random children can climb to it.
    scores.points[1].thirdsDistance = 0.08;
    EXPECT_NEAR(pointDemandBonus(scores, {2, 0}, problem), 0.5 * 0.25 * 0.5, 1e-12);
    EXPECT_EQ(pointDemandBonus(scores, {2, 1}, problem), 0.0);
}

TEST(Sites, StepLimitsFollowTheMotionLimits) {
    PlanningProblem problem = openProblem();
    problem.seconds = 11.0;
    problem.planner.nodes = 12;  // one second a step
    EXPECT_EQ(stepLimits(problem).pitchDeg, problem.camera.pitchDeltaDeg);
    problem.camera.maxPitchRateDegS = 4.0;
    problem.camera.maxHeightRate = 100.0;
    EXPECT_NEAR(stepLimits(problem).pitchDeg, kRateShare * 4.0, 1e-12);
    EXPECT_EQ(stepLimits(problem).height, problem.camera.heightDelta);
}

TEST(Sites, PlannedChildrenKeepTheYawRangeAndTheStepLimits) {
    PlanningProblem problem = openProblem(12.0, 4.0);
    problem.camera.maxPitchRateDegS = 3.0;
    problem.orbit.centre = {0.0, 0.0, 0.0};
    problem.scorer = [](const std::vector<CameraConfig>& configs) {
        std::vector<Evaluation> out(configs.size());
        for (std::size_t i = 0; i < configs.size(); ++i) {
            out[i].valid = true;
            // Best turned 10 deg left and 20 deg down.
            out[i].quality = std::exp(-std::pow(configs[i].yawDeg - 10.0, 2) / 50.0 -
                                      std::pow(configs[i].pitchDeg - 20.0, 2) / 200.0);
        }
        return out;
    };
    auto plan = planPath(problem);
    ASSERT_TRUE(plan) << plan.error().message;
    const double pitchStep = stepLimits(problem).pitchDeg;
    bool turned = false;
    for (std::size_t k = 0; k < plan->keyframes.size(); ++k) {
        const CameraConfig& c = plan->keyframes[k].config;
        EXPECT_LE(std::abs(c.yawDeg), 12.0 + 1e-12);
        turned |= std::abs(c.yawDeg) > 1.0;
        if (k == 0) continue;
        const CameraConfig& before = plan->keyframes[k - 1].config;
        EXPECT_LE(std::abs(c.pitchDeg - before.pitchDeg), pitchStep + 1e-9) << k;
        EXPECT_LE(std::abs(c.yawDeg - before.yawDeg), 4.0 + 1e-9) << k;
    }
    EXPECT_TRUE(turned);
}

TEST(Sites, RatesOfKnownMotion) {
    // Pitch rising 2 deg a frame at 10 fps, height falling 0.5 a frame.
    std::vector<CameraPose> poses;
    OrbitSettings orbit;
    for (int f = 0; f < 5; ++f)
        poses.push_back(poseFromConfig({0.0, 20.0, 10.0 - 0.5 * f, 2.0 * f, 1.0 * f}, orbit, 50.0));
    std::vector<std::array<double, 3>> each;
    const MotionRates rates = measureRates(poses, orbit.centre, 10.0, &each);
    EXPECT_NEAR(rates.pitchDegS, 20.0, 1e-6);
    EXPECT_NEAR(rates.yawDegS, 10.0, 1e-6);
    EXPECT_NEAR(rates.height, 5.0, 1e-9);
    ASSERT_EQ(each.size(), 5u);
    EXPECT_EQ(each[0][0], 0.0);
    EXPECT_NEAR(each[3][0], 20.0, 1e-6);
}

TEST(Sites, PlaybackEasesKeyframesUntilNoFrameTurnsTooFast) {
    std::vector<CameraConfig> keys;
    for (int k = 0; k < 12; ++k)
        keys.push_back({360.0 * k / 11, 27.0, 8.0, k % 2 == 0 ? 10.0 : 25.0, 0.0});
    PlaybackSettings settings;
    settings.maxPitchRateDegS = 4.0;
    const auto clear = [](const glm::dvec3& p) { return p.y; };
    Expected<RepairedPath> repaired =
        repairForPlayback(keys, OrbitSettings{}, 50.0, settings, clear);
    ASSERT_TRUE(repaired) << repaired.error().message;
    EXPECT_LE(repaired->report.rates.pitchDegS, 4.0);
    EXPECT_FALSE(repaired->easedKeyframes.empty());
    // Measured again over every played frame of the final keyframes.
    std::vector<CameraPose> keyPoses;
    for (const CameraConfig& c : repaired->keyframes)
        keyPoses.push_back(poseFromConfig(c, OrbitSettings{}, 50.0));
    const auto frames = playbackPoses(CameraSpline(keyPoses), settings.fps, settings.seconds);
    EXPECT_LE(measureRates(frames, {0.0, 0.0, 0.0}, settings.fps).pitchDegS, 4.0);
    // Without a limit nothing is eased.
    Expected<RepairedPath> free =
        repairForPlayback(keys, OrbitSettings{}, 50.0, PlaybackSettings{}, clear);
    ASSERT_TRUE(free);
    EXPECT_TRUE(free->easedKeyframes.empty());
    EXPECT_GT(free->report.rates.pitchDegS, 4.0);
}

TEST(Sites, ALimitTheSplineCannotMeetIsAnErrorThatSaysWhy) {
    // Three keyframes half an orbit apart at one pitch: between them the spline's turn raises
    // the pitch, which moving the keyframes' pitches together cannot slow.
    std::vector<CameraConfig> keys;
    for (int k = 0; k < 3; ++k) keys.push_back({180.0 * k, 27.0, 8.0, 40.0, 0.0});
    PlaybackSettings settings;
    settings.maxPitchRateDegS = 0.5;
    Expected<RepairedPath> repaired = repairForPlayback(keys, OrbitSettings{}, 50.0, settings,
                                                        [](const glm::dvec3& p) { return p.y; });
    ASSERT_FALSE(repaired);
    EXPECT_NE(repaired.error().message.find("max_pitch_rate_deg_s"), std::string::npos)
        << repaired.error().message;
    EXPECT_NE(repaired.error().message.find("planner.nodes"), std::string::npos);
}

}  // namespace
}  // namespace flypath
