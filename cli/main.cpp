// flypath: one 3D model in, a cinematographic fly-through out.
#include <csignal>
#include <iostream>

#include "app.h"
#include "common.h"
#include "interrupt.h"

namespace {

using flypath::cli::kExitBadInput;
using flypath::cli::kExitRuntime;

}  // namespace

int main(int argc, char** argv) {
    // A video encoder that dies must surface as an error, not kill flypath with SIGPIPE.
    std::signal(SIGPIPE, SIG_IGN);
    flypath::cli::installInterruptHandlers();
    CLI::App app;
    const std::vector<flypath::cli::Command> commands = flypath::cli::buildApp(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "flypath: " << flypath::cli::parseErrorMessage(app, e) << "\n";
        std::cerr << "Run 'flypath --help' or 'flypath COMMAND --help' for usage.\n";
        return kExitBadInput;
    }

    for (const auto& command : commands) {
        if (!command.app->parsed()) continue;
        try {
            return command.run();
        } catch (const flypath::cli::Interrupted& e) {
            std::cerr << "flypath " << command.app->get_name() << ": " << e.message() << "\n";
            return flypath::cli::kExitInterrupted;
        } catch (const flypath::cli::CommandError& e) {
            std::cerr << "flypath " << command.app->get_name() << ": " << e.error.message << "\n";
            return e.error.kind == flypath::Error::Kind::BadInput ? kExitBadInput : kExitRuntime;
        } catch (const std::bad_alloc&) {
            std::cerr << "flypath " << command.app->get_name() << ": out of memory\n";
            return kExitRuntime;
        } catch (const std::exception& e) {
            std::cerr << "flypath " << command.app->get_name() << ": " << e.what() << "\n";
            return kExitRuntime;
        }
    }
    return kExitBadInput;
}
