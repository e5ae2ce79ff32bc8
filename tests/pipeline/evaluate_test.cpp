#include "flypath/pipeline/evaluate.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "flypath/planner/objectives.h"
#include "flypath/scoring/evaluation.h"
#include "support/test_support.h"

namespace flypath {
namespace {

SceneSettings studioSettings(Detector detector = Detector::Mask) {
    SceneSettings settings = testing::studioBoxSettings();
    settings.evaluation.subjectDetector = detector;
    return settings;
}

RenderScene studioScene(Detector detector = Detector::Mask) {
    Expected<RenderScene> scene =
        RenderScene::fromModel(testing::boxModel(), studioSettings(detector));
    if (!scene.ok()) {
        ADD_FAILURE() << scene.error().message;
        std::abort();
    }
    return std::move(scene).value();
}

// Views around the box, and three that must fail: inside the box, too close to its side,
// and too close to the ground.
std::vector<CameraConfig> sampleConfigs() {
    std::vector<CameraConfig> configs;
    for (int i = 0; i < 12; ++i) {
        configs.push_back({30.0 * i, 8.0 + (i % 3), 3.0 + 0.5 * (i % 4), 5.0 + 2.0 * (i % 5)});
    }
    configs.insert(configs.begin() + 3, CameraConfig{0.0, 0.0, 1.5, 10.0});
    configs.insert(configs.begin() + 7, CameraConfig{0.0, 2.5, 1.5, 0.0});
    configs.push_back({90.0, 10.0, 0.3, 0.0});
    return configs;
}

void expectSameScores(const ViewScores& a, const ViewScores& b) {
    EXPECT_EQ(a.thirdsError, b.thirdsError);
    EXPECT_EQ(a.normalsFraction, b.normalsFraction);
    EXPECT_EQ(a.weight, b.weight);
    EXPECT_EQ(a.bbox.x, b.bbox.x);
    EXPECT_EQ(a.bbox.y, b.bbox.y);
    EXPECT_EQ(a.bbox.width, b.bbox.width);
    EXPECT_EQ(a.bbox.height, b.bbox.height);
    EXPECT_EQ(a.subjectPixels, b.subjectPixels);
    EXPECT_EQ(a.subjectSeen, b.subjectSeen);
}

void expectSameEvaluation(const Evaluation& a, const Evaluation& b) {
    expectSameScores(a.scores, b.scores);
    EXPECT_EQ(a.quality, b.quality);
    EXPECT_EQ(a.valid, b.valid);
    EXPECT_EQ(a.clearance, b.clearance);
}

TEST(Evaluate, RenderOptionsAskForWhatTheDetectorNeeds) {
    const RenderScene maskScene = studioScene(Detector::Mask);
    const RenderOptions mask = ViewEvaluator(maskScene, Criterion::Combo).renderOptions();
    EXPECT_EQ(mask.width, 160);
    EXPECT_EQ(mask.height, 120);
    EXPECT_EQ(mask.spp, 1);
    EXPECT_FALSE(mask.shade);
    EXPECT_FALSE(mask.parallel);

    const RenderScene contourScene = studioScene(Detector::Contour);
    const ViewEvaluator contour(contourScene, Criterion::Thirds);
    EXPECT_TRUE(contour.renderOptions().shade);
    EXPECT_FALSE(contour.renderOptions().parallel);
    EXPECT_EQ(contour.scoring().detector, Detector::Contour);
    EXPECT_EQ(contour.criterion(), Criterion::Thirds);
}

TEST(Evaluate, AViewOfTheBoxSeesTheSubject) {
    const RenderScene scene = studioScene();
    const ViewEvaluator evaluator(scene, Criterion::Combo);
    ImageBuffers scratch;
    const Evaluation evaluation = evaluator.evaluateOne({20.0, 10.0, 4.0, 10.0}, scratch);
    EXPECT_TRUE(evaluation.valid);
    EXPECT_GE(evaluation.clearance, 1.0);
    EXPECT_TRUE(evaluation.scores.subjectSeen);
    EXPECT_GT(evaluation.scores.subjectPixels, 100);
    EXPECT_GT(evaluation.scores.normalsFraction, 0.0);
    EXPECT_LT(evaluation.scores.thirdsError, 1.0);
    EXPECT_EQ(evaluation.quality, evaluation.scores.weight);
}

TEST(Evaluate, InvalidCamerasAreHardFails) {
    const RenderScene scene = studioScene();
    const ViewEvaluator evaluator(scene, Criterion::Combo);
    ImageBuffers scratch;
    const CameraConfig inside{0.0, 0.0, 1.5, 10.0};
    const CameraConfig nearTheSide{0.0, 2.5, 1.5, 0.0};
    const CameraConfig nearTheGround{90.0, 10.0, 0.3, 0.0};
    for (const CameraConfig& config : {inside, nearTheSide, nearTheGround}) {
        const Evaluation evaluation = evaluator.evaluateOne(config, scratch);
        EXPECT_FALSE(evaluation.valid) << config.radius << " " << config.height;
        EXPECT_EQ(evaluation.quality, 0.0);
        EXPECT_FALSE(evaluation.scores.subjectSeen);
        EXPECT_EQ(evaluation.scores.thirdsError, 1.0);
    }
    EXPECT_LT(evaluator.evaluateOne(inside, scratch).clearance, 0.0);
}

TEST(Evaluate, BatchIsInInputOrderAndEqualsEvaluateOne) {
    const RenderScene scene = studioScene();
    const ViewEvaluator evaluator(scene, Criterion::Combo);
    const std::vector<CameraConfig> configs = sampleConfigs();
    const std::vector<Evaluation> batch = evaluator.evaluate(configs);
    ASSERT_EQ(batch.size(), configs.size());
    ImageBuffers scratch;
    int valid = 0;
    for (std::size_t i = 0; i < configs.size(); ++i) {
        SCOPED_TRACE(i);
        expectSameEvaluation(batch[i], evaluator.evaluateOne(configs[i], scratch));
        valid += batch[i].valid;
    }
    EXPECT_EQ(valid, int(configs.size()) - 3);
    EXPECT_FALSE(batch[3].valid);
    EXPECT_FALSE(batch[7].valid);
    EXPECT_FALSE(batch.back().valid);
    EXPECT_TRUE(evaluator.evaluate({}).empty());
}

TEST(Evaluate, SameResultsWithOneAndTwoThreads) {
    for (Detector detector : {Detector::Mask, Detector::Contour}) {
        SCOPED_TRACE(detectorName(detector));
        const RenderScene scene = studioScene(detector);
        const ViewEvaluator evaluator(scene, Criterion::Combo);
        const std::vector<CameraConfig> configs = sampleConfigs();
        std::vector<Evaluation> serial, parallel;
        tbb::task_arena(1).execute([&] { serial = evaluator.evaluate(configs); });
        tbb::task_arena(2).execute([&] { parallel = evaluator.evaluate(configs); });
        ASSERT_EQ(serial.size(), parallel.size());
        for (std::size_t i = 0; i < serial.size(); ++i) {
            SCOPED_TRACE(i);
            expectSameEvaluation(serial[i], parallel[i]);
        }
    }
}

TEST(Evaluate, ScoresAreRecomputableFromTheBuffers) {
    for (Detector detector : {Detector::Mask, Detector::Contour}) {
        SCOPED_TRACE(detectorName(detector));
        const RenderScene scene = studioScene(detector);
        for (Criterion criterion : {Criterion::Thirds, Criterion::Normals, Criterion::Combo}) {
            const ViewEvaluator evaluator(scene, criterion);
            ImageBuffers scratch;
            const Evaluation evaluation = evaluator.evaluateOne({45.0, 9.0, 5.0, 15.0}, scratch);
            ASSERT_TRUE(evaluation.valid);
            EXPECT_EQ(scratch.width, 160);
            EXPECT_EQ(scratch.height, 120);
            expectSameScores(evaluation.scores, scoreView(scratch, evaluator.scoring()));
            EXPECT_EQ(evaluation.quality, objectiveOf(criterion).quality(evaluation.scores));
        }
    }
}

}  // namespace
}  // namespace flypath
