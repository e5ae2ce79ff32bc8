#pragma once
// The report's charts as SVG: a small vocabulary (numbers, the quality colour scale, tick steps,
// a plot area with axes), line charts of a series (the scores along the path, the per-frame
// thirds error and rates) and the roadmap plots.
#include <string>
#include <utility>
#include <vector>

#include "flypath/assets/path_file.h"

namespace flypath::report_page {

// A coordinate with one decimal.
std::string num(double value);

// Viridis, sampled: dark purple (low quality) to yellow (high), for t in [0, 1].
std::string qualityColour(double t);

// Maps qualities onto the colour scale over the range the roadmap actually reached.
struct QualityScale {
    double low = 0.0;
    double high = 1.0;
    double fraction(double quality) const {
        return high > low ? (quality - low) / (high - low) : 1.0;
    }
    std::string colour(double quality) const { return qualityColour(fraction(quality)); }
};

// The scale as a labelled 160-pixel gradient bar at (x, y); `id` names its gradient.
std::string colourBar(const QualityScale& scale, const std::string& id, double x, double y);

// Round tick steps (1, 2, 5 x 10^k) for an axis spanning `span` with about `count` ticks.
double tickStep(double span, int count);
// Decimals that show a tick step exactly (at most 4).
int decimalsFor(double step);

// A plot area with axes, ticks and labels; maps data to pixels.
struct Plot {
    double width = 520, height = 220;
    double left = 56, right = 16, top = 28, bottom = 40;
    double xMin = 0, xMax = 1, yMin = 0, yMax = 1;
    double px(double x) const {
        return left + (xMax > xMin ? (x - xMin) / (xMax - xMin) : 0.5) * (width - left - right);
    }
    double py(double y) const {
        return height - bottom -
               (yMax > yMin ? (y - yMin) / (yMax - yMin) : 0.5) * (height - top - bottom);
    }
    // The <svg> element with its background and title (the element is left open).
    std::string open(const std::string& title, const std::string& label) const;
    // Grid lines, axes, tick labels and axis labels; xStep 0 picks about 8 x ticks.
    std::string axes(const std::string& xLabel, const std::string& yLabel, double xStep = 0) const;
};

// [low, high] widened to at least minimumSpan around its middle, then padded by 6% each side;
// [0, 1] when empty.
std::pair<double, double> paddedRange(double low, double high, double minimumSpan);

struct LineChart {
    std::string title;
    std::string xLabel;
    std::string yLabel;
    std::vector<double> xs, ys;
    std::string colour = "#1d5fa8";
    bool markers = true;
    bool haveThreshold = false;
    double threshold = 0;
    std::string thresholdLabel;
    std::vector<double> verticalMarks;  // keyframe positions on a time axis
    double minimumSpan = 0.05;
};

// The chart as SVG, "" without points. With markers each point is a dot that names its value.
std::string lineChart(const LineChart& chart);

// Every roadmap node by arc position and height (or pitch), coloured by quality, joined to the
// node it grew from, with the chosen path drawn over them.
std::string roadmapPlot(const PathFile& path, const QualityScale& scale, bool height);

}  // namespace flypath::report_page
