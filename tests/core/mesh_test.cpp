#include "flypath/core/mesh.h"

#include <gtest/gtest.h>

#include <limits>

namespace flypath {
namespace {

// 2x2: row 0 (v = 0) is red, green; row 1 is blue, white at alpha 128 / 255.
constexpr float kHalf = 128.0f / 255.0f;

Texture twoByTwo() {
    Texture texture;
    texture.width = 2;
    texture.height = 2;
    texture.rgba = {255, 0, 0,   255, 0,   255, 0,   255,  //
                    0,   0, 255, 255, 255, 255, 255, 128};
    return texture;
}

void expectColour(const glm::vec4& actual, const glm::vec4& expected) {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(actual[c], expected[c], 1e-5f) << "channel " << c;
}

TEST(MeshTexture, TexelCentresReturnTheTexel) {
    const Texture texture = twoByTwo();
    expectColour(texture.sample({0.25f, 0.25f}), {1, 0, 0, 1});
    expectColour(texture.sample({0.75f, 0.25f}), {0, 1, 0, 1});
    expectColour(texture.sample({0.25f, 0.75f}), {0, 0, 1, 1});
    expectColour(texture.sample({0.75f, 0.75f}), {1, 1, 1, kHalf});
}

TEST(MeshTexture, BlendsBilinearlyBetweenTexels) {
    const Texture texture = twoByTwo();
    expectColour(texture.sample({0.5f, 0.25f}), {0.5f, 0.5f, 0, 1});
    expectColour(texture.sample({0.25f, 0.5f}), {0.5f, 0, 0.5f, 1});
    expectColour(texture.sample({0.5f, 0.5f}), {0.5f, 0.5f, 0.5f, 0.75f + 0.25f * kHalf});
}

TEST(MeshTexture, WrapsWithRepeat) {
    const Texture texture = twoByTwo();
    // u = 0 lies half way between the last column (wrapped) and the first.
    expectColour(texture.sample({0.0f, 0.25f}), {0.5f, 0.5f, 0, 1});
    expectColour(texture.sample({1.25f, 0.25f}), {1, 0, 0, 1});
    expectColour(texture.sample({-0.25f, -0.25f}), {1, 1, 1, kHalf});
    expectColour(texture.sample({1e9f + 0.25f, 3.25f}), texture.sample({0.0f, 0.25f}));
}

TEST(MeshTexture, SurvivesNonFiniteCoordinatesAndEmptyTextures) {
    const Texture texture = twoByTwo();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const glm::vec4 value = texture.sample({nan, std::numeric_limits<float>::infinity()});
    for (int c = 0; c < 4; ++c) EXPECT_TRUE(std::isfinite(value[c]));
    expectColour(Texture{}.sample({0.3f, 0.3f}), {1, 1, 1, 1});
}

TEST(MeshModel, BoundsAndTriangleCountCoverEveryMesh) {
    Model model;
    EXPECT_TRUE(model.bounds().empty());
    EXPECT_EQ(model.triangleCount(), 0u);
    TriangleMesh a;
    a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
    a.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    a.triangles = {{0, 1, 2}};
    TriangleMesh b;
    b.positions = {{-3, 0, 5}, {1, 1, 1}, {0, 0, 0}, {2, 2, 2}};
    b.normals.assign(4, {0, 1, 0});
    b.triangles = {{0, 1, 2}, {1, 2, 3}};
    model.meshes = {a, b};
    const Bounds bounds = model.bounds();
    EXPECT_EQ(bounds.min, glm::vec3(-3, 0, 0));
    EXPECT_EQ(bounds.max, glm::vec3(2, 2, 5));
    EXPECT_EQ(model.triangleCount(), 3u);
}

}  // namespace
}  // namespace flypath
