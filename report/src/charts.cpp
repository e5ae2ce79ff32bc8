#include "charts.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "flypath/report/html.h"

namespace flypath::report_page {

std::string num(double value) { return formatNumber(value, 1); }

std::string qualityColour(double t) {
    static const double kStops[5][3] = {
        {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
    const int i = std::min(3, int(t));
    const double f = t - i;
    return fmt::format("#{:02x}{:02x}{:02x}",
                       int(std::lround(kStops[i][0] + f * (kStops[i + 1][0] - kStops[i][0]))),
                       int(std::lround(kStops[i][1] + f * (kStops[i + 1][1] - kStops[i][1]))),
                       int(std::lround(kStops[i][2] + f * (kStops[i + 1][2] - kStops[i][2]))));
}

std::string colourBar(const QualityScale& scale, const std::string& id, double x, double y) {
    std::ostringstream svg;
    svg << "<defs><linearGradient id=\"" << id << "\" x1=\"0\" x2=\"1\" y1=\"0\" y2=\"0\">";
    for (int i = 0; i <= 4; ++i)
        svg << "<stop offset=\"" << i * 25 << "%\" stop-color=\"" << qualityColour(i / 4.0)
            << "\"/>";
    svg << "</linearGradient></defs>";
    svg << "<rect x=\"" << num(x) << "\" y=\"" << num(y)
        << "\" width=\"160\" height=\"10\" fill=\"url(#" << id << ")\"/>";
    svg << "<text x=\"" << num(x) << "\" y=\"" << num(y + 23) << "\" font-size=\"11\">"
        << formatNumber(scale.low, 3) << "</text>";
    svg << "<text x=\"" << num(x + 160) << "\" y=\"" << num(y + 23)
        << "\" font-size=\"11\" text-anchor=\"end\">" << formatNumber(scale.high, 3) << "</text>";
    svg << "<text x=\"" << num(x + 80) << "\" y=\"" << num(y - 4)
        << "\" font-size=\"11\" text-anchor=\"middle\">quality</text>";
    return svg.str();
}

double tickStep(double span, int count) {
    if (!(span > 0)) return 1.0;
    const double raw = span / std::max(1, count);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (raw <= m * magnitude) return m * magnitude;
    return 10.0 * magnitude;
}

int decimalsFor(double step) {
    return step >= 1.0 ? 0 : std::min(4, int(std::ceil(-std::log10(step))));
}

std::string Plot::open(const std::string& title, const std::string& label) const {
    std::ostringstream svg;
    svg << "<svg viewBox=\"0 0 " << num(width) << " " << num(height) << "\" width=\"" << num(width)
        << "\" height=\"" << num(height) << "\" role=\"img\" aria-label=\"" << htmlEscape(label)
        << "\">";
    svg << "<rect x=\"0\" y=\"0\" width=\"" << num(width) << "\" height=\"" << num(height)
        << "\" fill=\"#ffffff\"/>";
    svg << "<text x=\"" << num(left) << "\" y=\"16\" font-size=\"13\" font-weight=\"600\">"
        << htmlEscape(title) << "</text>";
    return svg.str();
}

std::string Plot::axes(const std::string& xLabel, const std::string& yLabel, double xStep) const {
    std::ostringstream svg;
    const double x0 = left, x1 = width - right, y0 = height - bottom, y1 = top;
    svg << "<g stroke=\"#c9ced6\" stroke-width=\"1\">";
    const double yStep = tickStep(yMax - yMin, 5);
    for (double y = std::ceil(yMin / yStep) * yStep; y <= yMax + 1e-9; y += yStep)
        svg << "<line x1=\"" << num(x0) << "\" x2=\"" << num(x1) << "\" y1=\"" << num(py(y))
            << "\" y2=\"" << num(py(y)) << "\" stroke-dasharray=\"2 3\"/>";
    svg << "<line x1=\"" << num(x0) << "\" x2=\"" << num(x1) << "\" y1=\"" << num(y0) << "\" y2=\""
        << num(y0) << "\" stroke=\"#6b7482\"/>";
    svg << "<line x1=\"" << num(x0) << "\" x2=\"" << num(x0) << "\" y1=\"" << num(y0) << "\" y2=\""
        << num(y1) << "\" stroke=\"#6b7482\"/>";
    svg << "</g><g font-size=\"11\" fill=\"#4a5466\">";
    for (double y = std::ceil(yMin / yStep) * yStep; y <= yMax + 1e-9; y += yStep)
        svg << "<text x=\"" << num(x0 - 5) << "\" y=\"" << num(py(y) + 4)
            << "\" text-anchor=\"end\">"
            << formatNumber(std::abs(y) < 1e-9 * yStep ? 0.0 : y, decimalsFor(yStep)) << "</text>";
    if (xStep <= 0) xStep = tickStep(xMax - xMin, 8);
    for (double x = std::ceil(xMin / xStep) * xStep; x <= xMax + 1e-9; x += xStep)
        svg << "<text x=\"" << num(px(x)) << "\" y=\"" << num(y0 + 15)
            << "\" text-anchor=\"middle\">" << formatNumber(x, decimalsFor(xStep)) << "</text>";
    svg << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num(height - 6)
        << "\" text-anchor=\"middle\">" << htmlEscape(xLabel) << "</text>";
    svg << "<text transform=\"translate(13 " << num((y0 + y1) / 2)
        << ") rotate(-90)\" text-anchor=\"middle\">" << htmlEscape(yLabel) << "</text>";
    svg << "</g>";
    return svg.str();
}

std::pair<double, double> paddedRange(double low, double high, double minimumSpan) {
    if (!(high >= low)) return {0.0, 1.0};
    if (high - low < minimumSpan) {
        const double middle = 0.5 * (low + high);
        low = middle - 0.5 * minimumSpan;
        high = middle + 0.5 * minimumSpan;
    }
    const double pad = 0.06 * (high - low);
    return {low - pad, high + pad};
}

std::string lineChart(const LineChart& chart) {
    Plot plot;
    if (chart.xs.empty()) return {};
    plot.xMin = *std::min_element(chart.xs.begin(), chart.xs.end());
    plot.xMax = std::max(plot.xMin + 1, *std::max_element(chart.xs.begin(), chart.xs.end()));
    double low = *std::min_element(chart.ys.begin(), chart.ys.end());
    double high = *std::max_element(chart.ys.begin(), chart.ys.end());
    if (chart.haveThreshold) {
        low = std::min(low, chart.threshold);
        high = std::max(high, chart.threshold);
    }
    std::tie(plot.yMin, plot.yMax) = paddedRange(low, high, chart.minimumSpan);
    std::ostringstream svg;
    svg << plot.open(chart.title, chart.title);
    svg << plot.axes(chart.xLabel, chart.yLabel, chart.markers ? 1.0 : 0.0);
    for (double mark : chart.verticalMarks)
        svg << "<line x1=\"" << num(plot.px(mark)) << "\" x2=\"" << num(plot.px(mark)) << "\" y1=\""
            << num(plot.top) << "\" y2=\"" << num(plot.height - plot.bottom)
            << "\" stroke=\"#ff3d9a\" stroke-opacity=\"0.35\"/>";
    if (chart.haveThreshold) {
        svg << "<line x1=\"" << num(plot.left) << "\" x2=\"" << num(plot.width - plot.right)
            << "\" y1=\"" << num(plot.py(chart.threshold)) << "\" y2=\""
            << num(plot.py(chart.threshold))
            << "\" stroke=\"#2a9d5b\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>";
        svg << "<text x=\"" << num(plot.width - plot.right - 4) << "\" y=\""
            << num(plot.py(chart.threshold) - 5)
            << "\" font-size=\"11\" fill=\"#2a9d5b\" text-anchor=\"end\">"
            << htmlEscape(chart.thresholdLabel) << "</text>";
    }
    svg << "<polyline points=\"";
    for (std::size_t i = 0; i < chart.xs.size(); ++i)
        svg << num(plot.px(chart.xs[i])) << "," << num(plot.py(chart.ys[i])) << " ";
    svg << "\" fill=\"none\" stroke=\"" << chart.colour << "\" stroke-width=\"2\"/>";
    if (chart.markers)
        for (std::size_t i = 0; i < chart.xs.size(); ++i)
            svg << "<circle cx=\"" << num(plot.px(chart.xs[i])) << "\" cy=\""
                << num(plot.py(chart.ys[i])) << "\" r=\"3.5\" fill=\"" << chart.colour
                << "\"><title>keyframe " << i << ": " << formatNumber(chart.ys[i], 4)
                << "</title></circle>";
    svg << "</svg>";
    return svg.str();
}

std::string roadmapPlot(const PathFile& path, const QualityScale& scale, bool height) {
    Plot plot;
    plot.width = 1060;
    plot.height = 330;
    plot.left = 62;
    plot.right = 210;
    plot.xMin = 0;
    plot.xMax = std::max(1.0, path.orbit.arcDeg);
    auto value = [height](const CameraConfig& c) { return height ? c.height : c.pitchDeg; };
    double low = 1e300, high = -1e300;
    for (const PathRoadmapNode& node : path.roadmap) {
        low = std::min(low, value(node.config));
        high = std::max(high, value(node.config));
    }
    for (const PathKeyframe& key : path.keyframes) {
        low = std::min(low, value(key.config));
        high = std::max(high, value(key.config));
    }
    std::tie(plot.yMin, plot.yMax) = paddedRange(low, high, 1.0);
    const std::string label = height ? "height (scene units)" : "pitch (degrees below horizon)";
    std::ostringstream svg;
    svg << plot.open(std::string("Roadmap: ") + (height ? "height" : "pitch") +
                         " of every candidate along the orbit",
                     "Roadmap nodes by arc position and " + label);
    svg << plot.axes("position along the orbit (degrees)", label,
                     tickStep(plot.xMax - plot.xMin, 12));
    svg << "<g stroke=\"#7a8494\" stroke-opacity=\"0.28\" stroke-width=\"1\">";
    for (const PathRoadmapNode& node : path.roadmap) {
        if (node.parent < 0 || std::size_t(node.parent) >= path.roadmap.size()) continue;
        const CameraConfig& parent = path.roadmap[std::size_t(node.parent)].config;
        svg << "<line x1=\"" << num(plot.px(parent.angleDeg)) << "\" y1=\""
            << num(plot.py(value(parent))) << "\" x2=\"" << num(plot.px(node.config.angleDeg))
            << "\" y2=\"" << num(plot.py(value(node.config))) << "\"/>";
    }
    svg << "</g><g>";
    for (const PathRoadmapNode& node : path.roadmap) {
        const double x = plot.px(node.config.angleDeg), y = plot.py(value(node.config));
        if (!node.valid) {
            svg << "<path d=\"M" << num(x - 3) << " " << num(y - 3) << "l6 6m0 -6l-6 6\" "
                << "stroke=\"#9aa1ab\" stroke-width=\"1.2\"/>";
            continue;
        }
        svg << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"3.2\" fill=\""
            << scale.colour(node.quality) << "\" fill-opacity=\"0.9\"/>";
    }
    svg << "</g><polyline points=\"";
    for (const PathKeyframe& key : path.keyframes)
        svg << num(plot.px(key.config.angleDeg)) << "," << num(plot.py(value(key.config))) << " ";
    svg << "\" fill=\"none\" stroke=\"#ff3d9a\" stroke-width=\"2.5\"/>";
    for (const PathKeyframe& key : path.keyframes) {
        const double x = plot.px(key.config.angleDeg), y = plot.py(value(key.config));
        svg << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"8\" fill=\""
            << scale.colour(key.quality) << "\" stroke=\"#ff3d9a\" stroke-width=\"2.5\"/>";
        svg << "<text x=\"" << num(x) << "\" y=\"" << num(y - 12)
            << "\" font-size=\"11\" font-weight=\"700\" text-anchor=\"middle\">" << key.index
            << "</text>";
    }
    const double legendX = plot.width - plot.right + 24;
    svg << colourBar(scale, height ? "heightQuality" : "pitchQuality", legendX, 60);
    svg << "<g font-size=\"11\" fill=\"#333d4d\">"
        << "<line x1=\"" << num(legendX) << "\" x2=\"" << num(legendX + 24)
        << "\" y1=\"112\" y2=\"112\" stroke=\"#ff3d9a\" stroke-width=\"2.5\"/>"
        << "<text x=\"" << num(legendX + 30) << "\" y=\"116\">chosen path</text>"
        << "<line x1=\"" << num(legendX) << "\" x2=\"" << num(legendX + 24)
        << "\" y1=\"134\" y2=\"134\" stroke=\"#7a8494\" stroke-opacity=\"0.5\"/>"
        << "<text x=\"" << num(legendX + 30) << "\" y=\"138\">grown from (parent-child)</text>"
        << "<path d=\"M" << num(legendX + 9) << " 153l6 6m0 -6l-6 6\" stroke=\"#9aa1ab\"/>"
        << "<text x=\"" << num(legendX + 30) << "\" y=\"160\">invalid camera (quality 0)</text>"
        << "</g>";
    svg << "</svg>";
    return svg.str();
}

}  // namespace flypath::report_page
