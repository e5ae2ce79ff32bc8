// Scale-free environments (docs/own_model.md "Scale-free surroundings"): a model placed on the
// ground gets an orbit and surroundings in proportion to its size, so the same model in other
// units, seen from the same auto camera, renders the same picture.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "flypath/core/image.h"
#include "flypath/renderer/render_scene.h"
#include "support/auto_pose.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using testing::bunnyLikeModel;
using testing::modelSceneSettings;

// 8-bit sRGB, as the PNG a user would look at.
std::vector<int> srgb8(const ImageBuffers& image) {
    std::vector<int> out;
    for (std::size_t i = 0; i < image.pixelCount(); ++i) {
        for (int c = 0; c < 3; ++c) out.push_back(linearToSrgb8(image.color[4 * i + c]));
    }
    return out;
}

double psnr(const std::vector<int>& a, const std::vector<int>& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += double(a[i] - b[i]) * double(a[i] - b[i]);
    const double mse = sum / double(a.size());
    return mse == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

struct Still {
    SceneSettings settings;
    std::vector<int> pixels;
};

Still renderAt(double scale, const std::string& environment, double time) {
    Expected<RenderScene> scene =
        RenderScene::fromModel(bunnyLikeModel(scale), modelSceneSettings(environment));
    EXPECT_TRUE(scene) << scene.error().message;
    if (!scene) return {};
    EXPECT_TRUE(scene->setTime(time));
    const ImageBuffers image = testing::renderFromAutoPose(*scene, 192, 108);
    return {scene->settings(), srgb8(image)};
}

class ScaleFree : public ::testing::TestWithParam<std::string> {};

TEST_P(ScaleFree, AModelAtAHundredthAndAHundredTimesRendersAsAtItsOwnSize) {
    // At t = 2 s the seaweed has swayed and the bubbles have risen: their speeds scale too.
    const Still one = renderAt(1.0, GetParam(), 2.0);
    ASSERT_FALSE(one.pixels.empty());
    for (const double scale : {0.01, 100.0}) {
        SCOPED_TRACE(scale);
        const Still other = renderAt(scale, GetParam(), 2.0);
        ASSERT_EQ(other.pixels.size(), one.pixels.size());
        // The orbit and the camera ranges are the model's size times the same factors.
        EXPECT_NEAR(other.settings.orbit.radiusMin, scale * one.settings.orbit.radiusMin,
                    1e-4 * scale * one.settings.orbit.radiusMin);
        EXPECT_NEAR(other.settings.orbit.standoffMin, scale * one.settings.orbit.standoffMin,
                    1e-4 * scale * one.settings.orbit.standoffMin);
        EXPECT_NEAR(other.settings.camera.heightMax, scale * one.settings.camera.heightMax,
                    1e-4 * scale * std::abs(one.settings.camera.heightMax));
        EXPECT_NEAR(other.settings.orbit.minClearance, scale * one.settings.orbit.minClearance,
                    1e-4 * scale * one.settings.orbit.minClearance);
        EXPECT_GE(psnr(other.pixels, one.pixels), 35.0);
    }
}

INSTANTIATE_TEST_SUITE_P(Environments, ScaleFree, ::testing::Values("underwater", "studio"));

TEST(ScaleFree, TheBuiltInSceneKeepsItsScale) {
    // A scene file's subject (not placed on the ground) keeps the lengths as written.
    SceneSettings settings;
    settings.subjects[0].model = "generated.glb";
    Expected<RenderScene> scene = RenderScene::fromModel(bunnyLikeModel(10.0), settings);
    ASSERT_TRUE(scene);
    EXPECT_EQ(scene->environmentScale(), 1.0);
    EXPECT_EQ(scene->settings().orbit.radiusMin, 25.0);
    EXPECT_EQ(scene->settings().orbit.minClearance, 1.5);
}

}  // namespace
}  // namespace flypath
