#pragma once
// The stored fuzz inputs of one target (tests/data/fuzz/TARGET/), for the regression tests
// that replay them through the fuzz target's body (fuzz/fuzz_targets.h). An input whose fix is
// still pending has a NAME.skip file beside it holding the reason; the test skips it with that
// reason, and deleting the .skip file turns the test on.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

namespace flypath::testing {

struct FuzzInput {
    std::string name;  // the file name
    std::vector<std::uint8_t> bytes;
    std::string skipReason;  // the NAME.skip file's text; empty when the input must pass

    friend void PrintTo(const FuzzInput& input, std::ostream* out) { *out << input.name; }
};

inline std::vector<FuzzInput> fuzzInputs(const std::string& target) {
    namespace fs = std::filesystem;
    const auto readAll = [](const fs::path& file) {
        std::ifstream in(file, std::ios::binary);
        return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
    };
    std::vector<FuzzInput> inputs;
    const fs::path folder = fs::path(FLYPATH_FUZZ_DATA_DIR) / target;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
        const fs::path file = entry.path();
        if (!entry.is_regular_file() || file.extension() == ".skip") continue;
        FuzzInput input{file.filename().string(), readAll(file), {}};
        const fs::path skip = fs::path(file.string() + ".skip");
        if (fs::exists(skip)) {
            const std::vector<std::uint8_t> reason = readAll(skip);
            input.skipReason.assign(reason.begin(), reason.end());
            if (input.skipReason.empty()) input.skipReason = "(no reason given)";
        }
        inputs.push_back(std::move(input));
    }
    std::sort(inputs.begin(), inputs.end(),
              [](const FuzzInput& a, const FuzzInput& b) { return a.name < b.name; });
    return inputs;
}

// A GoogleTest parameter name from the file name: letters, digits and underscores only.
inline std::string fuzzInputTestName(const FuzzInput& input) {
    std::string name = input.name;
    for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    return name;
}

}  // namespace flypath::testing
