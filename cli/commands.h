#pragma once
// Each command adds its subcommand to the root app and returns what to run when chosen.
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace flypath::cli {

struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};

Command addStillCommand(CLI::App& root);
Command addScoreCommand(CLI::App& root);
Command addPlanCommand(CLI::App& root);
Command addRenderCommand(CLI::App& root);
Command addExportGltfCommand(CLI::App& root);
Command addRunCommand(CLI::App& root);
Command addReportCommand(CLI::App& root);
Command addStudyCommand(CLI::App& root);

}  // namespace flypath::cli
