#pragma once
// Each command adds its subcommand to the root app and returns what to run when chosen.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common.h"

namespace flypath::cli {

struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};

// A subcommand of root whose options live as long as the program: addOptions registers the
// command's own options, then every command's global ones (--threads, --quiet) follow.
template <class Options>
Command makeCommand(CLI::App& root, const std::string& name, const std::string& description,
                    void (*addOptions)(CLI::App&, Options&), int (*run)(const Options&)) {
    auto options = std::make_shared<Options>();
    CLI::App* app = root.add_subcommand(name, description);
    addOptions(*app, *options);
    addGlobalOptions(*app, options->global);
    return {app, [options, run] { return run(*options); }};
}

Command addStillCommand(CLI::App& root);
Command addScoreCommand(CLI::App& root);
Command addPlanCommand(CLI::App& root);
Command addRenderCommand(CLI::App& root);
Command addEncodeCommand(CLI::App& root);
Command addExportGltfCommand(CLI::App& root);
Command addRunCommand(CLI::App& root);
Command addReportCommand(CLI::App& root);
Command addStudyCommand(CLI::App& root);

}  // namespace flypath::cli
