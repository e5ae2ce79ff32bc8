#pragma once
// The fuzz targets' bodies, shared by the libFuzzer executables (fuzz/*_fuzzer.cpp) and the
// regression tests that replay the stored crash inputs (tests/*/fuzz_regression_test.cpp), so a
// stored input runs exactly as the fuzzer ran it. Each returns normally for any input; a broken
// invariant throws FuzzFinding (an uncaught exception aborts, which libFuzzer reports), and
// memory errors and undefined behaviour are the sanitizers' to report.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace flypath::fuzzing {

struct FuzzFinding : std::logic_error {
    using std::logic_error::logic_error;
};

// The model loader on the bytes as a file with `extension` (".gltf", ".glb", ".obj", ".ply", or
// ".model", which no format claims: STL, FBX, COLLADA, 3DS and OFF are recognised by content),
// every read a render makes of the model, then the scene `still --model` builds around it and
// a tiny render.
void runModelInput(const std::uint8_t* data, std::size_t size, const char* extension);
// The scene JSON reader, then the scene built from the settings, poses at the ends of every
// range, clearance queries and tiny renders.
void runSceneFileInput(const std::uint8_t* data, std::size_t size);
// The path.json reader, its round trip, the playback spline and the frame count.
void runPathFileInput(const std::uint8_t* data, std::size_t size);

}  // namespace flypath::fuzzing
