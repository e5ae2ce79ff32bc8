// Resource limits: each is an exit-2 error that names the limit and, where it can be raised,
// the environment variable that raises it (docs/limits.md "Input limits").
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "flypath/assets/image_io.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using testing::CommandResult;
using testing::runFlypath;
using testing::TempDir;

constexpr int kExitBadInput = 2;

std::filesystem::path wreck() { return testing::builtInScene().parent_path() / "wreck.glb"; }

// Sets an environment variable for the child processes started while it lives.
class ScopedEnvironment {
public:
    ScopedEnvironment(const char* name, const std::string& value) : name_(name) {
        ::setenv(name, value.c_str(), 1);
    }
    ~ScopedEnvironment() { ::unsetenv(name_); }

private:
    const char* name_;
};

// A studio score of a model: loads it the way every command does, quickly.
CommandResult scoreModel(const std::filesystem::path& model) {
    return runFlypath({"score", "--model", model.string(), "--environment", "studio", "--camera",
                       "auto,auto,auto,auto", "--threads", "2"});
}

// Two nested nodes holding one textured quad whose texture is a 4x3 PNG file.
std::filesystem::path writeTexturedModel(const std::filesystem::path& folder) {
    std::vector<std::uint8_t> rgb(4 * 3 * 3, 128);
    EXPECT_TRUE(writePngRgb8(folder / "texture.png", 4, 3, rgb.data()));
    // Positions (4 x vec3), uvs (4 x vec2), indices (6 x u16): 48 + 32 + 12 bytes, base64 below.
    const float positions[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const float uvs[] = {0, 1, 1, 1, 1, 0, 0, 0};
    const std::uint16_t indices[] = {0, 1, 2, 0, 2, 3};
    std::string bytes(reinterpret_cast<const char*>(positions), sizeof positions);
    bytes.append(reinterpret_cast<const char*>(uvs), sizeof uvs);
    bytes.append(reinterpret_cast<const char*>(indices), sizeof indices);
    std::ofstream(folder / "quad.bin", std::ios::binary) << bytes;
    const std::string gltf = R"({
  "asset": {"version": "2.0"},
  "buffers": [{"uri": "quad.bin", "byteLength": 92}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                  {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
  "images": [{"uri": "texture.png"}],
  "textures": [{"source": 0}],
  "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2,
                              "material": 0}]}],
  "nodes": [{"children": [1]}, {"mesh": 0}],
  "scenes": [{"nodes": [0]}], "scene": 0
})";
    const auto file = folder / "quad.gltf";
    std::ofstream(file) << gltf;
    return file;
}

void expectLimitError(const CommandResult& result, const std::string& limit,
                      const std::string& variable) {
    EXPECT_EQ(result.exitCode, kExitBadInput) << result.err;
    EXPECT_NE(result.err.find(limit), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("raise it with " + variable + "="), std::string::npos) << result.err;
    EXPECT_TRUE(result.out.empty()) << result.out;
}

TEST(Limits, TheTexturedTestModelLoadsWithTheDefaultLimits) {
    TempDir dir;
    const CommandResult result = scoreModel(writeTexturedModel(dir.path()));
    EXPECT_EQ(result.exitCode, 0) << result.err;
}

TEST(Limits, FileSizeNamesTheLimitAndItsVariable) {
    ScopedEnvironment limit("FLYPATH_MAX_FILE_MB", "1");  // the wreck is 1.8 MB
    expectLimitError(scoreModel(wreck()), "larger than the limit maxFileBytes (1048576)",
                     "FLYPATH_MAX_FILE_MB");
}

TEST(Limits, RaisingTheFileSizeLimitLetsTheModelLoad) {
    ScopedEnvironment limit("FLYPATH_MAX_FILE_MB", "2");
    const CommandResult result = scoreModel(wreck());
    EXPECT_EQ(result.exitCode, 0) << result.err;
}

TEST(Limits, TriangleCountNamesTheLimitAndItsVariable) {
    ScopedEnvironment limit("FLYPATH_MAX_TRIANGLES", "1000");
    expectLimitError(scoreModel(wreck()), "the limit maxTriangles (1000)", "FLYPATH_MAX_TRIANGLES");
}

TEST(Limits, TextureDimensionNamesTheLimitAndItsVariable) {
    TempDir dir;
    ScopedEnvironment limit("FLYPATH_MAX_TEXTURE", "3");  // the texture is 4x3
    expectLimitError(scoreModel(writeTexturedModel(dir.path())),
                     "is 4x3, larger than the limit maxTextureDimension (3)",
                     "FLYPATH_MAX_TEXTURE");
}

TEST(Limits, NodeCountNamesTheLimitAndItsVariable) {
    TempDir dir;
    ScopedEnvironment limit("FLYPATH_MAX_NODES", "1");
    expectLimitError(scoreModel(writeTexturedModel(dir.path())),
                     "has 2 nodes, more than the limit maxNodes (1)", "FLYPATH_MAX_NODES");
}

TEST(Limits, NodeDepthNamesTheLimitAndItsVariable) {
    TempDir dir;
    ScopedEnvironment limit("FLYPATH_MAX_NODE_DEPTH", "1");
    expectLimitError(scoreModel(writeTexturedModel(dir.path())),
                     "nested 2 levels deep, more than the limit maxNodeDepth (1)",
                     "FLYPATH_MAX_NODE_DEPTH");
}

// Assimp's polygon triangulation takes time quadratic in the corners (a face may have 32767):
// two faces of 30,000 corners take it many seconds. The importer's child process is stopped at
// its CPU-time limit (or at four times that in wall-clock time, on a busy machine), an error
// naming the file and the limit.
TEST(Limits, TheImporterTimeNamesTheLimitAndItsVariable) {
    // Two polygons of 30,000 corners in a COLLADA file: Assimp's triangulation takes seconds.
    TempDir dir;
    const int corners = 30'000;
    std::string positions, vcount, indices;
    for (int i = 0; i < corners; ++i) {
        const double angle = 6.283185307179586 * i / corners;
        positions +=
            std::to_string(std::cos(angle)) + " " + std::to_string(std::sin(angle)) + " 0 ";
        indices += std::to_string(i) + " ";
    }
    const std::string count = std::to_string(corners);
    std::ofstream(dir / "polygon.dae")
        << "<?xml version=\"1.0\"?>\n<COLLADA "
           "xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
           "version=\"1.4.1\"><library_geometries><geometry id=\"g\"><mesh><source id=\"p\">"
           "<float_array id=\"pa\" count=\""
        << 3 * corners << "\">" << positions
        << "</float_array><technique_common><accessor source=\"#pa\" count=\"" << count
        << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
           "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>"
           "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>"
           "<polylist count=\"2\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><vcount>"
        << count << " " << count << "</vcount><p>" << indices << indices
        << "</p></polylist></mesh></geometry></library_geometries><library_visual_scenes>"
           "<visual_scene id=\"s\"><node id=\"n\"><instance_geometry url=\"#g\"/></node>"
           "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/>"
           "</scene></COLLADA>\n";
    ScopedEnvironment limit("FLYPATH_IMPORT_SECONDS", "1");
    const CommandResult result = scoreModel(dir / "polygon.dae");
    expectLimitError(result, "the limit importSeconds (1)", "FLYPATH_IMPORT_SECONDS");
    EXPECT_NE(result.err.find((dir / "polygon.dae").string() +
                              ": the COLLADA importer (Assimp) failed on this file: "),
              std::string::npos)
        << result.err;
}

TEST(Limits, MalformedLimitVariableIsBadInput) {
    for (const char* value : {"lots", "0", "-5", "1e6", "99999999999999999999999"}) {
        ScopedEnvironment limit("FLYPATH_MAX_TRIANGLES", value);
        const CommandResult result = scoreModel(wreck());
        EXPECT_EQ(result.exitCode, kExitBadInput) << value << ": " << result.err;
        EXPECT_NE(result.err.find(std::string("FLYPATH_MAX_TRIANGLES=") + value +
                                  ": expected a whole number in 1.."),
                  std::string::npos)
            << result.err;
    }
}

TEST(Limits, ImageSizeIsLimitedPerSideAndInTotal) {
    TempDir dir;
    for (const char* size : {"16385x100", "100x20000", "4x4"}) {
        const CommandResult result =
            runFlypath({"still", "--model", wreck().string(), "--environment", "studio", "--camera",
                        "auto,auto,auto,auto", "--size", size, "-o", (dir / "a.png").string()});
        EXPECT_EQ(result.exitCode, kExitBadInput) << size << ": " << result.err;
        EXPECT_NE(result.err.find(std::string("--size ") + size + ": each side must be 8..16384"),
                  std::string::npos)
            << result.err;
    }
    const CommandResult tooMany = runFlypath({"still", "--model", wreck().string(), "--size",
                                              "16384x16384", "-o", (dir / "a.png").string()});
    EXPECT_EQ(tooMany.exitCode, kExitBadInput) << tooMany.err;
    EXPECT_NE(tooMany.err.find("more than the limit of 33554432 pixels"), std::string::npos)
        << tooMany.err;
    EXPECT_NE(tooMany.err.find("FLYPATH_MAX_PIXELS"), std::string::npos) << tooMany.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "a.png"));
}

TEST(Limits, SamplesPerPixelAndPathLengthAreRangeChecked) {
    TempDir dir;
    const CommandResult spp =
        runFlypath({"still", "--model", wreck().string(), "--camera", "auto,auto,auto,auto",
                    "--spp", "5000", "-o", (dir / "a.png").string()});
    EXPECT_EQ(spp.exitCode, kExitBadInput) << spp.err;
    EXPECT_NE(spp.err.find("--spp"), std::string::npos) << spp.err;
    EXPECT_NE(spp.err.find("1024"), std::string::npos) << spp.err;

    const CommandResult nodes = runFlypath({"plan", "--model", wreck().string(), "--nodes", "5000",
                                            "-o", (dir / "path.json").string()});
    EXPECT_EQ(nodes.exitCode, kExitBadInput) << nodes.err;
    EXPECT_NE(nodes.err.find("--nodes"), std::string::npos) << nodes.err;
    EXPECT_NE(nodes.err.find("1000"), std::string::npos) << nodes.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "path.json"));
}

TEST(Limits, FrameCountIsLimited) {
    TempDir dir;
    // A path file is needed before the frame count is checked; plan a tiny one.
    const auto path = dir / "path.json";
    const std::string scene = R"({"subject": {"model": ")" + wreck().string() +
                              R"("}, "environment": "studio",
        "planner": {"nodes": 3, "root_candidates": 5}, "evaluation": {"size": [40, 30]}})";
    std::ofstream(dir / "scene.json") << scene;
    const CommandResult planned =
        runFlypath({"plan", (dir / "scene.json").string(), "-o", path.string(), "-q"});
    ASSERT_EQ(planned.exitCode, 0) << planned.err;
    const CommandResult result =
        runFlypath({"render", path.string(), "-o", (dir / "frames").string(), "--fps", "240",
                    "--seconds", "36000"});
    EXPECT_EQ(result.exitCode, kExitBadInput) << result.err;
    EXPECT_NE(result.err.find("8640000 frames, more than the limit of 1000000"), std::string::npos)
        << result.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "frames" / "frame_00000.png"));

    // export-gltf writes a key a frame: the same limit (it ran out of memory before).
    const CommandResult exported =
        runFlypath({"export-gltf", path.string(), "-o", (dir / "camera.gltf").string(), "--fps",
                    "240", "--seconds", "36000"});
    EXPECT_EQ(exported.exitCode, kExitBadInput) << exported.err;
    EXPECT_NE(exported.err.find("8640000 frames, more than the limit of 1000000"),
              std::string::npos)
        << exported.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "camera.gltf"));
}

// Past 1e10 the single-precision ray caster overflows: a camera at 1e30 failed Embree's ray
// check and aborted.
TEST(Limits, CameraValuesAreBounded) {
    TempDir dir;
    const CommandResult result =
        runFlypath({"still", "--model", wreck().string(), "--environment", "studio", "--camera",
                    "0,1e30,auto,20", "-o", (dir / "a.png").string(), "--size", "64x36"});
    EXPECT_EQ(result.exitCode, kExitBadInput) << result.err;
    EXPECT_NE(result.err.find("--camera 0,1e30,auto,20: RADIUS 1e30 is larger than 1e10 in "
                              "magnitude"),
              std::string::npos)
        << result.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "a.png"));
}

}  // namespace
}  // namespace flypath
