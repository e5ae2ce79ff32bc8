// The glTF JSON schema as the Khronos validator checks it (TYPE_MISMATCH, INVALID_INDEX,
// UNDEFINED_PROPERTY, VALUE_NOT_IN_RANGE): an error naming the element where flypath cannot
// go on, a warning naming it (and the element left out) where it can.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "flypath/assets/gltf_loader.h"
#include "support/gltf_builder.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using nlohmann::json;
using namespace flypath::testing;

// The triangle with a material 0 whose base colour texture is texture 0 (a 2x2 PNG).
GltfBuilder texturedTriangle() {
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] =
        builder.addVec2({{0, 0}, {1, 0}, {0, 1}});
    builder.document["meshes"][0]["primitives"][0]["material"] = 0;
    const std::vector<unsigned char> texels(16, 255);
    builder.document["images"] =
        json::array({{{"uri", "data:image/png;base64," + base64(pngBytes(2, 2, texels))}}});
    builder.document["textures"] = json::array({{{"source", 0}}});
    builder.document["materials"] =
        json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
    return builder;
}

struct Case {
    const char* what;
    void (*edit)(json& document);
    std::vector<const char*> mentions;  // in the one warning, or in the error
};

// Cases flypath can go on from: one warning naming the element; the model still loads.
const std::vector<Case> kWarnings = {
    {"pbrMetallicRoughness is an array",
     [](json& d) {
         d["materials"][0]["pbrMetallicRoughness"] = json::array({1, 2});
     },
     {"material 0 pbrMetallicRoughness", "an array, not an object"}},
    {"texture index -1",
     [](json& d) { d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = -1; },
     {"material 0 baseColorTexture", "texture -1"}},
    {"texture index past the textures",
     [](json& d) { d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = 4; },
     {"material 0 baseColorTexture", "texture 4", "1 textures"}},
    {"texture index a string",
     [](json& d) { d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = "0"; },
     {"material 0 baseColorTexture index", "a string, not an integer"}},
    {"material name is a number",
     [](json& d) { d["materials"][0]["name"] = 5; },
     {"material 0 name", "not a string"}},
    {"node name is a number",
     [](json& d) { d["nodes"][0]["name"] = 12; },
     {"node 0 name", "not a string"}},
    {"mesh name is an object",
     [](json& d) { d["meshes"][0]["name"] = json::object(); },
     {"mesh 0 name", "an object, not a string"}},
    {"an extension that is not an object",
     [](json& d) {
         d["materials"][0]["extensions"] = {{"KHR_materials_unlit", 5}};
     },
     {"material 0 extension KHR_materials_unlit", "not an object"}},
    {"node extension not an object",
     [](json& d) {
         d["nodes"][0]["extensions"] = {{"EXT_mesh_gpu_instancing", "x"}};
     },
     {"node 0 extension EXT_mesh_gpu_instancing", "not an object"}},
    {"accessor extension not an object",
     [](json& d) {
         d["accessors"][0]["extensions"] = {{"KHR_x", 1}};
     },
     {"accessor 0 extension KHR_x", "not an object"}},
    {"extensions is an array",
     [](json& d) { d["materials"][0]["extensions"] = json::array(); },
     {"material 0 extensions", "an array, not an object"}},
    {"normalTexture without index",
     [](json& d) {
         d["materials"][0]["normalTexture"] = {{"texCoord", 0}};
     },
     {"material 0 normalTexture", "no index"}},
    {"occlusionTexture strength out of range",
     [](json& d) {
         d["materials"][0]["occlusionTexture"] = {{"index", 0}, {"strength", 3}};
     },
     {"material 0 occlusionTexture strength", "outside"}},
    {"baseColorFactor of three numbers",
     [](json& d) {
         d["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {1, 1, 1};
     },
     {"material 0 pbrMetallicRoughness baseColorFactor", "3 elements, not 4"}},
    {"alphaMode unknown",
     [](json& d) { d["materials"][0]["alphaMode"] = "GLASS"; },
     {"material 0 alphaMode", "GLASS"}},
    {"texture source -1",
     [](json& d) { d["textures"][0]["source"] = -1; },
     {"texture 0 source", "image -1"}},
    {"texture sampler past the samplers",
     [](json& d) { d["textures"][0]["sampler"] = 2; },
     {"texture 0 sampler", "sampler 2", "0 samplers"}},
    {"image uri is a number",
     [](json& d) { d["images"][0]["uri"] = 7; },
     {"image 0 uri", "not a string"}},
    {"image without a source",
     [](json& d) {
         d["images"][0] = {{"mimeType", "image/png"}};
     },
     {"image 0", "neither a uri nor a bufferView"}},
    {"sampler wrapS unknown",
     [](json& d) {
         d["samplers"] = {{{"wrapS", 1}}};
     },
     {"sampler 0 wrapS"}},
    {"primitive material past the materials",
     [](json& d) { d["meshes"][0]["primitives"][0]["material"] = 9; },
     {"mesh 0 primitive 0 material", "material 9"}},
    {"accessor max not numbers",
     [](json& d) { d["accessors"][0]["max"] = {"a"}; },
     {"accessor 0 max", "not a number"}},
    {"node camera is a string",
     [](json& d) { d["nodes"][0]["camera"] = "main"; },
     {"node 0 camera"}},
};

TEST(GltfSchema, ElementsFlypathCanDoWithoutAreWarningsNamingThem) {
    TempDir dir;
    for (const Case& c : kWarnings) {
        SCOPED_TRACE(c.what);
        GltfBuilder builder = texturedTriangle();
        c.edit(builder.document);
        const auto file = builder.writeGltf(dir / "model.gltf");
        Expected<Model> model = loadGltf(file);
        ASSERT_TRUE(model) << model.error().message;
        // One warning names the element (a dropped texture source also leaves its material
        // with a second one, from the material).
        ASSERT_FALSE(model->warnings.empty());
        EXPECT_LE(model->warnings.size(), 2u);
        const std::string& warning = model->warnings[0];
        EXPECT_EQ(warning.rfind(file.string() + ": ", 0), 0u) << warning;
        for (const char* part : c.mentions) {
            EXPECT_NE(warning.find(part), std::string::npos)
                << "'" << part << "' not in: " << warning;
        }
        EXPECT_EQ(model->triangleCount(), 1u);
    }
}

TEST(GltfSchema, ADroppedTextureReferenceLeavesTheMaterialUntextured) {
    TempDir dir;
    GltfBuilder builder = texturedTriangle();
    builder.document["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = -1;
    Expected<Model> model = loadGltf(builder.writeGltf(dir / "model.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->materials.at(0).baseColorTexture, -1);

    builder = texturedTriangle();
    builder.document["materials"][0]["pbrMetallicRoughness"] = json::array();
    model = loadGltf(builder.writeGltf(dir / "model.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->materials.at(0).baseColorTexture, -1);
    EXPECT_EQ(model->materials.at(0).baseColorFactor, glm::vec4(1.0f));
}

// Cases in what the geometry needs: an error naming the element.
const std::vector<Case> kErrors = {
    {"asset version a number",
     [](json& d) { d["asset"]["version"] = 2; },
     {"asset version", "not a string"}},
    {"no asset", [](json& d) { d.erase("asset"); }, {"asset", "required"}},
    {"node mesh a string",
     [](json& d) { d["nodes"][0]["mesh"] = "0"; },
     {"node 0 mesh", "a string, not an integer"}},
    {"node mesh -1", [](json& d) { d["nodes"][0]["mesh"] = -1; }, {"node 0 mesh", "mesh -1"}},
    {"node matrix of strings",
     [](json& d) {
         d["nodes"][0]["matrix"] = json::array({"1", 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
     },
     {"node 0 matrix element 0", "not a number"}},
    {"node translation of two numbers",
     [](json& d) {
         d["nodes"][0]["translation"] = {1, 2};
     },
     {"node 0 translation", "2 elements, not 3"}},
    {"node children not an array",
     [](json& d) { d["nodes"][0]["children"] = 1; },
     {"node 0 children", "not an array"}},
    {"scene nodes index past the nodes",
     [](json& d) { d["scenes"][0]["nodes"] = {3}; },
     {"scene 0 nodes element 0", "node 3"}},
    {"default scene past the scenes",
     [](json& d) { d["scene"] = 2; },
     {"default scene", "scene 2"}},
    {"accessor count a string",
     [](json& d) { d["accessors"][0]["count"] = "3"; },
     {"accessor 0 count", "a string, not an integer"}},
    {"accessor type unknown",
     [](json& d) { d["accessors"][0]["type"] = "VEC5"; },
     {"accessor 0 type", "VEC5"}},
    {"accessor without componentType",
     [](json& d) { d["accessors"][0].erase("componentType"); },
     {"accessor 0", "componentType", "required"}},
    {"accessor bufferView -1",
     [](json& d) { d["accessors"][0]["bufferView"] = -1; },
     {"accessor 0 bufferView", "bufferView -1"}},
    {"bufferView buffer past the buffers",
     [](json& d) { d["bufferViews"][0]["buffer"] = 5; },
     {"bufferView 0 buffer", "buffer 5"}},
    {"bufferView byteStride 2",
     [](json& d) { d["bufferViews"][0]["byteStride"] = 2; },
     {"bufferView 0 byteStride", "4..252"}},
    {"primitive attributes an array",
     [](json& d) { d["meshes"][0]["primitives"][0]["attributes"] = json::array(); },
     {"mesh 0 primitive 0 attributes", "not an object"}},
    {"attribute accessor a string",
     [](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = "0"; },
     {"mesh 0 primitive 0 attributes POSITION", "not an integer"}},
    {"primitive indices past the accessors",
     [](json& d) { d["meshes"][0]["primitives"][0]["indices"] = 40; },
     {"mesh 0 primitive 0 indices", "accessor 40"}},
    {"primitive mode 7",
     [](json& d) { d["meshes"][0]["primitives"][0]["mode"] = 7; },
     {"mesh 0 primitive 0 mode", "0..6"}},
    {"mesh primitives an object",
     [](json& d) { d["meshes"][0]["primitives"] = json::object(); },
     {"mesh 0 primitives", "not an array"}},
    {"meshes not an array",
     [](json& d) { d["meshes"] = json::object(); },
     {"meshes", "not an array"}},
    {"extensionsRequired not strings",
     [](json& d) { d["extensionsRequired"] = {1}; },
     {"extensionsRequired element 0", "not a string"}},
    {"Draco extension not an object",
     [](json& d) {
         d["meshes"][0]["primitives"][0]["extensions"] = {{"KHR_draco_mesh_compression", 1}};
     },
     {"mesh 0 primitive 0 extension KHR_draco_mesh_compression", "not an object"}},
    {"node extensions an array",
     [](json& d) { d["nodes"][0]["extensions"] = json::array(); },
     {"node 0 extensions", "not an object"}},
};

TEST(GltfSchema, GeometryTypeMismatchesAndBadIndicesAreErrorsNamingTheElement) {
    TempDir dir;
    for (const Case& c : kErrors) {
        SCOPED_TRACE(c.what);
        GltfBuilder builder = texturedTriangle();
        c.edit(builder.document);
        const auto file = builder.writeGltf(dir / "model.gltf");
        Expected<Model> model = loadGltf(file);
        ASSERT_FALSE(model) << "loaded";
        EXPECT_EQ(model.error().kind, Error::Kind::BadInput);
        const std::string& message = model.error().message;
        EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << message;
        for (const char* part : c.mentions) {
            EXPECT_NE(message.find(part), std::string::npos)
                << "'" << part << "' not in: " << message;
        }
    }
}

TEST(GltfSchema, AGlbWithASchemaWarningStillReadsItsBinChunk) {
    TempDir dir;
    GltfBuilder builder = texturedTriangle();
    builder.document["nodes"][0]["name"] = 3;
    Expected<Model> model = loadGltf(builder.writeGlb(dir / "model.glb"));
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->warnings.size(), 1u);
    EXPECT_EQ(model->triangleCount(), 1u);
}

TEST(GltfSchema, UnsupportedRequiredExtensionsAreNamedAndUnknownUsedOnesWarn) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    builder.useExtension("KHR_materials_variants", true);
    const auto file = builder.writeGltf(dir / "model.gltf");
    Expected<Model> model = loadGltf(file);
    ASSERT_FALSE(model);
    EXPECT_NE(model.error().message.find("requires extension KHR_materials_variants"),
              std::string::npos)
        << model.error().message;

    GltfBuilder basis = GltfBuilder::triangle();
    basis.useExtension("KHR_texture_basisu", true);
    model = loadGltf(basis.writeGltf(dir / "basis.gltf"));
    ASSERT_FALSE(model);
    EXPECT_NE(model.error().message.find("`gltf-transform ktxdecompress"), std::string::npos)
        << model.error().message;

    builder.document.erase("extensionsRequired");
    model = loadGltf(builder.writeGltf(file));
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->warnings.size(), 1u);
    EXPECT_NE(model->warnings[0].find("KHR_materials_variants"), std::string::npos);
    EXPECT_NE(model->warnings[0].find("ignores"), std::string::npos) << model->warnings[0];
}

}  // namespace
}  // namespace flypath
