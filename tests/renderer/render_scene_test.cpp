// Analytic renders: scenes whose answer is known.
#include "flypath/renderer/render_scene.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <glm/gtc/constants.hpp>

#include "support/render_support.h"

namespace flypath {
namespace {

// High above the studio floor, so that the floor (at y = 0, finite) never shows.
constexpr double kAltitude = 500.0;

// A w x h quad in the plane z = zPlane, centred on (cx, cy), facing +z.
TriangleMesh quad(double cx, double cy, double zPlane, double w, double h) {
    TriangleMesh mesh;
    const float x0 = float(cx - w / 2), x1 = float(cx + w / 2), y0 = float(cy - h / 2),
                y1 = float(cy + h / 2), z = float(zPlane);
    mesh.positions = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
    mesh.normals.assign(4, glm::vec3(0, 0, 1));
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    return mesh;
}

using testing::uvSphere;

RenderScene studioScene(TriangleMesh mesh) {
    Model model;
    model.meshes.push_back(std::move(mesh));
    SceneSettings settings;
    settings.environment = EnvironmentType::Studio;
    auto scene = RenderScene::fromModel(std::move(model), settings);
    EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().message);
    return std::move(scene).value();
}

CameraPose lookingDownMinusZ(double fovDeg) {
    CameraPose pose;
    pose.position = {0.0, kAltitude, 0.0};
    pose.direction = {0.0, 0.0, -1.0};
    pose.fovDeg = fovDeg;
    return pose;
}

TEST(RenderScene, QuadAtKnownDistanceHasExactDepthNormalAndMask) {
    const double distance = 10.0;
    // A 4 x 3 quad centred on the view axis.
    RenderScene scene = studioScene(quad(0.0, kAltitude, -distance, 4.0, 3.0));
    RenderOptions options;
    options.width = 320;
    options.height = 240;
    options.shade = false;
    ImageBuffers image;
    const CameraPose pose = lookingDownMinusZ(60.0);
    scene.render(pose, options, image);

    // Predicted rectangle: focal length in pixels f = (H/2) / tan(fov/2).
    const double f = (options.height / 2.0) / std::tan(glm::radians(30.0));
    const double halfW = f * 2.0 / distance, halfH = f * 1.5 / distance;
    const double left = options.width / 2.0 - halfW, right = options.width / 2.0 + halfW;
    const double top = options.height / 2.0 - halfH, bottom = options.height / 2.0 + halfH;
    int minX = options.width, maxX = -1, minY = options.height, maxY = -1;
    for (int y = 0; y < options.height; ++y) {
        for (int x = 0; x < options.width; ++x) {
            const std::size_t i = std::size_t(y) * options.width + x;
            if (image.id[i] != kIdSubject) {
                EXPECT_TRUE(std::isinf(image.depth[i]));
                continue;
            }
            minX = std::min(minX, x);
            maxX = std::max(maxX, x);
            minY = std::min(minY, y);
            maxY = std::max(maxY, y);
            // Depth is the distance along the ray: distance / cos(angle to the axis).
            const double ex = (x + 0.5 - options.width / 2.0) / f;
            const double ey = (y + 0.5 - options.height / 2.0) / f;
            const double expected = distance * std::sqrt(1.0 + ex * ex + ey * ey);
            EXPECT_NEAR(image.depth[i], expected, 1e-4 * expected);
            EXPECT_NEAR(image.normal[3 * i + 0], 0.0, 1e-6);
            EXPECT_NEAR(image.normal[3 * i + 1], 0.0, 1e-6);
            EXPECT_NEAR(image.normal[3 * i + 2], 1.0, 1e-6);
        }
    }
    EXPECT_NEAR(minX, left, 1.0);
    EXPECT_NEAR(maxX + 1, right, 1.0);
    EXPECT_NEAR(minY, top, 1.0);
    EXPECT_NEAR(maxY + 1, bottom, 1.0);
}

TEST(RenderScene, SphereSilhouetteAreaMatchesTheory) {
    const double distance = 20.0, radius = 3.0;
    RenderScene scene = studioScene(uvSphere({0.0, kAltitude, -distance}, radius, 256, 512));
    RenderOptions options;
    options.width = 400;
    options.height = 400;
    options.shade = false;
    ImageBuffers image;
    scene.render(lookingDownMinusZ(40.0), options, image);
    long covered = 0;
    for (auto id : image.id) covered += id == kIdSubject;
    // A sphere on the axis projects to a disc of radius f tan(asin(R/d)).
    const double f = (options.height / 2.0) / std::tan(glm::radians(20.0));
    const double discRadius = f * std::tan(std::asin(radius / distance));
    const double expected = glm::pi<double>() * discRadius * discRadius;
    EXPECT_NEAR(double(covered), expected, 0.01 * expected);
}

TEST(RenderScene, OutputDoesNotDependOnThreadCount) {
    RenderScene scene = studioScene(uvSphere({0.0, 1.0, 0.0}, 1.0, 32, 64));
    CameraPose pose = poseFromConfig({30.0, 5.0, 2.0, 15.0}, scene.settings().orbit, 50.0);
    RenderOptions options;
    options.width = 161;  // not a multiple of the tile size
    options.height = 97;
    options.spp = 4;
    ImageBuffers one, two;
    tbb::task_arena(1).execute([&] { scene.render(pose, options, one); });
    tbb::task_arena(2).execute([&] { scene.render(pose, options, two); });
    EXPECT_EQ(one.color, two.color);
    EXPECT_EQ(one.normal, two.normal);
    EXPECT_EQ(one.depth, two.depth);
    EXPECT_EQ(one.id, two.id);
    options.parallel = false;
    ImageBuffers serial;
    scene.render(pose, options, serial);
    EXPECT_EQ(one.color, serial.color);
}

TEST(RenderScene, ClearanceMeasuresDistanceAndDetectsInside) {
    RenderScene scene = studioScene(uvSphere({0.0, 10.0, 0.0}, 2.0, 64, 128));
    // 3 units from the sphere's surface, 13 above the floor.
    EXPECT_NEAR(scene.clearance({5.0, 10.0, 0.0}), 3.0, 0.15);
    EXPECT_LT(scene.clearance({0.0, 10.0, 0.0}), 0.0);   // inside
    EXPECT_LT(scene.clearance({20.0, -1.0, 0.0}), 0.0);  // under the floor
    EXPECT_NEAR(scene.groundHeight(3.0, 4.0), 0.0, 1e-9);
}

TEST(RenderScene, ShadedStudioViewIsLitAndOpaque) {
    RenderScene scene = studioScene(uvSphere({0.0, 1.0, 0.0}, 1.0, 32, 64));
    CameraPose pose = poseFromConfig({30.0, 6.0, 2.0, 10.0}, scene.settings().orbit, 50.0);
    RenderOptions options;
    options.width = 64;
    options.height = 48;
    ImageBuffers image;
    scene.render(pose, options, image);
    ASSERT_EQ(image.color.size(), image.pixelCount() * 4);
    double brightest = 0.0;
    for (std::size_t i = 0; i < image.pixelCount(); ++i) {
        EXPECT_EQ(image.color[4 * i + 3], 1.0f);
        if (image.id[i] == kIdSubject) brightest = std::max(brightest, double(image.color[4 * i]));
    }
    EXPECT_GT(brightest, 0.3);
}

}  // namespace
}  // namespace flypath
