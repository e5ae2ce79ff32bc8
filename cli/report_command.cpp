// flypath report: the HTML page that shows where the camera goes and why.
#include "commands.h"
#include "common.h"
#include "flypath/core/atomic_file.h"
#include "flypath/report/report.h"
#include "keyframe_ref.h"

namespace flypath::cli {

namespace {

struct ReportCommandOptions : PathCommandOptions {
    GlobalOptions global;
    bool noTopImage = false;
};

int runReport(const ReportCommandOptions& options) {
    ThreadLimit threads(options.global.threads);
    const PathFile path = orFail(readPathFile(options.path));
    orFail(checkWritableFolder(options.output));
    const RenderScene scene =
        buildScene(settingsForPath(path), options.allowExternalFiles, options.global.quiet);
    ReportOptions report;
    report.quiet = options.global.quiet;
    report.topViewImage = !options.noTopImage;
    writeReportFile(scene, path, options.output, report);
    return kExitSuccess;
}

}  // namespace

Command addReportCommand(CLI::App& root) {
    return makePathCommand(
        root, "report", "Write an offline HTML page: top view, roadmap, scored keyframes, charts",
        "Output FILE.html",
        [](CLI::App& app, ReportCommandOptions& options) {
            app.add_flag("--no-top-image", options.noTopImage,
                         "Draw the top view without the rendered scene under it (faster)");
        },
        runReport);
}

}  // namespace flypath::cli
