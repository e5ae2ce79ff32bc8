// libFuzzer executable fuzz_gltf_text or fuzz_gltf_binary (FLYPATH_FUZZ_EXTENSION): the body is
// runGltfInput (gltf_target.cpp), which the regression tests replay too.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    flypath::fuzzing::runGltfInput(data, size, FLYPATH_FUZZ_EXTENSION);
    return 0;
}
