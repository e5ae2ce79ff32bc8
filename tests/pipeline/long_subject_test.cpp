// A long, low subject placed on the ground (docs/camera_track.md): the footprint track it gets
// by default frames it large where the paper's ellipse sees a sliver, with the same guarantees
// (one plan for any thread count, clearance and motion limits on every played frame, the
// baselines and free yaw).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "flypath/assets/scene_file.h"
#include "flypath/pipeline/plan_scene.h"
#include "flypath/pipeline/playback.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/planner/spline.h"
#include "support/test_support.h"

namespace flypath {
namespace {

// The generated long hull (5 x 0.9 x 1) stretched 4x along its length: 20 long, 0.9 tall.
Model longHull() {
    Model model = testing::wideHullModel();
    for (TriangleMesh& mesh : model.meshes) {
        for (glm::vec3& p : mesh.positions) p.x *= 4.0f;
        for (glm::vec3& n : mesh.normals) n = glm::normalize(glm::vec3(n.x / 4.0f, n.y, n.z));
    }
    return model;
}

RenderScene longHullScene(std::optional<OrbitShape> shape = std::nullopt) {
    SceneSettings settings = testing::modelSceneSettings("studio");
    settings.planner.rootCandidates = 40;  // quicker; the path keeps its 12 keyframes
    if (shape) {
        settings.orbit.shape = *shape;
        settings.orbit.shapeGiven = true;
    }
    auto scene = RenderScene::fromModel(longHull(), settings);
    EXPECT_TRUE(scene.ok()) << scene.error().message;
    return std::move(scene).value();
}

PathFile plan(const RenderScene& scene, Criterion criterion = Criterion::Combo) {
    PlanRequest request = PlanRequest::from(scene.settings());
    request.criterion = criterion;
    request.checkFraming = false;
    auto planned = planScene(scene, request);
    EXPECT_TRUE(planned.ok()) << planned.error().message;
    if (!planned.ok()) return {};
    return makePathFile(planned.value(), scene, SceneReference{}, request);
}

double medianCoverage(const PathFile& file) {
    std::vector<double> shares;
    for (const PathKeyframe& key : file.keyframes)
        shares.push_back(key.subjects.at(0).pixelsFraction);
    std::sort(shares.begin(), shares.end());
    return shares.empty() ? 0.0 : shares[shares.size() / 2];
}

TEST(LongSubject, PlacedOnTheGroundItGetsTheFootprintTrackFittedToItsCrossSection) {
    const RenderScene scene = longHullScene();
    const OrbitSettings& orbit = scene.settings().orbit;
    ASSERT_EQ(orbit.shape, OrbitShape::Footprint);
    EXPECT_GE(orbit.footprint.size(), 4u);
    ASSERT_EQ(orbit.axis.size(), 2u);
    // The axis runs along the hull, most of its length.
    EXPECT_GT(std::abs(orbit.axis[1].x - orbit.axis[0].x), 15.0);
    // Standoffs from the cross-section (1 wide seen end-on, 0.9 tall), not the 10-unit sphere.
    EXPECT_LT(orbit.standoffMax, 3.0);
    EXPECT_LT(orbit.standoffMin, orbit.standoffMax);
    EXPECT_GT(orbit.minClearance, 0.0);
    EXPECT_LT(scene.settings().camera.heightMax, 3.0);
    // A scene that names the ellipse keeps it.
    EXPECT_EQ(longHullScene(OrbitShape::Ellipse).settings().orbit.shape, OrbitShape::Ellipse);
}

TEST(LongSubject, TheFootprintTrackFramesItLargeWhereTheEllipseSeesASliver) {
    const PathFile footprint = plan(longHullScene());
    const PathFile ellipse = plan(longHullScene(OrbitShape::Ellipse));
    ASSERT_EQ(footprint.keyframes.size(), 12u);
    ASSERT_EQ(ellipse.keyframes.size(), 12u);
    const double onTrack = medianCoverage(footprint), onEllipse = medianCoverage(ellipse);
    RecordProperty("median_coverage", std::to_string(onTrack) + " " + std::to_string(onEllipse));
    EXPECT_GE(onTrack, 0.06);
    EXPECT_GT(onTrack, 3.0 * onEllipse);
    // The top edge near the upper thirds line on average (round the ends, where the view
    // changes fastest, a keyframe may miss it by more).
    double thirdsError = 0.0;
    for (const PathKeyframe& key : footprint.keyframes) {
        ASSERT_TRUE(key.aim);
        thirdsError += key.thirdsError / 12.0;
        EXPECT_GE(key.config.radius, footprint.orbit.standoffMin);
        EXPECT_LE(key.config.radius, footprint.orbit.standoffMax);
    }
    EXPECT_LE(thirdsError, 0.05);
    EXPECT_GE(footprint.playback.minClearance, footprint.orbit.minClearance);
    EXPECT_EQ(footprint.playback.framesChecked, 450);
}

TEST(LongSubject, ThePlanIsTheSameOnOneAndTwoThreads) {
    const RenderScene scene = longHullScene();
    std::vector<std::string> paths;
    for (int threads : {1, 2}) {
        tbb::task_arena arena(threads);
        arena.execute([&] { paths.push_back(pathFileToJson(plan(scene))); });
    }
    ASSERT_EQ(paths.size(), 2u);
    EXPECT_EQ(paths[0], paths[1]);
    EXPECT_NE(paths[0].find("\"version\": 3"), std::string::npos);
}

TEST(LongSubject, BaselinesFreeYawAndMotionLimitsWorkOnTheTrack) {
    for (Criterion criterion : {Criterion::Flat, Criterion::Random}) {
        const PathFile file = plan(longHullScene(), criterion);
        ASSERT_EQ(file.keyframes.size(), 12u) << criterionName(criterion);
        for (const PathKeyframe& key : file.keyframes) {
            EXPECT_GE(key.config.radius, file.orbit.standoffMin);
            EXPECT_LE(key.config.radius, file.orbit.standoffMax);
        }
    }
    SceneSettings settings = testing::modelSceneSettings("studio");
    settings.planner.rootCandidates = 40;
    settings.camera.yawRangeDeg = 20.0;
    settings.camera.maxYawRateDegS = 3.0;
    settings.camera.maxPitchRateDegS = 4.0;
    auto scene = RenderScene::fromModel(longHull(), settings);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const PathFile file = plan(scene.value());
    ASSERT_EQ(file.keyframes.size(), 12u);
    // Measured on every played frame, the yaw from that frame's aim.
    const std::vector<CameraPose> frames = framePoses(file, scene->settings().render);
    const MotionRates rates = measureRates(frames, frameAims(file, scene->settings().render),
                                           scene->settings().render.fps);
    EXPECT_LE(rates.yawDegS, 3.0 + 1e-9) << "at frame " << rates.yawFrame;
    EXPECT_LE(rates.pitchDegS, 4.0 + 1e-9) << "at frame " << rates.pitchFrame;
    EXPECT_NEAR(file.playback.maxYawRateDegS, rates.yawDegS, 1e-9);
}

TEST(LongSubject, TheBuiltInSceneStaysOnTheEllipseAndWritesVersion2) {
    auto settings = loadSceneFile(testing::builtInScene());
    ASSERT_TRUE(settings.ok()) << settings.error().message;
    EXPECT_EQ(settings->orbit.shape, OrbitShape::Ellipse);
    EXPECT_FALSE(settings->orbit.shapeGiven);
    PathFile file;
    file.orbit = settings->orbit;
    file.keyframes.resize(2);
    EXPECT_NE(pathFileToJson(file).find("\"version\": 2"), std::string::npos);
    EXPECT_EQ(pathFileToJson(file).find("standoff"), std::string::npos);
}

}  // namespace
}  // namespace flypath
