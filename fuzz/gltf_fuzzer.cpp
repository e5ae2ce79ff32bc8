// libFuzzer executable fuzz_gltf_text, fuzz_gltf_binary, fuzz_obj or fuzz_ply
// (FLYPATH_FUZZ_EXTENSION): the body is runModelInput (gltf_target.cpp), which the regression
// tests replay too.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    flypath::fuzzing::runModelInput(data, size, FLYPATH_FUZZ_EXTENSION);
    return 0;
}
