// The report as a library: a whole page written for a small planned path, checked without the
// flypath binary.
#include "flypath/report/report.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "flypath/pipeline/plan_scene.h"
#include "support/test_support.h"

namespace flypath {
namespace {

// A studio scene around the test box, planned small.
struct SmallPlan {
    RenderScene scene;
    PathFile path;
};

SmallPlan planSmall() {
    SceneSettings settings = testing::studioBoxSettings();
    settings.orbit.maxHeight = 8.0;
    settings.camera.heightMin = 2.0;
    settings.camera.heightMax = 5.0;
    settings.camera.heightDelta = 0.8;
    settings.evaluation.width = 80;
    settings.evaluation.height = 60;
    settings.planner.nodes = 4;
    settings.planner.rootCandidates = 16;
    settings.render.seconds = 2.0;
    settings.render.fps = 10.0;
    Expected<RenderScene> scene = RenderScene::fromModel(testing::boxModel(), settings);
    if (!scene.ok()) throw std::runtime_error(scene.error().message);
    PlanRequest request = PlanRequest::from(scene.value().settings());
    request.checkFraming = false;
    Expected<ScenePlan> plan = planScene(scene.value(), request);
    if (!plan.ok()) throw std::runtime_error(plan.error().message);
    SceneReference reference;
    reference.model = "/models/box.glb";
    reference.environment = EnvironmentType::Studio;
    PathFile path = makePathFile(plan.value(), scene.value(), reference, request);
    return {std::move(scene).value(), std::move(path)};
}

TEST(Report, PageShowsEveryPartAndKeyframe) {
    const SmallPlan small = planSmall();
    testing::TempDir dir;
    const auto html = dir / "report.html";
    ReportOptions options;
    options.quiet = true;
    options.topViewImage = false;
    std::vector<int> steps;
    options.progress = [&](int step, int total, const std::string&) {
        EXPECT_EQ(total, 4);
        steps.push_back(step);
    };
    Status status = writeReport(small.scene, small.path, html, options);
    ASSERT_TRUE(status.ok()) << status.error().message;
    EXPECT_EQ(steps, (std::vector<int>{1, 2, 3, 4}));
    const std::string page = testing::readFile(html);
    for (const char* id : {"top-view", "roadmap", "keyframes", "along-the-path", "reproduce"})
        EXPECT_NE(page.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
    for (std::size_t k = 0; k < small.path.keyframes.size(); ++k)
        EXPECT_NE(page.find("id=\"keyframe-" + std::to_string(k) + "\""), std::string::npos) << k;
    EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
    EXPECT_NE(page.find("box.glb (studio)"), std::string::npos);
    EXPECT_EQ(page.find("<script src"), std::string::npos) << "the page is self-contained";
}

TEST(Report, EmptyPathIsAnErrorAndWritesNothing) {
    SmallPlan small = planSmall();
    small.path.keyframes.clear();
    testing::TempDir dir;
    ReportOptions options;
    options.topViewImage = false;
    Status status = writeReport(small.scene, small.path, dir / "report.html", options);
    ASSERT_FALSE(status.ok());
    EXPECT_NE(status.error().message.find("keyframes"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(dir / "report.html"));
}

TEST(Report, PlanCommandLineRepeatsThePlan) {
    const SmallPlan small = planSmall();
    const std::string command = planCommandLine(small.path, "again.json");
    EXPECT_NE(command.find("flypath plan"), std::string::npos);
    EXPECT_NE(command.find("--model /models/box.glb"), std::string::npos) << command;
    EXPECT_NE(command.find("--seed " + std::to_string(small.path.seed)), std::string::npos);
    EXPECT_NE(command.find("-o again.json"), std::string::npos) << command;
}

}  // namespace
}  // namespace flypath
