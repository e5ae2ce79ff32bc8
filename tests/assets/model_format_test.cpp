// The formats flypath reads through Assimp besides OBJ and PLY (STL, FBX, COLLADA, 3DS, OFF),
// each recognised by its content before its name, under the same limits; and the refusals of
// the formats it does not read, each saying how to convert the file (docs/own_model.md
// "Formats").
#include <gtest/gtest.h>

#include <string>

#include "flypath/assets/model_loader.h"
#include "support/load_errors.h"
#include "support/model_files.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using namespace flypath::testing;
namespace fs = std::filesystem;

struct Sample {
    const char* name;  // the file's name as its program writes it
    ModelFormat format;
    std::string bytes;
    friend void PrintTo(const Sample& s, std::ostream* out) { *out << s.name; }
};

std::vector<Sample> samples() {
    return {{"binary.stl", ModelFormat::Stl, binaryStlTriangle()},
            {"ascii.stl", ModelFormat::Stl, asciiStlTriangle()},
            {"model.off", ModelFormat::Off, offTriangle()},
            {"model.dae", ModelFormat::Collada, colladaTriangle()},
            {"model.fbx", ModelFormat::Fbx, fbxTriangle()},
            {"model.3ds", ModelFormat::ThreeDs, threeDsTriangle()}};
}

class AssimpFormat : public ::testing::TestWithParam<Sample> {};

void expectTheTriangle(const fs::path& file) {
    Expected<Model> model = loadModel(file);
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->triangleCount(), 1u);
    const Bounds bounds = model->bounds();
    EXPECT_NEAR(bounds.min.x, 0.0f, 1e-6f);
    EXPECT_NEAR(bounds.max.x, 1.0f, 1e-6f);
    // COLLADA's and 3DS's z-up scenes are turned y-up by Assimp; the triangle's extent stays 1.
    EXPECT_NEAR(glm::length(bounds.max - bounds.min), std::sqrt(2.0f), 1e-5f);
    EXPECT_EQ(model->meshes[0].normals.size(), 3u);
}

TEST_P(AssimpFormat, LoadsItsTriangle) {
    TempDir dir;
    const fs::path file = dir / GetParam().name;
    writeModelBytes(file, GetParam().bytes);
    EXPECT_EQ(modelFormatOf(file), GetParam().format);
    expectTheTriangle(file);
}

// Its content decides, whatever the file is called (a download renamed, an export given the
// wrong extension).
TEST_P(AssimpFormat, IsRecognisedByItsContentUnderAnyName) {
    TempDir dir;
    for (const char* name : {"model.obj", "model.ply", "model.bin", "model"}) {
        const fs::path file = dir / name;
        writeModelBytes(file, GetParam().bytes);
        EXPECT_EQ(modelFormatOf(file), GetParam().format) << name;
        expectTheTriangle(file);
    }
}

std::string sampleName(const ::testing::TestParamInfo<Sample>& param) {
    std::string name = param.param.name;
    for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    return name;
}

INSTANTIATE_TEST_SUITE_P(Formats, AssimpFormat, ::testing::ValuesIn(samples()), sampleName);

TEST(ModelFormat, APlyNamedObjIsReadAsPly) {
    TempDir dir;
    const fs::path file = dir / "scan.obj";
    writeText(file,
              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
              "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
              "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    EXPECT_EQ(modelFormatOf(file), ModelFormat::Ply);
    expectTheTriangle(file);
}

TEST(ModelFormat, StlAndOffCountsAreCheckedBeforeAssimpReadsThem) {
    TempDir dir;
    const fs::path stl = dir / "part.stl";
    std::string truncated = binaryStlTriangle();
    truncated[80] = char(0xE8);  // 1000 triangles
    truncated[81] = char(0x03);
    writeModelBytes(stl, truncated);
    testing::expectErrorMentions(
        testing::modelLoadError(stl), stl,
        {"not a valid STL file", "says 1000 triangles", "50084 bytes", "has 134"});
    GltfLoadOptions options;
    options.maxTriangles = 999;
    testing::expectErrorMentions(testing::modelLoadError(stl, options), stl,
                                 {"maxTriangles (999)"});

    writeModelBytes(stl, asciiStlTriangle() + asciiStlTriangle());
    options.maxTriangles = 1;
    testing::expectErrorMentions(testing::modelLoadError(stl, options), stl, {"maxTriangles (1)"});
    writeModelBytes(stl, "solid");
    testing::expectErrorMentions(testing::modelLoadError(stl), stl, {"not a valid STL file"});

    const fs::path off = dir / "mesh.off";
    writeModelBytes(off, "OFF\n3000000 1 0\n0 0 0\n");
    testing::expectErrorMentions(
        testing::modelLoadError(off), off,
        {"not a valid OFF file", "3000000 vertices and 1 faces", "can hold"});
    writeModelBytes(off, offTriangle());
    options.maxTriangles = 0;
    testing::expectErrorMentions(testing::modelLoadError(off, options), off, {"maxTriangles (0)"});

    const fs::path fbx = dir / "model.fbx";
    writeModelBytes(fbx, fbxTriangle());
    options = {};
    options.maxFileBytes = 100;
    testing::expectErrorMentions(testing::modelLoadError(fbx, options), fbx,
                                 {"maxFileBytes (100)"});
    writeModelBytes(fbx, "");
    testing::expectErrorMentions(testing::modelLoadError(fbx), fbx, {"is empty"});
    // Connections in a cycle (Assimp followed them until its stack ran out): a model its own
    // parent, and two models each the other's.
    std::string cyclic = fbxTriangle();
    cyclic.replace(cyclic.find("\"OO\",2000,0"), 13, "\"OO\",2000,2000");
    writeModelBytes(fbx, cyclic);
    testing::expectErrorMentions(
        testing::modelLoadError(fbx), fbx,
        {"connections form a cycle", "object 2000 is connected under 2000"});
    cyclic = fbxTriangle();
    cyclic.replace(cyclic.find("\"OO\",2000,0"), 13, "\"OO\",2000,1000");
    writeModelBytes(fbx, cyclic);
    testing::expectErrorMentions(testing::modelLoadError(fbx), fbx, {"connections form a cycle"});

    // COLLADA data arrays shorter than their accessors read (Assimp read past them, or through a
    // null pointer for an array of count 0): refused before import. Comments are not data.
    const fs::path dae = dir / "model.dae";
    auto collada = [](const std::string& from, const std::string& to) {
        std::string text = colladaTriangle();
        text.replace(text.find(from), from.size(), to);
        return text;
    };
    writeModelBytes(dae, collada("count=\"9\"", "count=\"0z\""));
    testing::expectErrorMentions(testing::modelLoadError(dae), dae,
                                 {"<float_array> has count \"0z\", which is not a whole number",
                                  "not a valid COLLADA file"});
    writeModelBytes(dae, collada("count=\"9\"", "count=\"4\""));
    testing::expectErrorMentions(
        testing::modelLoadError(dae), dae,
        {"an accessor reads 9 values of array \"pa\"", "3 items of stride 3", "which holds 4"});
    writeModelBytes(dae,
                    collada("<accessor source=\"#pa\" count=\"3\" stride=\"3\">",
                            "<accessor source=\"#pa\" count=\"3\" stride=\"3\" offset=\"1\">"));
    testing::expectErrorMentions(testing::modelLoadError(dae), dae,
                                 {"reads 10 values", "offset 1"});
    writeModelBytes(dae,
                    collada("<library_geometries>",
                            "<!-- <float_array id=\"pa\" count=\"x\"/> -->\n<library_geometries>"));
    expectTheTriangle(dae);
}

TEST(ModelFormat, BrokenFilesOfEachFormatAreErrorsNamingTheFormat) {
    TempDir dir;
    for (const Sample& sample : samples()) {
        const fs::path file = dir / sample.name;
        // The first half of the file: enough to be recognised, not enough to be read.
        writeModelBytes(file, sample.bytes.substr(0, sample.bytes.size() / 2));
        const std::string message = testing::modelLoadError(file);
        EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << message;
        EXPECT_EQ(message.find("\n"), std::string::npos) << message;
    }
}

TEST(ModelFormat, OtherFormatsAreRefusedWithHowToConvertThem) {
    TempDir dir;
    struct Case {
        const char* name;
        std::string bytes;
        std::vector<std::string> parts;
    };
    const fs::path folder = dir.path();
    const std::vector<Case> cases = {
        {"ship.blend", "BLENDER-v279", {"Blender file", "File > Export > glTF 2.0"}},
        {"ship.dat", "BLENDER-v300", {"Blender file"}},
        {"house.ifc", "ISO-10303-21;", {"IFC", "IfcConvert", (folder / "house.glb").string()}},
        {"scene.usdz", "PK\x03\x04", {"USD", "Blender"}},
        {"scan.e57", "ASTM-E57", {"point cloud", "PLY"}},
        {"part.step", "ISO-10303-21;", {"CAD", "export"}},
        {"duck.zae", "PK\x03\x04", {"unzip"}},
        {"print.3mf",
         "PK\x03\x04",
         {"`assimp export " + (folder / "print.3mf").string() + " " +
          (folder / "print.glb").string() + "`"}},
        {"notes.txt", "hello", {"not a model format flypath reads", "STL, FBX", "assimp export"}},
    };
    for (const Case& c : cases) {
        const fs::path file = dir / c.name;
        writeModelBytes(file, c.bytes);
        EXPECT_FALSE(modelFormatOf(file)) << c.name;
        const std::string message = testing::modelLoadError(file);
        testing::expectErrorMentions(message, file, {});
        for (const std::string& part : c.parts) {
            EXPECT_NE(message.find(part), std::string::npos)
                << "'" << part << "' not in: " << message;
        }
    }
}

TEST(ModelFormat, ADirectoryIsNotAModel) {
    TempDir dir;
    fs::create_directory(dir / "model.glb");
    testing::expectErrorMentions(testing::modelLoadError(dir / "model.glb"), dir / "model.glb",
                                 {"is a directory"});
}

}  // namespace
}  // namespace flypath
