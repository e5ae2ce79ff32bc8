// The report page's sections.
#include "sections.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "charts.h"
#include "flypath/pipeline/plan_scene.h"
#include "flypath/pipeline/playback.h"
#include "flypath/planner/objectives.h"
#include "flypath/planner/spline.h"
#include "flypath/report/html.h"
#include "flypath/report/report.h"
#include "keyframe_card.h"

namespace flypath::report_page {

namespace {

std::string stat(const std::string& value, const std::string& label) {
    return "<div class=\"stat\"><b>" + value + "</b><span>" + label + "</span></div>";
}

std::string row(const std::string& name, const std::string& value) {
    return "<tr><th>" + name + "</th><td>" + value + "</td></tr>";
}

std::string settingsTable(const PathFile& path) {
    const OrbitSettings& o = path.orbit;
    const CameraSettings& c = path.camera;
    const PlannerSettings& p = path.planner;
    const EvaluationSettings& e = path.evaluation;
    const RenderSettings& r = path.render;
    std::ostringstream html;
    html << "<table>";
    html << row("orbit",
                "centre (" + formatNumber(o.centre.x, 2) + ", " + formatNumber(o.centre.y, 2) +
                    ", " + formatNumber(o.centre.z, 2) + "), radius " +
                    formatNumber(o.radiusMin, 2) + "&ndash;" + formatNumber(o.radiusMax, 2) +
                    " (delta " + formatNumber(o.radiusDelta, 2) + "), z_scale " +
                    formatNumber(o.zScale, 2) + ", arc " + formatNumber(o.arcDeg, 0) +
                    "&deg;, max height " + formatNumber(o.maxHeight, 2) + ", min clearance " +
                    formatNumber(o.minClearance, 2) +
                    (o.shape == OrbitShape::Footprint
                         ? "; footprint track, standoff " + formatNumber(o.standoffMin, 2) +
                               "&ndash;" + formatNumber(o.standoffMax, 2) + " (delta " +
                               formatNumber(o.standoffDelta, 2) + ")"
                         : ""));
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

// A chart (or several) and the sentence the section's caption says about it.
struct CaptionedCharts {
    std::string charts;
    std::string caption;
};

// Quality, thirds error and normals fraction by keyframe, each against its high-weight
// threshold (the quality's only when the PRM chose the keyframes by it).
std::string keyframeCharts(const PathFile& path) {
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
    return lineChart(qualityChart) + lineChart(thirdsChart) + lineChart(normalsChart);
}

CaptionedCharts frameThirdsChart(const RenderScene& scene, const PathFile& path) {
    std::ostringstream page;
    const CameraSpline spline = splineFor(path);
    std::vector<CameraPose> poses = playbackPoses(spline, path.playback.fps, path.playback.seconds);
    for (CameraPose& pose : poses) pose.fovDeg = path.fovDeg;
    // As `plan` checks: at the video's aspect.
    const int frameWidth = kFramingCheckWidth;
    const int frameHeight = heightForRenderAspect(frameWidth, path.render);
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
    page << " The last chart scores every frame of the " << formatNumber(path.playback.seconds, 1)
         << " s playback (at " << frameWidth << "&times;" << frameHeight
         << "); pink lines mark the moments the camera passes a "
            "keyframe. Between keyframes the framing is whatever the spline gives.";
    return {lineChart(chart), page.str()};
}

// Motion along the played frames against the limits (docs/sites.md "Motion limits").
CaptionedCharts rateCharts(const PathFile& path) {
    std::string charts;
    const CameraSpline spline = splineFor(path);
    std::vector<CameraPose> poses = playbackPoses(spline, path.playback.fps, path.playback.seconds);
    std::vector<std::array<double, 3>> rates;
    measureRates(poses,
                 playbackAims(spline, path.playback.fps, path.playback.seconds, path.orbit.centre),
                 path.playback.fps, &rates);
    const struct {
        const char* title;
        const char* unit;
        double limit;
        const char* colour;
    } kinds[] = {{"Pitch rate of every frame", "deg/s", path.camera.maxPitchRateDegS, "#1d5fa8"},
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
        charts += lineChart(chart);
    }
    return {charts,
            " The rate charts show how fast the camera's pitch, yaw and height change from "
            "frame to frame; dashed lines are the scene's motion limits, where set."};
}

}  // namespace

PathSummary summarizePath(const PathFile& path) {
    PathSummary summary;
    QualityScale& scale = summary.scale;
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
    summary.best = best;
    summary.worst = worst;
    summary.meanThirds = sumThirds / count;
    summary.meanNormals = sumNormals / count;
    summary.meanWeight = sumWeight / count;
    summary.heightMin = heightMin;
    summary.heightMax = heightMax;
    summary.pitchMin = pitchMin;
    summary.pitchMax = pitchMax;
    return summary;
}

std::string pageHead(const PathFile& path) {
    std::ostringstream page;
    page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         << "<title>flypath report: " << htmlEscape(sceneName(path)) << "</title>\n<style>"
         << reportStyle() << "</style>\n</head>\n<body>\n<main>\n";
    return page.str();
}

std::string leadSection(const PathFile& path, const PathSummary& summary) {
    const std::size_t best = summary.best, worst = summary.worst;
    std::ostringstream page;
    page << "<h1>Camera fly-through report</h1>\n";
    page << "<p class=\"lead\">The camera flies once along the orbit around the subject of <code>"
         << htmlEscape(sceneName(path)) << "</code>, through " << path.keyframes.size()
         << " keyframes chosen by the <b>" << criterionName(path.criterion) << "</b> criterion ("
         << criterionPlan(path.criterion).summary << "). It stays between height "
         << formatNumber(summary.heightMin, 1) << " and " << formatNumber(summary.heightMax, 1)
         << " and looks " << formatNumber(summary.pitchMin, 0) << "&ndash;"
         << formatNumber(summary.pitchMax, 0)
         << "&deg; below the horizon. The best view is keyframe " << best << " (quality "
         << formatNumber(path.keyframes[best].quality, 3) << "), the weakest keyframe " << worst
         << " (quality " << formatNumber(path.keyframes[worst].quality, 3) << ").</p>\n";
    page << "<nav><a href=\"#top-view\">Top view</a><a href=\"#roadmap\">Roadmap</a>"
            "<a href=\"#keyframes\">Keyframes</a><a href=\"#along-the-path\">Scores along the "
            "path</a><a href=\"#video\">Video</a><a href=\"#reproduce\">Reproduce</a></nav>\n";
    page << "<div class=\"summary\">"
         << stat(formatNumber(path.averageQuality, 4), "average keyframe quality")
         << stat(formatNumber(summary.meanThirds, 4), "mean thirds error (lower is better)")
         << stat(formatNumber(summary.meanNormals, 4), "mean normals fraction (higher is better)")
         << stat(formatNumber(summary.meanWeight, 4), "mean weight (combo)")
         << stat(std::to_string(path.roadmapNodes), "roadmap nodes (" +
                                                        std::to_string(path.evaluations) +
                                                        " views rendered and scored)")
         << stat(formatNumber(path.seconds, 2) + " s",
                 "planning time on " + std::to_string(path.threads) + " threads")
         << stat(formatNumber(path.playback.minClearance, 2),
                 "closest the camera comes to anything (min " +
                     formatNumber(path.orbit.minClearance, 2) + ")")
         << stat(std::to_string(path.seed), "seed") << "</div>\n";

    return page.str();
}

std::string topViewSection(const PathFile& path, const std::string& topViewSvg) {
    std::ostringstream page;
    page << "<section id=\"top-view\">\n<h2>Where the camera goes: top view</h2>\n"
         << "<div class=\"figure\">" << topViewSvg << "</div>\n"
         << "<p class=\"caption\">Seen from straight above (water haze and caustics off, as in "
            "the paper's Figure 1). The <b style=\"color:#ff3d9a\">pink line</b> is the flown "
            "spline (centripetal Catmull-Rom through the keyframes, constant speed); the arrow "
            "near keyframe 0 shows the direction of travel. Numbered circles are the keyframes, "
            "coloured by quality (yellow best), each with a white tick for where it looks ";
    if (path.orbit.shape == OrbitShape::Footprint) {
        page << "and a dashed yellow line to the point it aims at, the nearest point of the "
                "subject's long axis (the yellow line inside the footprint's outline). The light "
                "dashed band is where the planner may place the camera: the footprint track "
                "(docs/camera_track.md) between standoff_min "
             << formatNumber(path.orbit.standoffMin, 1) << " and standoff_max "
             << formatNumber(path.orbit.standoffMax, 1)
             << ". The green dashed rectangle is the subject's bounding-box footprint.</p>\n"
                "</section>\n";
    } else {
        page << "(always at the orbit centre, marked +). The light dashed band is where the "
                "planner may place the camera: the orbit ellipse between radius_min "
             << formatNumber(path.orbit.radiusMin, 1) << " and radius_max "
             << formatNumber(path.orbit.radiusMax, 1)
             << " (z radius = " << formatNumber(path.orbit.zScale, 2)
             << " &times; x radius). The green dashed rectangle is the subject's bounding-box "
                "footprint.</p>\n</section>\n";
    }

    return page.str();
}

std::string roadmapSection(const PathFile& path, const QualityScale& scale) {
    std::ostringstream page;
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
    return page.str();
}

std::string keyframesSection(const PathFile& path, const std::vector<ScoredView>& views,
                             const PathSummary& summary) {
    const std::size_t best = summary.best, worst = summary.worst;
    std::ostringstream page;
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
    return page.str();
}

std::string scoresAlongThePathSection(const RenderScene& scene, const PathFile& path,
                                      bool frameThirds) {
    const CaptionedCharts frames = frameThirds ? frameThirdsChart(scene, path) : CaptionedCharts{};
    const CaptionedCharts rates = rateCharts(path);
    std::ostringstream page;
    page << "<section id=\"along-the-path\">\n<h2>Scores along the path</h2>\n"
         << "<p class=\"caption\">Each keyframe's scores in flight order. Dashed green lines are "
            "the high-weight thresholds.";
    page << frames.caption << rates.caption;
    page << "</p>\n<div class=\"charts\">" << keyframeCharts(path) << frames.charts << rates.charts
         << "</div>\n</section>\n";
    return page.str();
}

std::string videoSection(const std::filesystem::path& html) {
    std::ostringstream page;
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
    return page.str();
}

std::string reproduceSection(const PathFile& path) {
    std::ostringstream page;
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
    return page.str();
}

std::string pageFoot() {
    return "<p class=\"caption\">Written by flypath. This page is self-contained: every image "
           "is inside it, nothing is fetched.</p>\n</main>\n</body>\n</html>\n";
}

}  // namespace flypath::report_page
