#include "flypath/scoring/overlay.h"

#include <gtest/gtest.h>

#include <array>

#include "support/synthetic_view.h"

namespace flypath {
namespace {

using Rgb = std::array<int, 3>;

constexpr int kWidth = 300;   // thirds columns 100 and 200
constexpr int kHeight = 240;  // thirds rows 80 and 160
constexpr float kBackground = 0.01f;

const Rgb kThirdsLine{255, 230, 60};
const Rgb kBox{0, 255, 0};
const Rgb kBoxTop{255, 40, 200};

// A dark frame with a lit subject rectangle at x 120..179, y 40..139 whose left half faces the
// camera.
ImageBuffers sampleView(bool withColor = true) {
    ImageBuffers view = testing::blankView(kWidth, kHeight, kBackground);
    if (!withColor) view.color.clear();
    for (int y = 40; y < 140; ++y) {
        for (int x = 120; x < 180; ++x) {
            const std::size_t i = std::size_t(y) * kWidth + x;
            view.id[i] = kIdSubject;
            view.normal[3 * i + 2] = x < 150 ? 0.95f : 0.3f;
            if (withColor) {
                for (int c = 0; c < 3; ++c) view.color[4 * i + c] = 0.5f;
            }
        }
    }
    return view;
}

Rgb pixelAt(const std::vector<std::uint8_t>& rgb, int x, int y) {
    const std::size_t i = 3 * (std::size_t(y) * kWidth + x);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

class Overlay : public ::testing::Test {
protected:
    void SetUp() override {
        view = sampleView();
        scores = scoreView(view, settings);
        ASSERT_TRUE(scores.subjectSeen);
        ASSERT_EQ(scores.bbox.x, 120);
        ASSERT_EQ(scores.bbox.y, 40);
        const Rgb8Image overlay = drawOverlay(view, scores, settings);
        ASSERT_EQ(overlay.width, kWidth);
        ASSERT_EQ(overlay.height, kHeight);
        rgb = overlay.rgb;
        ASSERT_EQ(rgb.size(), std::size_t(kWidth) * kHeight * 3);
    }

    ScoringSettings settings;
    ImageBuffers view;
    ViewScores scores;
    std::vector<std::uint8_t> rgb;
};

TEST_F(Overlay, DrawsTheThirdsLines) {
    for (int x : {5, 250, 299}) {
        EXPECT_EQ(pixelAt(rgb, x, kHeight / 3), kThirdsLine) << x;
        EXPECT_EQ(pixelAt(rgb, x, 2 * kHeight / 3), kThirdsLine) << x;
    }
    for (int y : {0, 20, 150}) {
        EXPECT_EQ(pixelAt(rgb, kWidth / 3, y), kThirdsLine) << y;
        EXPECT_EQ(pixelAt(rgb, 2 * kWidth / 3, y), kThirdsLine) << y;
    }
    // Next to a line is the view itself.
    EXPECT_NE(pixelAt(rgb, 250, kHeight / 3 + 1), kThirdsLine);
    EXPECT_NE(pixelAt(rgb, 2 * kWidth / 3 + 1, 20), kThirdsLine);
}

TEST_F(Overlay, DrawsTheSubjectBoxWithAnEmphasizedTopEdge) {
    EXPECT_EQ(pixelAt(rgb, 120, 100), kBox);  // left
    EXPECT_EQ(pixelAt(rgb, 179, 100), kBox);  // right
    EXPECT_EQ(pixelAt(rgb, 160, 139), kBox);  // bottom
    EXPECT_EQ(pixelAt(rgb, 160, 40), kBoxTop);
    EXPECT_EQ(pixelAt(rgb, 160, 41), kBoxTop);
    EXPECT_NE(pixelAt(rgb, 160, 42), kBoxTop);
}

TEST_F(Overlay, ShowsTheViewInSrgbAndTintsCameraFacingSubjectPixels) {
    const int background = linearToSrgb8(kBackground);
    EXPECT_EQ(pixelAt(rgb, 250, 20), (Rgb{background, background, background}));
    const int lit = linearToSrgb8(0.5f);
    EXPECT_EQ(pixelAt(rgb, 165, 100), (Rgb{lit, lit, lit}));  // not facing: untouched
    const Rgb facing = pixelAt(rgb, 135, 100);
    EXPECT_GT(facing[2], facing[0] + 60);
    EXPECT_GT(facing[2], facing[1] + 30);
}

TEST_F(Overlay, WritesALegendInTheBottomLeftCorner) {
    int brightPixels = 0;
    for (int y = kHeight * 2 / 3 + 1; y < kHeight; ++y) {
        for (int x = 0; x < kWidth / 2; ++x) {
            const Rgb p = pixelAt(rgb, x, y);
            if (p[0] > 180 && p[1] > 180 && p[2] > 180) ++brightPixels;
        }
    }
    EXPECT_GT(brightPixels, 20);
}

TEST(OverlayWithoutColor, DrawsFromNormalsAndIds) {
    const ImageBuffers view = sampleView(/*withColor=*/false);
    const ScoringSettings settings;
    const ViewScores scores = scoreView(view, settings);
    const std::vector<std::uint8_t> rgb = drawOverlay(view, scores, settings).rgb;
    ASSERT_EQ(rgb.size(), std::size_t(kWidth) * kHeight * 3);
    const Rgb background = pixelAt(rgb, 250, 20);
    const Rgb subject = pixelAt(rgb, 165, 100);
    EXPECT_GT(subject[0] + subject[1] + subject[2], background[0] + background[1] + background[2]);
    EXPECT_EQ(pixelAt(rgb, 250, kHeight / 3), kThirdsLine);
    EXPECT_EQ(pixelAt(rgb, 120, 100), kBox);
}

TEST(OverlayWithoutSubject, DrawsNoBox) {
    ImageBuffers view = sampleView();
    std::fill(view.id.begin(), view.id.end(), kIdNothing);
    const ScoringSettings settings;
    const ViewScores scores = scoreView(view, settings);
    ASSERT_FALSE(scores.subjectSeen);
    const std::vector<std::uint8_t> rgb = drawOverlay(view, scores, settings).rgb;
    EXPECT_NE(pixelAt(rgb, 0, 0), kBox);
    EXPECT_NE(pixelAt(rgb, 0, 0), kBoxTop);
    EXPECT_EQ(pixelAt(rgb, 5, kHeight / 3), kThirdsLine);
}

TEST(OverlayOfAnEmptyView, IsEmpty) {
    const Rgb8Image overlay = drawOverlay(ImageBuffers{}, ViewScores{}, {});
    EXPECT_TRUE(overlay.empty());
    EXPECT_EQ(overlay.width, 0);
    EXPECT_EQ(overlay.height, 0);
}

}  // namespace
}  // namespace flypath
