#pragma once
// The report page's sections, in page order, each as HTML.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "charts.h"
#include "flypath/assets/path_file.h"
#include "flypath/renderer/render_scene.h"
#include "flypath/report/scored_views.h"

namespace flypath::report_page {

// What the page quotes about the path as a whole: the colour scale over the qualities the
// roadmap reached, the best and weakest keyframes, the keyframes' mean scores and ranges.
struct PathSummary {
    QualityScale scale;
    std::size_t best = 0, worst = 0;
    double meanThirds = 0, meanNormals = 0, meanWeight = 0;
    double heightMin = 0, heightMax = 0, pitchMin = 0, pitchMax = 0;
};
// `path` has at least one keyframe.
PathSummary summarizePath(const PathFile& path);

// From the doctype to the opening <main>.
std::string pageHead(const PathFile& path);
// The title, the lead paragraph, the navigation and the summary figures.
std::string leadSection(const PathFile& path, const PathSummary& summary);
std::string topViewSection(const PathFile& path, const std::string& topViewSvg);
std::string roadmapSection(const PathFile& path, const QualityScale& scale);
// One card a keyframe; `views` holds one per keyframe.
std::string keyframesSection(const PathFile& path, const std::vector<ScoredView>& views,
                             const PathSummary& summary);
// The keyframes' scores, with `frameThirds` the thirds error of every played frame (rendered
// small, as `plan` checks it), and the motion rates against their limits.
std::string scoresAlongThePathSection(const RenderScene& scene, const PathFile& path,
                                      bool frameThirds);
// The video when flythrough.mp4 sits beside `html`, else how to make it.
std::string videoSection(const std::filesystem::path& html);
// The command line that plans the path again, the settings and this run's figures.
std::string reproduceSection(const PathFile& path);
// From the closing note to </html>.
std::string pageFoot();

}  // namespace flypath::report_page
