// EXT_mesh_gpu_instancing: a node's mesh once per instance, at node * T * R * S.
#include "gltf_instancing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flypath/assets/gltf_loader.h"
#include "support/gltf_builder.h"
#include "support/load_errors.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using nlohmann::json;
using namespace testing;

// Node 0 of BUILDER (its mesh the triangle (0,0,0) (1,0,0) (0,1,0)) drawn once per element of
// the ATTRIBUTES accessors.
void instance(GltfBuilder& builder, json attributes) {
    builder.document["nodes"][0]["extensions"] = {
        {"EXT_mesh_gpu_instancing", {{"attributes", attributes}}}};
    builder.useExtension("EXT_mesh_gpu_instancing", true);
}

GltfBuilder instanced(const std::vector<glm::vec3>& translations) {
    GltfBuilder builder = GltfBuilder::triangle();
    instance(builder, {{"TRANSLATION", builder.addVec3(translations)}});
    return builder;
}

void expectCorner(const Model& model, std::size_t mesh, glm::vec3 expected) {
    ASSERT_LT(mesh, model.meshes.size());
    const glm::vec3 corner = model.meshes[mesh].positions.at(0);
    EXPECT_NEAR(corner.x, expected.x, 1e-5f) << "mesh " << mesh;
    EXPECT_NEAR(corner.y, expected.y, 1e-5f) << "mesh " << mesh;
    EXPECT_NEAR(corner.z, expected.z, 1e-5f) << "mesh " << mesh;
}

TEST(GltfInstancing, EachInstanceIsTheMeshAtItsTranslation) {
    TempDir dir;
    GltfBuilder builder = instanced({{0, 0, 0}, {10, 0, 0}, {0, 0, -5}});
    builder.document["nodes"][0]["translation"] = {0, 2, 0};  // the node's own transform first
    Expected<Model> model = loadGltf(builder.writeGlb(dir / "model.glb"));
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->meshes.size(), 3u);
    EXPECT_EQ(model->triangleCount(), 3u);
    expectCorner(*model, 0, {0, 2, 0});
    expectCorner(*model, 1, {10, 2, 0});
    expectCorner(*model, 2, {0, 2, -5});
    EXPECT_TRUE(model->warnings.empty());
}

TEST(GltfInstancing, RotationAndScaleApplyBeforeTheTranslation) {
    TempDir dir;
    GltfBuilder builder = GltfBuilder::triangle();
    // A quarter turn about y (x -> -z) and a scale of 2, then a move by (5, 0, 0).
    const float s = std::sqrt(0.5f);
    const std::vector<float> rotation = {0, s, 0, s};
    instance(builder,
             {{"TRANSLATION", builder.addVec3({{5, 0, 0}})},
              {"ROTATION", builder.addAccessor(builder.addView(rotation), kFloat, 1, "VEC4")},
              {"SCALE", builder.addVec3({{2, 2, 2}})}});
    Expected<Model> model = loadGltf(builder.writeGlb(dir / "model.glb"));
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->meshes.size(), 1u);
    // Corner (1, 0, 0): scaled to (2, 0, 0), turned to (0, 0, -2), moved to (5, 0, -2).
    const glm::vec3 corner = model->meshes[0].positions.at(1);
    EXPECT_NEAR(corner.x, 5.0f, 1e-5f);
    EXPECT_NEAR(corner.y, 0.0f, 1e-5f);
    EXPECT_NEAR(corner.z, -2.0f, 1e-5f);
}

TEST(GltfInstancing, BadAttributesAndTheTriangleLimitAreErrors) {
    TempDir dir;
    GltfBuilder builder = instanced({{0, 0, 0}, {1, 0, 0}});
    const int scales = builder.addVec3({{1, 1, 1}});
    builder.document["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["SCALE"] =
        scales;
    auto file = builder.writeGlb(dir / "model.glb");
    std::string message = testing::gltfLoadError(file);
    EXPECT_NE(message.find("node 0 EXT_mesh_gpu_instancing attribute SCALE has 1 elements, the "
                           "others 2"),
              std::string::npos)
        << message;

    builder = instanced({{0, 0, 0}, {1, 0, 0}});
    builder
        .document["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["ROTATION"] =
        0;  // accessor 0 is the mesh's VEC3 positions
    message = testing::gltfLoadError(builder.writeGlb(file));
    EXPECT_NE(message.find("attribute ROTATION (accessor 0) must be VEC4"), std::string::npos)
        << message;

    builder = instanced(std::vector<glm::vec3>(5, glm::vec3(0)));
    GltfLoadOptions options;
    options.maxTriangles = 4;
    message = testing::gltfLoadError(builder.writeGlb(file), options);
    EXPECT_NE(message.find("draws its mesh of 1 triangles 5 times, more than the limit "
                           "maxTriangles (4)"),
              std::string::npos)
        << message;
}

}  // namespace
}  // namespace flypath
