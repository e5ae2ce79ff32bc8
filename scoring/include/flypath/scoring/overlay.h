#pragma once
// "Why" pictures: the view with the subject's bounding box, the thirds lines and the
// camera-facing pixels tinted.
#include <filesystem>
#include <vector>

#include "flypath/core/expected.h"
#include "flypath/core/image.h"
#include "flypath/scoring/scores.h"

namespace flypath {

// 8-bit sRGB RGB pixels of the overlay (width * height * 3).
std::vector<std::uint8_t> drawOverlay(const ImageBuffers& view, const ViewScores& scores,
                                      const ScoringSettings& settings);
Status writeOverlay(const std::filesystem::path& file, const ImageBuffers& view,
                    const ViewScores& scores, const ScoringSettings& settings);

}  // namespace flypath
