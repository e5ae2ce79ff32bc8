// Every stored fuzz finding of the model and scene targets (tests/data/fuzz/gltf_text,
// gltf_binary, obj, ply, formats, scene_file), replayed through the fuzz target's body exactly as
// libFuzzer ran it: a clean error or success, never a crash, a sanitizer report or a broken
// invariant. Then what each finding now reports.
#include <gtest/gtest.h>

#include <fstream>

#include "flypath/assets/gltf_loader.h"
#include "flypath/assets/model_loader.h"
#include "flypath/assets/scene_file.h"
#include "flypath/core/settings.h"
#include "fuzz_targets.h"
#include "support/fuzz_replay.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using testing::FuzzInput;

// Replays the corpus file of the test's parameter through a fuzz target: it must not throw.
class FuzzRegression : public ::testing::TestWithParam<FuzzInput> {
protected:
    template <class Target>
    void replay(Target target) {
        const FuzzInput& input = GetParam();
        if (!input.skipReason.empty()) GTEST_SKIP() << input.skipReason;
        EXPECT_NO_THROW(target(input.bytes.data(), input.bytes.size()));
    }
    static void model(const std::uint8_t* data, std::size_t size, const char* extension) {
        fuzzing::runModelInput(data, size, extension);
    }
};
class GltfTextFuzzRegression : public FuzzRegression {};
class GltfBinaryFuzzRegression : public FuzzRegression {};
class SceneFileFuzzRegression : public FuzzRegression {};
class ObjFuzzRegression : public FuzzRegression {};
class PlyFuzzRegression : public FuzzRegression {};
class FormatsFuzzRegression : public FuzzRegression {};

TEST_P(GltfTextFuzzRegression, ReplaysCleanly) {
    replay([](const std::uint8_t* data, std::size_t size) { model(data, size, ".gltf"); });
}

TEST_P(GltfBinaryFuzzRegression, ReplaysCleanly) {
    replay([](const std::uint8_t* data, std::size_t size) { model(data, size, ".glb"); });
}

TEST_P(ObjFuzzRegression, ReplaysCleanly) {
    replay([](const std::uint8_t* data, std::size_t size) { model(data, size, ".obj"); });
}

TEST_P(PlyFuzzRegression, ReplaysCleanly) {
    replay([](const std::uint8_t* data, std::size_t size) { model(data, size, ".ply"); });
}

TEST_P(FormatsFuzzRegression, ReplaysCleanly) {
    replay([](const std::uint8_t* data, std::size_t size) { model(data, size, ".model"); });
}

TEST_P(SceneFileFuzzRegression, ReplaysCleanly) { replay(fuzzing::runSceneFileInput); }

std::string paramName(const ::testing::TestParamInfo<FuzzInput>& info) {
    return testing::fuzzInputTestName(info.param);
}

INSTANTIATE_TEST_SUITE_P(Stored, GltfTextFuzzRegression,
                         ::testing::ValuesIn(testing::fuzzInputs("gltf_text")), paramName);
INSTANTIATE_TEST_SUITE_P(Stored, GltfBinaryFuzzRegression,
                         ::testing::ValuesIn(testing::fuzzInputs("gltf_binary")), paramName);
INSTANTIATE_TEST_SUITE_P(Stored, ObjFuzzRegression, ::testing::ValuesIn(testing::fuzzInputs("obj")),
                         paramName);
INSTANTIATE_TEST_SUITE_P(Stored, PlyFuzzRegression, ::testing::ValuesIn(testing::fuzzInputs("ply")),
                         paramName);
INSTANTIATE_TEST_SUITE_P(Stored, FormatsFuzzRegression,
                         ::testing::ValuesIn(testing::fuzzInputs("formats")), paramName);
INSTANTIATE_TEST_SUITE_P(Stored, SceneFileFuzzRegression,
                         ::testing::ValuesIn(testing::fuzzInputs("scene_file")), paramName);

// The input as a file `name` in a fresh folder.
std::filesystem::path storedInput(const testing::TempDir& dir, const std::string& target,
                                  const std::string& input, const std::string& name) {
    std::filesystem::copy_file(std::filesystem::path(FLYPATH_FUZZ_DATA_DIR) / target / input,
                               dir / name);
    return dir / name;
}

std::string loadError(const std::filesystem::path& model) {
    const Expected<Model> loaded = loadGltf(model);
    if (loaded) return "(loaded)";
    EXPECT_EQ(loaded.error().kind, Error::Kind::BadInput);
    return loaded.error().message;
}

// PLY files Assimp gives up on half-way made it leak the mesh it had built (LeakSanitizer,
// fuzz_ply): a face element without a vertex_indices list, a control character inside a value;
// faces of no vertex indices (over vertices without y and z), and a NUL inside a header line
// (Assimp reads another header there), made its triangulation abort on an assertion. All are
// now refused before Assimp reads them.
TEST(FuzzFindings, PlyFilesAssimpWouldLeakOnAreRefusedBeforeAssimp) {
    const testing::TempDir dir;
    for (const auto& [input, message] :
         {std::pair{"face_without_index_list_assimp_leak.ply",
                    "PLY element face has no vertex_indices list"},
          std::pair{"control_character_in_a_value_assimp_leak.ply",
                    "PLY element vertex row 2 property z"},
          std::pair{"empty_faces_assimp_assertion.ply", "PLY element vertex has no y property"},
          std::pair{"nul_in_a_header_line_assimp_assertion.ply",
                    "PLY header line 8: a control byte 0 in the header (a PLY header is text)"}}) {
        const Expected<Model> loaded =
            loadModel(storedInput(dir, "ply", input, std::string(input).substr(0, 20) + ".ply"));
        ASSERT_FALSE(loaded) << input;
        EXPECT_NE(loaded.error().message.find(message), std::string::npos)
            << loaded.error().message;
    }
}

Expected<Model> loadInProcess(const std::filesystem::path& model) {
    GltfLoadOptions options;
    options.isolateImporters = false;  // a crash in Assimp would end the test
    return loadModel(model, options);
}

// Assimp's MTL reader dereferenced a null material for a texture statement (map_Kd, bump, ...)
// before the library's first newmtl (SIGSEGV, fuzz_obj). The OBJ reached it through its own
// bytes: its library was missing, Assimp tried "<model name>.mtl", and the in-memory name it
// gave the model served the OBJ again. Now the model is read by its file's name, and every
// library starts with a material of flypath's (left out of the model).
TEST(FuzzFindings, TextureStatementsBeforeTheFirstMaterialNoLongerCrashAssimp) {
    const testing::TempDir dir;
    const auto stored =
        storedInput(dir, "obj", "map_kd_before_newmtl_assimp_segv.obj", "crash.obj");
    for (const bool isolated : {false, true}) {
        const Expected<Model> loaded = isolated ? loadModel(stored) : loadInProcess(stored);
        ASSERT_TRUE(loaded) << loaded.error().message;
        EXPECT_EQ(loaded->triangleCount(), 1u);
        EXPECT_TRUE(loaded->materials.empty());
        ASSERT_FALSE(loaded->warnings.empty());
        EXPECT_NE(loaded->warnings[0].find("material library \"model.mtl\" was not found; using "
                                           "the default material"),
                  std::string::npos)
            << loaded->warnings[0];
    }
    // The same statements in a library on disk, before and after its first material.
    testing::writeText(dir / "stray.mtl",
                       "# made by hand\nmap_Kd stray.png\nbump b.png\nrefl r.png\ndisp d.png\n"
                       "newmtl red\nKd 1 0 0\nmap_Kd nowhere.png\n");
    testing::writeText(dir / "stray.obj",
                       "mtllib stray.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const Expected<Model> stray = loadInProcess(dir / "stray.obj");
    ASSERT_TRUE(stray) << stray.error().message;
    ASSERT_EQ(stray->materials.size(), 1u);
    EXPECT_EQ(stray->materials[0].baseColorFactor, glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(stray->meshes.at(0).material, 0);
    // A missing library: Assimp reads the one named after the model, and says so.
    testing::writeText(dir / "fallback.mtl", "newmtl red\nKd 1 0 0\n");
    testing::writeText(dir / "fallback.obj",
                       "mtllib absent.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const Expected<Model> fallback = loadInProcess(dir / "fallback.obj");
    ASSERT_TRUE(fallback) << fallback.error().message;
    ASSERT_EQ(fallback->materials.size(), 1u);
    ASSERT_EQ(fallback->warnings.size(), 1u);
    EXPECT_NE(fallback->warnings[0].find("\"absent.mtl\" was not found; using \"fallback.mtl\", "
                                         "named after the model, instead"),
              std::string::npos)
        << fallback->warnings[0];
}

// An ASCII PLY face index too large for any integer (2.18e20) was converted to long long for
// the error message (UBSan, fuzz_ply): the message now quotes the index as the file has it.
TEST(FuzzFindings, AHugePlyFaceIndexIsQuotedAsWritten) {
    const testing::TempDir dir;
    const Expected<Model> loaded =
        loadModel(storedInput(dir, "ply", "face_index_2e20.ply", "model.ply"));
    ASSERT_FALSE(loaded);
    EXPECT_NE(loaded.error().message.find("PLY element face row 0 refers to vertex "
                                          "218447000000000000000, but there are 3 vertices"),
              std::string::npos)
        << loaded.error().message;
}

// Vertices of ~1e30 (text bytes read as floats) made the bounding sphere infinite in float and
// the studio scene NaN: RenderScene::fromModel crashed in Heightfield::heightAt. Vertices of
// ~4e12 made Embree's single-precision intersection overflow to an infinite hit distance, and
// the shadow ray from there failed Embree's ray assertion. Both are now the loader's error.
TEST(FuzzFindings, HugeCoordinatesAreALoaderError) {
    const testing::TempDir dir;
    for (const auto& [target, input, name] :
         {std::tuple{"gltf_text", "coordinates_4e30_from_text.gltf", "model.gltf"},
          std::tuple{"gltf_binary", "coordinates_4e12_studio_ground.glb", "model.glb"}}) {
        const auto model = storedInput(dir, target, input, name);
        EXPECT_NE(loadError(model).find("to a position beyond +-1e10, the largest coordinate "
                                        "flypath renders"),
                  std::string::npos)
            << input << ": " << loadError(model);
        std::filesystem::remove(model);
    }
}

std::string sceneError(const std::string& input) {
    const testing::TempDir dir;
    const auto scene = storedInput(dir, "scene_file", input, "scene.json");
    std::ofstream(dir / "wreck.glb") << "";  // the model check only needs the file
    const Expected<SceneSettings> loaded = loadSceneFile(scene);
    if (loaded) return "(loaded)";
    EXPECT_EQ(loaded.error().kind, Error::Kind::BadInput);
    return loaded.error().message;
}

// nlohmann::json throws out_of_range, not parse_error, for a number a double cannot hold;
// loadSceneFile let it escape and the program terminated.
TEST(FuzzFindings, NumberOverflowIsMalformedJson) {
    const std::string error = sceneError("number_overflow.json");
    EXPECT_NE(error.find("scene.json: malformed JSON: number overflow parsing '45.01e309'"),
              std::string::npos)
        << error;
}

// Values the renderer cannot hold: a camera orbit of 1e25 failed Embree's ray assertion, a
// seafloor of 1e30 overflowed the noise lattice's integer conversion, a frame rate of 1e-300
// put the frames at times that overflowed the caustics tile's, a scale of 1e300 overflowed
// the float placement matrix.
TEST(FuzzFindings, SceneNumbersAreBounded) {
    EXPECT_NE(sceneError("orbit_radius_1e25.json")
                  .find("orbit.radius_max: expected a number > 0 and at most 1e+10 in magnitude, "
                        "got 1e+25"),
              std::string::npos)
        << sceneError("orbit_radius_1e25.json");
    EXPECT_NE(sceneError("seafloor_extent_1e30.json")
                  .find("environment.underwater.seafloor_extent: expected a number > 0 and at "
                        "most 1e+10 in magnitude"),
              std::string::npos)
        << sceneError("seafloor_extent_1e30.json");
    EXPECT_NE(sceneError("fps_1e-300.json")
                  .find("render.fps: expected a number in [0.001, 1000], got 1e-300"),
              std::string::npos)
        << sceneError("fps_1e-300.json");
    EXPECT_NE(sceneError("scale_1e300.json")
                  .find("subject.scale: expected a number > 0 and at most 1e+10 in magnitude"),
              std::string::npos)
        << sceneError("scale_1e300.json");
}

}  // namespace
}  // namespace flypath
