#include "flypath/core/tone_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "flypath/core/image.h"

namespace flypath {
namespace {

glm::vec3 grey(float v) { return glm::vec3(v); }

// Values of the Khronos reference formula, worked by hand: below 0.08 a grey g is 6.25 g^2 (the
// offset is g - 6.25 g^2), between 0.08 and 0.8 it is g - 0.04, and above, the peak p = g - 0.04
// becomes 1 - 0.24^2 / (p + 0.24 - 0.76).
TEST(ToneMapping, PbrNeutralMatchesTheKhronosReference) {
    EXPECT_NEAR(pbrNeutral(grey(0.04f)).r, 0.01f, 1e-6f);
    EXPECT_NEAR(pbrNeutral(grey(0.5f)).g, 0.46f, 1e-6f);
    EXPECT_NEAR(pbrNeutral(grey(0.8f)).b, 0.76f, 1e-6f);  // where the compression starts
    EXPECT_NEAR(pbrNeutral(grey(1.0f)).r, 1.0f - 0.0576f / 0.44f, 1e-6f);
    EXPECT_NEAR(pbrNeutral(grey(10.0f)).r, 1.0f - 0.0576f / 9.44f, 1e-6f);
    // A colour: the peak compressed as a grey's, then a 0.15-strength fade towards it.
    const glm::vec3 c = pbrNeutral({1.0f, 0.5f, 0.25f});
    EXPECT_NEAR(c.r, 0.869091f, 1e-5f);
    EXPECT_NEAR(c.g, 0.422529f, 1e-5f);
    EXPECT_NEAR(c.b, 0.199248f, 1e-5f);
}

TEST(ToneMapping, IsMonotoneAndNeverClips) {
    float previous = -1.0f;
    for (float v = 0.0f; v < 1000.0f; v = v < 1.0f ? v + 1.0f / 512.0f : v * 1.01f) {
        const float mapped = pbrNeutral(grey(v)).r;
        ASSERT_GE(mapped, previous) << v;
        ASSERT_LT(mapped, 1.0f) << v;
        previous = mapped;
    }
    // Brighter light stays distinguishable in 8 bits well past where the plain encoding clips.
    EXPECT_LT(linearToSrgb8(pbrNeutral(grey(2.0f)).r), linearToSrgb8(pbrNeutral(grey(4.0f)).r));
    EXPECT_LT(linearToSrgb8(pbrNeutral(grey(4.0f)).r), 255);
}

TEST(ToneMapping, KeepsTheDarkAndMidRangeAsItIs) {
    // Slope 1 from the toe to the compression: contrast in the mid range is untouched.
    for (float v = 0.08f; v < 0.8f; v += 0.01f) {
        EXPECT_NEAR(pbrNeutral(grey(v)).r, v - 0.04f, 1e-6f) << v;
    }
    // Hue is kept below the compression: channel differences are exactly the input's.
    const glm::vec3 c = pbrNeutral({0.6f, 0.3f, 0.2f});
    EXPECT_NEAR(c.r - c.g, 0.3f, 1e-6f);
    EXPECT_NEAR(c.g - c.b, 0.1f, 1e-6f);
    EXPECT_EQ(pbrNeutral(grey(0.0f)), grey(0.0f));
    EXPECT_EQ(pbrNeutral(grey(-1.0f)), grey(0.0f));
    EXPECT_EQ(pbrNeutral(grey(NAN)), grey(0.0f));
}

TEST(ToneMapping, TheInverseGivesBackWhatWasShown) {
    // Display colours over the whole range, dark, saturated and near white: through the inverse
    // and the curve they come back to within float rounding.
    for (const glm::vec3 shown : {glm::vec3(0.0f), glm::vec3(0.01f, 0.2f, 0.5f),
                                  glm::vec3(0.305f, 0.102f, 0.045f), glm::vec3(0.5f, 0.5f, 0.3f),
                                  glm::vec3(0.9f, 0.3f, 0.1f), glm::vec3(0.98f, 0.95f, 0.9f)}) {
        const glm::vec3 back = pbrNeutral(pbrNeutralInverse(shown));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], shown[c], 2e-4f) << c;
    }
    EXPECT_EQ(inverseToneMap(ToneMapping::None, glm::vec3(0.3f)), glm::vec3(0.3f));
}

TEST(ToneMapping, NoneLeavesPixelsAndAlphaAsTheyAre) {
    std::vector<float> rgba = {2.0f, 0.5f, 0.1f, 1.0f, 0.3f, 0.3f, 0.3f, 0.5f};
    const std::vector<float> before = rgba;
    toneMapPixels(ToneMapping::None, rgba.data(), 0, 2);
    EXPECT_EQ(rgba, before);
    toneMapPixels(ToneMapping::PbrNeutral, rgba.data(), 0, 2);
    const glm::vec3 first = pbrNeutral({2.0f, 0.5f, 0.1f});
    EXPECT_EQ(rgba[0], first.r);
    EXPECT_EQ(rgba[2], first.b);
    EXPECT_EQ(rgba[3], 1.0f);
    EXPECT_NEAR(rgba[4], 0.26f, 1e-6f);
    EXPECT_EQ(rgba[7], 0.5f);
}

}  // namespace
}  // namespace flypath
