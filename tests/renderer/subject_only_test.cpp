// RenderOptions::subjectOnly traces only the packets the subject's triangles project onto; the
// subject's pixels (ids and normals) must be exactly those of a full render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>

#include "flypath/assets/scene_file.h"
#include "flypath/core/camera.h"
#include "flypath/core/settings.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/renderer/render_scene.h"
#include "support/render_support.h"

namespace flypath {
namespace {

using SubjectOnly = testing::BuiltInSceneTest;
using testing::compareSubjectOnly;
using testing::SubjectOnlyComparison;

TEST_F(SubjectOnly, SubjectPixelsMatchAFullRenderAllAroundTheOrbit) {
    const SceneSettings& settings = scene_->settings();
    SubjectOnlyComparison all;
    for (int k = 0; k < 12; ++k) {
        CameraConfig config;
        config.angleDeg = 30.0 * k;
        config.radius = settings.orbit.radiusMin +
                        (k % 3) * 0.5 * (settings.orbit.radiusMax - settings.orbit.radiusMin);
        config.height = settings.camera.heightMin + (k % 4) * 2.5;
        config.pitchDeg = settings.camera.pitchMinDeg + (k % 5) * 10.0;
        const SubjectOnlyComparison view = compareSubjectOnly(
            *scene_, poseFromConfig(config, settings.orbit, settings.camera.fovDeg), 320, 240);
        EXPECT_GT(view.subject, 0u) << "view " << k;
        all += view;
    }
    testing::expectExactAndCheaper(all);
}

// The framing term's rectangle: the subject's box hierarchy projected, unclipped. It holds
// every subject pixel of a full render (and the wreck's debris the sand and rocks hide, so it
// is not compared with the pixels' box here; tests/pipeline/framing_test.cpp does that on a
// model with nothing hidden).
TEST_F(SubjectOnly, TheScreenRectHoldsTheSubjectAndFitsItClosely) {
    const SceneSettings& settings = scene_->settings();
    for (int k = 0; k < 12; ++k) {
        CameraConfig config;
        config.angleDeg = 30.0 * k;
        config.radius = settings.orbit.radiusMin + (k % 2) * 8.0;
        config.height = settings.camera.heightMin + (k % 4) * 2.5;
        config.pitchDeg = settings.camera.pitchMinDeg + (k % 5) * 10.0;
        const CameraPose pose = poseFromConfig(config, settings.orbit, settings.camera.fovDeg);
        const auto [x0, y0, x1, y1] =
            testing::subjectPixelBox(testing::unshadedView(*scene_, pose, 320, 180));
        ASSERT_GE(x1, 0) << "view " << k;
        const ScreenRect rect = scene_->subjectScreenRect(pose, 320, 180);
        ASSERT_TRUE(rect.bounded);
        EXPECT_LE(rect.x0, x0 + 0.5) << "view " << k;
        EXPECT_LE(rect.y0, y0 + 0.5) << "view " << k;
        EXPECT_GE(rect.x1, x1 + 0.5) << "view " << k;
        EXPECT_GE(rect.y1, y1 + 0.5) << "view " << k;
    }
    // Behind the camera: nothing; the camera inside the wreck's boxes: unbounded.
    CameraPose away = poseFromConfig({0.0, settings.orbit.radiusMin, 6.0, 0.0}, settings.orbit,
                                     settings.camera.fovDeg);
    away.direction = -away.direction;
    EXPECT_TRUE(scene_->subjectScreenRect(away, 320, 180).empty());
    CameraPose inside;
    inside.position = settings.orbit.centre;
    inside.direction = {1.0, 0.0, 0.0};
    EXPECT_FALSE(scene_->subjectScreenRect(inside, 320, 180).bounded);
}

TEST_F(SubjectOnly, OddImageSizesAndACameraInsideTheWreckStayExact) {
    const glm::dvec3 centre = scene_->settings().orbit.centre;
    // Close up, with part of the wreck behind the camera: everything is traced.
    CameraPose inside;
    inside.position = centre + glm::dvec3(1.0, 1.0, 0.5);
    inside.direction = glm::normalize(glm::dvec3(9.0, -1.0, 2.5));
    inside.fovDeg = 50.0;
    compareSubjectOnly(*scene_, inside, 97, 61);
    // Looking away from the wreck, up into open water: nothing to trace, nothing of it seen.
    CameraPose away;
    away.position = centre + glm::dvec3(0.0, 15.0, 40.0);
    away.direction = glm::normalize(glm::dvec3(0.0, 15.0, 40.0));
    away.fovDeg = 50.0;
    const SubjectOnlyComparison counts = compareSubjectOnly(*scene_, away, 83, 45);
    EXPECT_EQ(counts.subject, 0u);
    EXPECT_EQ(counts.traced, 0u);
}

}  // namespace
}  // namespace flypath
