// flypath export-gltf, end to end: the camera and its animation read back with tinygltf and
// checked against the playback spline, --with-model loading back through the loader, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <memory>

#include "cli/cli_fixtures.h"
#include "flypath/assets/gltf_loader.h"
#include "flypath/assets/path_file.h"
#include "flypath/planner/spline.h"
#include "support/gltf_reading.h"
#include "support/survey_models.h"

namespace flypath {
namespace {

using namespace cli_testing;
using testing::accessorFloats;
using testing::loadWrittenGltf;

class ExportGltfCommand : public PlannedSmallScene {
protected:
    // The camera node's animation against the spline through path.json's keyframes.
    static void expectCameraMatchesThePath(const tinygltf::Model& model, double fps,
                                           double seconds) {
        const auto planned = readPathFile(path);
        ASSERT_TRUE(planned) << planned.error().message;
        std::vector<CameraPose> keys;
        for (const auto& keyframe : planned->keyframes) {
            CameraPose pose = keyframe.pose;
            pose.fovDeg = planned->fovDeg;
            keys.push_back(pose);
        }
        const std::vector<CameraPose> poses = playbackPoses(CameraSpline(keys), fps, seconds);

        ASSERT_EQ(model.cameras.size(), 1u);
        const tinygltf::Camera& camera = model.cameras[0];
        EXPECT_EQ(camera.type, "perspective");
        EXPECT_NEAR(camera.perspective.yfov, planned->fovDeg * M_PI / 180.0, 1e-6);

        int cameraNode = -1;
        for (std::size_t n = 0; n < model.nodes.size(); ++n) {
            if (model.nodes[n].camera == 0) cameraNode = int(n);
        }
        ASSERT_GE(cameraNode, 0) << "no node carries the camera";

        ASSERT_EQ(model.animations.size(), 1u);
        const tinygltf::Animation& animation = model.animations[0];
        std::vector<float> translations, rotations, translationTimes, rotationTimes;
        for (const auto& channel : animation.channels) {
            EXPECT_EQ(channel.target_node, cameraNode);
            const tinygltf::AnimationSampler& sampler =
                animation.samplers.at(std::size_t(channel.sampler));
            EXPECT_EQ(sampler.interpolation, "LINEAR");
            if (channel.target_path == "translation") {
                translationTimes = accessorFloats(model, sampler.input);
                translations = accessorFloats(model, sampler.output);
            } else if (channel.target_path == "rotation") {
                rotationTimes = accessorFloats(model, sampler.input);
                rotations = accessorFloats(model, sampler.output);
            }
        }
        ASSERT_EQ(translationTimes.size(), poses.size()) << "one key per frame";
        ASSERT_EQ(rotationTimes.size(), poses.size());
        ASSERT_EQ(translations.size(), 3 * poses.size());
        ASSERT_EQ(rotations.size(), 4 * poses.size());
        for (std::size_t f = 0; f < poses.size(); ++f) {
            SCOPED_TRACE("frame " + std::to_string(f));
            EXPECT_NEAR(translationTimes[f], double(f) / fps, 1e-6);
            EXPECT_NEAR(rotationTimes[f], double(f) / fps, 1e-6);
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(translations[3 * f + std::size_t(c)], poses[f].position[c], 1e-4);
            }
            // glTF cameras look down their local -z; x, y, z, w order.
            const glm::dquat rotation(rotations[4 * f + 3], rotations[4 * f], rotations[4 * f + 1],
                                      rotations[4 * f + 2]);
            const glm::dvec3 looking = rotation * glm::dvec3(0.0, 0.0, -1.0);
            const glm::dvec3 direction = glm::normalize(poses[f].direction);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(looking[c], direction[c], 1e-4);
            const glm::dvec3 up = rotation * glm::dvec3(0.0, 1.0, 0.0);
            EXPECT_GT(up.y, 0.0) << "roll 0: the camera's up stays up";
        }
    }

    TempDir out;
};

TEST_F(ExportGltfCommand, GltfCameraFollowsTheSpline) {
    const auto file = out / "camera.gltf";
    const CommandResult result = runFlypath({"export-gltf", path, "-o", file, "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    expectCameraMatchesThePath(loadWrittenGltf(file), 5.0,
                               1.0);  // the small scene's render section
    EXPECT_EQ(folderEntries(out.path()), std::vector<std::string>{"camera.gltf"});
}

TEST_F(ExportGltfCommand, GlbCameraAtAnotherRate) {
    const auto file = out / "camera.glb";
    const CommandResult result =
        runFlypath({"export-gltf", path, "-o", file, "--fps", "12", "--seconds", "2", "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    expectCameraMatchesThePath(loadWrittenGltf(file), 12.0, 2.0);
}

TEST_F(ExportGltfCommand, WithModelLoadsBackAsAScene) {
    for (const std::string name : {"scene.glb", "scene.gltf"}) {
        SCOPED_TRACE(name);
        const auto file = out / name;
        const CommandResult result =
            runFlypath({"export-gltf", path, "-o", file, "--with-model", "--quiet"});
        ASSERT_EQ(result.exitCode, 0) << describe(result);
        expectCameraMatchesThePath(loadWrittenGltf(file), 5.0, 1.0);
        const auto model = loadGltf(file);
        ASSERT_TRUE(model) << model.error().message;
        std::size_t triangles = 0;
        for (const auto& mesh : model->meshes) triangles += mesh.triangles.size();
        EXPECT_GT(triangles, 1000u) << "the wreck's triangles";
    }
}

// A statue at UTM coordinates placed on the ground by a scene file that plans in a fraction of a
// second: its path.json records the origin, and --model-frame puts the camera back at it.
TEST_F(ExportGltfCommand, ModelFramePutsTheCameraAtTheOriginPlusItsPosition) {
    const testing::StatueMesh statue = testing::statueMesh();
    const auto model = out / "statue.ply";
    testing::writeStatuePly(model, statue, testing::filePositions(statue, testing::kUtmOffset));
    const nlohmann::json scene = tinySceneFor(model);
    writeText(out / "statue.json", scene.dump());
    const auto planned = planInto(out / "statue.json", out.path());
    ASSERT_FALSE(planned.empty());
    const auto plan = readPathFile(planned);
    ASSERT_TRUE(plan) << plan.error().message;
    ASSERT_TRUE(plan->origin);
    EXPECT_LT(glm::length(*plan->origin - testing::kUtmOffset), 0.5);

    const auto file = out / "camera.gltf";
    const CommandResult result =
        runFlypath({"export-gltf", planned, "-o", file, "--model-frame", "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << describe(result);
    const nlohmann::json gltf = readJson(file);
    const auto& roots = gltf["scenes"][0]["nodes"];
    ASSERT_EQ(roots.size(), 1u);
    const nlohmann::json& root = gltf["nodes"][roots[0].get<std::size_t>()];
    EXPECT_EQ(root["name"], "model frame");
    EXPECT_EQ(root["children"], nlohmann::json::array({0}));
    for (int k = 0; k < 3; ++k) {
        // The root's translation is the origin itself, in double.
        EXPECT_EQ(root["translation"][k].get<double>(), (*plan->origin)[k]);
        const double camera =
            root["translation"][k].get<double>() + gltf["nodes"][0]["translation"][k].get<double>();
        EXPECT_NEAR(camera, (*plan->origin)[k] + plan->keyframes[0].pose.position[k], 1e-4);
    }
    // A scene that keeps its positions has no model frame to go back to.
    expectBadInput(
        runFlypath({"export-gltf", path, "-o", out / "other.gltf", "--model-frame", "--quiet"}),
        "--model-frame");
}

TEST_F(ExportGltfCommand, BadInput) {
    expectBadInput(runFlypath({"export-gltf", path, "-o", out / "camera.obj", "--quiet"}),
                   "camera.obj");
    expectBadInput(runFlypath({"export-gltf", path, "-o", out / "camera", "--quiet"}), "camera");
    expectBadInput(
        runFlypath({"export-gltf", path, "-o", out / "missing" / "camera.gltf", "--quiet"}),
        "camera.gltf");
    expectBadInput(runFlypath({"export-gltf", path, "-o", "/proc/flypath_camera.gltf", "--quiet"}),
                   "/proc/flypath_camera.gltf");
    expectBadInput(
        runFlypath({"export-gltf", out / "nothere.json", "-o", out / "camera.gltf", "--quiet"}),
        "nothere.json");
    expectBadInput(
        runFlypath({"export-gltf", path, "-o", out / "camera.gltf", "--size", "wide", "--quiet"}),
        "--size");
    EXPECT_TRUE(folderEntries(out.path()).empty());
}

}  // namespace
}  // namespace flypath
