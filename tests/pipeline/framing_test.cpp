// The subject kept in frame (the framing term, docs/scoring.md "The framing term") and evaluations
// framed as the video (evaluation size from the render's aspect), end to end on generated models
// brought as `--model` brings them.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "flypath/pipeline/evaluate.h"
#include "flypath/pipeline/plan_scene.h"
#include "support/render_support.h"

namespace flypath {
namespace {

// The --model scene on the paper's ellipse, for the tests of the ellipse's fit (the footprint
// track these models get by default frames a long one differently: a pass along it may run
// past the frame's sides).
SceneSettings ellipseModelSettings() {
    SceneSettings settings = testing::modelSceneSettings();
    settings.orbit.shape = OrbitShape::Ellipse;
    settings.orbit.shapeGiven = true;
    return settings;
}

RenderScene modelScene(Model model, int renderWidth = 1280, int renderHeight = 720,
                       SceneSettings settings = testing::modelSceneSettings()) {
    settings.render.width = renderWidth;
    settings.render.height = renderHeight;
    Expected<RenderScene> scene = RenderScene::fromModel(std::move(model), settings);
    EXPECT_TRUE(scene) << scene.error().message;
    return std::move(scene).value();
}

// Keyframes whose subject, rendered at the video's aspect, reaches the frame's bottom row, its
// top row, or its left or right column.
struct Touches {
    int bottom = 0, top = 0, sides = 0;
};

Touches edgeTouches(const RenderScene& scene, const PathFile& path) {
    const RenderSettings& render = scene.settings().render;
    RenderOptions options;
    options.width = 320;
    options.height = 320 * render.height / render.width;
    options.shade = false;
    Touches touches;
    ImageBuffers view;
    for (const PathKeyframe& key : path.keyframes) {
        CameraPose pose = key.pose;
        pose.fovDeg = path.fovDeg;
        scene.render(pose, options, view);
        bool bottom = false, top = false, sides = false;
        for (int x = 0; x < view.width; ++x) {
            bottom = bottom || view.id[std::size_t(view.height - 1) * view.width + x] == kIdSubject;
            top = top || view.id[std::size_t(x)] == kIdSubject;
        }
        for (int y = 0; y < view.height; ++y) {
            const std::size_t row = std::size_t(y) * view.width;
            sides =
                sides || view.id[row] == kIdSubject || view.id[row + view.width - 1] == kIdSubject;
        }
        touches.bottom += bottom;
        touches.top += top;
        touches.sides += sides;
    }
    return touches;
}

// The counts of keyframes touching each edge, in the test's XML record.
void recordTouches(const Touches& touches) {
    ::testing::Test::RecordProperty("bottom_top_sides", std::to_string(touches.bottom) + " " +
                                                            std::to_string(touches.top) + " " +
                                                            std::to_string(touches.sides));
}

PathFile planPath(const RenderScene& scene, std::uint64_t seed = 7) {
    PlanRequest request = PlanRequest::from(scene.settings());
    request.planner.seed = seed;
    Expected<ScenePlan> plan = planScene(scene, request);
    EXPECT_TRUE(plan) << plan.error().message;
    SceneReference reference;
    reference.model = "generated.glb";
    return makePathFile(plan.value(), scene, reference, request);
}

// Plans SCENE's 12 keyframes and counts, and records in the test's XML, the edges they touch.
Touches plannedTouches(const RenderScene& scene, PathFile& path) {
    path = planPath(scene);
    EXPECT_EQ(path.keyframes.size(), 12u);
    const Touches touches = edgeTouches(scene, path);
    recordTouches(touches);
    return touches;
}

// Measured with this test: without the framing term and the orbit fit the duck-like figure's
// plan cuts its bottom off in 12 of 12 keyframes, with the term alone in 4, with the fit alone
// and with both in none.
TEST(Framing, ATallModelIsKeptWholeInTheVideoFrame) {
    const RenderScene scene = modelScene(testing::duckLikeModel());
    PathFile path;
    const Touches touches = plannedTouches(scene, path);
    EXPECT_LE(touches.bottom, 2);
    EXPECT_LE(touches.top, 2);
    EXPECT_LE(touches.sides, 2);
    int penalized = 0;
    for (const PathKeyframe& key : path.keyframes) penalized += key.framingPenalty > 0.0;
    EXPECT_LE(penalized, 2);
}

// At 4:3, where a long hull is hardest to keep whole (without the term and the fit: 2 of 12
// keyframes cut at a side; with them, none).
TEST(Framing, AWideModelIsKeptWholeInTheVideoFrame) {
    const RenderScene scene =
        modelScene(testing::wideHullModel(), 960, 720, ellipseModelSettings());
    PathFile path;
    const Touches touches = plannedTouches(scene, path);
    EXPECT_LE(touches.sides, 2);
    EXPECT_LE(touches.bottom, 2);
}

// On the footprint track a long hull may run past the frame's sides (a pass along it), but
// its top and bottom stay in the frame.
TEST(Framing, FootprintTrackCutsNeitherTopNorBottom) {
    const RenderScene scene = modelScene(testing::wideHullModel(), 960, 720);
    ASSERT_EQ(scene.settings().orbit.shape, OrbitShape::Footprint);
    PathFile path;
    const Touches touches = plannedTouches(scene, path);
    EXPECT_LE(touches.bottom, 2);
    EXPECT_LE(touches.top, 2);
}

TEST(Framing, TheModelOrbitLeavesRoomForTheWholeSubject) {
    // The tall figure needs a wider orbit than 1.9-2.3 bounding radii; the low hull does not.
    const RenderScene tall =
        modelScene(testing::duckLikeModel(), 1280, 720, ellipseModelSettings());
    const double r = tall.subjectBounds().radius();
    EXPECT_GT(tall.settings().orbit.radiusMax, 2.3 * r * 1.05);
    EXPECT_NEAR(tall.settings().orbit.radiusMin / tall.settings().orbit.radiusMax, 1.9 / 2.3, 1e-9);
    // From the nearest point of the orbit at its largest radius, looking level at the subject's
    // centre, the subject's projection fits inside the frame.
    const SceneSettings& s = tall.settings();
    const CameraConfig nearest{90.0, s.orbit.radiusMax, s.orbit.centre.y, 0.0};
    const CameraPose pose = poseFromConfig(nearest, s.orbit, s.camera.fovDeg);
    const ScreenRect rect = tall.subjectScreenRect(pose, 320, 180);
    ASSERT_TRUE(rect.bounded);
    EXPECT_LE(rect.y1 - rect.y0, (2.0 / 3.0) * 180.0);
    EXPECT_LE(rect.x1 - rect.x0, 320.0);
}

TEST(Framing, TheSubjectsScreenRectIsCloseToItsPixels) {
    const RenderScene scene = modelScene(testing::duckLikeModel());
    const SceneSettings& s = scene.settings();
    for (int k = 0; k < 8; ++k) {
        const CameraConfig config{45.0 * k, s.orbit.radiusMax, s.camera.heightMin + 0.1 * k,
                                  3.0 * k};
        const CameraPose pose = poseFromConfig(config, s.orbit, s.camera.fovDeg);
        const auto [x0, y0, x1, y1] =
            testing::subjectPixelBox(testing::unshadedView(scene, pose, 320, 180));
        ASSERT_GE(x1, 0) << "view " << k;
        const ScreenRect rect = scene.subjectScreenRect(pose, 320, 180);
        // It holds every subject pixel, within a few pixels of their box (leaf boxes are a 64th
        // of the model, and the base sunk into the sand is partly hidden).
        EXPECT_LE(rect.x0, x0 + 0.5) << "view " << k;
        EXPECT_LE(rect.y0, y0 + 0.5) << "view " << k;
        EXPECT_GE(rect.x1, x1 + 0.5) << "view " << k;
        EXPECT_GE(rect.y1, y1 + 0.5) << "view " << k;
        EXPECT_GT(rect.x0, x0 - 4.0) << "view " << k;
        EXPECT_GT(rect.y0, y0 - 4.0) << "view " << k;
        EXPECT_LT(rect.x1, x1 + 5.0) << "view " << k;
        EXPECT_LT(rect.y1, y1 + 5.0) << "view " << k;
    }
}

TEST(Framing, OffTheQualityIsThePapersWeight) {
    SceneSettings settings = ellipseModelSettings();
    settings.evaluation.framing = false;
    Expected<RenderScene> scene = RenderScene::fromModel(testing::duckLikeModel(), settings);
    ASSERT_TRUE(scene);
    const ViewEvaluator evaluator(scene.value(), Criterion::Combo);
    const SceneSettings& s = scene->settings();
    // Close in: the subject overflows the frame.
    const CameraConfig close{0.0, 0.4 * s.orbit.radiusMin, s.orbit.centre.y, 0.0};
    ImageBuffers view;
    const Evaluation off = evaluator.evaluateOne(close, view);
    ASSERT_TRUE(off.valid);
    EXPECT_EQ(off.scores.framingPenalty, 0.0);
    EXPECT_EQ(off.quality, off.scores.weight);

    Expected<RenderScene> framed =
        RenderScene::fromModel(testing::duckLikeModel(), ellipseModelSettings());
    ASSERT_TRUE(framed);
    const Evaluation on = ViewEvaluator(framed.value(), Criterion::Combo).evaluateOne(close, view);
    EXPECT_GT(on.scores.framingPenalty, 0.1);
    EXPECT_DOUBLE_EQ(on.quality, on.scores.weight - on.scores.framingPenalty);
    EXPECT_EQ(on.scores.weight, off.scores.weight);
}

TEST(EvaluationSize, FollowsTheRenderAspect) {
    const struct {
        int renderWidth, renderHeight, width, height;
    } cases[] = {
        {1280, 720, 320, 180}, {1000, 1000, 320, 320}, {640, 480, 320, 240}, {720, 1280, 320, 569}};
    for (const auto& c : cases) {
        SceneSettings settings = testing::modelSceneSettings("studio");
        settings.render.width = c.renderWidth;
        settings.render.height = c.renderHeight;
        Expected<RenderScene> scene = RenderScene::fromModel(testing::boxModel(), settings);
        ASSERT_TRUE(scene);
        const RenderOptions options =
            ViewEvaluator(scene.value(), Criterion::Combo).renderOptions();
        EXPECT_EQ(options.width, c.width) << c.renderWidth << "x" << c.renderHeight;
        EXPECT_EQ(options.height, c.height) << c.renderWidth << "x" << c.renderHeight;
    }
    // A size given in the scene is used as it is.
    SceneSettings settings = testing::modelSceneSettings("studio");
    settings.evaluation.width = 200;
    settings.evaluation.height = 100;
    Expected<RenderScene> scene = RenderScene::fromModel(testing::boxModel(), settings);
    ASSERT_TRUE(scene);
    const RenderOptions options = ViewEvaluator(scene.value(), Criterion::Combo).renderOptions();
    EXPECT_EQ(options.width, 200);
    EXPECT_EQ(options.height, 100);
}

TEST(EvaluationSize, PathFilesRecordIt) {
    SceneSettings settings = testing::modelSceneSettings("studio");
    settings.render.width = 800;
    settings.render.height = 400;
    settings.planner.rootCandidates = 40;
    settings.planner.nodes = 4;
    Expected<RenderScene> scene = RenderScene::fromModel(testing::boxModel(), settings);
    ASSERT_TRUE(scene);
    const PathFile path = planPath(scene.value());
    EXPECT_EQ(path.evaluation.width, 320);
    EXPECT_EQ(path.evaluation.height, 160);
    EXPECT_TRUE(path.evaluation.framing);
    EXPECT_DOUBLE_EQ(path.aspect, 2.0);
}

}  // namespace
}  // namespace flypath
