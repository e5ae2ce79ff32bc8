// libFuzzer executable fuzz_path_file: the body is runPathFileInput (path_file_target.cpp),
// which the regression tests replay too.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    flypath::fuzzing::runPathFileInput(data, size);
    return 0;
}
