#pragma once
// Viewpoint scores (README "Commands", score): rule of thirds, camera-facing normals, their
// combination. Computed from the renderer's buffers; OpenCV stays private to this module.
#include <optional>
#include <string>

#include "flypath/core/image.h"
#include "flypath/core/settings.h"

namespace flypath {

struct ScoringSettings {
    Detector detector = Detector::Mask;
    int threshold = 60;            // contour: binary threshold on the 0-255 gray image
    double normalThreshold = 0.7;  // eye-space n.z above this faces the camera
    bool framing = true;           // the framing term (EvaluationSettings::framing)
    double framingMargin = 0.03;   // of the width and height, on every side

    static ScoringSettings from(const EvaluationSettings& evaluation);
};

struct PixelBox {
    int x = 0;
    int y = 0;  // top row, rows counted from the top
    int width = 0;
    int height = 0;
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
};

// Scores one view. The mask detector needs `id` (and `normal`); the contour detector needs
// `color` as well.
ViewScores scoreView(const ImageBuffers& view, const ScoringSettings& settings);

// The share of `rect` (the subject's projection, ScreenRect) outside a width x height frame
// shrunk by `margin` x width and `margin` x height on every side: 0 when it lies inside, 1 when
// unbounded or wholly outside; an empty rect has no share outside.
double framingShare(const ScreenRect& rect, int width, int height, double margin);
// Sets scores.framingPenalty from the subject's projection when settings.framing is on.
void applyFraming(ViewScores& scores, const ScreenRect& subject, int width, int height,
                  const ScoringSettings& settings);

// The planner's quality of a node by criterion: thirds 1 - thirdsError - framingPenalty, normals
// normalsFraction, combo (and the baselines, which report it) weight - framingPenalty; never
// below 0.
double quality(const ViewScores& scores, Criterion criterion);

}  // namespace flypath
