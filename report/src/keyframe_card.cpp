#include "keyframe_card.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "flypath/report/html.h"
#include "report_failure.h"

namespace flypath::report_page {

namespace {

// The card's heading, its image and where the camera is.
std::string cardHeading(const PathKeyframe& key, const ScoredView& view, const std::string& tag) {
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
    const bool footprint = key.aim.has_value();  // docs/camera_track.md
    html << "<p>" << formatNumber(key.config.angleDeg, 0)
         << (footprint ? "&deg; along the track, standoff " : "&deg; along the orbit, radius ")
         << formatNumber(key.config.radius, 1) << ", height " << formatNumber(key.config.height, 1)
         << ", looking " << formatNumber(key.config.pitchDeg, 1) << "&deg; down";
    if (key.config.yawDeg != 0.0) {
        html << ", turned " << formatNumber(std::abs(key.config.yawDeg), 1) << "&deg; "
             << (key.config.yawDeg > 0 ? "left" : "right")
             << (footprint ? " of its aim" : " of the orbit centre");
    }
    html << ".</p>";
    return html.str();
}

// What the keyframe frames: each subject's share, and the points of interest.
std::string whatItFrames(const PathKeyframe& key, const PathFile& path) {
    std::ostringstream html;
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
    return html.str();
}

// The scores in words, then as chips: green when good enough for the high-weight list.
std::string scoresInWords(const ScoredView& view, const PathFile& path) {
    const ViewScores& s = view.evaluation.scores;
    const double thirdsGood = path.planner.highWeightThirdsError;
    std::ostringstream html;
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
    return html.str();
}

std::string scoreCells(const PathKeyframe& key) {
    std::ostringstream html;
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
    return html.str();
}

}  // namespace

std::string keyframeCard(const PathKeyframe& key, const ScoredView& view, const PathFile& path,
                         const std::string& tag) {
    return cardHeading(key, view, tag) + whatItFrames(key, path) + scoresInWords(view, path) +
           scoreCells(key) + "</div>";
}

}  // namespace flypath::report_page
