// The report's charts: the SVG vocabulary with known answers, a line chart's parts, and the
// roadmap plot's nodes.
#include "charts.h"

#include <gtest/gtest.h>

#include <string>
#include <tuple>

namespace flypath::report_page {
namespace {

TEST(Svg, TickStepsAreRoundNumbers) {
    EXPECT_EQ(tickStep(10.0, 5), 2.0);
    EXPECT_EQ(tickStep(360.0, 12), 50.0);
    EXPECT_DOUBLE_EQ(tickStep(0.3, 5), 0.1);
    EXPECT_EQ(tickStep(0.0, 5), 1.0) << "an empty span";
    EXPECT_EQ(decimalsFor(5.0), 0);
    EXPECT_EQ(decimalsFor(0.1), 1);
    EXPECT_EQ(decimalsFor(0.05), 2);
}

TEST(Svg, PaddedRangeWidensShortSpansAndPadsBothSides) {
    auto [low, high] = paddedRange(0.0, 1.0, 0.1);
    EXPECT_DOUBLE_EQ(low, -0.06);
    EXPECT_DOUBLE_EQ(high, 1.06);
    std::tie(low, high) = paddedRange(2.0, 2.0, 1.0);
    EXPECT_DOUBLE_EQ(low, 1.5 - 0.06);
    EXPECT_DOUBLE_EQ(high, 2.5 + 0.06);
    std::tie(low, high) = paddedRange(1e300, -1e300, 1.0);
    EXPECT_EQ(low, 0.0) << "nothing to range over";
    EXPECT_EQ(high, 1.0);
}

TEST(Svg, TheQualityScaleRunsFromPurpleToYellow) {
    EXPECT_EQ(qualityColour(0.0), "#440154");
    EXPECT_EQ(qualityColour(1.0), "#fde725");
    EXPECT_EQ(qualityColour(2.0), "#fde725") << "clamped";
    QualityScale scale{0.5, 1.5};
    EXPECT_DOUBLE_EQ(scale.fraction(1.0), 0.5);
    EXPECT_EQ(scale.colour(1.5), qualityColour(1.0));
    const QualityScale single{1.0, 1.0};
    EXPECT_EQ(single.fraction(1.0), 1.0) << "one quality: the top colour";
}

TEST(Svg, APlotMapsItsDataRangeOntoItsInnerArea) {
    Plot plot;
    plot.xMin = 0;
    plot.xMax = 10;
    plot.yMin = -1;
    plot.yMax = 1;
    EXPECT_DOUBLE_EQ(plot.px(0), plot.left);
    EXPECT_DOUBLE_EQ(plot.px(10), plot.width - plot.right);
    EXPECT_DOUBLE_EQ(plot.py(-1), plot.height - plot.bottom);
    EXPECT_DOUBLE_EQ(plot.py(1), plot.top);
    const std::string axes = plot.axes("time <s>", "value");
    EXPECT_NE(axes.find("time &lt;s&gt;"), std::string::npos) << "labels are escaped";
    EXPECT_NE(plot.open("A & B", "label").find("A &amp; B"), std::string::npos);
}

int count(const std::string& text, const std::string& part) {
    int n = 0;
    for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
    return n;
}

TEST(LineChart, MarkersThresholdAndMarks) {
    LineChart chart{"Quality", "keyframe", "quality", {0, 1, 2}, {0.5, 0.9, 0.7}};
    EXPECT_EQ(count(lineChart(chart), "<circle"), 3) << "a marker a point";
    EXPECT_EQ(count(lineChart(chart), "stroke-dasharray=\"6 4\""), 0);
    chart.haveThreshold = true;
    chart.threshold = 0.96;
    chart.thresholdLabel = "high-weight list";
    chart.verticalMarks = {0.5, 1.5};
    chart.markers = false;
    const std::string svg = lineChart(chart);
    EXPECT_EQ(count(svg, "<circle"), 0);
    EXPECT_EQ(count(svg, "stroke-dasharray=\"6 4\""), 1) << "the threshold line";
    EXPECT_NE(svg.find(">high-weight list</text>"), std::string::npos);
    EXPECT_EQ(count(svg, "stroke=\"#ff3d9a\" stroke-opacity=\"0.35\""), 2);
    EXPECT_EQ(lineChart(LineChart{"empty"}), "") << "no points, no chart";
}

TEST(RoadmapPlot, EveryNodeAndEveryKeyframe) {
    PathFile path;
    path.orbit.arcDeg = 360;
    CameraConfig config;
    config.height = 5;
    for (int i = 0; i < 3; ++i) {
        config.angleDeg = 30.0 * i;
        path.roadmap.push_back({i - 1, i, config, 0.5 + 0.1 * i, i != 1});
    }
    PathKeyframe key;
    key.config = config;
    key.quality = 0.7;
    path.keyframes = {key};
    const std::string svg = roadmapPlot(path, QualityScale{0.5, 0.7}, true);
    EXPECT_EQ(count(svg, "r=\"3.2\""), 2) << "the valid nodes";
    EXPECT_EQ(count(svg, "l6 6m0 -6l-6 6"), 2) << "the invalid node and its legend entry";
    EXPECT_EQ(count(svg, "r=\"8\""), 1) << "the keyframe";
    EXPECT_NE(svg.find("height (scene units)"), std::string::npos);
}

}  // namespace
}  // namespace flypath::report_page
