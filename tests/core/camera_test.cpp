#include "flypath/core/camera.h"

#include <gtest/gtest.h>

#include <glm/gtc/constants.hpp>

namespace flypath {
namespace {

TEST(Camera, OrbitPositionFollowsTheEllipse) {
    OrbitSettings orbit;
    orbit.centre = {1.0, 0.0, 2.0};
    orbit.zScale = 0.5;
    const glm::dvec3 p0 = orbitPosition({0.0, 10.0, 3.0, 0.0}, orbit);
    EXPECT_NEAR(p0.x, 11.0, 1e-12);
    EXPECT_NEAR(p0.y, 3.0, 1e-12);
    EXPECT_NEAR(p0.z, 2.0, 1e-12);
    const glm::dvec3 p90 = orbitPosition({90.0, 10.0, 3.0, 0.0}, orbit);
    EXPECT_NEAR(p90.x, 1.0, 1e-9);
    EXPECT_NEAR(p90.z, 7.0, 1e-9);
}

TEST(Camera, PoseLooksAtTheCentreAndPitchesDown) {
    OrbitSettings orbit;
    const CameraPose level = poseFromConfig({0.0, 20.0, 5.0, 0.0}, orbit, 50.0);
    EXPECT_NEAR(level.direction.x, -1.0, 1e-12);
    EXPECT_NEAR(level.direction.y, 0.0, 1e-12);
    const CameraPose down = poseFromConfig({0.0, 20.0, 5.0, 30.0}, orbit, 50.0);
    EXPECT_NEAR(down.direction.y, -0.5, 1e-12);
    EXPECT_NEAR(glm::length(down.direction), 1.0, 1e-12);
    // Eye space: the view direction is -z, world up projects to +y.
    const glm::dmat3 eye = eyeFromWorld(down);
    const glm::dvec3 d = eye * down.direction;
    EXPECT_NEAR(d.z, -1.0, 1e-12);
    EXPECT_GT((eye * glm::dvec3(0, 1, 0)).y, 0.0);
}

}  // namespace
}  // namespace flypath
