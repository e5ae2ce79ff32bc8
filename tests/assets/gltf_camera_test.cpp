// The camera animation written as glTF: the camera's projection, one LINEAR key per pose at
// f / fps, translations at the poses and rotations that turn the glTF camera (looking down -z)
// into each pose's view, read back with tinygltf; the subject embedded on request, with its
// materials, textures and uvs (read back by flypath's loader, and by Blender where it is
// installed); bad names.
#include "flypath/assets/gltf_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/gtc/quaternion.hpp>
#include <sstream>

#include "flypath/assets/gltf_loader.h"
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

// Two textured quads: one MASK material with metallic-roughness and a strong emissive texture,
// one BLEND and unlit, sharing the checker texture; and a third quad without a material.
Model texturedQuads() {
    Model model;
    Texture checker;
    checker.width = 4;
    checker.height = 2;
    for (int i = 0; i < 8; ++i) {
        const std::uint8_t on = (i + i / 4) % 2 ? 230 : 20;
        for (std::uint8_t c : {on, std::uint8_t(255 - on), std::uint8_t(40 * i), on})
            checker.rgba.push_back(c);
    }
    Texture glow = checker;
    glow.width = 2;
    glow.height = 4;
    model.textures = {checker, glow};
    Material masked;
    masked.baseColorFactor = {0.9f, 0.6f, 0.3f, 1.0f};
    masked.baseColorTexture = 0;
    masked.metallicFactor = 0.25f;
    masked.roughnessFactor = 0.375f;
    masked.emissiveFactor = {0.5f, 1.0f, 2.0f};
    masked.emissiveTexture = 1;
    masked.alphaMode = AlphaMode::Mask;
    masked.alphaCutoff = 0.3f;
    Material blended;
    blended.baseColorFactor = {0.2f, 0.4f, 0.6f, 0.5f};
    blended.baseColorTexture = 0;
    blended.alphaMode = AlphaMode::Blend;
    blended.unlit = true;
    model.materials = {masked, blended};
    for (int q = 0; q < 3; ++q) {
        TriangleMesh mesh;
        const float x = 2.0f * float(q);
        mesh.positions = {{x, 0, 0}, {x + 1, 0, 0}, {x + 1, 1, 0}, {x, 1, 0}};
        mesh.normals.assign(4, {0, 0, 1});
        mesh.uvs = {{0, 1}, {1.5f, 1}, {1.5f, -0.25f}, {0, -0.25f}};
        mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
        mesh.material = q < 2 ? q : -1;
        model.meshes.push_back(mesh);
    }
    return model;
}

TEST(CameraGltf, KeepsMaterialsTexturesAndUvs) {
    const Model source = texturedQuads();
    for (const std::string name : {"scene.glb", "scene.gltf"}) {
        SCOPED_TRACE(name);
        const testing::TempDir dir;
        const Status written = writeCameraGltf(dir / name, sampleAnimation(), &source);
        ASSERT_TRUE(written.ok()) << written.error().message;
        const tinygltf::Model raw = testing::loadWrittenGltf(dir / name);
        EXPECT_EQ(raw.images.size(), 2u) << "one image a texture, however many materials use it";
        for (const tinygltf::Image& image : raw.images) {
            EXPECT_EQ(image.mimeType, "image/png");
            EXPECT_GE(image.bufferView, 0) << "embedded";
        }
        const Expected<Model> back = loadGltf(dir / name);
        ASSERT_TRUE(back) << back.error().message;
        EXPECT_TRUE(back->warnings.empty()) << back->warnings.front();
        ASSERT_EQ(back->meshes.size(), 3u);
        ASSERT_EQ(back->materials.size(), 3u);
        ASSERT_EQ(back->textures.size(), 2u);
        for (std::size_t q = 0; q < 3; ++q) {
            const TriangleMesh& mesh = back->meshes[q];
            EXPECT_EQ(mesh.uvs, source.meshes[q].uvs);
            ASSERT_EQ(mesh.material, int(q));
        }
        const Material& masked = back->materials[0];
        EXPECT_EQ(masked.baseColorFactor, source.materials[0].baseColorFactor);
        EXPECT_EQ(masked.metallicFactor, 0.25f);
        EXPECT_EQ(masked.roughnessFactor, 0.375f);
        EXPECT_EQ(masked.emissiveFactor, glm::vec3(0.5f, 1.0f, 2.0f));
        EXPECT_EQ(masked.alphaMode, AlphaMode::Mask);
        EXPECT_EQ(masked.alphaCutoff, 0.3f);
        EXPECT_FALSE(masked.unlit);
        const Material& blended = back->materials[1];
        EXPECT_EQ(blended.alphaMode, AlphaMode::Blend);
        EXPECT_TRUE(blended.unlit);
        EXPECT_EQ(blended.baseColorTexture, masked.baseColorTexture);
        EXPECT_EQ(back->materials[2].baseColorTexture, -1);
        EXPECT_EQ(back->materials[2].alphaMode, AlphaMode::Opaque);
        for (auto [from, to] :
             {std::pair{0, masked.baseColorTexture}, std::pair{1, masked.emissiveTexture}}) {
            ASSERT_GE(to, 0);
            const Texture& texture = back->textures[std::size_t(to)];
            const Texture& original = source.textures[std::size_t(from)];
            EXPECT_EQ(texture.width, original.width);
            EXPECT_EQ(texture.height, original.height);
            EXPECT_EQ(texture.rgba, original.rgba) << "the same texels";
        }
    }
}

// What Blender's glTF importer made of a file: "image NAME WxH" for each image and "uses NAME"
// for each material's image texture node, one a line, from a headless run.
std::string blenderImport(const std::filesystem::path& file, const std::filesystem::path& dir) {
    const std::filesystem::path script = dir / "import.py";
    std::FILE* out = std::fopen(script.c_str(), "w");
    EXPECT_NE(out, nullptr);
    // Debian's Blender predates numpy 1.24, which removed numpy.bool that its importer uses.
    const std::string text =
        "import sys, numpy\n"
        "numpy.bool = bool\n"
        "import bpy\n"
        "bpy.ops.wm.read_factory_settings(use_empty=True)\n"
        "bpy.ops.import_scene.gltf(filepath=sys.argv[-1])\n"
        "for image in bpy.data.images:\n"
        "    print('image %s %dx%d' % (image.name, image.size[0], image.size[1]))\n"
        "for material in bpy.data.materials:\n"
        "    for node in (material.node_tree.nodes if material.node_tree else []):\n"
        "        if node.type == 'TEX_IMAGE' and node.image:\n"
        "            print('uses %s' % node.image.name)\n";
    std::fputs(text.c_str(), out);
    std::fclose(out);
    const std::filesystem::path log = dir / "blender.log";
    const std::string command = "blender -b --factory-startup --python-exit-code 1 --python '" +
                                script.string() + "' -- '" + file.string() + "' > '" +
                                log.string() + "' 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::FILE* in = std::fopen(log.c_str(), "r");
    std::string printed;
    if (in) {
        char buffer[4096];
        for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, in)) > 0;)
            printed.append(buffer, n);
        std::fclose(in);
    }
    return printed;
}

TEST(CameraGltf, BlenderImportsTheTextures) {
    if (std::system("command -v blender > /dev/null 2>&1") != 0) {
        GTEST_SKIP() << "blender is not installed";
    }
    // Debian's Blender runs the system's Python (/usr/bin/python3), whose numpy its glTF importer
    // needs.
    if (std::system("/usr/bin/python3 -c 'import numpy' > /dev/null 2>&1") != 0) {
        GTEST_SKIP() << "blender's glTF importer needs numpy (Debian's python3-numpy)";
    }
    const std::filesystem::path box =
        "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
    if (!std::filesystem::exists(box)) GTEST_SKIP() << box << " is not installed";
    const Expected<Model> model = loadGltf(box);
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->textures.size(), 1u);
    const testing::TempDir dir;
    ASSERT_TRUE(writeCameraGltf(dir / "box.glb", sampleAnimation(), &*model).ok());
    const std::string printed = blenderImport(dir / "box.glb", dir.path());
    std::istringstream lines(printed);
    std::string imageName, sizeSeen;
    bool used = false;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("image ", 0) == 0) {
            imageName = line.substr(6, line.rfind(' ') - 6);
            sizeSeen = line.substr(line.rfind(' ') + 1);
        }
    }
    const std::string expected =
        std::to_string(model->textures[0].width) + "x" + std::to_string(model->textures[0].height);
    EXPECT_EQ(sizeSeen, expected) << printed;
    used = !imageName.empty() && printed.find("uses " + imageName) != std::string::npos;
    EXPECT_TRUE(used) << "a material uses the image\n" << printed;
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
