#pragma once
// "Why" pictures: the view with the subject's bounding box, the thirds lines and the
// camera-facing pixels tinted.
#include "flypath/core/image.h"
#include "flypath/scoring/scores.h"

namespace flypath {

// The overlay at the view's size; empty for an empty view. Scoring writes no files: the caller
// saves it (assets' writePngRgb8) or embeds it (the report).
Rgb8Image drawOverlay(const ImageBuffers& view, const ViewScores& scores,
                      const ScoringSettings& settings);

}  // namespace flypath
