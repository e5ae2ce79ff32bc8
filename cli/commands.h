#pragma once
// Each command adds its subcommand to the root app and returns what to run when chosen.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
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
                    std::type_identity_t<std::function<void(CLI::App&, Options&)>> addOptions,
                    int (*run)(const Options&)) {
    auto options = std::make_shared<Options>();
    CLI::App* app = root.add_subcommand(name, description);
    addOptions(*app, *options);
    addGlobalOptions(*app, options->global);
    return {app, [options, run] { return run(*options); }};
}
// The same for an addOptions function (one of an overload set, too).
template <class Options>
Command makeCommand(CLI::App& root, const std::string& name, const std::string& description,
                    std::type_identity_t<void (*)(CLI::App&, Options&)> addOptions,
                    int (*run)(const Options&)) {
    return makeCommand<Options>(root, name, description,
                                std::function<void(CLI::App&, Options&)>(addOptions), run);
}

// The options of the commands that read a planned path (render, export-gltf, report); their
// Options derive from it.
struct PathCommandOptions {
    std::string path;    // the PATH.json
    std::string output;  // what the command writes
    bool allowExternalFiles = false;
};

// makeCommand for a command that reads a planned path: the PATH.json and -o/--output (both
// required) come first, then the command's own options, then --allow-external-files.
template <class Options>
Command makePathCommand(CLI::App& root, const std::string& name, const std::string& description,
                        const std::string& outputHelp,
                        std::type_identity_t<std::function<void(CLI::App&, Options&)>> addOptions,
                        int (*run)(const Options&)) {
    return makeCommand<Options>(
        root, name, description,
        [&](CLI::App& app, Options& options) {
            app.add_option("path", options.path, "PATH.json from flypath plan or run")->required();
            app.add_option("-o,--output", options.output, outputHelp)->required();
            addOptions(app, options);
            addAllowExternalFiles(app, options.allowExternalFiles);
        },
        run);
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
