// KHR_draco_mesh_compression and EXT_meshopt_compression, on files made here with the
// libraries' own encoders (draco::Encoder, meshopt_encode*), and KHR_mesh_quantization.
#include "gltf_compression.h"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <tiny_gltf.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "flypath/assets/gltf_loader.h"
#include "support/compressed_gltf.h"
#include "support/gltf_builder.h"
#include "support/load_errors.h"
#include "support/test_meshes.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using nlohmann::json;
using namespace flypath::testing;

// ---- Draco ----------------------------------------------------------------------------------

struct DracoOptions {
    int method = draco::MESH_EDGEBREAKER_ENCODING;
    bool quantize = true;
};

// Encodes the mesh with draco::Encoder; `ids` gets each glTF semantic's Draco unique id (set
// to ids a glTF exporter could choose, not the attribute order, so the test sees the mapping).
std::vector<unsigned char> dracoEncode(const TestMesh& source, const DracoOptions& options,
                                       std::map<std::string, int>& ids) {
    draco::Mesh mesh;
    mesh.set_num_points(int(source.positions.size()));
    // The values' Draco type, bytes per component, and the id it gets.
    auto add = [&](draco::GeometryAttribute::Type type, int components, draco::DataType dataType,
                   bool normalized, const void* values, int componentBytes, int uniqueId) {
        addDracoAttribute(mesh, type, components, dataType, normalized, values,
                          std::size_t(componentBytes) * components)
            ->set_unique_id(uniqueId);
        return uniqueId;
    };
    ids["POSITION"] = add(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32, false,
                          source.positions.data(), 4, 7);
    ids["NORMAL"] = add(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32, false,
                        source.normals.data(), 4, 2);
    ids["TEXCOORD_0"] = add(draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32, false,
                            source.uvs.data(), 4, 11);
    ids["COLOR_0"] =
        add(draco::GeometryAttribute::COLOR, 4, draco::DT_UINT8, true, source.colors.data(), 1, 0);
    addDracoFaces(mesh, source.indices);
    draco::Encoder encoder;
    encoder.SetEncodingMethod(options.method);
    if (options.quantize) {
        encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 16);
        encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, 14);
        encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 12);
    }
    draco::EncoderBuffer out;
    const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &out);
    EXPECT_TRUE(status.ok()) << status.error_msg_string();
    return std::vector<unsigned char>(out.data(), out.data() + out.size());
}

// A glTF whose one primitive is Draco-compressed, as gltf-transform writes it: the accessors
// have counts and types but no bufferView, and the extension names the bufferView of the
// Draco data and the attribute ids.
GltfBuilder dracoGltf(const TestMesh& mesh, const DracoOptions& options = {}) {
    std::map<std::string, int> ids;
    const std::vector<unsigned char> encoded = dracoEncode(mesh, options, ids);
    GltfBuilder builder;
    const int view = builder.addView(encoded);
    const std::size_t n = mesh.positions.size();
    json attributes = {
        {"POSITION", builder.addAccessor(-1, kFloat, n, "VEC3")},
        {"NORMAL", builder.addAccessor(-1, kFloat, n, "VEC3")},
        {"TEXCOORD_0", builder.addAccessor(-1, kFloat, n, "VEC2")},
        {"COLOR_0", builder.addAccessor(-1, kUnsignedByte, n, "VEC4", {{"normalized", true}})}};
    const int indices = builder.addAccessor(-1, kUnsignedInt, mesh.indices.size(), "SCALAR");
    builder.addMesh(
        {{"attributes", attributes},
         {"indices", indices},
         {"extensions",
          {{"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", ids}}}}}});
    builder.setScene({builder.addNode({{"mesh", 0}})});
    builder.useExtension("KHR_draco_mesh_compression", true);
    return builder;
}

void expectMentions(const std::string& message, std::initializer_list<const char*> parts) {
    for (const char* part : parts) {
        EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
}

TEST(GltfDraco, EdgebreakerAndSequentialDecodeTheSameTrianglesAndAttributes) {
    TempDir dir;
    const TestMesh mesh = gridMesh(9);
    for (int method : {draco::MESH_EDGEBREAKER_ENCODING, draco::MESH_SEQUENTIAL_ENCODING}) {
        SCOPED_TRACE(method);
        const GltfBuilder builder = dracoGltf(mesh, {method, true});
        for (const auto& file :
             {builder.writeGltf(dir / "draco.gltf"), builder.writeGlb(dir / "draco.glb")}) {
            const Expected<Model> model = loadGltf(file);
            ASSERT_TRUE(expectLoadedAs(model, mesh, 1e-4f, true, true));
            const TriangleMesh& loaded = model->meshes.at(0);
            const int corner = vertexAt(mesh, loaded.positions[0], 1e-4f);
            ASSERT_GE(corner, 0);
            EXPECT_NEAR(loaded.colors[0].r, mesh.colors[corner].r / 255.0f, 1e-6f);
        }
    }
}

TEST(GltfDraco, UnquantizedDataIsExact) {
    TempDir dir;
    const TestMesh mesh = gridMesh(4);
    Expected<Model> model = loadGltf(
        dracoGltf(mesh, {draco::MESH_SEQUENTIAL_ENCODING, false}).writeGltf(dir / "exact.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(trianglesOf(*model, mesh, 0.0f), trianglesOf(mesh));
}

TEST(GltfDraco, CountsThatDisagreeWithTheAccessorsAreErrorsBeforeDecoding) {
    TempDir dir;
    const TestMesh mesh = gridMesh(5);  // 32 triangles, 25 vertices
    GltfBuilder builder = dracoGltf(mesh, {draco::MESH_SEQUENTIAL_ENCODING, true});
    builder.document["accessors"][4]["count"] = 30;  // the indices accessor: 10 triangles
    const auto file = builder.writeGltf(dir / "model.gltf");
    expectMentions(testing::gltfLoadError(file),
                   {file.string().c_str(), "mesh 0 primitive 0", "KHR_draco_mesh_compression",
                    "32 triangles", "10"});

    builder = dracoGltf(mesh, {draco::MESH_SEQUENTIAL_ENCODING, true});
    builder.document["accessors"][0]["count"] = 20;  // POSITION: fewer points than the data
    for (int a = 1; a < 4; ++a) builder.document["accessors"][a]["count"] = 20;
    expectMentions(testing::gltfLoadError(builder.writeGltf(file)),
                   {"25 points", "POSITION", "20"});

    builder = dracoGltf(mesh);
    builder.document["accessors"][0]["count"] = 26;
    for (int a = 1; a < 4; ++a) builder.document["accessors"][a]["count"] = 26;
    expectMentions(testing::gltfLoadError(builder.writeGltf(file)), {"decodes 25 points", "26"});
}

TEST(GltfDraco, LimitsAndBrokenDataAreClearErrors) {
    TempDir dir;
    const TestMesh mesh = gridMesh(5);
    GltfBuilder builder = dracoGltf(mesh);
    const auto file = builder.writeGlb(dir / "model.glb");
    GltfLoadOptions options;
    options.maxTriangles = 31;
    expectMentions(testing::gltfLoadError(file, options), {"Draco", "maxTriangles (31)"});
    options.maxTriangles = 32;
    EXPECT_TRUE(loadGltf(file, options));

    // The Draco data cut in half, then replaced by bytes that are no Draco data at all.
    const std::size_t length = builder.document["bufferViews"][0]["byteLength"];
    builder.document["bufferViews"][0]["byteLength"] = length / 2;
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)),
                   {"mesh 0 primitive 0 KHR_draco_mesh_compression", "malformed"});
    builder.document["bufferViews"][0]["byteLength"] = length;
    std::memset(builder.bin.data(), 0x5a, 8);
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)), {"not Draco data"});

    // A POSITION count nothing backs is bounded before Draco sees it.
    builder = dracoGltf(mesh, {draco::MESH_SEQUENTIAL_ENCODING, true});
    for (int a = 0; a < 4; ++a) builder.document["accessors"][a]["count"] = 1'000'000'000'000;
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)),
                   {"accessor 0 (POSITION of mesh 0 primitive 0)", "3 x maxTriangles"});

    // An attribute id the data does not hold.
    builder = dracoGltf(mesh);
    builder.document["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]
                    ["attributes"]["NORMAL"] = 40;
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)),
                   {"NORMAL", "Draco attribute 40"});

    // Schema: the extension without its bufferView.
    builder = dracoGltf(mesh);
    builder.document["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]
        .erase("bufferView");
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)),
                   {"mesh 0 primitive 0 KHR_draco_mesh_compression has no bufferView"});
}

// ---- meshopt --------------------------------------------------------------------------------

struct MeshoptOptions {
    const char* indexMode = "TRIANGLES";
    bool fallbackFlag = true;  // mark buffer 1 with "fallback": true (else: only no uri)
};

// The grid as gltfpack -cc writes it: float positions (filter NONE), octahedral normals in
// 4 bytes (KHR_mesh_quantization), exponential-filtered uvs, compressed indices.
GltfBuilder meshoptGltf(const TestMesh& mesh, const MeshoptOptions& options = {}) {
    GltfBuilder builder;
    const std::size_t n = mesh.positions.size();
    std::size_t fallback = 0;
    const int positions =
        builder.addAccessor(addMeshoptView(builder, meshoptVertices(mesh.positions.data(), n, 12),
                                           n, 12, "ATTRIBUTES", nullptr, true, fallback),
                            kFloat, n, "VEC3");

    std::vector<float> normals4;
    for (const glm::vec3& v : mesh.normals) normals4.insert(normals4.end(), {v.x, v.y, v.z, 0});
    std::vector<std::int8_t> octahedral(n * 4);
    meshopt_encodeFilterOct(octahedral.data(), n, 4, 8, normals4.data());
    const int normals =
        builder.addAccessor(addMeshoptView(builder, meshoptVertices(octahedral.data(), n, 4), n, 4,
                                           "ATTRIBUTES", "OCTAHEDRAL", true, fallback),
                            kByte, n, "VEC3", {{"normalized", true}});

    std::vector<std::uint32_t> exponential(n * 2);
    meshopt_encodeFilterExp(exponential.data(), n, 8, 15,
                            reinterpret_cast<const float*>(mesh.uvs.data()));
    const int uvs =
        builder.addAccessor(addMeshoptView(builder, meshoptVertices(exponential.data(), n, 8), n, 8,
                                           "ATTRIBUTES", "EXPONENTIAL", true, fallback),
                            kFloat, n, "VEC2");

    const std::vector<unsigned char> encodedIndices =
        meshoptIndices(mesh.indices, n, std::string(options.indexMode) == "TRIANGLES");
    const int indices =
        builder.addAccessor(addMeshoptView(builder, encodedIndices, mesh.indices.size(), 2,
                                           options.indexMode, nullptr, false, fallback),
                            kUnsignedShort, mesh.indices.size(), "SCALAR");

    builder.addMesh(
        {{"attributes", {{"POSITION", positions}, {"NORMAL", normals}, {"TEXCOORD_0", uvs}}},
         {"indices", indices}});
    builder.setScene({builder.addNode({{"mesh", 0}})});
    json placeholder = {{"byteLength", fallback}};
    if (options.fallbackFlag) {
        placeholder["extensions"] = {{"EXT_meshopt_compression", {{"fallback", true}}}};
    }
    builder.extraBuffers.push_back(placeholder);
    builder.useExtension("EXT_meshopt_compression", true);
    builder.useExtension("KHR_mesh_quantization", true);
    return builder;
}

TEST(GltfMeshopt, CompressedGlbAndGltfLoadTheMeshWithoutReadingTheFallbackBuffer) {
    TempDir dir;
    const TestMesh mesh = gridMesh(9);
    for (const char* mode : {"TRIANGLES", "INDICES"}) {
        for (bool flagged : {true, false}) {
            SCOPED_TRACE(std::string(mode) + (flagged ? " fallback: true" : " placeholder"));
            const GltfBuilder builder = meshoptGltf(mesh, {mode, flagged});
            for (const auto& file :
                 {builder.writeGlb(dir / "meshopt.glb"), builder.writeGltf(dir / "meshopt.gltf")}) {
                EXPECT_TRUE(expectLoadedAs(loadGltf(file), mesh, 0.0f, true, false));
            }
        }
    }
}

TEST(GltfMeshopt, BrokenViewsAreErrorsNamingTheBufferView) {
    TempDir dir;
    const TestMesh mesh = gridMesh(5);
    const auto file = dir / "model.glb";
    auto extensionOf = [](GltfBuilder& b, int view) -> json& {
        return b.document["bufferViews"][view]["extensions"]["EXT_meshopt_compression"];
    };

    GltfBuilder builder = meshoptGltf(mesh);
    builder.document["bufferViews"][0]["byteLength"] = 100;
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)),
                   {"bufferView 0 EXT_meshopt_compression", "25 x 12", "byteLength is 100"});

    builder = meshoptGltf(mesh);
    extensionOf(builder, 0)["byteLength"] = 20;  // cut short
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)), {"bufferView 0", "malformed"});

    builder = meshoptGltf(mesh);
    extensionOf(builder, 1)["filter"] = "QUATERNION";
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)),
                   {"bufferView 1", "QUATERNION needs byteStride 8"});

    builder = meshoptGltf(mesh);
    extensionOf(builder, 3)["mode"] = "TRIANGLE_STRIP";
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)),
                   {"bufferView 3 EXT_meshopt_compression mode", "TRIANGLE_STRIP"});

    builder = meshoptGltf(mesh);
    extensionOf(builder, 2)["byteOffset"] = 1 << 20;
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)),
                   {"bufferView 2", "past the end of buffer 0"});

    // An uncompressed bufferView may not read the fallback buffer, which has no data.
    builder = meshoptGltf(mesh);
    builder.document["bufferViews"][0].erase("extensions");
    expectMentions(testing::gltfLoadError(builder.writeGlb(file)),
                   {"bufferView 0", "fallback buffer"});

    // The decoded data counts against maxFileBytes: a limit the file passes, its data not.
    builder = meshoptGltf(gridMesh(40));
    builder.writeGlb(file);
    GltfLoadOptions options;
    options.maxFileBytes = std::filesystem::file_size(file) + 16;
    expectMentions(testing::gltfLoadError(file, options), {"decoded data", "maxFileBytes"});
}

// All three filters and modes through the loader's own decoding step, checked on the decoded
// buffers (the quaternion filter is for rotations, which no mesh attribute holds).
TEST(GltfMeshopt, EveryFilterAndModeDecodes) {
    const std::size_t n = 40;
    std::vector<float> quaternions;
    for (std::size_t i = 0; i < n; ++i) {
        const float h = 0.05f * float(i);
        quaternions.insert(quaternions.end(), {0.0f, std::sin(h), 0.0f, std::cos(h)});
    }
    std::vector<std::int16_t> quat(n * 4);
    meshopt_encodeFilterQuat(quat.data(), n, 8, 12, quaternions.data());
    std::vector<float> values;
    for (std::size_t i = 0; i < n * 3; ++i) values.push_back(std::sin(0.37f * float(i)) * 1000.0f);
    std::vector<std::uint32_t> exp(n * 3);
    meshopt_encodeFilterExp(exp.data(), n, 12, 18, values.data());

    GltfBuilder builder;
    std::size_t fallback = 0;
    addMeshoptView(builder, meshoptVertices(quat.data(), n, 8), n, 8, "ATTRIBUTES", "QUATERNION",
                   true, fallback);
    addMeshoptView(builder, meshoptVertices(exp.data(), n, 12), n, 12, "ATTRIBUTES", "EXPONENTIAL",
                   true, fallback);
    builder.extraBuffers.push_back(
        {{"byteLength", fallback},
         {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    builder.useExtension("EXT_meshopt_compression", true);

    json document = builder.document;
    document["buffers"] =
        json::array({{{"byteLength", builder.bin.size()},
                      {"uri", "data:application/octet-stream;base64," + base64(builder.bin)}},
                     builder.extraBuffers[0]});
    bool modified = false;
    Expected<gltf::CompressionPlan> plan = gltf::prepareCompressed(document, false, "f", modified);
    ASSERT_TRUE(plan) << plan.error().message;
    EXPECT_TRUE(modified);
    tinygltf::TinyGLTF parser;
    tinygltf::Model parsed;
    std::string errors, warnings;
    const std::string text = document.dump();
    ASSERT_TRUE(parser.LoadASCIIFromString(&parsed, &errors, &warnings, text.c_str(),
                                           unsigned(text.size()), "/"))
        << errors;
    ASSERT_TRUE(gltf::decodeCompressed(parsed, *plan, "f", {}));

    auto viewBytes = [&](int view) {
        const tinygltf::BufferView& v = parsed.bufferViews[view];
        return parsed.buffers[v.buffer].data.data() + v.byteOffset;
    };
    const auto* q = reinterpret_cast<const std::int16_t*>(viewBytes(0));
    for (std::size_t i = 0; i < n; ++i) {
        double plus = 0, minus = 0;  // q and -q are the same rotation
        for (int c = 0; c < 4; ++c) {
            plus = std::max(plus, std::fabs(q[4 * i + c] / 32767.0 - quaternions[4 * i + c]));
            minus = std::max(minus, std::fabs(q[4 * i + c] / 32767.0 + quaternions[4 * i + c]));
        }
        EXPECT_LT(std::min(plus, minus), 2e-3) << i;
    }
    const auto* e = viewBytes(1);
    for (std::size_t i = 0; i < n * 3; ++i) {
        float f;
        std::memcpy(&f, e + 4 * i, 4);
        // The three components share an exponent: the error follows the largest (1000).
        EXPECT_NEAR(f, values[i], 0.02) << i;
    }
}

// ---- KHR_mesh_quantization ----------------------------------------------------------------------

TEST(GltfQuantization, ShortPositionsByteNormalsAndShortUvsLoad) {
    TempDir dir;
    GltfBuilder builder;
    // Positions in millimetres as shorts, scaled to metres by the node.
    const std::vector<std::int16_t> positions = {0, 0, 0, 0, 1000, 0, 0, 0, 0, 1000, 0, 0};
    const std::vector<std::int8_t> normals = {0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0};
    const std::vector<std::uint16_t> uvs = {0, 0, 65535, 0, 0, 65535};
    const int p =
        builder.addAccessor(builder.addView(positions, {{"byteStride", 8}}), kShort, 3, "VEC3");
    const int nrm = builder.addAccessor(builder.addView(normals, {{"byteStride", 4}}), kByte, 3,
                                        "VEC3", {{"normalized", true}});
    const int t = builder.addAccessor(builder.addView(uvs), kUnsignedShort, 3, "VEC2",
                                      {{"normalized", true}});
    builder.addMesh({{"attributes", {{"POSITION", p}, {"NORMAL", nrm}, {"TEXCOORD_0", t}}}});
    builder.setScene({builder.addNode({{"mesh", 0}, {"scale", {0.001, 0.001, 0.001}}})});
    builder.useExtension("KHR_mesh_quantization", true);
    Expected<Model> model = loadGltf(builder.writeGlb(dir / "quantized.glb"));
    ASSERT_TRUE(model) << model.error().message;
    const TriangleMesh& mesh = model->meshes.at(0);
    ASSERT_EQ(mesh.positions.size(), 3u);
    EXPECT_NEAR(mesh.positions[1].x, 1.0f, 1e-6f);
    EXPECT_NEAR(mesh.positions[2].y, 1.0f, 1e-6f);
    EXPECT_NEAR(mesh.normals[0].z, 1.0f, 1e-6f);
    EXPECT_NEAR(mesh.uvs[1].x, 1.0f, 1e-6f);

    // Without the extension the same types are an error naming the accessor.
    builder.document.erase("extensionsUsed");
    builder.document.erase("extensionsRequired");
    const auto file = builder.writeGlb(dir / "unquantized.glb");
    expectMentions(testing::gltfLoadError(file),
                   {"accessor 1 (NORMAL of mesh 0 primitive 0)", "byte"});
}

}  // namespace
}  // namespace flypath
