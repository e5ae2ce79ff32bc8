#pragma once
// The HTML report of a planned path (`flypath report`, and the last step of `flypath run`): one
// offline page that shows where the camera goes, which views scored well and why. The HTML and
// image helpers it shares with the study are html.h and scored_views.h.
#include <filesystem>
#include <functional>
#include <string>

#include "flypath/assets/path_file.h"
#include "flypath/core/expected.h"
#include "flypath/renderer/render_scene.h"
#include "flypath/report/html.h"
#include "flypath/report/scored_views.h"

namespace flypath {

// The command that plans this path again: `flypath plan SCENE --criterion C --seed N ...`.
std::string planCommandLine(const PathFile& path, const std::string& output = "path.json");

struct ReportOptions {
    bool quiet = false;  // no notes on stderr (a missing top view image)
    // Called after each of the page's `steps` parts (the last with the file written).
    std::function<void(int step, int steps, const std::string& what)> progress;
    // The top view comes from a render looking straight down; off for quick tests.
    bool topViewImage = true;
    // Per-frame thirds error of the whole playback, rendered small.
    bool frameThirds = true;
};

// Writes the report for `path` (planned in `scene`) to `html`, atomically. The video is embedded
// when flythrough.mp4 sits beside the page.
Status writeReport(const RenderScene& scene, const PathFile& path,
                   const std::filesystem::path& html, const ReportOptions& options);

}  // namespace flypath
