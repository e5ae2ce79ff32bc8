#pragma once
// What the file-reading fuzzers share: a private scratch folder per process, so that parallel
// fuzzing jobs (libFuzzer -jobs/-fork) never read each other's inputs.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace flypath::fuzzing {

inline std::filesystem::path scratchPath() {
    return std::filesystem::temp_directory_path() / ("flypath-fuzz-" + std::to_string(::getpid()));
}

inline const std::filesystem::path& scratchFolder() {
    static const std::filesystem::path folder = [] {
        std::filesystem::create_directories(scratchPath());
        // libFuzzer ends a timed run with exit(): the folder goes with it. (The handler runs
        // after `folder` is destroyed, so it names the folder afresh.)
        std::atexit([] {
            std::error_code ignored;
            std::filesystem::remove_all(scratchPath(), ignored);
        });
        return scratchPath();
    }();
    return folder;
}

// Writes the fuzzer's bytes to scratch/NAME and returns the path.
inline std::filesystem::path writeInput(const std::string& name, const std::uint8_t* data,
                                        std::size_t size) {
    const auto file = scratchFolder() / name;
    std::ofstream(file, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return file;
}

}  // namespace flypath::fuzzing
