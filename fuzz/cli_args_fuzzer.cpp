// libFuzzer target: the flypath command line parser. The input is split into arguments at
// newlines (and NULs) and parsed by the same CLI11 app the program builds; no command runs.
// Every argument also goes through the value parsers the commands apply after parsing
// (--size WxH and --camera ANGLE,RADIUS,HEIGHT,PITCH).
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "app.h"
#include "common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> args;
    std::string current;
    for (std::size_t i = 0; i < size; ++i) {
        const char c = char(data[i]);
        if (c == '\n' || c == '\0') {
            args.push_back(current);
            current.clear();
        } else {
            current += c;
        }
    }
    if (!current.empty()) args.push_back(current);
    if (args.size() > 64) return 0;

    CLI::App app;
    const std::vector<flypath::cli::Command> commands = flypath::cli::buildApp(app);
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
    std::ostringstream out, err;
    try {
        app.parse(reversed);
    } catch (const CLI::CallForHelp& e) {
        app.exit(e, out, err);
    } catch (const CLI::CallForAllHelp& e) {
        app.exit(e, out, err);
    } catch (const CLI::ParseError& e) {
        err << flypath::cli::parseErrorMessage(app, e);
    }
    const flypath::SceneSettings settings;
    for (const std::string& arg : args) {
        try {
            (void)flypath::cli::parseSize(arg, "--size");
        } catch (const flypath::cli::CommandError&) {
        }
        try {
            (void)flypath::cli::parseCameraSpec(arg, settings);
        } catch (const flypath::cli::CommandError&) {
        }
    }
    return 0;
}
