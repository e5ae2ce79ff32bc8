// End to end on the built-in scene: the criteria against the paper's baselines.
#include "flypath/pipeline/plan_scene.h"

#include <gtest/gtest.h>

#include "flypath/assets/scene_file.h"
#include "flypath/pipeline/scene_loader.h"
#include "support/test_support.h"

namespace flypath {
namespace {

struct Means {
    double thirdsError = 0.0;
    double weight = 0.0;
};

Means keyframeMeans(const PlannedPath& path) {
    Means m;
    for (const RoadmapNode& node : path.keyframes) {
        m.thirdsError += node.evaluation.scores.thirdsError;
        m.weight += node.evaluation.scores.weight;
    }
    m.thirdsError /= double(path.keyframes.size());
    m.weight /= double(path.keyframes.size());
    return m;
}

TEST(PlanScene, CriteriaBeatTheFlatAndRandomBaselinesOverFiveSeeds) {
    auto settings = loadSceneFile(testing::builtInScene());
    ASSERT_TRUE(settings.ok()) << settings.error().message;
    // At the default evaluation size (320x240): at 160x120 one pixel row is 0.008 of thirds
    // error, too coarse for the planner to tell its children apart.
    auto scene = loadRenderScene(settings.value());
    ASSERT_TRUE(scene.ok()) << scene.error().message;

    auto mean = [&](Criterion criterion) {
        Means total;
        for (std::uint64_t seed = 1; seed <= 5; ++seed) {
            PlanRequest request = PlanRequest::from(scene->settings());
            request.criterion = criterion;
            request.planner.seed = seed;
            request.checkFraming = false;
            auto plan = planScene(scene.value(), request);
            EXPECT_TRUE(plan.ok()) << criterionName(criterion) << " seed " << seed << ": "
                                   << (plan.ok() ? "" : plan.error().message);
            if (!plan.ok()) continue;
            EXPECT_EQ(plan->path.keyframes.size(), std::size_t(scene->settings().planner.nodes));
            const Means m = keyframeMeans(plan->path);
            total.thirdsError += m.thirdsError / 5.0;
            total.weight += m.weight / 5.0;
        }
        return total;
    };
    const Means thirds = mean(Criterion::Thirds);
    const Means combo = mean(Criterion::Combo);
    const Means flat = mean(Criterion::Flat);
    const Means random = mean(Criterion::Random);
    EXPECT_LT(thirds.thirdsError, random.thirdsError);
    EXPECT_GT(combo.weight, random.weight);
    // Flat keeps the best of 200 root views at one height and pitch all around a wreck that
    // looks alike from every side: the margin comes from re-aiming every level onto the
    // thirds line (PrmOptions::refineFraming). Measured: thirds 0.004 against flat 0.026,
    // combo 1.062 against flat 1.034.
    EXPECT_LT(thirds.thirdsError, flat.thirdsError);
    EXPECT_GT(combo.weight, flat.weight);
    RecordProperty("thirds_error_thirds_flat_random", std::to_string(thirds.thirdsError) + " " +
                                                          std::to_string(flat.thirdsError) + " " +
                                                          std::to_string(random.thirdsError));
    RecordProperty("weight_combo_flat_random", std::to_string(combo.weight) + " " +
                                                   std::to_string(flat.weight) + " " +
                                                   std::to_string(random.weight));
}

}  // namespace
}  // namespace flypath
