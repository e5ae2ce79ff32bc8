// RenderOptions::subjectOnly traces only the packets the subject's triangles project onto; the
// subject's pixels (ids and normals) must be exactly those of a full render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>

#include "flypath/assets/scene_file.h"
#include "flypath/core/camera.h"
#include "flypath/core/settings.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/renderer/render_scene.h"
#include "support/test_support.h"

namespace flypath {
namespace {

class SubjectOnly : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        auto settings = loadSceneFile(testing::builtInScene());
        ASSERT_TRUE(settings.ok()) << settings.error().message;
        auto scene = loadRenderScene(settings.value());
        ASSERT_TRUE(scene.ok()) << scene.error().message;
        scene_ = new RenderScene(std::move(scene).value());
    }
    static void TearDownTestSuite() {
        delete scene_;
        scene_ = nullptr;
    }

    struct Counts {
        std::size_t subject = 0;  // subject pixels in the full render
        std::size_t traced = 0;   // pixels the masked render traced (anything but water)
    };
    // Renders the pose in full and subject-only and compares them pixel by pixel; also the ids
    // alone of the subject (castOnly, as the playback check renders) and the ids, depths and
    // normals a shaded render writes beside its colours (the unshaded renders trace a tile's
    // packets before they read the hits, the shaded one a packet at a time).
    static Counts compare(const CameraPose& pose, int width, int height) {
        RenderOptions full;
        full.width = width;
        full.height = height;
        full.shade = false;
        RenderOptions masked = full;
        masked.subjectOnly = true;
        RenderOptions idsOnly = masked;
        idsOnly.castOnly = true;
        RenderOptions shaded = full;
        shaded.shade = true;
        ImageBuffers a, b, ids, colour;
        scene_->render(pose, full, a);
        scene_->render(pose, masked, b);
        scene_->render(pose, idsOnly, ids);
        scene_->render(pose, shaded, colour);
        EXPECT_TRUE(ids.normal.empty());
        Counts counts;
        for (std::size_t i = 0; i < a.pixelCount(); ++i) {
            const bool subjectA = a.id[i] == kIdSubject, subjectB = b.id[i] == kIdSubject;
            EXPECT_EQ(subjectA, subjectB) << "pixel " << i;
            EXPECT_EQ(subjectA, ids.id[i] == kIdSubject) << "pixel " << i;
            EXPECT_EQ(a.id[i], colour.id[i]) << "pixel " << i;
            EXPECT_EQ(a.subject[i], colour.subject[i]) << "pixel " << i;
            EXPECT_EQ(a.subject[i], ids.subject[i]) << "pixel " << i;
            EXPECT_EQ(a.depth[i], colour.depth[i]) << "pixel " << i;
            for (int c = 0; c < 3; ++c) EXPECT_EQ(a.normal[3 * i + c], colour.normal[3 * i + c]);
            if (subjectA) {
                ++counts.subject;
                for (int c = 0; c < 3; ++c) EXPECT_EQ(a.normal[3 * i + c], b.normal[3 * i + c]);
                EXPECT_EQ(a.depth[i], b.depth[i]);
                EXPECT_EQ(a.depth[i], ids.depth[i]);
            }
            if (b.id[i] != kIdNothing) {
                ++counts.traced;
                // What was traced is what the full render saw.
                EXPECT_EQ(a.id[i], b.id[i]) << "pixel " << i;
            }
        }
        return counts;
    }

    static RenderScene* scene_;
};
RenderScene* SubjectOnly::scene_ = nullptr;

TEST_F(SubjectOnly, SubjectPixelsMatchAFullRenderAllAroundTheOrbit) {
    const SceneSettings& settings = scene_->settings();
    std::size_t subject = 0, traced = 0, total = 0;
    for (int k = 0; k < 12; ++k) {
        CameraConfig config;
        config.angleDeg = 30.0 * k;
        config.radius = settings.orbit.radiusMin +
                        (k % 3) * 0.5 * (settings.orbit.radiusMax - settings.orbit.radiusMin);
        config.height = settings.camera.heightMin + (k % 4) * 2.5;
        config.pitchDeg = settings.camera.pitchMinDeg + (k % 5) * 10.0;
        const Counts counts =
            compare(poseFromConfig(config, settings.orbit, settings.camera.fovDeg), 320, 240);
        EXPECT_GT(counts.subject, 0u) << "view " << k;
        subject += counts.subject;
        traced += counts.traced;
        total += 320 * 240;
    }
    // The point of it: far fewer rays than the whole image.
    EXPECT_LT(traced, total * 3 / 4);
    EXPECT_GE(traced, subject);
}

// The framing term's rectangle: the subject's box hierarchy projected, unclipped. It holds
// every subject pixel of a full render (and the wreck's debris the sand and rocks hide, so it
// is not compared with the pixels' box here; tests/pipeline/framing_test.cpp does that on a
// model with nothing hidden).
TEST_F(SubjectOnly, TheScreenRectHoldsTheSubjectAndFitsItClosely) {
    const SceneSettings& settings = scene_->settings();
    for (int k = 0; k < 12; ++k) {
        CameraConfig config;
        config.angleDeg = 30.0 * k;
        config.radius = settings.orbit.radiusMin + (k % 2) * 8.0;
        config.height = settings.camera.heightMin + (k % 4) * 2.5;
        config.pitchDeg = settings.camera.pitchMinDeg + (k % 5) * 10.0;
        const CameraPose pose = poseFromConfig(config, settings.orbit, settings.camera.fovDeg);
        RenderOptions options;
        options.width = 320;
        options.height = 180;
        options.shade = false;
        ImageBuffers view;
        scene_->render(pose, options, view);
        int x0 = options.width, y0 = options.height, x1 = -1, y1 = -1;
        for (int y = 0; y < view.height; ++y) {
            for (int x = 0; x < view.width; ++x) {
                if (view.id[std::size_t(y) * view.width + x] != kIdSubject) continue;
                x0 = std::min(x0, x);
                y0 = std::min(y0, y);
                x1 = std::max(x1, x);
                y1 = std::max(y1, y);
            }
        }
        ASSERT_GE(x1, 0) << "view " << k;
        const ScreenRect rect = scene_->subjectScreenRect(pose, options.width, options.height);
        ASSERT_TRUE(rect.bounded);
        EXPECT_LE(rect.x0, x0 + 0.5) << "view " << k;
        EXPECT_LE(rect.y0, y0 + 0.5) << "view " << k;
        EXPECT_GE(rect.x1, x1 + 0.5) << "view " << k;
        EXPECT_GE(rect.y1, y1 + 0.5) << "view " << k;
    }
    // Behind the camera: nothing; the camera inside the wreck's boxes: unbounded.
    CameraPose away = poseFromConfig({0.0, settings.orbit.radiusMin, 6.0, 0.0}, settings.orbit,
                                     settings.camera.fovDeg);
    away.direction = -away.direction;
    EXPECT_TRUE(scene_->subjectScreenRect(away, 320, 180).empty());
    CameraPose inside;
    inside.position = settings.orbit.centre;
    inside.direction = {1.0, 0.0, 0.0};
    EXPECT_FALSE(scene_->subjectScreenRect(inside, 320, 180).bounded);
}

TEST_F(SubjectOnly, OddImageSizesAndACameraInsideTheWreckStayExact) {
    const glm::dvec3 centre = scene_->settings().orbit.centre;
    // Close up, with part of the wreck behind the camera: everything is traced.
    CameraPose inside;
    inside.position = centre + glm::dvec3(1.0, 1.0, 0.5);
    inside.direction = glm::normalize(glm::dvec3(9.0, -1.0, 2.5));
    inside.fovDeg = 50.0;
    compare(inside, 97, 61);
    // Looking away from the wreck, up into open water: nothing to trace, nothing of it seen.
    CameraPose away;
    away.position = centre + glm::dvec3(0.0, 15.0, 40.0);
    away.direction = glm::normalize(glm::dvec3(0.0, 15.0, 40.0));
    away.fovDeg = 50.0;
    const Counts counts = compare(away, 83, 45);
    EXPECT_EQ(counts.subject, 0u);
    EXPECT_EQ(counts.traced, 0u);
}

}  // namespace
}  // namespace flypath
