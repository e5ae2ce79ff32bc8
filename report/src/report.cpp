#include "flypath/report/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "flypath/assets/image_io.h"
#include "flypath/core/atomic_file.h"
#include "flypath/pipeline/plan_scene.h"
#include "flypath/pipeline/playback.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/planner/objectives.h"
#include "flypath/planner/prm.h"
#include "flypath/planner/spline.h"
#include "flypath/scoring/evaluation.h"
#include "flypath/scoring/overlay.h"
#include "report_css.h"

namespace flypath {

std::string htmlEscape(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string formatNumber(double value, int decimals) {
    if (!std::isfinite(value)) return value > 0 ? "inf" : (value < 0 ? "-inf" : "n/a");
    return fmt::format("{:.{}f}", value, decimals);
}

namespace {

// Inside this file a failure unwinds to writeReport, which returns it as a Status; nothing is
// thrown out of the module.
struct ReportFailure {
    Error error;
};

template <class T>
T orThrow(Expected<T> value) {
    if (!value) throw ReportFailure{value.error()};
    return std::move(value).value();
}

std::string dataUri(int width, int height, const std::vector<std::uint8_t>& rgb) {
    return orThrow(pngDataUri(width, height, rgb));
}

}  // namespace

Expected<std::string> pngDataUri(int width, int height, const std::vector<std::uint8_t>& rgb) {
    if (rgb.size() != std::size_t(width) * std::size_t(height) * 3)
        return Error::runtime("pngDataUri: the pixels are not width x height RGB");
    Expected<std::string> png = encodePngRgb8(width, height, rgb.data());
    if (!png) return png.error();
    return "data:image/png;base64," + base64Encode(png.value());
}

const char* reportStyle() { return kReportCss; }

std::vector<ScoredView> scoreViews(const RenderScene& scene, Criterion criterion,
                                   const std::vector<CameraConfig>& configs) {
    const ViewEvaluator evaluator(scene, criterion);
    const std::vector<Evaluation> evaluations = evaluator.evaluate(configs);
    const SceneSettings& settings = scene.settings();
    RenderOptions render = evaluator.renderOptions();
    render.shade = true;         // people see the view in colour, whatever the detector needed
    render.subjectOnly = false;  // and in full
    render.parallel = true;
    std::vector<ScoredView> views;
    ImageBuffers shaded;
    for (std::size_t i = 0; i < configs.size(); ++i) {
        scene.render(poseFromConfig(configs[i], settings.orbit, settings.camera.fovDeg), render,
                     shaded);
        ScoredView view;
        view.config = configs[i];
        view.evaluation = evaluations[i];
        view.width = shaded.width;
        view.height = shaded.height;
        view.overlay = drawOverlay(shaded, evaluations[i].scores, evaluator.scoring()).rgb;
        views.push_back(std::move(view));
    }
    return views;
}

ContactSheet makeContactSheet(const std::vector<ScoredView>& views, int columns, int minWidth) {
    ContactSheet sheet;
    if (views.empty()) return sheet;
    const int viewWidth = views.front().width;
    const int viewHeight = views.front().height;
    const int factor = std::max(1, (minWidth + viewWidth - 1) / std::max(1, viewWidth));
    const int gap = 4;
    columns = std::max(1, std::min<int>(columns, int(views.size())));
    const int rows = (int(views.size()) + columns - 1) / columns;
    const int cellWidth = viewWidth * factor;
    const int cellHeight = viewHeight * factor;
    sheet.width = columns * cellWidth + (columns + 1) * gap;
    sheet.height = rows * cellHeight + (rows + 1) * gap;
    sheet.rgb.assign(std::size_t(sheet.width) * sheet.height * 3, 40);
    for (std::size_t v = 0; v < views.size(); ++v) {
        const ScoredView& view = views[v];
        const int left = gap + int(v % columns) * (cellWidth + gap);
        const int top = gap + int(v / columns) * (cellHeight + gap);
        for (int y = 0; y < cellHeight; ++y) {
            const int sourceRow = std::min(view.height - 1, y / factor);
            for (int x = 0; x < cellWidth; ++x) {
                const int sourceColumn = std::min(view.width - 1, x / factor);
                const std::size_t from = (std::size_t(sourceRow) * view.width + sourceColumn) * 3;
                const std::size_t to = (std::size_t(top + y) * sheet.width + left + x) * 3;
                for (int c = 0; c < 3; ++c) sheet.rgb[to + c] = view.overlay[from + c];
            }
        }
    }
    return sheet;
}

namespace {

std::string shellQuote(const std::string& text) {
    if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUV"
                                                "WXYZ0123456789_-./=:,+@") == std::string::npos)
        return text;
    std::string out = "'";
    for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

}  // namespace

std::string planCommandLine(const PathFile& path, const std::string& output) {
    std::string command = "flypath plan";
    if (path.scene.isModel()) {
        command += " --model " + shellQuote(path.scene.model.string()) + " --environment " +
                   enumName(path.scene.environment);
    } else {
        command += " " + shellQuote(path.scene.sceneFile.string());
    }
    command += std::string(" --criterion ") + criterionName(path.criterion);
    if (path.bestOf > 1) {
        command += " --seed " + std::to_string(path.planner.seed) + " --best-of " +
                   std::to_string(path.bestOf);
    } else {
        command += " --seed " + std::to_string(path.seed);
    }
    command += " --nodes " + std::to_string(path.keyframes.size());
    command += " --batch " + std::to_string(path.planner.batch);
    return command + " -o " + shellQuote(output);
}

namespace {

// ---------------------------------------------------------------------------------------------
// Small SVG vocabulary.

std::string num(double value) { return formatNumber(value, 1); }

// Viridis, sampled: dark purple (low quality) to yellow (high).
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

// Maps qualities onto the colour scale over the range the roadmap actually reached.
struct QualityScale {
    double low = 0.0;
    double high = 1.0;
    double fraction(double quality) const {
        return high > low ? (quality - low) / (high - low) : 1.0;
    }
    std::string colour(double quality) const { return qualityColour(fraction(quality)); }
};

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

// Round tick steps (1, 2, 5 x 10^k) for an axis spanning `span` with about `count` ticks.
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
    std::string open(const std::string& title, const std::string& label) const {
        std::ostringstream svg;
        svg << "<svg viewBox=\"0 0 " << num(width) << " " << num(height) << "\" width=\""
            << num(width) << "\" height=\"" << num(height) << "\" role=\"img\" aria-label=\""
            << htmlEscape(label) << "\">";
        svg << "<rect x=\"0\" y=\"0\" width=\"" << num(width) << "\" height=\"" << num(height)
            << "\" fill=\"#ffffff\"/>";
        svg << "<text x=\"" << num(left) << "\" y=\"16\" font-size=\"13\" font-weight=\"600\">"
            << htmlEscape(title) << "</text>";
        return svg.str();
    }
    std::string axes(const std::string& xLabel, const std::string& yLabel, double xStep = 0) const {
        std::ostringstream svg;
        const double x0 = left, x1 = width - right, y0 = height - bottom, y1 = top;
        svg << "<g stroke=\"#c9ced6\" stroke-width=\"1\">";
        const double yStep = tickStep(yMax - yMin, 5);
        for (double y = std::ceil(yMin / yStep) * yStep; y <= yMax + 1e-9; y += yStep)
            svg << "<line x1=\"" << num(x0) << "\" x2=\"" << num(x1) << "\" y1=\"" << num(py(y))
                << "\" y2=\"" << num(py(y)) << "\" stroke-dasharray=\"2 3\"/>";
        svg << "<line x1=\"" << num(x0) << "\" x2=\"" << num(x1) << "\" y1=\"" << num(y0)
            << "\" y2=\"" << num(y0) << "\" stroke=\"#6b7482\"/>";
        svg << "<line x1=\"" << num(x0) << "\" x2=\"" << num(x0) << "\" y1=\"" << num(y0)
            << "\" y2=\"" << num(y1) << "\" stroke=\"#6b7482\"/>";
        svg << "</g><g font-size=\"11\" fill=\"#4a5466\">";
        for (double y = std::ceil(yMin / yStep) * yStep; y <= yMax + 1e-9; y += yStep)
            svg << "<text x=\"" << num(x0 - 5) << "\" y=\"" << num(py(y) + 4)
                << "\" text-anchor=\"end\">"
                << formatNumber(std::abs(y) < 1e-9 * yStep ? 0.0 : y, decimalsFor(yStep))
                << "</text>";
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
};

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

// ---------------------------------------------------------------------------------------------
// Top view (the paper's Figure 1).

struct TopViewFrame {
    double minX = 0, minZ = 0, spanX = 1, spanZ = 1;
    int width = 960, height = 720;
    double sx(double x) const { return (x - minX) / spanX * width; }
    double sy(double z) const { return (z - minZ) / spanZ * height; }
};

TopViewFrame topViewFrame(const PathFile& path, const Bounds& subject) {
    const OrbitSettings& orbit = path.orbit;
    double minX = orbit.centre.x - orbit.radiusMax, maxX = orbit.centre.x + orbit.radiusMax;
    double minZ = orbit.centre.z - orbit.zScale * orbit.radiusMax;
    double maxZ = orbit.centre.z + orbit.zScale * orbit.radiusMax;
    if (!subject.empty()) {
        minX = std::min(minX, double(subject.min.x));
        maxX = std::max(maxX, double(subject.max.x));
        minZ = std::min(minZ, double(subject.min.z));
        maxZ = std::max(maxZ, double(subject.max.z));
    }
    for (const PathKeyframe& key : path.keyframes) {
        minX = std::min(minX, key.pose.position.x);
        maxX = std::max(maxX, key.pose.position.x);
        minZ = std::min(minZ, key.pose.position.z);
        maxZ = std::max(maxZ, key.pose.position.z);
    }
    const double pad = 0.1 * std::max(maxX - minX, maxZ - minZ);
    TopViewFrame frame;
    frame.minX = minX - pad;
    frame.minZ = minZ - pad;
    frame.spanX = std::max(1e-6, maxX - minX + 2 * pad);
    frame.spanZ = std::max(1e-6, maxZ - minZ + 2 * pad);
    frame.width = 960;
    frame.height = std::clamp(int(std::lround(960 * frame.spanZ / frame.spanX)), 240, 1400);
    frame.spanZ = frame.spanX * frame.height / frame.width;  // square pixels
    frame.minZ = 0.5 * (minZ + maxZ) - 0.5 * frame.spanZ;
    return frame;
}

// The scene from straight above, without water haze or caustics (as the paper's Figure 1),
// framed so that the plane through the orbit centre maps exactly onto the SVG coordinates.
std::string topViewImage(const RenderScene& scene, const PathFile& path, const TopViewFrame& frame,
                         bool quiet) {
    SceneSettings clear = scene.settings();
    clear.underwater.fogDensity = 0.0;
    clear.underwater.causticsStrength = 0.0;
    clear.underwater.absorption = glm::dvec3(0.0);
    Expected<RenderScene> built = loadRenderScene(clear);
    if (!built) {
        if (!quiet)
            std::fprintf(stderr, "report: no top view image (%s)\n", built.error().message.c_str());
        return {};
    }
    constexpr double kFovDeg = 20.0;  // narrow: little parallax between seafloor and cameras
    const double halfZ = 0.5 * frame.spanZ;
    const double distance = halfZ / std::tan(glm::radians(0.5 * kFovDeg));
    CameraPose pose;
    pose.position = {frame.minX + 0.5 * frame.spanX, path.orbit.centre.y + distance,
                     frame.minZ + 0.5 * frame.spanZ};
    pose.direction = {0.0, -1.0, 0.0};
    pose.up = {0.0, 0.0, -1.0};  // image right = +x, image down = +z: the SVG's axes
    pose.fovDeg = kFovDeg;
    // Anti-aliased as a still is (README "Sampling"), up to 8 samples where the seafloor's
    // rocks, the subject and the seaweed have edges.
    RenderSettings settings;
    settings.width = frame.width;
    settings.height = frame.height;
    settings.spp = 8;
    const RenderOptions options = frameRenderOptions(settings);
    ImageBuffers image;
    built->render(pose, options, image);
    return dataUri(image.width, image.height, toRgb8(image));
}

std::string topViewSvg(const RenderScene& scene, const PathFile& path, const QualityScale& scale,
                       const ReportOptions& options) {
    const Bounds& subject = scene.subjectBounds();
    const TopViewFrame frame = topViewFrame(path, subject);
    const OrbitSettings& orbit = path.orbit;
    std::ostringstream svg;
    svg << "<svg viewBox=\"0 0 " << frame.width << " " << frame.height << "\" width=\""
        << frame.width << "\" height=\"" << frame.height
        << "\" role=\"img\" aria-label=\"Top view of the camera path\">";
    svg << "<rect width=\"" << frame.width << "\" height=\"" << frame.height
        << "\" fill=\"#2b4a52\"/>";
    if (options.topViewImage) {
        const std::string image = topViewImage(scene, path, frame, options.quiet);
        if (!image.empty())
            svg << "<image x=\"0\" y=\"0\" width=\"" << frame.width << "\" height=\""
                << frame.height << "\" href=\"" << image << "\"/>";
    }
    // The allowed band of the orbit: between radius_min and radius_max.
    auto ellipsePoints = [&](double radius, bool reverse) {
        std::ostringstream points;
        const int steps = 180;
        for (int i = 0; i <= steps; ++i) {
            const int j = reverse ? steps - i : i;
            const double angle = glm::radians(orbit.arcDeg * j / steps);
            points << num(frame.sx(orbit.centre.x + radius * std::cos(angle))) << ","
                   << num(frame.sy(orbit.centre.z + orbit.zScale * radius * std::sin(angle)))
                   << " ";
        }
        return points.str();
    };
    svg << "<polygon points=\"" << ellipsePoints(orbit.radiusMax, false)
        << ellipsePoints(orbit.radiusMin, true)
        << "\" fill=\"#ffffff\" fill-opacity=\"0.18\" fill-rule=\"evenodd\" stroke=\"none\"/>";
    for (double radius : {orbit.radiusMin, orbit.radiusMax})
        svg << "<polyline points=\"" << ellipsePoints(radius, false)
            << "\" fill=\"none\" stroke=\"#ffffff\" stroke-opacity=\"0.75\" stroke-width=\"1.2\" "
               "stroke-dasharray=\"6 5\"/>";
    // The subject's bounding-box footprint and the orbit centre.
    if (!subject.empty()) {
        svg << "<rect x=\"" << num(frame.sx(subject.min.x)) << "\" y=\""
            << num(frame.sy(subject.min.z)) << "\" width=\""
            << num(frame.sx(subject.max.x) - frame.sx(subject.min.x)) << "\" height=\""
            << num(frame.sy(subject.max.z) - frame.sy(subject.min.z))
            << "\" fill=\"none\" stroke=\"#7CFC8A\" stroke-width=\"2\" stroke-dasharray=\"8 4\"/>";
    }
    // Several subjects: each one's footprint, named; points of interest as labelled diamonds.
    const std::vector<Bounds>& each = scene.subjectBoundsEach();
    if (each.size() > 1) {
        for (std::size_t i = 0; i < each.size(); ++i) {
            if (each[i].empty()) continue;
            const std::string name = i < path.subjectNames.size() ? path.subjectNames[i] : "";
            svg << "<rect x=\"" << num(frame.sx(each[i].min.x)) << "\" y=\""
                << num(frame.sy(each[i].min.z)) << "\" width=\""
                << num(frame.sx(each[i].max.x) - frame.sx(each[i].min.x)) << "\" height=\""
                << num(frame.sy(each[i].max.z) - frame.sy(each[i].min.z))
                << "\" fill=\"#7CFC8A\" fill-opacity=\"0.12\" stroke=\"#7CFC8A\" "
                   "stroke-width=\"1.5\"/><text x=\""
                << num(frame.sx(each[i].min.x)) << "\" y=\"" << num(frame.sy(each[i].min.z) - 4)
                << "\" font-size=\"12\" fill=\"#ffffff\">" << htmlEscape(name) << "</text>";
        }
    }
    for (const PathPoint& point : path.points) {
        const double px = frame.sx(point.position.x), pz = frame.sy(point.position.z);
        svg << "<path d=\"M" << num(px) << " " << num(pz - 7) << "l7 7l-7 7l-7 -7z\" "
            << "fill=\"#ffd23f\" stroke=\"#1b1b1b\" stroke-width=\"1.2\"/><text x=\"" << num(px + 9)
            << "\" y=\"" << num(pz + 4) << "\" font-size=\"12\" fill=\"#ffd23f\">"
            << htmlEscape(point.name) << "</text>";
    }
    const double cx = frame.sx(orbit.centre.x), cz = frame.sy(orbit.centre.z);
    svg << "<path d=\"M" << num(cx - 7) << " " << num(cz) << "h14M" << num(cx) << " " << num(cz - 7)
        << "v14\" stroke=\"#ffffff\" stroke-width=\"2\"/>";
    // The flown spline, sampled finely.
    const CameraSpline spline = splineFor(path);
    svg << "<polyline points=\"";
    const int samples = 600;
    for (int i = 0; i <= samples; ++i) {
        const glm::dvec3 p = spline.poseAt(double(i) / samples).position;
        svg << num(frame.sx(p.x)) << "," << num(frame.sy(p.z)) << " ";
    }
    svg << "\" fill=\"none\" stroke=\"#ff3d9a\" stroke-width=\"3\" stroke-linejoin=\"round\"/>";
    // Direction of travel, halfway between the first two keyframes.
    if (path.keyframes.size() >= 2) {
        const double u = 0.5 * (spline.keyframeParameter(0) + spline.keyframeParameter(1));
        const glm::dvec3 a = spline.poseAt(u).position;
        const glm::dvec3 b = spline.poseAt(std::min(1.0, u + 0.01)).position;
        const double angle =
            std::atan2(frame.sy(b.z) - frame.sy(a.z), frame.sx(b.x) - frame.sx(a.x));
        svg << "<g transform=\"translate(" << num(frame.sx(a.x)) << " " << num(frame.sy(a.z))
            << ") rotate(" << num(glm::degrees(angle))
            << ")\"><path d=\"M-9 -8 L9 0 L-9 8 Z\" fill=\"#ff3d9a\" stroke=\"#ffffff\" "
               "stroke-width=\"1.5\"/></g>";
    }
    // Keyframes: where the camera is and which way it looks.
    for (const PathKeyframe& key : path.keyframes) {
        const glm::dvec3 p = key.pose.position;
        glm::dvec2 look{key.pose.direction.x, key.pose.direction.z};
        if (glm::length(look) > 1e-9) look = glm::normalize(look);
        const double x = frame.sx(p.x), y = frame.sy(p.z);
        svg << "<line x1=\"" << num(x) << "\" y1=\"" << num(y) << "\" x2=\"" << num(x + 30 * look.x)
            << "\" y2=\"" << num(y + 30 * look.y)
            << "\" stroke=\"#ffffff\" stroke-width=\"2\" stroke-opacity=\"0.85\"/>";
        svg << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"11\" fill=\""
            << scale.colour(key.quality) << "\" stroke=\"#ffffff\" stroke-width=\"2\"/>";
        svg << "<text x=\"" << num(x) << "\" y=\"" << num(y + 4)
            << "\" font-size=\"11\" font-weight=\"700\" text-anchor=\"middle\" fill=\""
            << (scale.fraction(key.quality) > 0.55 ? "#111111" : "#ffffff") << "\">" << key.index
            << "</text>";
    }
    // Scale bar: a round length near a fifth of the width.
    const double barLength = tickStep(frame.spanX / 5, 1);
    const double barPixels = barLength / frame.spanX * frame.width;
    svg << "<g transform=\"translate(16 " << frame.height - 18 << ")\">"
        << "<rect x=\"-6\" y=\"-20\" width=\"" << num(barPixels + 80)
        << "\" height=\"30\" rx=\"4\" fill=\"#000000\" fill-opacity=\"0.45\"/>"
        << "<path d=\"M0 0h" << num(barPixels) << "\" stroke=\"#ffffff\" stroke-width=\"3\"/>"
        << "<text x=\"" << num(barPixels + 6) << "\" y=\"4\" font-size=\"12\" fill=\"#ffffff\">"
        << formatNumber(barLength, decimalsFor(barLength)) << " units</text></g>";
    svg << "<g transform=\"translate(" << frame.width - 190 << " 18)\">"
        << "<rect x=\"-10\" y=\"-14\" width=\"190\" height=\"50\" rx=\"4\" fill=\"#ffffff\" "
           "fill-opacity=\"0.85\"/>"
        << colourBar(scale, "topQuality", 5, 5) << "</g>";
    svg << "</svg>";
    return svg.str();
}

// ---------------------------------------------------------------------------------------------
// Roadmap plots: every node by arc position and height or pitch.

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

// ---------------------------------------------------------------------------------------------
// Charts along the path.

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

// ---------------------------------------------------------------------------------------------
// The page.

std::string stat(const std::string& value, const std::string& label) {
    return "<div class=\"stat\"><b>" + value + "</b><span>" + label + "</span></div>";
}

std::string row(const std::string& name, const std::string& value) {
    return "<tr><th>" + name + "</th><td>" + value + "</td></tr>";
}

std::string keyframeCard(const PathKeyframe& key, const ScoredView& view, const PathFile& path,
                         const std::string& tag) {
    const ViewScores& s = view.evaluation.scores;
    const double thirdsGood = path.planner.highWeightThirdsError;
    std::ostringstream html;
    html << "<div class=\"card"
         << (tag == "best"      ? " best"
             : tag == "weakest" ? " worst"
                                : "")
         << "\" id=\"keyframe-" << key.index << "\">";
    html << "<h3>Keyframe " << key.index;
    if (tag == "best") html << "<span class=\"tag\">best view</span>";
    if (tag == "weakest") html << "<span class=\"tag worst\">weakest view</span>";
    html << "</h3>";
    html << "<img alt=\"keyframe " << key.index << " with its score overlay\" src=\""
         << dataUri(view.width, view.height, view.overlay) << "\">";
    html << "<p>" << formatNumber(key.config.angleDeg, 0) << "&deg; along the orbit, radius "
         << formatNumber(key.config.radius, 1) << ", height " << formatNumber(key.config.height, 1)
         << ", looking " << formatNumber(key.config.pitchDeg, 1) << "&deg; down";
    if (key.config.yawDeg != 0.0) {
        html << ", turned " << formatNumber(std::abs(key.config.yawDeg), 1) << "&deg; "
             << (key.config.yawDeg > 0 ? "left" : "right") << " of the orbit centre";
    }
    html << ".</p>";
    // What the keyframe frames: each subject's share, and the points of interest.
    if (key.subjects.size() > 1 || !key.points.empty()) {
        html << "<p class=\"frames\">";
        if (key.subjects.size() > 1) {
            html << "Subjects: ";
            for (std::size_t i = 0; i < key.subjects.size(); ++i) {
                const PathSubjectScore& subject = key.subjects[i];
                html << (i ? ", " : "") << htmlEscape(subject.name) << " "
                     << formatNumber(100 * subject.pixelsFraction, 1) << "%"
                     << (subject.pixelsFraction >= path.evaluation.subjectSeenFraction
                             ? ""
                             : " (not seen)");
            }
            html << ". ";
        }
        for (const PathPointScore& point : key.points) {
            html << "<span class=\"chip " << (point.framed ? "good" : "weak") << "\">"
                 << htmlEscape(point.name) << ": "
                 << (point.framed ? "framed"
                     : point.visible
                         ? "seen, " + formatNumber(point.thirdsDistance, 2) + " from a thirds point"
                         : std::string("not seen"))
                 << "</span>";
        }
        html << "</p>";
    }
    html << "<p>";
    if (!s.subjectSeen) {
        html << "The subject is not in view: thirds error 1.";
    } else {
        const double offset = s.bbox.y - view.height / 3.0;
        html << "Top of the subject " << formatNumber(std::abs(offset), 0) << " px "
             << (offset >= 0 ? "below" : "above") << " the upper thirds line. ";
        html << formatNumber(100 * s.normalsFraction, 1)
             << "% of the frame is subject surface facing the camera.";
        if (s.framingPenalty > 0.0) {
            html << " " << formatNumber(100 * s.framingPenalty, 1)
                 << "% of the subject's box is outside the framing margin (the quality loses "
                    "that share).";
        }
    }
    html << "</p><p>";
    html << "<span class=\"chip " << (s.thirdsError <= thirdsGood + 1e-12 ? "good" : "weak")
         << "\">thirds " << (s.thirdsError <= thirdsGood + 1e-12 ? "on the line" : "off")
         << "</span>";
    html << "<span class=\"chip "
         << (s.normalsFraction >= path.planner.highWeightNormals ? "good\">normals high"
                                                                 : "weak\">normals low")
         << "</span>";
    html << "<span class=\"chip "
         << (s.weight >= path.planner.highWeightCombo ? "good\">weight high" : "weak\">weight low")
         << "</span>";
    if (path.evaluation.framing) {
        html << "<span class=\"chip "
             << (s.framingPenalty <= 0.0 ? "good\">whole in frame" : "weak\">cut by the frame")
             << "</span>";
    }
    html << "</p>";
    html << "<div class=\"scores\">";
    const std::pair<const char*, std::string> cells[] = {
        {"thirds error", formatNumber(key.thirdsError, 4)},
        {"normals", formatNumber(key.normalsFraction, 4)},
        {"weight", formatNumber(key.weight, 4)},
        {"quality", formatNumber(key.quality, 4)},
        {"clearance", formatNumber(key.clearance, 2)}};
    for (const auto& [label, value] : cells)
        html << "<div><span>" << label << "</span><b>" << value << "</b></div>";
    html << "</div>";
    html << "</div>";
    return html.str();
}

std::string settingsTable(const PathFile& path) {
    const OrbitSettings& o = path.orbit;
    const CameraSettings& c = path.camera;
    const PlannerSettings& p = path.planner;
    const EvaluationSettings& e = path.evaluation;
    const RenderSettings& r = path.render;
    std::ostringstream html;
    html << "<table>";
    html << row("orbit", "centre (" + formatNumber(o.centre.x, 2) + ", " +
                             formatNumber(o.centre.y, 2) + ", " + formatNumber(o.centre.z, 2) +
                             "), radius " + formatNumber(o.radiusMin, 2) + "&ndash;" +
                             formatNumber(o.radiusMax, 2) + " (delta " +
                             formatNumber(o.radiusDelta, 2) + "), z_scale " +
                             formatNumber(o.zScale, 2) + ", arc " + formatNumber(o.arcDeg, 0) +
                             "&deg;, max height " + formatNumber(o.maxHeight, 2) +
                             ", min clearance " + formatNumber(o.minClearance, 2));
    html << row("camera", "fov " + formatNumber(c.fovDeg, 1) + "&deg;, initial height " +
                              formatNumber(c.heightMin, 2) + "&ndash;" +
                              formatNumber(c.heightMax, 2) + ", initial pitch " +
                              formatNumber(c.pitchMinDeg, 1) + "&ndash;" +
                              formatNumber(c.pitchMaxDeg, 1) + "&deg;, height delta " +
                              formatNumber(c.heightDelta, 2) + ", pitch delta " +
                              formatNumber(c.pitchDeltaDeg, 2) + "&deg;");
    html << row("planner", std::to_string(path.keyframes.size()) + " keyframes, " +
                               std::to_string(p.rootCandidates) + " root candidates, batch " +
                               std::to_string(p.batch) + ", high-weight list: thirds error &le; " +
                               formatNumber(p.highWeightThirdsError, 3) + ", normals &ge; " +
                               formatNumber(p.highWeightNormals, 3) + ", combo &ge; " +
                               formatNumber(p.highWeightCombo, 3) + ", expansion decay " +
                               formatNumber(p.expansionDecay, 4));
    html << row("evaluation", std::to_string(e.width) + "&times;" + std::to_string(e.height) +
                                  ", detector " + htmlEscape(enumName(e.subjectDetector)) +
                                  ", facing when eye-space normal z &gt; " +
                                  formatNumber(e.normalThreshold, 2));
    html << row("render", std::to_string(r.width) + "&times;" + std::to_string(r.height) + ", " +
                              formatNumber(r.fps, 1) + " fps, " + formatNumber(r.seconds, 1) +
                              " s, " + std::to_string(r.spp) + " samples per pixel");
    html << "</table>";
    return html.str();
}

std::string sceneName(const PathFile& path) {
    return path.scene.isModel() ? path.scene.model.filename().string() + " (" +
                                      enumName(path.scene.environment) + ")"
                                : path.scene.sceneFile.string();
}

}  // namespace

namespace {

Status writeReportPage(const RenderScene& scene, const PathFile& path,
                       const std::filesystem::path& html, const ReportOptions& options) {
    if (path.keyframes.empty()) return Error::badInput("path.json: keyframes: the path is empty");
    auto progress = [&](int step, const std::string& what) {
        if (options.progress) options.progress(step, 4, what);
    };

    QualityScale scale;
    scale.low = 1e300;
    scale.high = -1e300;
    for (const PathRoadmapNode& node : path.roadmap)
        if (node.valid) {
            scale.low = std::min(scale.low, node.quality);
            scale.high = std::max(scale.high, node.quality);
        }
    for (const PathKeyframe& key : path.keyframes) {
        scale.low = std::min(scale.low, key.quality);
        scale.high = std::max(scale.high, key.quality);
    }

    std::vector<CameraConfig> configs;
    for (const PathKeyframe& key : path.keyframes) configs.push_back(key.config);
    const std::vector<ScoredView> views = scoreViews(scene, path.criterion, configs);
    progress(1, "keyframe views");
    const std::string topView = topViewSvg(scene, path, scale, options);
    progress(2, "top view");

    std::size_t best = 0, worst = 0;
    double sumThirds = 0, sumNormals = 0, sumWeight = 0;
    double heightMin = 1e300, heightMax = -1e300, pitchMin = 1e300, pitchMax = -1e300;
    for (std::size_t k = 0; k < path.keyframes.size(); ++k) {
        const PathKeyframe& key = path.keyframes[k];
        if (key.quality > path.keyframes[best].quality) best = k;
        if (key.quality < path.keyframes[worst].quality) worst = k;
        sumThirds += key.thirdsError;
        sumNormals += key.normalsFraction;
        sumWeight += key.weight;
        heightMin = std::min(heightMin, key.config.height);
        heightMax = std::max(heightMax, key.config.height);
        pitchMin = std::min(pitchMin, key.config.pitchDeg);
        pitchMax = std::max(pitchMax, key.config.pitchDeg);
    }
    const double count = double(path.keyframes.size());

    std::ostringstream page;
    page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         << "<title>flypath report: " << htmlEscape(sceneName(path)) << "</title>\n<style>"
         << reportStyle() << "</style>\n</head>\n<body>\n<main>\n";
    page << "<h1>Camera fly-through report</h1>\n";
    page << "<p class=\"lead\">The camera flies once along the orbit around the subject of <code>"
         << htmlEscape(sceneName(path)) << "</code>, through " << path.keyframes.size()
         << " keyframes chosen by the <b>" << criterionName(path.criterion) << "</b> criterion ("
         << criterionPlan(path.criterion).summary << "). It stays between height "
         << formatNumber(heightMin, 1) << " and " << formatNumber(heightMax, 1) << " and looks "
         << formatNumber(pitchMin, 0) << "&ndash;" << formatNumber(pitchMax, 0)
         << "&deg; below the horizon. The best view is keyframe " << best << " (quality "
         << formatNumber(path.keyframes[best].quality, 3) << "), the weakest keyframe " << worst
         << " (quality " << formatNumber(path.keyframes[worst].quality, 3) << ").</p>\n";
    page << "<nav><a href=\"#top-view\">Top view</a><a href=\"#roadmap\">Roadmap</a>"
            "<a href=\"#keyframes\">Keyframes</a><a href=\"#along-the-path\">Scores along the "
            "path</a><a href=\"#video\">Video</a><a href=\"#reproduce\">Reproduce</a></nav>\n";
    page << "<div class=\"summary\">"
         << stat(formatNumber(path.averageQuality, 4), "average keyframe quality")
         << stat(formatNumber(sumThirds / count, 4), "mean thirds error (lower is better)")
         << stat(formatNumber(sumNormals / count, 4), "mean normals fraction (higher is better)")
         << stat(formatNumber(sumWeight / count, 4), "mean weight (combo)")
         << stat(std::to_string(path.roadmapNodes), "roadmap nodes (" +
                                                        std::to_string(path.evaluations) +
                                                        " views rendered and scored)")
         << stat(formatNumber(path.seconds, 2) + " s",
                 "planning time on " + std::to_string(path.threads) + " threads")
         << stat(formatNumber(path.playback.minClearance, 2),
                 "closest the camera comes to anything (min " +
                     formatNumber(path.orbit.minClearance, 2) + ")")
         << stat(std::to_string(path.seed), "seed") << "</div>\n";

    page << "<section id=\"top-view\">\n<h2>Where the camera goes: top view</h2>\n"
         << "<div class=\"figure\">" << topView << "</div>\n"
         << "<p class=\"caption\">Seen from straight above (water haze and caustics off, as in "
            "the paper's Figure 1). The <b style=\"color:#ff3d9a\">pink line</b> is the flown "
            "spline (centripetal Catmull-Rom through the keyframes, constant speed); the arrow "
            "near keyframe 0 shows the direction of travel. Numbered circles are the keyframes, "
            "coloured by quality (yellow best), each with a white tick for where it looks "
            "(always at the orbit centre, marked +). The light dashed band is where the planner "
            "may place the camera: the orbit ellipse between radius_min "
         << formatNumber(path.orbit.radiusMin, 1) << " and radius_max "
         << formatNumber(path.orbit.radiusMax, 1)
         << " (z radius = " << formatNumber(path.orbit.zScale, 2)
         << " &times; x radius). The green dashed rectangle is the subject's bounding-box "
            "footprint.</p>\n</section>\n";

    page << "<section id=\"roadmap\">\n<h2>How the path was found: the roadmap</h2>\n"
         << "<p class=\"caption\">The planner (a probabilistic roadmap, the paper's Algorithm 1) "
            "starts from the best of "
         << path.planner.rootCandidates
         << " random views at 0&deg; and grows a tree: each new candidate sits one step further "
            "along the orbit than the node it grew from, with height, pitch and radius changed "
            "by at most the deltas. Every dot below is one candidate that was rendered and "
            "scored ("
         << path.roadmap.size()
         << " in all), coloured by its quality; faint lines join it to the node it grew from. "
            "The planner prefers to grow from high-quality nodes, so bright regions are where "
            "good views were found. The first chain to reach the end of the orbit becomes the "
            "path (pink).</p>\n";
    if (path.roadmap.empty()) {
        page << "<p>This path.json has no roadmap tree (<code>roadmap.tree</code>), so there is "
                "nothing to draw.</p>\n";
    } else {
        page << "<div class=\"figure\">" << roadmapPlot(path, scale, true) << "</div>\n";
        page << "<div class=\"figure\">" << roadmapPlot(path, scale, false) << "</div>\n";
    }
    page << "</section>\n";

    page << "<section id=\"keyframes\">\n<h2>What the camera sees: the keyframes and their "
            "scores</h2>\n"
         << "<p class=\"caption\">Each keyframe as the planner scored it, rendered at the "
            "evaluation size ("
         << views.front().width << "&times;" << views.front().height
         << "). <b style=\"color:#b8a000\">Yellow lines</b>: the thirds lines. <b "
            "style=\"color:#1b8a2a\">Green box</b>: the subject's bounding box; its <b "
            "style=\"color:#d020a0\">magenta top edge</b> is what the rule of thirds measures "
            "&mdash; thirds error = |top/H &minus; 1/3| is 0 when it sits on the upper yellow "
            "line. <b style=\"color:#2860ff\">Blue tint</b>: subject surface facing the camera; "
            "the normals fraction is the tinted share of the whole frame. Weight = (1 &minus; "
            "thirds error) + normals fraction. Green chips mark scores good enough for the "
            "planner's high-weight list (thirds error &le; "
         << formatNumber(path.planner.highWeightThirdsError, 3) << ", normals &ge; "
         << formatNumber(path.planner.highWeightNormals, 3) << ", weight &ge; "
         << formatNumber(path.planner.highWeightCombo, 3)
         << "). Clearance is the distance from the camera to the nearest surface.</p>\n"
         << "<div class=\"sheet\">";
    for (std::size_t k = 0; k < path.keyframes.size(); ++k) {
        const std::string tag = k == best ? "best" : (k == worst && worst != best ? "weakest" : "");
        page << keyframeCard(path.keyframes[k], views[k], path, tag);
    }
    page << "</div>\n</section>\n";
    progress(3, "charts");

    page << "<section id=\"along-the-path\">\n<h2>Scores along the path</h2>\n"
         << "<p class=\"caption\">Each keyframe's scores in flight order. Dashed green lines are "
            "the high-weight thresholds.";
    std::vector<double> indices;
    for (std::size_t k = 0; k < path.keyframes.size(); ++k) indices.push_back(double(k));
    auto series = [&](auto field) {
        std::vector<double> values;
        for (const PathKeyframe& key : path.keyframes) values.push_back(field(key));
        return values;
    };
    LineChart qualityChart{"Quality (" + std::string(criterionName(path.criterion)) + ")",
                           "keyframe", "quality", indices,
                           series([](const PathKeyframe& k) { return k.quality; })};
    qualityChart.colour = "#6a3d9a";
    if (const CriterionPlan& plan = criterionPlan(path.criterion); plan.mode == PlannerMode::Prm) {
        qualityChart.haveThreshold = true;
        qualityChart.threshold = plan.objective.highWeightQuality(path.planner);
        qualityChart.thresholdLabel = "high-weight list";
    }
    LineChart thirdsChart{"Thirds error (lower is better)", "keyframe", "thirds error", indices,
                          series([](const PathKeyframe& k) { return k.thirdsError; })};
    thirdsChart.colour = "#d6246e";
    thirdsChart.haveThreshold = true;
    thirdsChart.threshold = path.planner.highWeightThirdsError;
    thirdsChart.thresholdLabel = "on the thirds line";
    LineChart normalsChart{"Normals fraction (higher is better)", "keyframe", "normals fraction",
                           indices,
                           series([](const PathKeyframe& k) { return k.normalsFraction; })};
    normalsChart.colour = "#1d5fa8";
    normalsChart.haveThreshold = true;
    normalsChart.threshold = path.planner.highWeightNormals;
    normalsChart.thresholdLabel = "high";
    std::string frameChart;
    if (options.frameThirds) {
        const CameraSpline spline = splineFor(path);
        std::vector<CameraPose> poses =
            playbackPoses(spline, path.playback.fps, path.playback.seconds);
        for (CameraPose& pose : poses) pose.fovDeg = path.fovDeg;
        // As `plan` checks: 160 pixels wide at the video's aspect.
        const int frameWidth = 160, frameHeight = heightForRenderAspect(frameWidth, path.render);
        const std::vector<double> errors =
            frameThirdsErrors(scene, path.criterion, poses, frameWidth, frameHeight);
        LineChart chart{"Thirds error of every video frame", "time (s)", "thirds error"};
        chart.colour = "#d6246e";
        chart.markers = false;
        const long frames = long(poses.size());
        for (long f = 0; f < frames; ++f) {
            chart.xs.push_back(playbackFrameParameter(f, frames) * path.playback.seconds);
            chart.ys.push_back(errors[std::size_t(f)]);
        }
        for (std::size_t k = 0; k < path.keyframes.size(); ++k)
            chart.verticalMarks.push_back(spline.keyframeParameter(k) * path.playback.seconds);
        frameChart = lineChart(chart);
        page << " The last chart scores every frame of the "
             << formatNumber(path.playback.seconds, 1) << " s playback (at " << frameWidth
             << "&times;" << frameHeight
             << "); pink lines mark the moments the camera passes a "
                "keyframe. Between keyframes the framing is whatever the spline gives.";
    }
    // Motion along the played frames against the limits (README "Motion limits").
    std::string rateCharts;
    {
        const CameraSpline spline = splineFor(path);
        std::vector<CameraPose> poses =
            playbackPoses(spline, path.playback.fps, path.playback.seconds);
        std::vector<std::array<double, 3>> rates;
        measureRates(poses, path.orbit.centre, path.playback.fps, &rates);
        const struct {
            const char* title;
            const char* unit;
            double limit;
            const char* colour;
        } kinds[] = {
            {"Pitch rate of every frame", "deg/s", path.camera.maxPitchRateDegS, "#1d5fa8"},
            {"Yaw rate of every frame (turn from the orbit centre)", "deg/s",
             path.camera.maxYawRateDegS, "#6a3d9a"},
            {"Height rate of every frame", "units/s", path.camera.maxHeightRate, "#2a7f3f"}};
        const long frames = long(poses.size());
        for (int kind = 0; kind < 3; ++kind) {
            LineChart chart{kinds[kind].title, "time (s)", kinds[kind].unit};
            chart.colour = kinds[kind].colour;
            chart.markers = false;
            for (long f = 1; f < frames; ++f) {
                chart.xs.push_back(playbackFrameParameter(f, frames) * path.playback.seconds);
                chart.ys.push_back(rates[std::size_t(f)][std::size_t(kind)]);
            }
            if (kinds[kind].limit > 0.0) {
                chart.haveThreshold = true;
                chart.threshold = kinds[kind].limit;
                chart.thresholdLabel = "limit";
            }
            for (std::size_t k = 0; k < path.keyframes.size(); ++k)
                chart.verticalMarks.push_back(spline.keyframeParameter(k) * path.playback.seconds);
            rateCharts += lineChart(chart);
        }
        page << " The rate charts show how fast the camera's pitch, yaw and height change from "
                "frame to frame; dashed lines are the scene's motion limits, where set.";
    }
    page << "</p>\n<div class=\"charts\">" << lineChart(qualityChart) << lineChart(thirdsChart)
         << lineChart(normalsChart) << frameChart << rateCharts << "</div>\n</section>\n";

    page << "<section id=\"video\">\n<h2>The fly-through</h2>\n";
    const std::filesystem::path folder = html.parent_path();
    std::error_code ec;
    if (std::filesystem::is_regular_file((folder.empty() ? "." : folder) / "flythrough.mp4", ec)) {
        page << "<video controls preload=\"metadata\" src=\"flythrough.mp4\" "
                "width=\"960\"></video>\n"
             << "<p class=\"caption\">flythrough.mp4, beside this page.</p>\n";
    } else {
        page << "<p class=\"caption\">No flythrough.mp4 beside this page. Render it with "
                "<code>flypath render path.json -o frames --video flythrough.mp4</code> (or use "
                "<code>flypath run</code>, which writes both).</p>\n";
    }
    page << "</section>\n";

    page << "<section id=\"reproduce\">\n<h2>Settings, seed and how to reproduce</h2>\n"
         << "<p class=\"caption\">The plan depends only on the scene, these settings and the "
            "seed, never on the number of threads: this command plans the same keyframes again "
            "(if the scene file is unchanged).</p>\n"
         << "<pre>" << htmlEscape(planCommandLine(path)) << "\n"
         << "flypath render path.json -o frames --video flythrough.mp4\n"
         << "flypath report path.json -o report.html</pre>\n"
         << settingsTable(path) << "<h3>This run</h3><table>"
         << row("scene", "<code>" + htmlEscape(sceneName(path)) + "</code>")
         << row("criterion and seed",
                std::string(criterionName(path.criterion)) + ", seed " + std::to_string(path.seed) +
                    (path.bestOf > 1 ? " (best of " + std::to_string(path.bestOf) + " seeds from " +
                                           std::to_string(path.planner.seed) + ")"
                                     : ""))
         << row("roadmap", std::to_string(path.roadmapNodes) + " nodes, " +
                               std::to_string(path.evaluations) + " views evaluated")
         << row("timing", formatNumber(path.seconds, 2) + " s on " + std::to_string(path.threads) +
                              " threads (the only part that varies between identical runs)")
         << row("playback check",
                std::to_string(path.playback.framesChecked) + " frames checked, min clearance " +
                    formatNumber(path.playback.minClearance, 3) + " (frame " +
                    std::to_string(path.playback.worstFrame) + ")" +
                    (path.playback.framingChecked
                         ? ", per-frame thirds error " +
                               formatNumber(path.playback.thirdsErrorMin, 3) + "&ndash;" +
                               formatNumber(path.playback.thirdsErrorMax, 3)
                         : std::string()));
    std::string raised;
    for (int k : path.playback.raisedKeyframes)
        raised += (raised.empty() ? "" : ", ") + std::to_string(k);
    page << row("raised keyframes", raised.empty() ? "none (the spline was clear everywhere)"
                                                   : raised + " (lifted to clear the spline)")
         << "</table>\n</section>\n";
    page << "<p class=\"caption\">Written by flypath. This page is self-contained: every image "
            "is inside it, nothing is fetched.</p>\n</main>\n</body>\n</html>\n";

    if (Status status = writeFileAtomically(html, page.str()); !status) return status;
    progress(4, html.string());
    return Status::success();
}

}  // namespace

Status writeReport(const RenderScene& scene, const PathFile& path,
                   const std::filesystem::path& html, const ReportOptions& options) {
    try {
        return writeReportPage(scene, path, html, options);
    } catch (const ReportFailure& failure) {
        return failure.error;
    }
}

}  // namespace flypath
