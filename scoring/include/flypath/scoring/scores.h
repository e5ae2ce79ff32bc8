#pragma once
// Viewpoint scores (docs/scoring.md "The scores"): rule of thirds, camera-facing normals, their
// combination. Computed from the renderer's buffers; OpenCV stays private to this module.
#include <optional>
#include <string>
#include <vector>

#include "flypath/core/image.h"
#include "flypath/core/settings.h"

namespace flypath {

struct ScoringSettings {
    Detector detector = Detector::Mask;
    int threshold = 60;            // contour: binary threshold on the 0-255 gray image
    double normalThreshold = 0.7;  // eye-space n.z above this faces the camera
    bool framing = true;           // the framing term (EvaluationSettings::framing)
    double framingMargin = 0.03;   // of the width and height, on every side
    // A footprint track (docs/camera_track.md): a subject wider than the frame may pass its
    // left and right edges; only a cut at the top or bottom counts (framingShareAlong).
    bool sidesMayCut = false;
    // Several subjects (docs/sites.md "Several subjects"): each one's weight, the share of the
    // frame from which it counts as seen, and how much of the quality rests on the coverage.
    std::vector<double> subjectWeights{1.0};
    double subjectSeenFraction = 0.005;
    double coverageWeight = 0.5;
    double pointFramedDistance = 0.04;

    static ScoringSettings from(const EvaluationSettings& evaluation);
    static ScoringSettings from(const SceneSettings& scene);
};

struct PixelBox {
    int x = 0;
    int y = 0;  // top row, rows counted from the top
    int width = 0;
    int height = 0;
};

// One subject's share of a view (scenes with several subjects).
struct SubjectScores {
    long pixels = 0;
    double pixelsFraction = 0.0;  // pixels / (W x H)
    double thirdsError = 1.0;     // its own top edge against the upper thirds line; 1 unseen
    bool seen = false;            // pixelsFraction >= subjectSeenFraction
};

// One point of interest in a view.
struct PointScores {
    bool visible = false;         // in front of the camera, inside the frame, not occluded
    double thirdsDistance = 1.0;  // to the nearest thirds intersection, in (x/W, y/H) units
    bool framed = false;          // visible and within pointFramedDistance of an intersection
};

struct ViewScores {
    double thirdsError = 1.0;      // |top/H - 1/3|; 1 with no subject in view
    double thirdsOffset = 0.0;     // top/H - 1/3, signed (> 0: top edge below the line); 0 unseen
    double normalsFraction = 0.0;  // facing subject pixels / (W x H)
    double weight = 0.0;           // (1 - thirdsError) + normalsFraction
    // The framing term: the share of the subject's projected bounding box outside the frame
    // shrunk by the margin (0 whole inside it, 1 wholly outside or reaching beside the camera);
    // 0 when framing is off or not applied.
    double framingPenalty = 0.0;
    PixelBox bbox;           // the detected subject's bounding box
    long subjectPixels = 0;  // pixels with object id 1
    bool subjectSeen = false;
    // Several subjects: one entry each, and the coverage term sum_s w_s min(1, f_s / seen) /
    // sum_s w_s over their pixel fractions f_s (1 with one subject, whose list stays empty).
    std::vector<SubjectScores> subjects;
    double coverage = 1.0;
    std::vector<PointScores> points;  // one per point of interest, in the scene's order
};

// Scores one view. The mask detector needs `id` (and `normal`); the contour detector needs
// `color` as well.
ViewScores scoreView(const ImageBuffers& view, const ScoringSettings& settings);

// The share of `rect` (the subject's projection, ScreenRect) outside a width x height frame
// shrunk by `margin` x width and `margin` x height on every side: 0 when it lies inside, 1 when
// unbounded or wholly outside; an empty rect has no share outside.
double framingShare(const ScreenRect& rect, int width, int height, double margin);
// The framing share on a footprint track, for a subject that may be longer than the frame:
// framingShare(whole) when the whole subject would fit between the side margins; when it is
// wider, or reaches beside the camera, the share of its part between the frame's left and
// right edges (`betweenSides`) that lies above the top margin or below the bottom one.
double framingShareAlong(const ScreenRect& whole, const ScreenRect& betweenSides, int width,
                         int height, double margin);
// Sets scores.framingPenalty from the subject's projection when settings.framing is on.
void applyFraming(ViewScores& scores, const ScreenRect& subject, int width, int height,
                  const ScoringSettings& settings);
// The same with the rule of settings.sidesMayCut (framingShareAlong) when it is set.
void applyFraming(ViewScores& scores, const ScreenRect& whole, const ScreenRect& betweenSides,
                  int width, int height, const ScoringSettings& settings);

// Sets scores.points: each point's projection into the width x height view from `pose`, its
// distance to the nearest thirds intersection and whether it is framed. `visible(i)` is the
// occlusion test of point i (the renderer's ray test).
template <class Visible>
void scorePoints(ViewScores& scores, const CameraPose& pose,
                 const std::vector<PointOfInterest>& points, int width, int height,
                 double framedDistance, Visible&& visible) {
    scores.points.assign(points.size(), PointScores{});
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto screen = projectPoint(pose, points[i].position, width, height);
        if (!screen || screen->x < 0.0 || screen->x > width || screen->y < 0.0 ||
            screen->y > height)
            continue;
        PointScores& point = scores.points[i];
        point.thirdsDistance = thirdsIntersectionDistance(*screen, width, height);
        point.visible = visible(i);
        point.framed = point.visible && point.thirdsDistance <= framedDistance;
    }
}

}  // namespace flypath
