// The camera animation written as glTF: the camera's projection, one LINEAR key per pose at
// f / fps, translations at the poses and rotations that turn the glTF camera (looking down -z)
// into each pose's view, read back with tinygltf; the subject embedded on request; bad names.
#include "flypath/assets/gltf_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>

#include "support/gltf_reading.h"
#include "support/test_support.h"

namespace flypath {
namespace {

// Three poses circling the origin, each looking at it.
CameraAnimation sampleAnimation() {
    CameraAnimation animation{.fps = 4.0, .fovDeg = 40.0, .aspectRatio = 2.0};
    for (double angle : {0.0, 60.0, 120.0}) {
        CameraPose pose;
        const double a = glm::radians(angle);
        pose.position = {10.0 * std::cos(a), 3.0, 10.0 * std::sin(a)};
        pose.direction = glm::normalize(-pose.position);
        animation.poses.push_back(pose);
    }
    return animation;
}

TEST(CameraGltf, KeysEveryPoseAtItsFrameTime) {
    const testing::TempDir dir;
    const CameraAnimation animation = sampleAnimation();
    const Status written = writeCameraGltf(dir / "camera.gltf", animation, nullptr);
    ASSERT_TRUE(written.ok()) << written.error().message;
    const tinygltf::Model model = testing::loadWrittenGltf(dir / "camera.gltf");

    ASSERT_EQ(model.cameras.size(), 1u);
    EXPECT_NEAR(model.cameras[0].perspective.yfov, glm::radians(40.0), 1e-12);
    EXPECT_EQ(model.cameras[0].perspective.aspectRatio, 2.0);
    ASSERT_EQ(model.nodes.size(), 1u);  // the camera alone
    ASSERT_EQ(model.animations.size(), 1u);
    const tinygltf::Animation& clip = model.animations[0];
    ASSERT_EQ(clip.channels.size(), 2u);
    for (const tinygltf::AnimationChannel& channel : clip.channels) {
        const tinygltf::AnimationSampler& sampler = clip.samplers.at(std::size_t(channel.sampler));
        EXPECT_EQ(sampler.interpolation, "LINEAR");
        EXPECT_EQ(testing::accessorFloats(model, sampler.input),
                  (std::vector<float>{0.0f, 0.25f, 0.5f}));
        const std::vector<float> values = testing::accessorFloats(model, sampler.output);
        for (std::size_t f = 0; f < animation.poses.size(); ++f) {
            const CameraPose& pose = animation.poses[f];
            if (channel.target_path == "translation") {
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(values[3 * f + std::size_t(c)], pose.position[c], 1e-5);
                continue;
            }
            ASSERT_EQ(channel.target_path, "rotation");
            const glm::quat q(values[4 * f + 3], values[4 * f], values[4 * f + 1],
                              values[4 * f + 2]);  // glTF stores x, y, z, w
            const glm::vec3 forward = q * glm::vec3(0.0f, 0.0f, -1.0f);
            EXPECT_NEAR(glm::dot(forward, glm::vec3(pose.direction)), 1.0f, 1e-5f) << f;
        }
    }
}

TEST(CameraGltf, EmbedsTheSubjectInABinaryFile) {
    const testing::TempDir dir;
    const Model box = testing::boxModel();
    const Status written = writeCameraGltf(dir / "scene.glb", sampleAnimation(), &box);
    ASSERT_TRUE(written.ok()) << written.error().message;
    const tinygltf::Model model = testing::loadWrittenGltf(dir / "scene.glb");
    EXPECT_EQ(model.meshes.size(), box.meshes.size());
    EXPECT_EQ(model.nodes.size(), 1 + box.meshes.size());
    std::size_t triangles = 0;
    for (const tinygltf::Mesh& mesh : model.meshes)
        triangles += model.accessors.at(std::size_t(mesh.primitives.at(0).indices)).count / 3;
    EXPECT_EQ(triangles, box.triangleCount());
}

TEST(CameraGltf, RefusesOtherNamesAndAnEmptyAnimation) {
    const testing::TempDir dir;
    const Status jpeg = writeCameraGltf(dir / "camera.jpg", sampleAnimation(), nullptr);
    ASSERT_FALSE(jpeg.ok());
    EXPECT_NE(jpeg.error().message.find("expected a .gltf or .glb file name"), std::string::npos);
    const Status empty = writeCameraGltf(dir / "camera.gltf", CameraAnimation{}, nullptr);
    ASSERT_FALSE(empty.ok());
    EXPECT_EQ(empty.error().kind, Error::Kind::BadInput);
    EXPECT_FALSE(std::filesystem::exists(dir / "camera.gltf"));
}

}  // namespace
}  // namespace flypath
