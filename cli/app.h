#pragma once
// The flypath command line without main(): the root app with every command registered, so the
// argument fuzzer parses exactly what the program parses.
#include <CLI/CLI.hpp>
#include <vector>

#include "commands.h"

namespace flypath::cli {

// Describes `app` and adds every command to it; a command runs only when its app was parsed.
std::vector<Command> buildApp(CLI::App& app);

}  // namespace flypath::cli
