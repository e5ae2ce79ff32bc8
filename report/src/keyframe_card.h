#pragma once
// One keyframe of the report as a card: its scored view, where the camera is, what it frames,
// its scores in words and chips, and the numbers.
#include <string>

#include "flypath/assets/path_file.h"
#include "flypath/report/scored_views.h"

namespace flypath::report_page {

// `tag` is "best", "weakest" or "".
std::string keyframeCard(const PathKeyframe& key, const ScoredView& view, const PathFile& path,
                         const std::string& tag);

}  // namespace flypath::report_page
