// flypath-wreckgen: repeatable output, the committed wreck.glb is current, and the wreck loads
// as the built-in scene expects (a ~25-unit hull with thousands of coloured triangles).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "flypath/assets/gltf_loader.h"
#include "support/test_support.h"

namespace flypath {
namespace {

namespace fs = std::filesystem;
using flypath::testing::readFile;
using flypath::testing::runProgram;
using flypath::testing::TempDir;

const fs::path kCommittedWreck = fs::path(FLYPATH_SOURCE_SCENES_DIR) / "shipwreck" / "wreck.glb";

std::string generate(const TempDir& dir, const std::string& name,
                     std::vector<std::string> extraArgs = {}) {
    extraArgs.push_back("-o");
    extraArgs.push_back((dir / name).string());
    const auto result = runProgram(FLYPATH_WRECKGEN_BINARY, extraArgs);
    EXPECT_EQ(result.exitCode, 0) << result.err;
    return readFile(dir / name);
}

TEST(WreckGenerator, IsByteIdenticalAcrossRunsAndMatchesTheCommittedFile) {
    TempDir dir;
    const std::string first = generate(dir, "first.glb");
    const std::string second = generate(dir, "second.glb");
    ASSERT_GT(first.size(), 100'000u);
    EXPECT_TRUE(first == second) << "two runs with the default seed differ";
    EXPECT_TRUE(first == readFile(kCommittedWreck))
        << "scenes/shipwreck/wreck.glb is stale: regenerate it with "
           "`flypath-wreckgen -o scenes/shipwreck/wreck.glb`";
    EXPECT_TRUE(first == generate(dir, "explicit.glb", {"--seed", "127"}))
        << "the default seed is 127";
}

TEST(WreckGenerator, DifferentSeedGivesADifferentWreck) {
    TempDir dir;
    EXPECT_FALSE(generate(dir, "a.glb", {"--seed", "1"}) ==
                 generate(dir, "b.glb", {"--seed", "2"}));
}

TEST(WreckGenerator, BadUsageExitsWithTwo) {
    EXPECT_EQ(runProgram(FLYPATH_WRECKGEN_BINARY, {}).exitCode, 2);
    EXPECT_EQ(
        runProgram(FLYPATH_WRECKGEN_BINARY, {"--seed", "x", "-o", "/tmp/unused.glb"}).exitCode, 2);
    EXPECT_EQ(runProgram(FLYPATH_WRECKGEN_BINARY, {"--frobnicate"}).exitCode, 2);
    EXPECT_EQ(runProgram(FLYPATH_WRECKGEN_BINARY, {"--help"}).exitCode, 0);
}

TEST(WreckGenerator, CommittedWreckLoadsAsAHullAbout25Long) {
    const auto model = loadGltf(kCommittedWreck);
    ASSERT_TRUE(model.ok()) << model.error().message;
    EXPECT_GT(model->triangleCount(), 5000u);
    EXPECT_LT(model->triangleCount(), 200'000u);

    const Bounds bounds = model->bounds();
    const glm::vec3 size = bounds.size();
    EXPECT_NEAR(size.x, 25.0f, 3.0f) << "length along +x";
    EXPECT_GT(size.y, 2.5f) << "hull depth plus wheelhouse";
    EXPECT_LT(size.y, 8.0f);
    EXPECT_LT(size.z, 20.0f) << "beam plus the debris field";
    EXPECT_NEAR(bounds.min.y, 0.0f, 0.3f) << "the keel sits at y = 0";
    EXPECT_NEAR(bounds.centre().x, 0.0f, 1.5f) << "origin under the middle of the keel";

    for (const TriangleMesh& mesh : model->meshes) {
        ASSERT_EQ(mesh.colors.size(), mesh.positions.size()) << "COLOR_0 carries the weathering";
        ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            ASSERT_NEAR(glm::length(mesh.normals[i]), 1.0f, 1e-3f);
            for (int c = 0; c < 3; ++c) {
                ASSERT_GE(mesh.colors[i][c], 0.0f);
                ASSERT_LE(mesh.colors[i][c], 1.0f);
            }
        }
    }
}

// Flat-shaded faces carry their own normal: it should agree with the winding (glTF front faces
// are counter-clockwise), so nothing renders inside out.
TEST(WreckGenerator, NormalsAgreeWithTheWinding) {
    const auto model = loadGltf(kCommittedWreck);
    ASSERT_TRUE(model.ok()) << model.error().message;
    std::size_t agreeing = 0, total = 0;
    for (const TriangleMesh& mesh : model->meshes) {
        for (const glm::uvec3& t : mesh.triangles) {
            const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y],
                            c = mesh.positions[t.z];
            const glm::vec3 face = glm::cross(b - a, c - a);
            if (glm::length(face) < 1e-8f) continue;
            const glm::vec3 shading = mesh.normals[t.x] + mesh.normals[t.y] + mesh.normals[t.z];
            agreeing += glm::dot(face, shading) > 0.0f;
            ++total;
        }
    }
    ASSERT_GT(total, 0u);
    EXPECT_GT(double(agreeing) / double(total), 0.999);
}

}  // namespace
}  // namespace flypath
