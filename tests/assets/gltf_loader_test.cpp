#include "flypath/assets/gltf_loader.h"

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/gltf_builder.h"
#include "support/load_errors.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using nlohmann::json;
using namespace testing;

void expectNear(const glm::vec3& actual, const glm::vec3& expected, float tolerance = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance) << "x";
    EXPECT_NEAR(actual.y, expected.y, tolerance) << "y";
    EXPECT_NEAR(actual.z, expected.z, tolerance) << "z";
}

// The world position of each corner of mesh 0's triangle 0, in order.
std::vector<glm::vec3> firstTriangle(const Model& model) {
    const TriangleMesh& mesh = model.meshes.at(0);
    const glm::uvec3 t = mesh.triangles.at(0);
    return {mesh.positions.at(t.x), mesh.positions.at(t.y), mesh.positions.at(t.z)};
}

// Every error starts with the file and names the element at fault.
TEST(GltfLoader, TrsHierarchyPlacesTheTriangleExactly) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["nodes"] = json::array();
    const float s = std::sqrt(0.5f);
    // The child scales by 2 and turns 90 degrees about +z; the parent moves it by (10, 0, 0).
    builder.addNode({{"translation", {10, 0, 0}}, {"children", {1}}});
    builder.addNode({{"mesh", 0}, {"rotation", {0, 0, s, s}}, {"scale", {2, 2, 2}}});
    builder.setScene({0});
    Expected<Model> model = loadGltf(builder.writeGltf(dir / "trs.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    const std::vector<glm::vec3> corners = firstTriangle(*model);
    expectNear(corners[0], {10, 0, 0});
    expectNear(corners[1], {10, 2, 0});
    expectNear(corners[2], {8, 0, 0});
    for (const glm::vec3& n : model->meshes[0].normals) expectNear(n, {0, 0, 1});
    EXPECT_TRUE(model->warnings.empty());
}

TEST(GltfLoader, NodeMatrixAndPlacementAreApplied) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    // Column-major: scale 3, then translate by (1, 2, 3).
    builder.document["nodes"][0]["matrix"] = {3, 0, 0, 0, 0, 3, 0, 0, 0, 0, 3, 0, 1, 2, 3, 1};
    const glm::mat4 placement = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -5));
    Expected<Model> model = loadGltf(builder.writeGltf(dir / "matrix.gltf"), {}, placement);
    ASSERT_TRUE(model) << model.error().message;
    const std::vector<glm::vec3> corners = firstTriangle(*model);
    expectNear(corners[0], {1, 2, -2});
    expectNear(corners[1], {4, 2, -2});
    expectNear(corners[2], {1, 5, -2});
    const Bounds bounds = model->bounds();
    expectNear(bounds.min, {1, 2, -2});
    expectNear(bounds.max, {4, 5, -2});
}

TEST(GltfLoader, LoadsEveryIndexTypeAndNonIndexedTriangles) {
    TempDir dir;
    const std::vector<glm::vec3> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (int componentType : {kUnsignedByte, kUnsignedShort, kUnsignedInt, 0}) {
        SCOPED_TRACE(componentType);
        GltfBuilder builder;
        json primitive = {{"attributes", {{"POSITION", builder.addVec3(square)}}}};
        if (componentType == kUnsignedByte) {
            primitive["indices"] =
                builder.addIndices<std::uint8_t>({0, 1, 2, 0, 2, 3}, kUnsignedByte);
        } else if (componentType == kUnsignedShort) {
            primitive["indices"] =
                builder.addIndices<std::uint16_t>({0, 1, 2, 0, 2, 3}, kUnsignedShort);
        } else if (componentType == kUnsignedInt) {
            primitive["indices"] =
                builder.addIndices<std::uint32_t>({0, 1, 2, 0, 2, 3}, kUnsignedInt);
        } else {
            primitive["attributes"]["POSITION"] =
                builder.addVec3({square[0], square[1], square[2], square[0], square[2], square[3]});
        }
        builder.setOnlyMesh(primitive);
        Expected<Model> model = loadGltf(builder.writeGltf(dir / "indices.gltf"));
        ASSERT_TRUE(model) << model.error().message;
        ASSERT_EQ(model->meshes.size(), 1u);
        EXPECT_EQ(model->triangleCount(), 2u);
        const TriangleMesh& mesh = model->meshes[0];
        EXPECT_EQ(mesh.positions.size(), mesh.normals.size());
        expectNear(mesh.positions[mesh.triangles[1].z], {0, 1, 0});
        expectNear(mesh.positions[mesh.triangles[1].y], {1, 1, 0});
    }
}

TEST(GltfLoader, ComputesAreaWeightedNormalsWhenAbsent) {
    TempDir dir;
    GltfBuilder builder;
    // A big triangle facing +z and a small one facing +x share vertex 0.
    const int positions = builder.addVec3({{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 0, 1}, {0, -1, 0}});
    const int indices = builder.addIndices<std::uint16_t>({0, 1, 2, 0, 3, 4}, kUnsignedShort);
    builder.setOnlyMesh({{"attributes", {{"POSITION", positions}}}, {"indices", indices}});
    Expected<Model> model = loadGltf(builder.writeGltf(dir / "normals.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    const TriangleMesh& mesh = model->meshes[0];
    // Vertex 0 sums the face cross products (0, 0, 16) and (1, 0, 0).
    const glm::vec3 shared = glm::normalize(glm::vec3(1, 0, 16));
    expectNear(mesh.normals[mesh.triangles[0].x], shared);
    expectNear(mesh.normals[mesh.triangles[0].y], {0, 0, 1});
    expectNear(mesh.normals[mesh.triangles[1].z], {1, 0, 0});
}

TEST(GltfLoader, TransformsGivenNormalsWithTheInverseTranspose) {
    TempDir dir;
    GltfBuilder builder;
    // A slanted triangle in the plane x + y = 1 with its normal (1, 1, 0) / sqrt 2.
    const int positions = builder.addVec3({{1, 0, 0}, {0, 1, 0}, {0, 1, 1}});
    const float r = std::sqrt(0.5f);
    const int normals = builder.addVec3({{r, r, 0}, {r, r, 0}, {r, r, 0}});
    builder.addMesh({{"attributes", {{"POSITION", positions}, {"NORMAL", normals}}}});
    // Stretching x by 2 tilts the plane to x/2 + y = 1, whose normal is (1, 2, 0) / sqrt 5.
    builder.setScene({builder.addNode({{"mesh", 0}, {"scale", {2, 1, 1}}})});
    Expected<Model> model = loadGltf(builder.writeGltf(dir / "stretch.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    for (const glm::vec3& n : model->meshes[0].normals) {
        expectNear(n, glm::normalize(glm::vec3(1, 2, 0)));
    }
}

TEST(GltfLoader, MirroringTransformFlipsWindingAndKeepsNormalsOutward) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["nodes"][0]["scale"] = {-1, 1, 1};
    Expected<Model> model = loadGltf(builder.writeGltf(dir / "mirror.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    const std::vector<glm::vec3> c = firstTriangle(*model);
    // The mirrored triangle is still counter-clockwise seen from +z.
    expectNear(glm::normalize(glm::cross(c[1] - c[0], c[2] - c[0])), {0, 0, 1});
    for (const glm::vec3& n : model->meshes[0].normals) expectNear(n, {0, 0, 1});
}

TEST(GltfLoader, ReadsColorsAsLinearRgba) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    const std::vector<std::uint8_t> colours = {255, 0, 0, 255, 0, 255, 0, 51, 0, 0, 255, 0};
    builder.document["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = builder.addAccessor(
        builder.addView(colours), kUnsignedByte, 3, "VEC4", {{"normalized", true}});
    Expected<Model> model = loadGltf(builder.writeGltf(dir / "colour.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    const TriangleMesh& mesh = model->meshes[0];
    ASSERT_EQ(mesh.colors.size(), 3u);
    // Corner order is kept for a non-mirrored node.
    EXPECT_NEAR(mesh.colors[mesh.triangles[0].y].g, 1.0f, 1e-6f);
    EXPECT_NEAR(mesh.colors[mesh.triangles[0].y].a, 0.2f, 1e-6f);
    EXPECT_NEAR(mesh.colors[mesh.triangles[0].z].b, 1.0f, 1e-6f);

    GltfBuilder floats = GltfBuilder::triangle();
    floats.document["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] =
        floats.addVec3({{0.5f, 0.25f, 0}, {0, 0, 0}, {1, 1, 1}});
    Expected<Model> vec3 = loadGltf(floats.writeGltf(dir / "colour3.gltf"));
    ASSERT_TRUE(vec3) << vec3.error().message;
    const glm::vec4 first = vec3->meshes[0].colors[vec3->meshes[0].triangles[0].x];
    EXPECT_EQ(first, glm::vec4(0.5f, 0.25f, 0, 1));
}

GltfBuilder texturedTriangle(json image) {
    GltfBuilder builder = GltfBuilder::triangle();
    std::vector<float> uvs = {0, 0, 1, 0, 0, 1};
    builder.document["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] =
        builder.addAccessor(builder.addView(uvs), kFloat, 3, "VEC2");
    builder.document["meshes"][0]["primitives"][0]["material"] = 0;
    builder.document["materials"] = json::array(
        {{{"pbrMetallicRoughness",
           {{"baseColorFactor", {1, 0.5, 1, 1}}, {"baseColorTexture", {{"index", 0}}}}}}});
    builder.document["textures"] = json::array({{{"source", 0}}});
    builder.document["images"] = json::array({image});
    return builder;
}

const std::vector<unsigned char> kTexels = {255, 0, 0,   255, 0,   255, 0,   255,  //
                                            0,   0, 255, 255, 188, 188, 188, 128};

void expectTwoByTwoTexture(const Model& model) {
    ASSERT_EQ(model.materials.size(), 1u);
    EXPECT_EQ(model.materials[0].baseColorFactor, glm::vec4(1, 0.5f, 1, 1));
    ASSERT_EQ(model.materials[0].baseColorTexture, 0);
    ASSERT_EQ(model.textures.size(), 1u);
    EXPECT_EQ(model.meshes[0].material, 0);
    const Texture& texture = model.textures[0];
    EXPECT_EQ(texture.width, 2);
    EXPECT_EQ(texture.height, 2);
    const glm::vec4 red = texture.sample({0.25f, 0.25f});
    EXPECT_NEAR(red.r, 1.0f, 1e-6f);
    EXPECT_NEAR(red.g, 0.0f, 1e-6f);
    const glm::vec4 green = texture.sample({0.75f, 0.25f});
    EXPECT_NEAR(green.g, 1.0f, 1e-6f);
    // sRGB 188 is linear 0.5029; alpha 128 stays linear.
    const glm::vec4 grey = texture.sample({0.75f, 0.75f});
    EXPECT_NEAR(grey.r, 0.50289f, 1e-4f);
    EXPECT_NEAR(grey.a, 128.0f / 255.0f, 1e-6f);
    const glm::vec4 between = texture.sample({0.5f, 0.25f});
    EXPECT_NEAR(between.r, 0.5f, 1e-6f);
    EXPECT_NEAR(between.g, 0.5f, 1e-6f);
    ASSERT_EQ(model.meshes[0].uvs.size(), 3u);
}

TEST(GltfLoader, DecodesAnEmbeddedTextureToLinearRgba) {
    TempDir dir;
    const std::vector<unsigned char> png = pngBytes(2, 2, kTexels);
    GltfBuilder builder = texturedTriangle({{"uri", "data:image/png;base64," + base64(png)}});
    Expected<Model> model = loadGltf(builder.writeGltf(dir / "textured.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_TRUE(model->warnings.empty());
    expectTwoByTwoTexture(*model);
}

TEST(GltfLoader, DecodesTexturesFromABufferViewAndFromAFile) {
    TempDir dir;
    const std::vector<unsigned char> png = pngBytes(2, 2, kTexels);
    GltfBuilder inBuffer = texturedTriangle(json::object());
    inBuffer.document["images"][0] = {{"bufferView", inBuffer.addView(png)},
                                      {"mimeType", "image/png"}};
    Expected<Model> fromGlb = loadGltf(inBuffer.writeGlb(dir / "textured.glb"));
    ASSERT_TRUE(fromGlb) << fromGlb.error().message;
    expectTwoByTwoTexture(*fromGlb);

    writeBytes(dir / "albedo.png", png);
    GltfBuilder inFile = texturedTriangle({{"uri", "albedo.png"}});
    Expected<Model> fromFile = loadGltf(inFile.writeGltf(dir / "textured.gltf"));
    ASSERT_TRUE(fromFile) << fromFile.error().message;
    expectTwoByTwoTexture(*fromFile);
}

// A .glb BIN chunk of 4 MiB or more goes to the document without tinygltf's copy; tinygltf
// still sees the part up to the last embedded image. Geometry before, between and after the
// image, and with no image, loads as from a small file.
TEST(GltfLoader, LargeGlbBuffersLoadLikeSmallOnes) {
    TempDir dir;
    const std::vector<unsigned char> png = pngBytes(2, 2, kTexels);
    const std::vector<std::uint32_t> padding((5u << 20) / 4, 0xdeadbeefu);
    struct Layout {
        const char* name;
        bool imageFirst;  // the image's view before the geometry's
        bool withImage;
    };
    for (const Layout layout :
         {Layout{"image_first", true, true}, Layout{"image_last", false, true},
          Layout{"no_image", false, false}}) {
        SCOPED_TRACE(layout.name);
        GltfBuilder builder;
        int image = -1;
        if (layout.withImage && layout.imageFirst) image = builder.addView(png);
        builder.addView(padding);
        const int positions = builder.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
        const int indices = builder.addIndices<std::uint16_t>({0, 1, 2}, kUnsignedShort);
        const int uvs = builder.addVec2({{0, 0}, {1, 0}, {0, 1}});
        if (layout.withImage && !layout.imageFirst) image = builder.addView(png);
        json primitive = {{"attributes", {{"POSITION", positions}, {"TEXCOORD_0", uvs}}},
                          {"indices", indices}};
        if (layout.withImage) {
            primitive["material"] = 0;
            builder.document["materials"] = json::array(
                {{{"pbrMetallicRoughness",
                   {{"baseColorFactor", {1, 0.5, 1, 1}}, {"baseColorTexture", {{"index", 0}}}}}}});
            builder.document["textures"] = json::array({{{"source", 0}}});
            builder.document["images"] =
                json::array({{{"bufferView", image}, {"mimeType", "image/png"}}});
        }
        builder.setOnlyMesh(primitive);
        ASSERT_GE(builder.bin.size(), 5u << 20);
        Expected<Model> model = loadGltf(builder.writeGlb(dir / "large.glb"));
        ASSERT_TRUE(model) << model.error().message;
        EXPECT_TRUE(model->warnings.empty());
        ASSERT_EQ(model->triangleCount(), 1u);
        const std::vector<glm::vec3> corners = firstTriangle(*model);
        EXPECT_EQ(corners, (std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
        EXPECT_EQ(model->meshes[0].uvs[model->meshes[0].triangles[0].y], glm::vec2(1, 0));
        if (layout.withImage) expectTwoByTwoTexture(*model);

        // Errors about the buffer name its real length, not the part tinygltf saw.
        const int positionView = builder.document["accessors"][positions]["bufferView"];
        builder.document["bufferViews"][positionView]["byteLength"] = builder.bin.size();
        const auto broken = builder.writeGlb(dir / "broken.glb");
        testing::expectErrorMentions(
            testing::gltfLoadError(broken), broken,
            {"past the end of buffer 0", ("length " + std::to_string(builder.bin.size())).c_str()});
    }
}

TEST(GltfLoader, GlbGltfAndExternalBinLoadTheSameGeometry) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    std::vector<std::vector<glm::vec3>> results;
    for (const std::filesystem::path& file :
         {builder.writeGltf(dir / "embedded.gltf"), builder.writeGlb(dir / "binary.glb"),
          builder.writeGltf(dir / "external.gltf", "external.bin")}) {
        Expected<Model> model = loadGltf(file);
        ASSERT_TRUE(model) << model.error().message;
        results.push_back(firstTriangle(*model));
    }
    EXPECT_EQ(results[0], results[1]);
    EXPECT_EQ(results[0], results[2]);
    expectNear(results[0][1], {1, 0, 0});
}

TEST(GltfLoader, SkipsNonTrianglePrimitivesWithAWarning) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    json lines = builder.document["meshes"][0]["primitives"][0];
    lines["mode"] = 1;
    builder.document["meshes"][0]["primitives"].push_back(lines);
    const auto model =
        testing::gltfWithOneWarning(builder.writeGltf(dir / "lines.gltf"), {"mesh 0 primitive 1"});
    ASSERT_TRUE(model);
    EXPECT_EQ(model->triangleCount(), 1u);
}

// ---- Validation: one test per error category. ----

TEST(GltfLoaderValidation, AccessorPastItsBufferView) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["accessors"][0]["count"] = 4;
    const auto file = builder.writeGltf(dir / "model.gltf");
    testing::expectErrorMentions(
        testing::gltfLoadError(file), file,
        {"accessor 0 (POSITION of mesh 0 primitive 0)", "0..48", "bufferView 0 (length 36)"});
}

TEST(GltfLoaderValidation, AccessorOffsetsThatOverflowAreCaught) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["accessors"][0]["byteOffset"] = 18446744073709551612ull;
    builder.document["accessors"][0]["count"] = 4611686018427387904ull;
    const auto file = builder.writeGltf(dir / "model.gltf");
    testing::expectErrorMentions(testing::gltfLoadError(file), file,
                                 {"accessor 0", "bufferView 0"});
}

TEST(GltfLoaderValidation, BufferViewPastItsBuffer) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["bufferViews"][1]["byteLength"] = 400;
    const auto file = builder.writeGlb(dir / "model.glb");
    testing::expectErrorMentions(testing::gltfLoadError(file), file,
                                 {"bufferView 1", "past the end of buffer 0"});
}

TEST(GltfLoaderValidation, ImageBufferViewPastItsBufferIsAnErrorNotACrash) {
    TempDir dir;
    GltfBuilder builder = texturedTriangle(json::object());
    const int view = builder.addView(pngBytes(2, 2, kTexels));
    builder.document["bufferViews"][view]["byteOffset"] = 1u << 30;
    builder.document["images"][0] = {{"bufferView", view}, {"mimeType", "image/png"}};
    const auto file = builder.writeGlb(dir / "model.glb");
    testing::expectErrorMentions(testing::gltfLoadError(file), file,
                                 {"bufferView 3", "past the end of buffer 0"});
}

TEST(GltfLoaderValidation, WrongComponentTypeForAnAttribute) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["accessors"][0]["componentType"] = kUnsignedShort;
    builder.document["accessors"][0]["count"] = 3;
    const auto file = builder.writeGltf(dir / "model.gltf");
    testing::expectErrorMentions(
        testing::gltfLoadError(file), file,
        {"accessor 0 (POSITION of mesh 0 primitive 0)", "componentType 5123"});

    builder.document["accessors"][0]["componentType"] = 5124;  // INT: not in glTF 2.0
    testing::expectErrorMentions(testing::gltfLoadError(builder.writeGltf(file)), file,
                                 {"accessor 0", "5124"});
}

TEST(GltfLoaderValidation, IndexPastTheVertexCount) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    const std::size_t indices = builder.document["bufferViews"][1]["byteOffset"];
    builder.bin[indices + 2 * sizeof(std::uint16_t)] = 3;  // the third index, 2, becomes 3
    const auto file = builder.writeGltf(dir / "model.gltf");
    testing::expectErrorMentions(
        testing::gltfLoadError(file), file,
        {"accessor 1 (indices of mesh 0 primitive 0)", "index 3", "3 vertices"});
}

TEST(GltfLoaderValidation, NanPosition) {
    TempDir dir;
    GltfBuilder builder;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const int positions = builder.addVec3({{0, 0, 0}, {1, nan, 0}, {0, 1, 0}});
    builder.setOnlyMesh({{"attributes", {{"POSITION", positions}}}});
    const auto file = builder.writeGltf(dir / "model.gltf");
    testing::expectErrorMentions(testing::gltfLoadError(file), file,
                                 {"accessor 0 (POSITION", "element 1", "NaN"});
}

TEST(GltfLoaderValidation, NodeCycle) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.addNode({{"children", {2}}});
    builder.addNode({{"children", {1}}, {"mesh", 0}});
    const auto file = builder.writeGltf(dir / "model.gltf");
    testing::expectErrorMentions(testing::gltfLoadError(file), file, {"cycle", "node"});

    builder.document["nodes"][1]["children"] = {1};
    builder.document["nodes"][2].erase("children");
    testing::expectErrorMentions(testing::gltfLoadError(builder.writeGltf(file)), file,
                                 {"cycle", "1 -> 1"});
}

TEST(GltfLoaderValidation, NodeDepthAndCountLimits) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    for (int i = 0; i < 5; ++i) {
        builder.document["nodes"][i]["children"] = {i + 1};
        builder.addNode(json::object());
    }
    const auto file = builder.writeGltf(dir / "model.gltf");
    GltfLoadOptions options;
    options.maxNodeDepth = 4;
    testing::expectErrorMentions(testing::gltfLoadError(file, options), file,
                                 {"node 4", "maxNodeDepth (4)"});
    options = {};
    options.maxNodes = 5;
    testing::expectErrorMentions(testing::gltfLoadError(file, options), file,
                                 {"6 nodes", "maxNodes (5)"});
    EXPECT_TRUE(loadGltf(file));
}

TEST(GltfLoaderValidation, SceneWithoutTriangles) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["meshes"][0]["primitives"][0]["mode"] = 0;  // POINTS
    const auto file = builder.writeGltf(dir / "model.gltf");
    testing::expectErrorMentions(testing::gltfLoadError(file), file, {"scene 0", "no triangles"});

    GltfBuilder empty;
    empty.setScene({empty.addNode(json::object())});
    testing::expectErrorMentions(testing::gltfLoadError(empty.writeGltf(file)), file,
                                 {"no triangles"});
}

TEST(GltfLoaderValidation, UnsupportedRequiredExtensionIsNamed) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["extensionsUsed"] = {"KHR_materials_clearcoat", "KHR_materials_variants"};
    builder.document["extensionsRequired"] = {"KHR_materials_variants"};
    const auto file = builder.writeGltf(dir / "model.gltf");
    testing::expectErrorMentions(testing::gltfLoadError(file), file,
                                 {"KHR_materials_variants", "extensionsRequired"});

    // Used, not required: material-only extensions are ignored.
    builder.document.erase("extensionsRequired");
    builder.document["extensionsUsed"] = {"KHR_materials_clearcoat"};
    EXPECT_TRUE(loadGltf(builder.writeGltf(file)));
}

TEST(GltfLoaderValidation, SparseAccessorsAreRejectedClearly) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    const int sparseIndices = builder.addView(std::vector<std::uint16_t>{1, 0});
    const int sparseValues = builder.addView(std::vector<float>{5, 5, 5});
    builder.document["accessors"][0]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", sparseIndices}, {"componentType", kUnsignedShort}}},
        {"values", {{"bufferView", sparseValues}}}};
    const auto file = builder.writeGltf(dir / "model.gltf");
    testing::expectErrorMentions(testing::gltfLoadError(file), file, {"accessor 0", "sparse"});
}

TEST(GltfLoaderValidation, UrisMayNotLeaveTheModelFolder) {
    TempDir dir;
    std::filesystem::create_directories(dir / "model");
    GltfBuilder builder = GltfBuilder::triangle();
    const auto file = builder.writeGltf(dir / "model" / "model.gltf", "../outside.bin");
    testing::expectErrorMentions(testing::gltfLoadError(file), file,
                                 {"buffer 0", "../outside.bin", "leaves"});

    GltfLoadOptions allow;
    allow.allowExternalFiles = true;
    EXPECT_TRUE(loadGltf(file, allow));

    // A symlink inside the folder that points out of it is resolved and refused too.
    std::filesystem::create_symlink(dir / "outside.bin", dir / "model" / "link.bin");
    const auto linked = builder.writeGltf(dir / "model" / "linked.gltf", "link.bin");
    testing::expectErrorMentions(testing::gltfLoadError(linked), linked,
                                 {"buffer 0", "link.bin", "leaves"});

    const auto absolute =
        builder.writeGltf(dir / "model" / "absolute.gltf", (dir / "outside.bin").string());
    testing::expectErrorMentions(testing::gltfLoadError(absolute), absolute,
                                 {"buffer 0", "absolute"});

    writeBytes(dir / "outside.png", pngBytes(2, 2, kTexels));
    GltfBuilder textured = texturedTriangle({{"uri", "../outside.png"}});
    const auto image = textured.writeGltf(dir / "model" / "image.gltf");
    testing::expectErrorMentions(testing::gltfLoadError(image), image,
                                 {"image 0", "../outside.png", "leaves", "--allow-external-files"});
}

TEST(GltfLoaderValidation, RemoteUrisAreNotFetched) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    const auto file = builder.writeGltf(dir / "model.gltf", "data.bin");
    std::string text = readFile(file);
    const std::size_t at = text.find("\"data.bin\"");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 10, "\"http://example.com/data.bin\"");
    writeText(file, text);
    testing::expectErrorMentions(
        testing::gltfLoadError(file), file,
        {"buffer 0", "http://example.com/data.bin", "remote URIs are not fetched"});
}

TEST(GltfLoaderValidation, GltfOneIsNamedBeforeAnythingElse) {
    TempDir dir;
    const auto file = dir / "duck.gltf";
    // As glTF 1.0 writes it: objects keyed by id where 2.0 has arrays.
    writeText(file, R"({"asset": {"version": "1.0"}, "accessors": {"a": {}}, "meshes": {}})");
    testing::expectErrorMentions(testing::gltfLoadError(file), file,
                                 {"is glTF 1.0; only glTF 2.0 is supported"});
    writeText(file, R"({"accessors": {"a": {}}, "scene": "s"})");
    testing::expectErrorMentions(testing::gltfLoadError(file), file, {"is glTF 1.0"});
}

TEST(GltfLoaderValidation, MissingFiles) {
    TempDir dir;
    const auto missing = dir / "missing.glb";
    testing::expectErrorMentions(testing::gltfLoadError(missing), missing, {"not found"});

    GltfBuilder builder = GltfBuilder::triangle();
    const auto file = builder.writeGltf(dir / "model.gltf", "data.bin");
    std::filesystem::remove(dir / "data.bin");
    testing::expectErrorMentions(testing::gltfLoadError(file), file,
                                 {"buffer 0", "data.bin", "not found"});
}

TEST(GltfLoaderValidation, TruncatedGlb) {
    TempDir dir;
    const std::vector<unsigned char> whole = GltfBuilder::triangle().glbBytes();
    for (std::size_t keep : {std::size_t(7), std::size_t(30), whole.size() - 4}) {
        SCOPED_TRACE(keep);
        const auto file = dir / "model.glb";
        writeBytes(file, std::vector<unsigned char>(whole.begin(), whole.begin() + keep));
        testing::expectErrorMentions(testing::gltfLoadError(file), file, {"truncated .glb"});
    }
}

TEST(GltfLoaderValidation, GarbageBytes) {
    TempDir dir;
    std::vector<unsigned char> garbage(1000);
    for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = (i * 7919 + 13) % 251;
    for (const char* name : {"garbage.glb", "garbage.gltf"}) {
        const auto file = dir / name;
        writeBytes(file, garbage);
        testing::expectErrorMentions(testing::gltfLoadError(file), file, {"glTF"});
    }
    const auto broken = dir / "broken.gltf";
    writeText(broken, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [");
    testing::expectErrorMentions(testing::gltfLoadError(broken), broken, {"invalid glTF"});
    const auto deep = dir / "deep.gltf";
    writeText(deep, "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(100000, '[') +
                        std::string(100000, ']') + "}");
    testing::expectErrorMentions(testing::gltfLoadError(deep), deep, {"nests deeper"});
}

TEST(GltfLoaderValidation, FileSizeTriangleAndTextureLimits) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    const auto file = builder.writeGlb(dir / "model.glb");
    GltfLoadOptions options;
    options.maxFileBytes = 100;
    testing::expectErrorMentions(testing::gltfLoadError(file, options), file,
                                 {"maxFileBytes (100)"});

    // Two nodes instance the same one-triangle mesh: two triangles in the scene.
    builder.setScene({0, builder.addNode({{"mesh", 0}})});
    builder.writeGlb(file);
    options = {};
    options.maxTriangles = 1;
    testing::expectErrorMentions(testing::gltfLoadError(file, options), file, {"maxTriangles"});
    options.maxTriangles = 2;
    EXPECT_TRUE(loadGltf(file, options));

    GltfBuilder textured =
        texturedTriangle({{"uri", "data:image/png;base64," + base64(pngBytes(2, 2, kTexels))}});
    const auto image = textured.writeGltf(dir / "textured.gltf");
    options = {};
    options.maxTextureDimension = 1;
    testing::expectErrorMentions(testing::gltfLoadError(image, options), image,
                                 {"image 0", "maxTextureDimension (1)"});

    // A PNG too large for the decoder even to give its size (60000x60000 RGBA is 14 GB) meets
    // the same limit, not a "could not be decoded" warning.
    std::vector<unsigned char> huge = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n',
                                       0,    0,   0,   13,  'I',  'H',  'D',  'R'};
    for (unsigned char byte : {0, 0, 0xea, 0x60, 0, 0, 0xea, 0x60, 8, 6, 0, 0, 0, 0, 0, 0, 0}) {
        huge.push_back(byte);  // 60000 x 60000, 8-bit RGBA, then a CRC nothing checks
    }
    textured.document["images"][0]["uri"] = "data:image/png;base64," + base64(huge);
    testing::expectErrorMentions(testing::gltfLoadError(textured.writeGltf(image)), image,
                                 {"image 0 is 60000x60000", "maxTextureDimension (16384)"});
}

// ---- Material mistakes load, with a warning. ----

TEST(GltfLoaderMaterials, BadTextureIndexWarnsAndLoads) {
    TempDir dir;
    GltfBuilder builder =
        texturedTriangle({{"uri", "data:image/png;base64," + base64(pngBytes(2, 2, kTexels))}});
    builder.document["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = 7;
    const auto model = testing::gltfWithOneWarning(builder.writeGltf(dir / "model.gltf"),
                                                   {"material 0 baseColorTexture", "texture 7"});
    ASSERT_TRUE(model);
    EXPECT_EQ(model->materials.at(0).baseColorTexture, -1);
    EXPECT_TRUE(model->textures.empty());
}

TEST(GltfLoaderMaterials, UndecodableImageAndBadMaterialIndexWarn) {
    TempDir dir;
    GltfBuilder builder =
        texturedTriangle({{"uri", "data:image/png;base64," + base64({1, 2, 3, 4, 5, 6, 7, 8})}});
    const auto model =
        testing::gltfWithOneWarning(builder.writeGltf(dir / "model.gltf"), {"image 0"});
    ASSERT_TRUE(model);
    EXPECT_EQ(model->materials.at(0).baseColorTexture, -1);

    builder.document["meshes"][0]["primitives"][0]["material"] = 3;
    Expected<Model> badIndex = loadGltf(builder.writeGltf(dir / "model.gltf"));
    ASSERT_TRUE(badIndex) << badIndex.error().message;
    EXPECT_EQ(badIndex->meshes[0].material, -1);
    ASSERT_FALSE(badIndex->warnings.empty());
    EXPECT_NE(badIndex->warnings[0].find("material 3"), std::string::npos);
}

TEST(GltfLoaderMaterials, ATextureWithoutTexcoord0Warns) {
    TempDir dir;
    GltfBuilder builder =
        texturedTriangle({{"uri", "data:image/png;base64," + base64(pngBytes(2, 2, kTexels))}});
    builder.document["meshes"][0]["primitives"][0]["attributes"].erase("TEXCOORD_0");
    EXPECT_TRUE(
        testing::gltfWithOneWarning(builder.writeGltf(dir / "model.gltf"),
                                    {"mesh 0 primitive 0 has no TEXCOORD_0", "shown untextured"}));
}

// ---- Vertex attributes the renderer would show wrongly are repaired, with a warning. ----

TEST(GltfLoaderAttributes, ColoursOutsideZeroToOneAreClampedWithAWarning) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    const std::vector<float> colours = {-1, 0.5f, 2, 1, 0.25f, 0.5f, 0.75f, 1, 0, 1, 0, 1};
    builder.document["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] =
        builder.addAccessor(builder.addView(colours), kFloat, 3, "VEC4");
    const auto model =
        testing::gltfWithOneWarning(builder.writeGltf(dir / "model.gltf"),
                                    {"1 of its 3 COLOR_0 values outside [0, 1]; clamped"});
    ASSERT_TRUE(model);
    const TriangleMesh& mesh = model->meshes.at(0);
    ASSERT_EQ(mesh.colors.size(), 3u);
    EXPECT_EQ(mesh.colors[0], glm::vec4(0, 0.5f, 1, 1));
    EXPECT_EQ(mesh.colors[1], glm::vec4(0.25f, 0.5f, 0.75f, 1));
}

TEST(GltfLoaderAttributes, ZeroLengthNormalsAreComputedWithAWarning) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    // The triangle lies in z = 0 and faces +z; vertex 1's normal is (0, 0, 0).
    builder.document["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] =
        builder.addVec3({{0, 0, 1}, {0, 0, 0}, {0, 0, 1}});
    const auto model = testing::gltfWithOneWarning(
        builder.writeGltf(dir / "model.gltf"),
        {"1 of its 3 normals of zero length", "computed from the faces"});
    ASSERT_TRUE(model);
    for (const glm::vec3& normal : model->meshes.at(0).normals) {
        EXPECT_EQ(normal, glm::vec3(0, 0, 1));
    }
}

TEST(GltfLoaderValidation, ABadDataUriIsNamedWithThePositionNotRepeated) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    // A second buffer of 2 MB: its URI is 2.8 MB of base64.
    const std::vector<unsigned char> large(2u << 20, 0);
    std::string uri = "data:application/octet-stream;base64," + base64(large);
    const std::size_t bad = uri.find(',') + 1000;
    uri[bad] = '!';
    builder.extraBuffers.push_back({{"byteLength", large.size()}, {"uri", uri}});
    const auto file = builder.writeGltf(dir / "model.gltf");
    const std::string message = testing::gltfLoadError(file);
    const std::string where = "'!' at character " + std::to_string(bad);
    testing::expectErrorMentions(message, file, {"buffer 1 uri", where.c_str(), "not base64"});
    EXPECT_LT(message.size(), 300u) << message.substr(0, 300);

    uri[bad] = 'A';
    uri.pop_back();
    uri.pop_back();
    uri.pop_back();  // cut short: a length no bytes encode to
    builder.extraBuffers.back()["uri"] = uri;
    testing::expectErrorMentions(testing::gltfLoadError(builder.writeGltf(file)), file,
                                 {"buffer 1 uri", "cut short"});
}

TEST(GltfLoaderMaterials, OneFileIsOneTextureAndAllTexturesMeetOneBudget) {
    TempDir dir;
    writeBytes(dir / "texels.png", pngBytes(2, 2, kTexels));
    GltfBuilder builder = texturedTriangle({{"uri", "texels.png"}});
    // A second image naming the same file, under a second material.
    builder.document["images"].push_back({{"uri", "texels.png"}});
    builder.document["textures"].push_back({{"source", 1}});
    builder.document["materials"].push_back(
        {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}});
    const auto file = builder.writeGltf(dir / "model.gltf");
    Expected<Model> model = loadGltf(file);
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->textures.size(), 1u);
    EXPECT_EQ(model->materials.at(1).baseColorTexture, 0);

    // 2x2 texels take 21 bytes with their mip levels: a budget of 20 refuses the first image.
    GltfLoadOptions options;
    options.maxTextureBytes = 20;
    testing::expectErrorMentions(testing::gltfLoadError(file, options), file,
                                 {"image 0 (\"texels.png\") (2x2, 1 MB with its mip levels)",
                                  "more than the limit maxTextureBytes"});
}

}  // namespace
}  // namespace flypath
