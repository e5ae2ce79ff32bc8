#pragma once
// The HTML report of a planned path (`flypath report`, and the last step of `flypath run`): one
// offline page that shows where the camera goes, which views scored well and why. Also the small
// HTML, SVG and image helpers that `flypath study` shares.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "flypath/assets/path_file.h"
#include "flypath/core/expected.h"
#include "flypath/pipeline/evaluate.h"
#include "flypath/renderer/render_scene.h"
#include "flypath/scoring/evaluation.h"

namespace flypath {

// Text made safe for HTML element content and attribute values.
std::string htmlEscape(const std::string& text);
// An 8-bit RGB image (width * height * 3 bytes) as a PNG data URI, so the page needs no files
// beside it.
Expected<std::string> pngDataUri(int width, int height, const std::vector<std::uint8_t>& rgb);
// The page's style sheet (report/report.css, built in): system fonts only, nothing fetched.
const char* reportStyle();
// "%.3f"-style formatting without iostream state.
std::string formatNumber(double value, int decimals);

// A view the way the planner scored it: rendered at the evaluation size (shaded, so people see
// what the camera sees), with the bounding box, thirds lines and camera-facing pixels drawn on.
struct ScoredView {
    CameraConfig config;
    Evaluation evaluation;
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> overlay;  // RGB, width * height * 3
};
// Scores with a ViewEvaluator for `criterion` (the quality column follows it); all three
// measures are always filled in.
std::vector<ScoredView> scoreViews(const RenderScene& scene, Criterion criterion,
                                   const std::vector<CameraConfig>& configs);
// Keyframe images side by side in rows of `columns`, each enlarged by a whole factor until it is
// at least minWidth pixels wide (small evaluation sizes stay legible, pixels stay honest).
struct ContactSheet {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;
};
ContactSheet makeContactSheet(const std::vector<ScoredView>& views, int columns, int minWidth);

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
