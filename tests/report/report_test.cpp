// The report as a library: its HTML helpers with known answers, and a whole page written for a
// small planned path, checked without the flypath binary.
#include "flypath/report/report.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "flypath/pipeline/plan_scene.h"
#include "support/test_support.h"

namespace flypath {
namespace {

// Standard base64 decoding, the inverse of what a data URI holds.
std::string base64Decode(const std::string& text) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::string out;
    std::uint32_t bits = 0;
    int count = 0;
    for (char c : text) {
        const int v = value(c);
        if (v < 0) break;  // padding
        bits = (bits << 6) | std::uint32_t(v);
        count += 6;
        if (count >= 8) {
            count -= 8;
            out += char((bits >> count) & 0xff);
        }
    }
    return out;
}

TEST(ReportHtml, EscapesMarkupAndQuotes) {
    EXPECT_EQ(htmlEscape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
    EXPECT_EQ(htmlEscape("plain text"), "plain text");
}

TEST(ReportHtml, FormatsNumbersWithFixedDecimals) {
    EXPECT_EQ(formatNumber(1.23456, 3), "1.235");
    EXPECT_EQ(formatNumber(-1.26, 1), "-1.3");
    EXPECT_EQ(formatNumber(1.0 / 0.0, 2), "inf");
    EXPECT_EQ(formatNumber(2.0, 2), "2.00");
}

TEST(ReportHtml, PngDataUriHoldsAPngOfTheImage) {
    const int width = 3, height = 2;
    std::vector<std::uint8_t> rgb(width * height * 3, 0);
    rgb[0] = 255;  // one red pixel
    Expected<std::string> uri = pngDataUri(width, height, rgb);
    ASSERT_TRUE(uri.ok()) << uri.error().message;
    const std::string prefix = "data:image/png;base64,";
    ASSERT_EQ(uri.value().rfind(prefix, 0), 0u);
    const std::string png = base64Decode(uri.value().substr(prefix.size()));
    ASSERT_GE(png.size(), 8u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    // The IHDR chunk: width and height, big-endian, right after the signature and chunk header.
    EXPECT_EQ(std::uint8_t(png[19]), width);
    EXPECT_EQ(std::uint8_t(png[23]), height);
}

TEST(ReportHtml, PngDataUriRejectsPixelsOfTheWrongSize) {
    EXPECT_FALSE(pngDataUri(4, 4, std::vector<std::uint8_t>(10, 0)).ok());
}

TEST(ReportHtml, StyleSheetIsBuiltIn) {
    const std::string css = reportStyle();
    EXPECT_NE(css.find("font-family"), std::string::npos);
    EXPECT_EQ(css.find("http"), std::string::npos) << "nothing may be fetched";
}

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

TEST(Report, ContactSheetEnlargesByWholeFactors) {
    ScoredView view;
    view.width = 40;
    view.height = 30;
    view.overlay.assign(40 * 30 * 3, 200);
    const ContactSheet sheet = makeContactSheet({view, view, view}, 2, 100);
    // Each view enlarged 3x (120 >= 100 wide), two columns and two rows with 4-pixel gaps.
    EXPECT_EQ(sheet.width, 2 * 120 + 3 * 4);
    EXPECT_EQ(sheet.height, 2 * 90 + 3 * 4);
    EXPECT_EQ(sheet.rgb.size(), std::size_t(sheet.width) * sheet.height * 3);
}

}  // namespace
}  // namespace flypath
