// flypath report: the HTML page that shows where the camera goes and why.
#include "commands.h"
#include "common.h"
#include "flypath/core/atomic_file.h"
#include "keyframe_ref.h"
#include "report.h"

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
    writeReport(scene, path, options.output, report);
    return kExitSuccess;
}

}  // namespace

Command addReportCommand(CLI::App& root) {
    auto options = std::make_shared<ReportCommandOptions>();
    CLI::App* app = root.add_subcommand(
        "report", "Write an offline HTML page: top view, roadmap, scored keyframes, charts");
    app->add_option("path", options->path, "PATH.json written by plan or run")->required();
    app->add_option("-o,--output", options->output, "Output FILE.html")->required();
    app->add_flag("--no-top-image", options->noTopImage,
                  "Draw the top view without the rendered scene under it (faster)");
    app->add_flag("--allow-external-files", options->allowExternalFiles,
                  "Let glTF URIs point outside the model's folder");
    addGlobalOptions(*app, options->global);
    return {app, [options] { return runReport(*options); }};
}

}  // namespace flypath::cli
