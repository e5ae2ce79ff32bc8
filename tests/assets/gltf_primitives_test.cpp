// Primitive modes (triangle strips and fans load; points and lines are named as unsupported),
// TEXCOORD_n selection and KHR_texture_transform.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "flypath/assets/gltf_loader.h"
#include "support/gltf_builder.h"
#include "support/test_meshes.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using nlohmann::json;
using namespace flypath::testing;

constexpr int kTriangleStrip = 5;
constexpr int kTriangleFan = 6;

// A square strip of 4 triangles over 6 vertices in the z = 0 plane, all facing +z:
//   1---3---5
//   | \ | \ |
//   0---2---4
const std::vector<glm::vec3> kStripPoints = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0},
                                             {1, 1, 0}, {2, 0, 0}, {2, 1, 0}};

std::vector<glm::vec3> faceNormals(const Model& model) {
    std::vector<glm::vec3> out;
    for (const TriangleMesh& mesh : model.meshes) {
        for (const glm::uvec3& t : mesh.triangles) {
            out.push_back(glm::normalize(glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                                    mesh.positions[t.z] - mesh.positions[t.x])));
        }
    }
    return out;
}

GltfBuilder modeGltf(const std::vector<glm::vec3>& points, int mode,
                     const std::vector<std::uint16_t>& indices = {}) {
    GltfBuilder builder;
    json primitive = {{"attributes", {{"POSITION", builder.addVec3(points)}}}, {"mode", mode}};
    if (!indices.empty()) primitive["indices"] = builder.addIndices(indices, kUnsignedShort);
    builder.setOnlyMesh(primitive);
    return builder;
}

TEST(GltfPrimitiveModes, TriangleStripsLoadWithAlternatingWindingFixed) {
    TempDir dir;
    for (bool indexed : {false, true}) {
        SCOPED_TRACE(indexed);
        const std::vector<std::uint16_t> indices =
            indexed ? std::vector<std::uint16_t>{0, 1, 2, 3, 4, 5} : std::vector<std::uint16_t>{};
        // Vertex 0, 2, 1 is counter-clockwise seen from +z; the strip starts 0, 1, 2, so its
        // first triangle (0,1,2) faces -z: mirror x so every triangle faces +z.
        std::vector<glm::vec3> points = kStripPoints;
        for (glm::vec3& p : points) p.x = -p.x;
        Expected<Model> model =
            loadGltf(modeGltf(points, kTriangleStrip, indices).writeGltf(dir / "strip.gltf"));
        ASSERT_TRUE(model) << model.error().message;
        EXPECT_TRUE(model->warnings.empty());
        EXPECT_EQ(model->triangleCount(), 4u);
        for (const glm::vec3& n : faceNormals(*model)) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
    }
}

TEST(GltfPrimitiveModes, TriangleFansLoad) {
    TempDir dir;
    // A hexagon around vertex 0, counter-clockwise seen from +z: 6 triangles over 8 indices.
    std::vector<glm::vec3> points = {{0, 0, 0}};
    for (int k = 0; k <= 6; ++k) {
        const float a = float(k) * 3.14159265f / 3.0f;
        points.emplace_back(std::cos(a), std::sin(a), 0.0f);
    }
    for (bool indexed : {false, true}) {
        SCOPED_TRACE(indexed);
        std::vector<std::uint16_t> indices;
        if (indexed) indices = {0, 1, 2, 3, 4, 5, 6, 7};
        Expected<Model> model =
            loadGltf(modeGltf(points, kTriangleFan, indices).writeGltf(dir / "fan.gltf"));
        ASSERT_TRUE(model) << model.error().message;
        EXPECT_EQ(model->triangleCount(), 6u);
        for (const glm::vec3& n : faceNormals(*model)) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
        // Every triangle has the centre as a corner.
        for (const glm::uvec3& t : model->meshes[0].triangles) {
            const TriangleMesh& mesh = model->meshes[0];
            EXPECT_TRUE(glm::length(mesh.positions[t.x]) < 1e-6f ||
                        glm::length(mesh.positions[t.y]) < 1e-6f ||
                        glm::length(mesh.positions[t.z]) < 1e-6f);
        }
    }
}

TEST(GltfPrimitiveModes, DegenerateStripTrianglesAreDropped) {
    TempDir dir;
    // Two strips stitched with repeated indices (2 2 and 3 3), as strip exporters join them.
    std::vector<glm::vec3> points = kStripPoints;
    for (glm::vec3& p : points) p.x = -p.x;
    Expected<Model> model = loadGltf(
        modeGltf(points, kTriangleStrip, {0, 1, 2, 3, 3, 2, 2, 3, 4, 5}).writeGltf(dir / "s.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    for (const glm::uvec3& t : model->meshes[0].triangles) {
        EXPECT_TRUE(t.x != t.y && t.y != t.z && t.x != t.z);
    }
    EXPECT_GE(model->triangleCount(), 4u);
}

TEST(GltfPrimitiveModes, PointsAndLinesAreNamedAsUnsupported) {
    TempDir dir;
    for (int mode : {0, 1, 2, 3}) {
        SCOPED_TRACE(mode);
        GltfBuilder builder = modeGltf(kStripPoints, mode);
        const auto file = builder.writeGltf(dir / "lines.gltf");
        Expected<Model> model = loadGltf(file);
        ASSERT_FALSE(model);
        EXPECT_NE(model.error().message.find("does not support"), std::string::npos)
            << model.error().message;
        EXPECT_NE(model.error().message.find("points or lines"), std::string::npos)
            << model.error().message;

        // Beside a triangle they are skipped with a warning that says so.
        GltfBuilder mixed = GltfBuilder::triangle();
        json lines = mixed.document["meshes"][0]["primitives"][0];
        lines["mode"] = mode;
        mixed.document["meshes"][0]["primitives"].push_back(lines);
        Expected<Model> loaded = loadGltf(mixed.writeGltf(dir / "mixed.gltf"));
        ASSERT_TRUE(loaded) << loaded.error().message;
        ASSERT_EQ(loaded->warnings.size(), 1u);
        EXPECT_NE(loaded->warnings[0].find("mesh 0 primitive 1"), std::string::npos);
        EXPECT_NE(loaded->warnings[0].find("does not support"), std::string::npos);
    }
}

// ---- TEXCOORD_n and KHR_texture_transform
// ---------------------------------------------------------

// A triangle with two uv sets and a textured material whose baseColorTexture is `info`.
GltfBuilder twoUvSets(json info) {
    GltfBuilder builder = GltfBuilder::triangle();
    json& primitive = builder.document["meshes"][0]["primitives"][0];
    primitive["attributes"]["TEXCOORD_0"] = builder.addVec2({{0, 0}, {1, 0}, {0, 1}});
    primitive["attributes"]["TEXCOORD_1"] =
        builder.addVec2({{0.5f, 0.5f}, {0.75f, 0.5f}, {0.5f, 0.25f}});
    primitive["material"] = 0;
    const std::vector<unsigned char> texels(2 * 2 * 4, 200);
    builder.document["images"] =
        json::array({{{"uri", "data:image/png;base64," + base64(pngBytes(2, 2, texels))}}});
    builder.document["textures"] = json::array({{{"source", 0}}});
    builder.document["materials"] =
        json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", info}}}}});
    return builder;
}

void expectUvs(const Model& model, const std::vector<glm::vec2>& expected) {
    const TriangleMesh& mesh = model.meshes.at(0);
    ASSERT_EQ(mesh.uvs.size(), expected.size());
    // The loader keeps vertex order for a single indexed triangle.
    for (std::size_t v = 0; v < expected.size(); ++v) {
        EXPECT_NEAR(mesh.uvs[v].x, expected[v].x, 1e-5f) << v;
        EXPECT_NEAR(mesh.uvs[v].y, expected[v].y, 1e-5f) << v;
    }
}

TEST(GltfTextures, TexCoordSelectsTheUvSet) {
    TempDir dir;
    Expected<Model> model =
        loadGltf(twoUvSets({{"index", 0}, {"texCoord", 1}}).writeGltf(dir / "uv1.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_TRUE(model->warnings.empty()) << model->warnings.front();
    EXPECT_EQ(model->materials.at(0).baseColorTexture, 0);
    expectUvs(*model, {{0.5f, 0.5f}, {0.75f, 0.5f}, {0.5f, 0.25f}});

    // A set the primitive does not have: a warning, and no texture on that mesh.
    Expected<Model> missing =
        loadGltf(twoUvSets({{"index", 0}, {"texCoord", 3}}).writeGltf(dir / "uv3.gltf"));
    ASSERT_TRUE(missing) << missing.error().message;
    ASSERT_FALSE(missing->warnings.empty());
    EXPECT_NE(missing->warnings[0].find("TEXCOORD_3"), std::string::npos) << missing->warnings[0];
    EXPECT_TRUE(missing->meshes.at(0).uvs.empty());
}

TEST(GltfTextures, TextureTransformIsAppliedToTheUvs) {
    TempDir dir;
    // offset (0.5, 0.25), rotation 90 degrees, scale (2, 0.5): uv' = T R S uv, with R the
    // rotation KHR_texture_transform defines in its (u right, v down) space:
    //   u' = cos r su u + sin r sv v + ou,  v' = -sin r su u + cos r sv v + ov.
    const float r = 1.57079632679f;
    const json transform = {{"offset", {0.5, 0.25}}, {"rotation", r}, {"scale", {2.0, 0.5}}};
    auto apply = [&](glm::vec2 uv) {
        const float su = 2.0f * uv.x, sv = 0.5f * uv.y;
        return glm::vec2(std::cos(r) * su + std::sin(r) * sv + 0.5f,
                         -std::sin(r) * su + std::cos(r) * sv + 0.25f);
    };
    Expected<Model> model =
        loadGltf(twoUvSets({{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}})
                     .writeGltf(dir / "transform.gltf"));
    ASSERT_TRUE(model) << model.error().message;
    expectUvs(*model, {apply({0, 0}), apply({1, 0}), apply({0, 1})});
    EXPECT_NEAR(model->meshes[0].uvs[1].x, 0.5f, 1e-5f);  // (1,0) -> (0.5, -1.75)
    EXPECT_NEAR(model->meshes[0].uvs[1].y, -1.75f, 1e-5f);

    // The extension's texCoord overrides the textureInfo's.
    json overriding = transform;
    overriding["texCoord"] = 1;
    Expected<Model> second =
        loadGltf(twoUvSets({{"index", 0},
                            {"texCoord", 0},
                            {"extensions", {{"KHR_texture_transform", overriding}}}})
                     .writeGltf(dir / "override.gltf"));
    ASSERT_TRUE(second) << second.error().message;
    expectUvs(*second, {apply({0.5f, 0.5f}), apply({0.75f, 0.5f}), apply({0.5f, 0.25f})});

    // Required, it loads too; a malformed transform is a warning and is not applied.
    GltfBuilder required = twoUvSets(
        {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"offset", "left"}}}}}});
    required.useExtension("KHR_texture_transform", true);
    Expected<Model> malformed = loadGltf(required.writeGltf(dir / "malformed.gltf"));
    ASSERT_TRUE(malformed) << malformed.error().message;
    ASSERT_EQ(malformed->warnings.size(), 1u);
    EXPECT_NE(
        malformed->warnings[0].find("material 0 baseColorTexture KHR_texture_transform offset"),
        std::string::npos)
        << malformed->warnings[0];
    expectUvs(*malformed, {{0, 0}, {1, 0}, {0, 1}});
}

}  // namespace
}  // namespace flypath
