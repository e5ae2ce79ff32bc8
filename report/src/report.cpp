// The report page: its sections (sections.h) in order, written atomically.
#include "flypath/report/report.h"

#include <fmt/format.h>

#include <sstream>

#include "flypath/core/atomic_file.h"
#include "report_failure.h"
#include "sections.h"
#include "top_view.h"

namespace flypath {

namespace {

std::string shellQuote(const std::string& text) {
    if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUV"
                                                "WXYZ0123456789_-./=:,+@") == std::string::npos)
        return text;
    std::string out = "'";
    for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

Status writeReportPage(const RenderScene& scene, const PathFile& path,
                       const std::filesystem::path& html, const ReportOptions& options) {
    using namespace report_page;
    if (path.keyframes.empty()) return Error::badInput("path.json: keyframes: the path is empty");
    auto progress = [&](int step, const std::string& what) {
        if (options.progress) options.progress(step, 4, what);
    };
    const PathSummary summary = summarizePath(path);
    std::vector<CameraConfig> configs;
    for (const PathKeyframe& key : path.keyframes) configs.push_back(key.config);
    const std::vector<ScoredView> views = scoreViews(scene, path.criterion, configs);
    progress(1, "keyframe views");
    const std::string topView =
        topViewSvg(scene, path, summary.scale, options.topViewImage, options.quiet);
    progress(2, "top view");

    std::ostringstream page;
    page << pageHead(path) << leadSection(path, summary) << topViewSection(path, topView)
         << roadmapSection(path, summary.scale) << keyframesSection(path, views, summary);
    progress(3, "charts");
    page << scoresAlongThePathSection(scene, path, options.frameThirds) << videoSection(html)
         << reproduceSection(path) << pageFoot();

    if (Status status = writeFileAtomically(html, page.str()); !status) return status;
    progress(4, html.string());
    return Status::success();
}

}  // namespace

std::string planCommandLine(const PathFile& path, const std::string& output) {
    std::string command = "flypath plan";
    if (path.scene.isModel()) {
        command +=
            fmt::format(" --model {} --environment {}", shellQuote(path.scene.model.string()),
                        enumName(path.scene.environment));
        if (path.scene.up != UpAxis::Y) command += " --up " + std::string(enumName(path.scene.up));
    } else {
        command += " " + shellQuote(path.scene.sceneFile.string());
    }
    command += std::string(" --criterion ") + criterionName(path.criterion);
    if (path.bestOf > 1) {
        command += " --seed " + std::to_string(path.planner.seed) + " --best-of " +
                   std::to_string(path.bestOf);
    } else {
        command += " --seed " + std::to_string(path.seed);
    }
    command += " --nodes " + std::to_string(path.keyframes.size());
    command += " --batch " + std::to_string(path.planner.batch);
    return command + " -o " + shellQuote(output);
}

Status writeReport(const RenderScene& scene, const PathFile& path,
                   const std::filesystem::path& html, const ReportOptions& options) {
    try {
        return writeReportPage(scene, path, html, options);
    } catch (const report_page::ReportFailure& failure) {
        return failure.error;
    }
}

}  // namespace flypath
