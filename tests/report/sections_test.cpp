// The report page's sections that depend on the path file alone.
#include "sections.h"

#include <gtest/gtest.h>

#include <string>

#include "support/test_support.h"

namespace flypath::report_page {
namespace {

PathFile threeKeyframes(Criterion criterion) {
    PathFile path;
    path.criterion = criterion;
    path.scene.sceneFile = "/scenes/wreck/scene.json";
    const double qualities[] = {0.8, 1.1, 0.6};
    for (int k = 0; k < 3; ++k) {
        PathKeyframe key;
        key.index = k;
        key.quality = qualities[k];
        key.thirdsError = 0.1 * k;
        key.normalsFraction = 0.3;
        key.weight = 1.0 - key.thirdsError + 0.3;
        key.config.height = 4.0 + k;
        key.config.pitchDeg = 10.0 + 5 * k;
        path.keyframes.push_back(key);
    }
    path.roadmap.push_back({-1, 0, {}, 0.2, true});
    path.roadmap.push_back({0, 1, {}, 5.0, false});  // invalid: not on the scale
    return path;
}

TEST(ReportSections, SummaryOfTheKeyframes) {
    const PathSummary summary = summarizePath(threeKeyframes(Criterion::Combo));
    EXPECT_EQ(summary.best, 1u);
    EXPECT_EQ(summary.worst, 2u);
    EXPECT_DOUBLE_EQ(summary.meanThirds, 0.1);
    EXPECT_DOUBLE_EQ(summary.meanNormals, 0.3);
    EXPECT_EQ(summary.heightMin, 4.0);
    EXPECT_EQ(summary.heightMax, 6.0);
    EXPECT_EQ(summary.pitchMax, 20.0);
    EXPECT_EQ(summary.scale.low, 0.2) << "valid roadmap nodes and the keyframes";
    EXPECT_EQ(summary.scale.high, 1.1);
}

TEST(ReportSections, TheLeadSaysWhatTheCriterionsQualityIs) {
    for (Criterion criterion : {Criterion::Thirds, Criterion::Flat}) {
        const PathFile path = threeKeyframes(criterion);
        const std::string lead = leadSection(path, summarizePath(path));
        EXPECT_NE(lead.find(std::string("the <b>") + criterionName(criterion) + "</b> criterion"),
                  std::string::npos)
            << lead;
        EXPECT_NE(lead.find("The best view is keyframe 1"), std::string::npos);
    }
    const PathFile flat = threeKeyframes(Criterion::Flat);
    EXPECT_NE(leadSection(flat, summarizePath(flat)).find("flat baseline"), std::string::npos);
}

TEST(ReportSections, TheVideoWhenItIsBesideThePage) {
    testing::TempDir dir;
    EXPECT_NE(videoSection(dir / "report.html").find("No flythrough.mp4"), std::string::npos);
    testing::writeText(dir / "flythrough.mp4", "");
    EXPECT_NE(videoSection(dir / "report.html").find("<video"), std::string::npos);
}

TEST(ReportSections, ReproduceRepeatsThePlanCommand) {
    const std::string section = reproduceSection(threeKeyframes(Criterion::Normals));
    EXPECT_NE(section.find("flypath plan /scenes/wreck/scene.json --criterion normals"),
              std::string::npos)
        << section;
    EXPECT_NE(section.find("none (the spline was clear everywhere)"), std::string::npos);
}

}  // namespace
}  // namespace flypath::report_page
