// The program on every input the fuzzers ever found (tests/data/fuzz/): models through `still
// --model`, scene files through `still`, path files through `export-gltf`. Each is answered with
// success or a bad-input error (exit 0 or 2), never a signal, whatever the loaders and the
// importers (in their child process) make of it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/cli_fixtures.h"
#include "support/fuzz_replay.h"
#include "support/gltf_builder.h"

namespace flypath {
namespace {

using namespace cli_testing;
using flypath::testing::FuzzInput;
using flypath::testing::GltfBuilder;
using flypath::testing::writeBytes;

struct StoredInput {
    std::string target;  // the fuzz target's corpus folder
    FuzzInput input;

    friend void PrintTo(const StoredInput& s, std::ostream* out) {
        *out << s.target << "/" << s.input.name;
    }
};

std::vector<StoredInput> everyStoredInput() {
    std::vector<StoredInput> all;
    for (const char* target :
         {"gltf_text", "gltf_binary", "obj", "ply", "formats", "scene_file", "path_file"}) {
        for (FuzzInput& input : testing::fuzzInputs(target)) all.push_back({target, input});
    }
    return all;
}

// The name the fuzz target gave the bytes (some inputs refer to themselves by it).
std::string fileNameFor(const std::string& target) {
    if (target == "gltf_text") return "model.gltf";
    if (target == "gltf_binary") return "model.glb";
    if (target == "obj") return "model.obj";
    if (target == "ply") return "model.ply";
    if (target == "formats") return "model.model";
    if (target == "scene_file") return "scene.json";
    return "path.json";
}

std::vector<std::string> commandFor(const StoredInput& stored, const TempDir& dir) {
    const std::string file = (dir / fileNameFor(stored.target)).string();
    const std::vector<std::string> still = {
        "--camera", "30,auto,auto,15", "-o",    (dir / "still.png").string(),
        "--size",   "32x24",           "--spp", "1",
        "--quiet"};
    if (stored.target == "path_file") {
        return {"export-gltf", file, "-o", (dir / "camera.gltf").string(), "--quiet"};
    }
    if (stored.target == "scene_file") return args({"still", file}, still);
    // As the fuzz target: even sizes in the studio, odd ones underwater.
    const bool underwater = stored.input.bytes.size() % 2 == 1;
    return args({"still", "--model", file, "--environment", underwater ? "underwater" : "studio"},
                still);
}

class StoredFuzzInput : public ::testing::TestWithParam<StoredInput> {};

TEST_P(StoredFuzzInput, IsAnsweredWithSuccessOrABadInputError) {
    const StoredInput& stored = GetParam();
    const TempDir dir;
    writeBytes(dir / fileNameFor(stored.target), stored.input.bytes);
    // Scene files name the subject "wreck.glb": a triangle, as in the fuzz target.
    if (stored.target == "scene_file") {
        GltfBuilder::triangle().writeGlb(dir / "wreck.glb");
    }
    const CommandResult result = runFlypath(commandFor(stored, dir));
    EXPECT_TRUE(result.exitCode == 0 || result.exitCode == 2) << "exit " << result.exitCode << "\n"
                                                              << result.err;
    if (result.exitCode == 2) {
        EXPECT_FALSE(result.err.empty());
    }
}

INSTANTIATE_TEST_SUITE_P(Stored, StoredFuzzInput, ::testing::ValuesIn(everyStoredInput()),
                         [](const ::testing::TestParamInfo<StoredInput>& param) {
                             return param.param.target + "_" +
                                    testing::fuzzInputTestName(param.param.input);
                         });

}  // namespace
}  // namespace flypath
