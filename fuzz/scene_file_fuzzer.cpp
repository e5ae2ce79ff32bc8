// libFuzzer executable fuzz_scene_file: the body is runSceneFileInput (scene_file_target.cpp),
// which the regression tests replay too.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    flypath::fuzzing::runSceneFileInput(data, size);
    return 0;
}
