// flypath still, end to end: PNG and multi-channel EXR output, thread independence, --model
// in both environments, --keyframe, and every bad input (exit 2, nothing written).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <regex>

#include "cli/cli_fixtures.h"
#include "flypath/assets/image_io.h"
#include "support/model_files.h"

namespace flypath {
namespace {

using namespace cli_testing;

const std::vector<std::string> kTinyStill = {"--size", "64x36", "--spp", "1", "--quiet"};

CommandResult still(const std::vector<std::string>& arguments) {
    return runFlypath(args(args({"still"}, arguments), kTinyStill));
}

long subjectPixels(const ImageBuffers& image) {
    return long(std::count(image.id.begin(), image.id.end(), std::uint8_t(kIdSubject)));
}

// A unit cube centred at the origin as a .gltf with its buffer in a .bin beside it; no normals,
// so the loader has to make them.
std::filesystem::path writeBoxGltf(const std::filesystem::path& folder) {
    const float positions[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                   {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    const std::uint16_t indices[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                       3, 6, 2, 3, 7, 6, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
    std::string bytes(sizeof positions + sizeof indices, '\0');
    std::memcpy(bytes.data(), positions, sizeof positions);
    std::memcpy(bytes.data() + sizeof positions, indices, sizeof indices);
    writeText(folder / "box.bin", bytes);
    const nlohmann::json gltf = {
        {"asset", {{"version", "2.0"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
        {"buffers", {{{"uri", "box.bin"}, {"byteLength", bytes.size()}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", sizeof positions}},
          {{"buffer", 0}, {"byteOffset", sizeof positions}, {"byteLength", sizeof indices}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", 8},
           {"type", "VEC3"},
           {"min", {-1, -1, -1}},
           {"max", {1, 1, 1}}},
          {{"bufferView", 1}, {"componentType", 5123}, {"count", 36}, {"type", "SCALAR"}}}}};
    const auto file = folder / "box.gltf";
    writeText(file, gltf.dump(1));
    return file;
}

// The channel names of an EXR as OpenImageIO's iinfo lists them.
std::vector<std::string> exrChannelNames(const std::filesystem::path& file) {
    const CommandResult info = flypath::testing::runProgram("/usr/bin/iinfo", {"-v", file});
    std::smatch match;
    if (!std::regex_search(info.out, match, std::regex("channel list: ([^\n]*)"))) return {};
    std::vector<std::string> names;
    std::stringstream list(match[1].str());
    for (std::string name; std::getline(list, name, ',');) {
        name.erase(0, name.find_first_not_of(' '));
        names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    return names;
}

TEST(StillCommand, WritesPngOfTheRequestedSize) {
    TempDir out;
    const CommandResult result = still({"--camera", "30,auto,auto,15", "-o", out / "view.png"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    const auto image = readPngAsColor(out / "view.png");
    ASSERT_TRUE(image) << image.error().message;
    EXPECT_EQ(image->width, 64);
    EXPECT_EQ(image->height, 36);
    EXPECT_EQ(folderEntries(out.path()), std::vector<std::string>{"view.png"});
}

TEST(StillCommand, ExrHoldsColourNormalDepthAndIdChannels) {
    TempDir out;
    const CommandResult result = still({"--camera", "30,auto,auto,15", "-o", out / "view.exr"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    if (std::filesystem::exists("/usr/bin/iinfo")) {
        const std::vector<std::string> expected = {"A",   "B", "G", "N.X", "N.Y",
                                                   "N.Z", "R", "Z", "id",  "subject"};
        auto sortedExpected = expected;
        std::sort(sortedExpected.begin(), sortedExpected.end());
        EXPECT_EQ(exrChannelNames(out / "view.exr"), sortedExpected);
    }
    const auto image = readExr(out / "view.exr");
    ASSERT_TRUE(image) << image.error().message;
    ASSERT_EQ(image->width, 64);
    ASSERT_EQ(image->height, 36);
    EXPECT_GT(subjectPixels(*image), 0) << "the wreck should be in view";
    for (std::size_t i = 0; i < image->pixelCount(); ++i) {
        if (image->id[i] == kIdNothing) continue;
        const float* n = &image->normal[3 * i];
        EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-3) << i;
        EXPECT_TRUE(std::isfinite(image->depth[i]) && image->depth[i] > 0.0f) << i;
        // One subject: the `subject` channel is 1 exactly on subject pixels.
        EXPECT_EQ(image->subject[i], image->id[i] == kIdSubject ? 1 : 0) << i;
    }
}

// The built-in site has two subjects: the `subject` channel tells them apart.
TEST(StillCommand, ExrSubjectChannelNumbersEverySubject) {
    TempDir out;
    const auto site = std::filesystem::path(FLYPATH_SOURCE_SCENES_DIR) / "site" / "scene.json";
    // From above the orbit centre's side looking down at both the wreck and the crate.
    const CommandResult result =
        runFlypath({"still", site.string(), "--camera", "60,30,16,35", "--size", "160x90", "-o",
                    (out / "site.exr").string(), "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    const auto image = readExr(out / "site.exr");
    ASSERT_TRUE(image) << image.error().message;
    long first = 0, second = 0;
    for (std::size_t i = 0; i < image->pixelCount(); ++i) {
        EXPECT_EQ(image->subject[i] != 0, image->id[i] == kIdSubject) << i;
        first += image->subject[i] == 1 ? 1 : 0;
        second += image->subject[i] == 2 ? 1 : 0;
    }
    EXPECT_GT(first, 0);
    EXPECT_GT(second, 0);
}

// The product's promise: the same view whatever the thread count, byte for byte.
TEST(StillCommand, OneAndTwoThreadsGiveIdenticalFiles) {
    TempDir out;
    for (const std::string ext : {"png", "exr"}) {
        for (const std::string threads : {"1", "2"}) {
            const CommandResult result = still({"--camera", "30,auto,auto,15", "--threads", threads,
                                                "-o", out / ("view_" + threads + "." + ext)});
            ASSERT_EQ(result.exitCode, 0) << describe(result);
        }
        const std::string one = readFile(out / ("view_1." + ext));
        ASSERT_FALSE(one.empty());
        EXPECT_TRUE(one == readFile(out / ("view_2." + ext)))
            << ext << " differs between --threads 1 and --threads 2";
    }
}

TEST(StillCommand, ModelInStudioAndUnderwater) {
    TempDir in, out;
    const auto box = writeBoxGltf(in.path());
    const auto wreckCopy = in / "copy.glb";
    std::filesystem::copy_file(wreckModel(), wreckCopy);
    for (const auto& model : {box, wreckCopy}) {
        for (const std::string environment : {"studio", "underwater"}) {
            const auto file = out / (model.stem().string() + "_" + environment + ".exr");
            const CommandResult result = still({"--model", model, "--environment", environment,
                                                "--camera", "30,auto,auto,15", "-o", file});
            ASSERT_EQ(result.exitCode, 0) << model << " " << environment << describe(result);
            const auto image = readExr(file);
            ASSERT_TRUE(image) << image.error().message;
            EXPECT_GT(subjectPixels(*image), 20) << file << ": the model should be in view";
        }
    }
}

// The box as PLY and as OBJ (with an MTL), the formats --model takes besides glTF.
TEST(StillCommand, ModelAsPlyAndObj) {
    TempDir in, out;
    const std::string vertices =
        "-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n-1 -1 1\n1 -1 1\n1 1 1\n-1 1 1\n";
    const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                              {3, 6, 2}, {3, 7, 6}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
    std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
        "property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n" +
        vertices;
    std::string obj = "mtllib box.mtl\nusemtl red\n";
    std::size_t start = 0;
    for (int v = 0; v < 8; ++v) {
        const std::size_t end = vertices.find('\n', start);
        obj += "v " + vertices.substr(start, end - start) + "\n";
        start = end + 1;
    }
    for (const auto& f : faces) {
        ply += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " +
               std::to_string(f[2]) + "\n";
        obj += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
               std::to_string(f[2] + 1) + "\n";
    }
    writeText(in / "box.ply", ply);
    writeText(in / "box.obj", obj);
    writeText(in / "box.mtl", "newmtl red\nKd 0.8 0.1 0.1\n");
    for (const char* name : {"box.ply", "box.obj"}) {
        const auto file = out / (std::string(name) + ".exr");
        const CommandResult result = still({"--model", in / name, "--environment", "studio",
                                            "--camera", "30,auto,auto,15", "-o", file});
        ASSERT_EQ(result.exitCode, 0) << name << describe(result);
        EXPECT_EQ(result.err, "") << name;
        const auto image = readExr(file);
        ASSERT_TRUE(image) << image.error().message;
        EXPECT_GT(subjectPixels(*image), 20) << name;
    }

    // A broken file is exit code 2 naming the file; an unknown format names what is read.
    writeText(in / "broken.ply",
              "ply\nformat ascii 1.0\nelement vertex 9000\nproperty float x\nend_header\n1\n");
    writeText(in / "model.stl", "solid box\n");
    for (const char* name : {"broken.ply", "model.stl"}) {
        const CommandResult result =
            still({"--model", in / name, "--camera", "30,auto,auto,15", "-o", out / "x.png"});
        EXPECT_EQ(result.exitCode, 2) << name << describe(result);
        EXPECT_NE(result.err.find(name), std::string::npos) << result.err;
    }
}

// A model the loader warns about: the warning names the element, with --quiet too.
TEST(StillCommand, ModelWarningsPrintEvenWithQuiet) {
    TempDir in, out;
    const auto box = writeBoxGltf(in.path());
    nlohmann::json gltf = nlohmann::json::parse(readFile(box));
    gltf["nodes"][0]["name"] = 17;
    writeText(box, gltf.dump());
    const CommandResult result =
        still({"--model", box, "--camera", "30,auto,auto,15", "-o", out / "box.png"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    EXPECT_NE(
        result.err.find("warning: " + box.string() + ": node 0 name is an integer, not a string"),
        std::string::npos)
        << result.err;
}

TEST(StillCommand, KeyframeOfAPlanIsTheSameViewAsItsCamera) {
    TempDir work;
    const auto path = planSmallScene(work.path());
    ASSERT_FALSE(path.empty());
    const nlohmann::json keyframe = readJson(path)["keyframes"][1];
    char camera[160];
    std::snprintf(camera, sizeof camera, "%.17g,%.17g,%.17g,%.17g",
                  keyframe["angle_deg"].get<double>(), keyframe["radius"].get<double>(),
                  keyframe["height"].get<double>(), keyframe["pitch_deg"].get<double>());

    const CommandResult fromKeyframe =
        still({"--keyframe", path.string() + ":1", "-o", work / "keyframe.png"});
    ASSERT_EQ(fromKeyframe.exitCode, 0) << describe(fromKeyframe);
    const CommandResult fromCamera =
        still({work / "scene.json", "--camera", camera, "-o", work / "camera.png"});
    ASSERT_EQ(fromCamera.exitCode, 0) << describe(fromCamera);
    EXPECT_TRUE(readFile(work / "keyframe.png") == readFile(work / "camera.png"));
}

class StillBadInput : public ::testing::Test {
protected:
    // Runs still writing into an empty folder and checks the bad-input contract.
    void expectRejected(std::vector<std::string> arguments, const std::string& culprit,
                        const std::string& outputName = "view.png") {
        const bool hasOutput =
            std::find(arguments.begin(), arguments.end(), "-o") != arguments.end();
        if (!hasOutput) {
            arguments.push_back("-o");
            arguments.push_back(out / outputName);
        }
        if (std::find(arguments.begin(), arguments.end(), "--camera") == arguments.end() &&
            std::find(arguments.begin(), arguments.end(), "--keyframe") == arguments.end()) {
            arguments.push_back("--camera");
            arguments.push_back("30,auto,auto,15");
        }
        SCOPED_TRACE(::testing::PrintToString(arguments));
        expectBadInput(still(arguments), culprit);
        EXPECT_TRUE(folderEntries(out.path()).empty()) << "a rejected still wrote a file";
    }

    TempDir in;
    TempDir out;
};

TEST_F(StillBadInput, MissingModel) {
    expectRejected({"--model", in / "missing.glb"}, "missing.glb");
}

TEST_F(StillBadInput, ADirectoryAsTheModel) {
    std::filesystem::create_directory(in / "model.glb");
    expectRejected({"--model", in / "model.glb"}, "model.glb: is a directory");
}

TEST_F(StillBadInput, AFormatFlypathDoesNotReadSaysHowToConvertIt) {
    writeText(in / "ship.blend", "BLENDER-v279");
    expectRejected({"--model", in / "ship.blend"}, "ship.blend: is a Blender file");
    writeText(in / "print.3mf", "PK\x03\x04");
    expectRejected({"--model", in / "print.3mf"}, "assimp export");
}

TEST_F(StillBadInput, ATruncatedBinaryStl) {
    const std::string stl = flypath::testing::binaryStlTriangle();
    writeText(in / "part.stl", stl.substr(0, stl.size() - 1));
    expectRejected({"--model", in / "part.stl"}, "part.stl: is not a valid STL file");
}

TEST_F(StillBadInput, GarbageGlb) {
    writeText(in / "garbage.glb", std::string("\x13\x99not a model at all\x01\x02", 22));
    expectRejected({"--model", in / "garbage.glb"}, "garbage.glb");
}

TEST_F(StillBadInput, GarbageGltf) {
    writeText(in / "garbage.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [");
    expectRejected({"--model", in / "garbage.gltf"}, "garbage.gltf");
}

TEST_F(StillBadInput, TruncatedGlb) {
    const std::string whole = readFile(wreckModel());
    writeText(in / "truncated.glb", whole.substr(0, whole.size() / 2));
    expectRejected({"--model", in / "truncated.glb"}, "truncated.glb");
}

TEST_F(StillBadInput, MalformedSceneJson) {
    writeText(in / "broken.json", "{\"subject\": {\"model\": ");
    expectRejected({in / "broken.json"}, "broken.json");
}

TEST_F(StillBadInput, UnknownSceneKeyIsNamed) {
    nlohmann::json scene = readJson(writeSmallScene(in.path()));
    scene["orbit"] = {{"radius_mni", 3.0}};
    writeText(in / "typo.json", scene.dump());
    expectRejected({in / "typo.json"}, "radius_mni");
}

TEST_F(StillBadInput, MissingSceneFile) { expectRejected({in / "nothere.json"}, "nothere.json"); }

TEST_F(StillBadInput, CameraWithThreeValues) {
    expectRejected({"--camera", "30,auto,auto"}, "--camera");
}

TEST_F(StillBadInput, CameraWithFiveValuesOrATrailingComma) {
    expectRejected({"--camera", "30,auto,auto,15,2"}, "--camera");
    expectRejected({"--camera", "30,auto,auto,15,"}, "--camera");
}

TEST_F(StillBadInput, CameraWithAWord) {
    expectRejected({"--camera", "30,auto,high,15"}, "HEIGHT");
}

TEST_F(StillBadInput, CameraAndKeyframeTogetherOrNeither) {
    expectRejected({"--camera", "30,auto,auto,15", "--keyframe", "x.json:0"}, "--keyframe");
    expectBadInput(runFlypath({"still", "-o", out / "view.png", "--quiet"}), "--camera");
    EXPECT_TRUE(folderEntries(out.path()).empty());
}

TEST_F(StillBadInput, Sizes) {
    for (const std::string size :
         {"0x0", "10", "abc", "64x", "x36", "-64x36", " 64x36", "64x36x2", "4x4", "99999x10"}) {
        expectRejected({"--size", size}, "--size");
    }
}

TEST_F(StillBadInput, OutputUnderAMissingFolder) {
    expectRejected({"-o", out / "no" / "such" / "view.png"}, "view.png");
}

TEST_F(StillBadInput, OutputUnderAFile) {
    writeText(in / "plain_file", "x");
    expectRejected({"-o", in / "plain_file" / "view.png"}, "plain_file");
}

// Root ignores permission bits, but nobody may create files in /proc.
TEST_F(StillBadInput, OutputInAFolderThatRefusesFiles) {
    expectRejected({"-o", "/proc/flypath_view.png"}, "/proc/flypath_view.png");
    EXPECT_FALSE(std::filesystem::exists("/proc/flypath_view.png"));
}

TEST_F(StillBadInput, UnsupportedExtension) {
    expectRejected({"-o", out / "view.jpg"}, "view.jpg");
    expectRejected({"-o", out / "view"}, "view");
}

TEST_F(StillBadInput, Keyframes) {
    const auto scene = writeSmallScene(in.path());
    const auto path = in / "path.json";
    const CommandResult plan = runFlypath({"plan", scene, "-o", path, "--quiet"});
    ASSERT_EQ(plan.exitCode, 0) << describe(plan);
    expectRejected({"--keyframe", path.string() + ":4"}, "path.json");  // 4 nodes: 0..3
    expectRejected({"--keyframe", path.string() + ":-1"}, "path.json");
    expectRejected({"--keyframe", path.string() + ":one"}, "one");
    expectRejected({"--keyframe", path.string() + ":"}, "--keyframe");
    expectRejected({"--keyframe", path.string()}, "--keyframe");
    expectRejected({"--keyframe", (in / "nothere.json").string() + ":0"}, "nothere.json");
    writeText(in / "scene_not_path.json", readFile(scene));
    expectRejected({"--keyframe", (in / "scene_not_path.json").string() + ":0"},
                   "scene_not_path.json");
    expectRejected({scene, "--keyframe", path.string() + ":0"}, "--keyframe");
}

}  // namespace
}  // namespace flypath
