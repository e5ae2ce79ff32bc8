#include "app.h"

namespace flypath::cli {

std::vector<Command> buildApp(CLI::App& app) {
    app.description(
        "flypath: turns one 3D model into a cinematographic fly-through.\n"
        "Finds camera keyframes that frame the model well (rule of thirds, surfaces facing the\n"
        "camera) with a probabilistic roadmap, and renders video, stills, a glTF camera and a\n"
        "report. SCENE defaults to the built-in shipwreck scene.");
    app.require_subcommand(1);
    app.set_help_all_flag("--help-all", "Help for every command");

    using Adder = Command (*)(CLI::App&);
    std::vector<Command> commands;
    for (Adder add :
         {addRunCommand, addPlanCommand, addRenderCommand, addEncodeCommand, addStillCommand,
          addScoreCommand, addExportGltfCommand, addReportCommand, addStudyCommand}) {
        commands.push_back(add(app));
    }
    return commands;
}

}  // namespace flypath::cli
