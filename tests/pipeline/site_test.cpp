// The built-in site (scenes/site/scene.json): the wreck and a crate 15 units from it, a point of
// interest on the crate's lid node, free yaw and a pitch-rate limit, planned end to end.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "flypath/assets/scene_file.h"
#include "flypath/pipeline/plan_scene.h"
#include "flypath/pipeline/playback.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/planner/spline.h"
#include "support/test_support.h"

namespace flypath {
namespace {

std::filesystem::path siteScene() {
    return std::filesystem::path(FLYPATH_SOURCE_SCENES_DIR) / "site" / "scene.json";
}

TEST(Site, EverySubjectAndThePointAreFramedWithinTheMotionLimits) {
    auto settings = loadSceneFile(siteScene());
    ASSERT_TRUE(settings.ok()) << settings.error().message;
    ASSERT_EQ(settings->subjects.size(), 2u);
    auto scene = loadRenderScene(settings.value());
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    // The lid node sits on top of the crate, placed with it.
    const PointOfInterest& lid = scene->settings().pointsOfInterest.at(0);
    EXPECT_EQ(lid.subjectIndex, 1);
    const Bounds crate = scene->subjectBoundsEach().at(1);
    EXPECT_NEAR(lid.position.y, crate.max.y, 0.3);
    const glm::dvec3 wreckCentre(scene->subjectBoundsEach().at(0).centre());
    EXPECT_NEAR(
        glm::length(glm::dvec2(lid.position.x - wreckCentre.x, lid.position.z - wreckCentre.z)),
        15.0, 1.5);

    PlanRequest request = PlanRequest::from(scene->settings());
    request.checkFraming = false;
    auto plan = planScene(scene.value(), request);
    ASSERT_TRUE(plan.ok()) << plan.error().message;
    const PathFile file = makePathFile(plan.value(), scene.value(), SceneReference{}, request);

    int wreckSeen = 0, crateSeen = 0, lidFramed = 0;
    bool turned = false;
    for (const PathKeyframe& key : file.keyframes) {
        ASSERT_EQ(key.subjects.size(), 2u);
        wreckSeen += key.subjects[0].pixelsFraction >= 0.005 ? 1 : 0;
        crateSeen += key.subjects[1].pixelsFraction >= 0.005 ? 1 : 0;
        ASSERT_EQ(key.points.size(), 1u);
        if (key.points[0].framed) {
            EXPECT_LE(key.points[0].thirdsDistance, 0.04);
            ++lidFramed;
        }
        turned |= std::abs(key.config.yawDeg) > 0.5;
    }
    RecordProperty("wreck_crate_lid", std::to_string(wreckSeen) + " " + std::to_string(crateSeen) +
                                          " " + std::to_string(lidFramed));
    EXPECT_GE(wreckSeen, 3);
    EXPECT_GE(crateSeen, 3);
    EXPECT_GE(lidFramed, 2);
    EXPECT_TRUE(turned) << "no keyframe uses the free yaw";

    // The pitch-rate limit holds on every played frame, measured from the poses flown.
    const std::vector<CameraPose> frames = framePoses(file, scene->settings().render);
    const MotionRates rates =
        measureRates(frames, scene->settings().orbit.centre, scene->settings().render.fps);
    EXPECT_LE(rates.pitchDegS, 4.0 + 1e-9) << "at frame " << rates.pitchFrame;
    EXPECT_NEAR(file.playback.maxPitchRateDegS, rates.pitchDegS, 1e-9);
}

// Aiming, the points term, yaw and the easing keep the plan a function of the seed alone.
TEST(Site, ThePlanIsTheSameOnOneAndTwoThreads) {
    auto settings = loadSceneFile(siteScene());
    ASSERT_TRUE(settings.ok()) << settings.error().message;
    settings->planner.rootCandidates = 40;  // quicker; the path keeps its 12 keyframes
    auto scene = loadRenderScene(settings.value());
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    std::vector<std::string> paths;
    for (int threads : {1, 2}) {
        tbb::task_arena arena(threads);
        arena.execute([&] {
            PlanRequest request = PlanRequest::from(scene->settings());
            request.checkFraming = false;
            auto plan = planScene(scene.value(), request);
            ASSERT_TRUE(plan.ok()) << plan.error().message;
            PathFile file = makePathFile(plan.value(), scene.value(), SceneReference{}, request);
            paths.push_back(pathFileToJson(file));
        });
    }
    ASSERT_EQ(paths.size(), 2u);
    EXPECT_EQ(paths[0], paths[1]);
}

}  // namespace
}  // namespace flypath
