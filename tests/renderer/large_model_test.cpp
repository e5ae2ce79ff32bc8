// A generated closed model of 1.02M triangles (bench/closed_model.h), past the size from which
// the scene is built as a large model (render_scene.cpp): the subject-only render
// (RenderOptions::subjectOnly, which projects the subject's fixed-size box hierarchy) still
// traces every subject pixel exactly as a full render, from the orbit, from close by with
// boxes crossing the camera plane, and from inside the model; and the scene renders the same
// bytes when built and rendered on 1 or 2 threads.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstddef>
#include <cstring>

#include "closed_model.h"
#include "embree_scene.h"
#include "flypath/assets/scene_file.h"
#include "flypath/core/camera.h"
#include "flypath/renderer/render_scene.h"
#include "support/render_support.h"

namespace flypath {
namespace {

// 200 x 160 quads subdivided twice: 1,024,000 triangles.
RenderScene buildScene() {
    auto scene = RenderScene::fromModel(
        closedModel(2, 200, 160), sceneForModel("closed_torus.glb", EnvironmentType::Underwater));
    EXPECT_TRUE(scene.ok()) << scene.error().message;
    return std::move(scene).value();
}

class LargeModel : public ::testing::Test {
protected:
    static void SetUpTestSuite() { scene_ = new RenderScene(buildScene()); }
    static void TearDownTestSuite() {
        delete scene_;
        scene_ = nullptr;
    }

    static testing::SubjectOnlyComparison compare(const CameraPose& pose, int width, int height) {
        return testing::compareSubjectOnly(*scene_, pose, width, height);
    }

    static RenderScene* scene_;
};
RenderScene* LargeModel::scene_ = nullptr;

TEST_F(LargeModel, SubjectPixelsMatchAFullRenderAllAroundTheOrbit) {
    EXPECT_EQ(scene_->stats().subjectTriangles, 1024000u);
    const SceneSettings& settings = scene_->settings();
    testing::SubjectOnlyComparison all;
    for (int k = 0; k < 8; ++k) {
        CameraConfig config;
        config.angleDeg = 45.0 * k + 10.0;
        config.radius = settings.orbit.radiusMin +
                        (k % 3) * 0.5 * (settings.orbit.radiusMax - settings.orbit.radiusMin);
        config.height = settings.camera.heightMin +
                        (k % 4) / 3.0 * (settings.camera.heightMax - settings.camera.heightMin);
        // Up to 24 degrees down: from the lowest heights of the orbit, which is fitted to
        // leave room for the whole torus, a steeper view passes in front of it.
        config.pitchDeg = settings.camera.pitchMinDeg + (k % 5) * 6.0;
        const testing::SubjectOnlyComparison view =
            compare(poseFromConfig(config, settings.orbit, settings.camera.fovDeg), 320, 240);
        EXPECT_GT(view.subject, 0u) << "view " << k;
        all += view;
    }
    testing::expectExactAndCheaper(all);
}

TEST_F(LargeModel, CamerasCloseByAndInsideStayExact) {
    const Bounds& bounds = scene_->subjectBounds();
    const glm::dvec3 centre(bounds.centre());
    const double radius = bounds.radius();
    // Poses around and through the model: in the hole of the torus, grazing its surface (boxes
    // cross the camera plane), inside the tube, and looking away.
    const glm::dvec3 positions[] = {
        centre,
        centre + glm::dvec3(0.0, 0.05 * radius, 0.0),
        centre + glm::dvec3(0.55 * radius, 0.1 * radius, 0.0),
        centre + glm::dvec3(0.0, 0.3 * radius, 0.6 * radius),
        centre + glm::dvec3(0.9 * radius, 0.0, 0.2 * radius),
        centre + glm::dvec3(0.6 * radius, 0.6 * radius, -0.3 * radius),
    };
    const glm::dvec3 directions[] = {
        {1.0, 0.0, 0.0}, {0.3, -0.2, 1.0}, {0.0, -0.1, 1.0}, {-1.0, 0.2, 0.1}, {0.0, -1.0, 0.05},
    };
    for (const glm::dvec3& position : positions) {
        for (const glm::dvec3& direction : directions) {
            CameraPose pose;
            pose.position = position;
            pose.direction = glm::normalize(direction);
            pose.fovDeg = 60.0;
            compare(pose, 131, 77);
        }
    }
}

// A 320x180 frame of 2 samples from the orbit's nearest, lowest corner.
ImageBuffers orbitFrame(const RenderScene& scene) {
    const SceneSettings& settings = scene.settings();
    CameraConfig config{30.0, settings.orbit.radiusMin, settings.camera.heightMin, 20.0};
    RenderOptions options;
    options.width = 320;
    options.height = 180;
    options.spp = 2;
    ImageBuffers frame;
    scene.render(poseFromConfig(config, settings.orbit, settings.camera.fovDeg), options, frame);
    return frame;
}

TEST(LargeModelBuild, FramesAreTheSameBytesOnOneAndTwoThreads) {
    ImageBuffers frames[2];
    for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        frames[threads - 1] = orbitFrame(buildScene());
    }
    EXPECT_EQ(frames[0].color, frames[1].color);
    EXPECT_EQ(frames[0].normal, frames[1].normal);
    EXPECT_EQ(frames[0].depth, frames[1].depth);
    EXPECT_EQ(frames[0].id, frames[1].id);
}

// The build for survey-sized scans (compact triangles, a Morton BVH), reached with this model by
// lowering its threshold: the same bytes on 1 and 2 threads, and the same subject pixels as the
// usual build but for a few ties.
TEST(LargeModelBuild, TheSurveySizedBuildIsDeterministicAndSeesTheSameSurface) {
    auto render = [](std::size_t hugeFrom, int threads) {
        const std::size_t before = hugeModelTriangles();
        hugeModelTriangles() = hugeFrom;
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        const RenderScene scene = buildScene();
        hugeModelTriangles() = before;
        return orbitFrame(scene);
    };
    const ImageBuffers one = render(500'000, 1), two = render(500'000, 2);
    EXPECT_EQ(one.color, two.color);
    EXPECT_EQ(one.depth, two.depth);
    EXPECT_EQ(one.id, two.id);
    const ImageBuffers usual = render(~std::size_t{0}, 2);
    ASSERT_EQ(usual.id.size(), one.id.size());
    std::size_t subject = 0, differing = 0;
    for (std::size_t i = 0; i < one.id.size(); ++i) {
        subject += usual.id[i] == kIdSubject;
        differing += (usual.id[i] == kIdSubject) != (one.id[i] == kIdSubject);
    }
    EXPECT_GT(subject, 1000u);
    EXPECT_LE(differing, subject / 1000);
}

}  // namespace
}  // namespace flypath
