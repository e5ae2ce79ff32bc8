// flypath report: the HTML page that shows where the camera goes and why.
#include "commands.h"
#include "common.h"
#include "flypath/core/atomic_file.h"
#include "flypath/report/report.h"
#include "keyframe_ref.h"

namespace flypath::cli {

namespace {

struct ReportCommandOptions {
    GlobalOptions global;
    std::string path;
    std::string output;
    bool allowExternalFiles = false;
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

void addReportOptions(CLI::App& app, ReportCommandOptions& options) {
    app.add_option("path", options.path, "PATH.json written by plan or run")->required();
    app.add_option("-o,--output", options.output, "Output FILE.html")->required();
    app.add_flag("--no-top-image", options.noTopImage,
                 "Draw the top view without the rendered scene under it (faster)");
    app.add_flag("--allow-external-files", options.allowExternalFiles,
                 "Let glTF URIs point outside the model's folder");
}

}  // namespace

Command addReportCommand(CLI::App& root) {
    return makeCommand(root, "report",
                       "Write an offline HTML page: top view, roadmap, scored keyframes, charts",
                       addReportOptions, runReport);
}

}  // namespace flypath::cli
