// flypath encode: the MP4 of a folder of frames that renders (often many, docs/scale_out.md
// "Splitting a render over many machines") completed.
#include "commands.h"
#include "common.h"
#include "encode_job.h"

namespace flypath::cli {

namespace {

struct EncodeCommandOptions {
    GlobalOptions global;
    std::string folder;
    std::string video;
};

int runEncode(const EncodeCommandOptions& options) {
    ThreadLimit threads(options.global.threads);
    encodeFrameFolder(options.folder, options.video, options.global.quiet);
    return kExitSuccess;
}

}  // namespace

Command addEncodeCommand(CLI::App& root) {
    auto options = std::make_shared<EncodeCommandOptions>();
    CLI::App* app = root.add_subcommand(
        "encode",
        "Encode the MP4 (H.264) of a complete folder of PNG frames from flypath render; lists "
        "the missing frames instead when some are (never renders them)");
    app->add_option("folder", options->folder, "Folder that flypath render wrote")->required();
    app->add_option("-o,--output", options->video, "The video, FILE.mp4")->required();
    addGlobalOptions(*app, options->global);
    return {app, [options] { return runEncode(*options); }};
}

}  // namespace flypath::cli
