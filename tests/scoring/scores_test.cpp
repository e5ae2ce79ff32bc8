#include "flypath/scoring/scores.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "flypath/assets/image_io.h"
#include "support/synthetic_view.h"

namespace flypath {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;

struct Rect {
    int x, y, width, height;
};

// A view with nothing in it: ids 0, normals facing away from the threshold (z = 0.5), black.
ImageBuffers emptyView(int width = kWidth, int height = kHeight) {
    return testing::blankView(width, height, 0.0f, 0.5f);
}

// A box as {x, y, width, height}, to compare in one expectation.
std::array<int, 4> boxValues(const PixelBox& box) { return {box.x, box.y, box.width, box.height}; }

void setPixel(ImageBuffers& view, int x, int y, std::uint8_t id, float normalZ) {
    const std::size_t i = std::size_t(y) * view.width + x;
    view.id[i] = id;
    view.normal[3 * i + 2] = normalZ;
}

void setColor(ImageBuffers& view, int x, int y, float r, float g, float b) {
    const std::size_t i = std::size_t(y) * view.width + x;
    view.color[4 * i] = r;
    view.color[4 * i + 1] = g;
    view.color[4 * i + 2] = b;
}

void fillIds(ImageBuffers& view, Rect rect, std::uint8_t id, float normalZ = 0.5f) {
    for (int y = rect.y; y < rect.y + rect.height; ++y) {
        for (int x = rect.x; x < rect.x + rect.width; ++x) setPixel(view, x, y, id, normalZ);
    }
}

void fillColor(ImageBuffers& view, Rect rect, float r, float g, float b) {
    for (int y = rect.y; y < rect.y + rect.height; ++y) {
        for (int x = rect.x; x < rect.x + rect.width; ++x) setColor(view, x, y, r, g, b);
    }
}

ScoringSettings withDetector(Detector detector) {
    ScoringSettings settings;
    settings.detector = detector;
    return settings;
}

TEST(Scores, TopOnTheUpperThirdsLineScoresZero) {
    ImageBuffers view = emptyView();
    fillIds(view, {100, kHeight / 3, 50, 60}, kIdSubject);
    const ViewScores scores = scoreView(view, {});
    EXPECT_TRUE(scores.subjectSeen);
    EXPECT_EQ(scores.bbox.y, 80);
    EXPECT_NEAR(scores.thirdsError, 0.0, 1e-12);
}

TEST(Scores, TopAtRowZeroScoresOneThird) {
    ImageBuffers view = emptyView();
    fillIds(view, {100, 0, 50, 60}, kIdSubject);
    const ViewScores scores = scoreView(view, {});
    EXPECT_NEAR(scores.thirdsError, 1.0 / 3.0, 1e-12);
}

TEST(Scores, TopBelowTheLineCountsRowsFromTheTop) {
    ImageBuffers view = emptyView();
    fillIds(view, {10, 200, 20, 20}, kIdSubject);
    const ViewScores scores = scoreView(view, {});
    EXPECT_NEAR(scores.thirdsError, 200.0 / 240.0 - 1.0 / 3.0, 1e-12);
}

TEST(Scores, EmptyFrameHasNoSubject) {
    for (Detector detector : {Detector::Mask, Detector::Contour}) {
        const ViewScores scores = scoreView(emptyView(), withDetector(detector));
        EXPECT_FALSE(scores.subjectSeen);
        EXPECT_EQ(scores.thirdsError, 1.0);
        EXPECT_EQ(scores.normalsFraction, 0.0);
        EXPECT_EQ(scores.weight, 0.0);
        EXPECT_EQ(scores.subjectPixels, 0);
        EXPECT_EQ(boxValues(scores.bbox), (std::array<int, 4>{0, 0, 0, 0}));
    }
}

TEST(Scores, BuffersOfTheWrongSizeScoreAsEmpty) {
    ImageBuffers view;
    view.width = 10;
    view.height = 10;
    const ViewScores scores = scoreView(view, {});
    EXPECT_FALSE(scores.subjectSeen);
    EXPECT_EQ(scores.thirdsError, 1.0);
    EXPECT_EQ(scoreView(ImageBuffers{}, {}).weight, 0.0);
}

TEST(Scores, MaskBoxIsTheExactBoundsOfSubjectPixels) {
    ImageBuffers view = emptyView();
    fillIds(view, {37, 50, 100, 60}, kIdSubject);
    setPixel(view, 300, 3, kIdSubject, 0.5f);  // one stray subject pixel widens the box
    fillIds(view, {0, 0, 30, 30}, kIdRocks);   // other objects do not
    const ViewScores scores = scoreView(view, {});
    EXPECT_EQ(boxValues(scores.bbox), (std::array<int, 4>{37, 3, 300 - 37 + 1, 109 - 3 + 1}));
    EXPECT_EQ(scores.subjectPixels, 100 * 60 + 1);
}

TEST(Scores, NormalsFractionCountsFacingSubjectPixelsOverTheWholeFrame) {
    ImageBuffers view = emptyView();
    const Rect subject{40, 60, 100, 20};  // 2000 subject pixels
    fillIds(view, subject, kIdSubject, 0.5f);
    int facing = 0;
    for (int y = subject.y; y < subject.y + subject.height && facing < 1234; ++y) {
        for (int x = subject.x; x < subject.x + subject.width && facing < 1234; ++x, ++facing) {
            setPixel(view, x, y, kIdSubject, 0.9f);
        }
    }
    // Camera-facing pixels of other objects are not the subject's.
    fillIds(view, {200, 150, 50, 50}, kIdSeafloor, 0.95f);
    fillIds(view, {0, 200, 10, 10}, kIdNothing, 1.0f);
    const ViewScores scores = scoreView(view, {});
    EXPECT_EQ(scores.subjectPixels, 2000);
    EXPECT_DOUBLE_EQ(scores.normalsFraction, 1234.0 / (kWidth * kHeight));
}

TEST(Scores, NormalThresholdIsStrictAndConfigurable) {
    ImageBuffers view = emptyView();
    fillIds(view, {0, 0, 10, 10}, kIdSubject, 0.7f);
    fillIds(view, {20, 0, 10, 10}, kIdSubject, 0.71f);
    ScoringSettings settings;
    EXPECT_DOUBLE_EQ(scoreView(view, settings).normalsFraction, 100.0 / (kWidth * kHeight));
    settings.normalThreshold = 0.2;
    EXPECT_DOUBLE_EQ(scoreView(view, settings).normalsFraction, 200.0 / (kWidth * kHeight));
}

TEST(Scores, WeightIsOneMinusThirdsErrorPlusNormalsFraction) {
    ImageBuffers view = emptyView();
    fillIds(view, {50, 30, 120, 90}, kIdSubject, 0.8f);
    const ViewScores scores = scoreView(view, {});
    const double thirds = std::abs(30.0 / 240.0 - 1.0 / 3.0);
    const double normals = 120.0 * 90.0 / (kWidth * kHeight);
    EXPECT_NEAR(scores.thirdsError, thirds, 1e-12);
    EXPECT_NEAR(scores.normalsFraction, normals, 1e-12);
    EXPECT_NEAR(scores.weight, (1.0 - thirds) + normals, 1e-12);
    EXPECT_EQ(scores.weight, (1.0 - scores.thirdsError) + scores.normalsFraction);
}

TEST(Scores, ContourPicksTheLargerOfTwoBlobs) {
    ImageBuffers view = emptyView();
    fillColor(view, {10, 10, 30, 30}, 1.0f, 1.0f, 1.0f);
    const Rect large{150, 120, 90, 50};
    fillColor(view, large, 1.0f, 1.0f, 1.0f);
    fillColor(view, {280, 20, 20, 20}, 1.0f, 1.0f, 1.0f);
    const ViewScores scores = scoreView(view, withDetector(Detector::Contour));
    ASSERT_TRUE(scores.subjectSeen);
    // The 5x5 blur spreads a bright edge by one pixel above the threshold.
    EXPECT_NEAR(scores.bbox.x, large.x, 2);
    EXPECT_NEAR(scores.bbox.y, large.y, 2);
    EXPECT_NEAR(scores.bbox.width, large.width, 3);
    EXPECT_NEAR(scores.bbox.height, large.height, 3);
    EXPECT_NEAR(scores.thirdsError, std::abs(scores.bbox.y / 240.0 - 1.0 / 3.0), 1e-12);
}

TEST(Scores, ContourWithNothingBrightSeesNoSubjectButStillCountsIds) {
    ImageBuffers view = emptyView();
    fillIds(view, {10, 10, 40, 40}, kIdSubject, 0.9f);
    fillColor(view, {10, 10, 40, 40}, 0.01f, 0.01f, 0.01f);
    const ViewScores scores = scoreView(view, withDetector(Detector::Contour));
    EXPECT_FALSE(scores.subjectSeen);
    EXPECT_EQ(scores.thirdsError, 1.0);
    EXPECT_EQ(scores.subjectPixels, 1600);
    EXPECT_DOUBLE_EQ(scores.normalsFraction, 1600.0 / (kWidth * kHeight));
    EXPECT_DOUBLE_EQ(scores.weight, scores.normalsFraction);
}

TEST(Scores, ContourWithoutAColourBufferSeesNoSubject) {
    ImageBuffers view = emptyView();
    view.color.clear();
    fillIds(view, {10, 10, 40, 40}, kIdSubject);
    const ViewScores scores = scoreView(view, withDetector(Detector::Contour));
    EXPECT_FALSE(scores.subjectSeen);
    EXPECT_EQ(scores.subjectPixels, 1600);
}

TEST(Scores, ContourAndMaskAgreeOnACleanImage) {
    ImageBuffers view = emptyView();
    fillColor(view, {0, 0, kWidth, kHeight}, 0.02f, 0.025f, 0.03f);
    // A bright ellipse: a shape whose box is not trivially its pixels.
    const double cx = 170.5, cy = 130.0, rx = 80.0, ry = 45.0;
    for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
            const double u = (x - cx) / rx, v = (y - cy) / ry;
            if (u * u + v * v <= 1.0) {
                setPixel(view, x, y, kIdSubject, 0.8f);
                setColor(view, x, y, 0.7f, 0.6f, 0.5f);
            }
        }
    }
    const ViewScores mask = scoreView(view, withDetector(Detector::Mask));
    const ViewScores contour = scoreView(view, withDetector(Detector::Contour));
    ASSERT_TRUE(mask.subjectSeen);
    ASSERT_TRUE(contour.subjectSeen);
    EXPECT_NEAR(contour.bbox.x, mask.bbox.x, 2);
    EXPECT_NEAR(contour.bbox.y, mask.bbox.y, 2);
    EXPECT_NEAR(contour.bbox.x + contour.bbox.width, mask.bbox.x + mask.bbox.width, 2);
    EXPECT_NEAR(contour.bbox.y + contour.bbox.height, mask.bbox.y + mask.bbox.height, 2);
    EXPECT_NEAR(contour.thirdsError, mask.thirdsError, 2.0 / kHeight + 1e-12);
    EXPECT_EQ(contour.subjectPixels, mask.subjectPixels);
    EXPECT_EQ(contour.normalsFraction, mask.normalsFraction);
}

// Gray is cv::cvtColor RGB2GRAY (0.299 R + 0.587 G + 0.114 B) of the sRGB bytes: pure blue
// (gray 29) stays under the default threshold of 60, pure red (gray 76) passes it.
TEST(Scores, ContourGrayWeighsChannelsInRgbOrder) {
    ImageBuffers blue = emptyView();
    fillColor(blue, {100, 100, 50, 50}, 0.0f, 0.0f, 1.0f);
    EXPECT_FALSE(scoreView(blue, withDetector(Detector::Contour)).subjectSeen);
    ImageBuffers red = emptyView();
    fillColor(red, {100, 100, 50, 50}, 1.0f, 0.0f, 0.0f);
    EXPECT_TRUE(scoreView(red, withDetector(Detector::Contour)).subjectSeen);
}

// The contour detector thresholds the sRGB codes the renderer's PNG writer would give: a
// uniform frame of code c passes threshold c - 1 and fails threshold c.
TEST(Scores, ContourThresholdsTheRenderersSrgbCodes) {
    ImageBuffers view = emptyView(16, 12);
    ScoringSettings settings = withDetector(Detector::Contour);
    int checked = 0;
    for (int step = 1; step < 600; ++step) {
        // Dense near black, where the codes change fastest, and across the whole range.
        const float linear = step < 300 ? step * 1e-4f : (step - 300) / 299.0f;
        const int code = linearToSrgb8(linear);
        if (code == 0 || code == 255) continue;
        fillColor(view, {0, 0, 16, 12}, linear, linear, linear);
        settings.threshold = code - 1;
        EXPECT_TRUE(scoreView(view, settings).subjectSeen) << linear << " code " << code;
        settings.threshold = code;
        EXPECT_FALSE(scoreView(view, settings).subjectSeen) << linear << " code " << code;
        ++checked;
    }
    EXPECT_GT(checked, 500);
}

TEST(Scores, ContourClampsBrightColours) {
    ImageBuffers view = emptyView();
    fillColor(view, {60, 90, 40, 40}, 7.0f, 3.0f, 12.0f);
    fillColor(view, {0, 0, 20, 20}, -1.0f, NAN, -5.0f);
    const ViewScores scores = scoreView(view, withDetector(Detector::Contour));
    ASSERT_TRUE(scores.subjectSeen);
    EXPECT_NEAR(scores.bbox.y, 90, 2);
}

TEST(Scores, ParseAndNameDetectors) {
    EXPECT_EQ(parseDetector("mask"), Detector::Mask);
    EXPECT_EQ(parseDetector("contour"), Detector::Contour);
    EXPECT_EQ(parseDetector("Mask"), std::nullopt);
    EXPECT_EQ(parseDetector(""), std::nullopt);
    for (Detector detector : {Detector::Mask, Detector::Contour}) {
        EXPECT_EQ(parseDetector(detectorName(detector)), detector);
    }
}

TEST(Scores, ParseAndNameCriteria) {
    EXPECT_EQ(parseCriterion("thirds"), Criterion::Thirds);
    EXPECT_EQ(parseCriterion("normals"), Criterion::Normals);
    EXPECT_EQ(parseCriterion("combo"), Criterion::Combo);
    EXPECT_EQ(parseCriterion("flat"), Criterion::Flat);
    EXPECT_EQ(parseCriterion("random"), Criterion::Random);
    EXPECT_EQ(parseCriterion("best"), std::nullopt);
    for (Criterion criterion : {Criterion::Thirds, Criterion::Normals, Criterion::Combo,
                                Criterion::Flat, Criterion::Random}) {
        EXPECT_EQ(parseCriterion(criterionName(criterion)), criterion);
    }
}

TEST(Scores, SettingsFromEvaluationSettings) {
    EvaluationSettings evaluation;
    const ScoringSettings defaults = ScoringSettings::from(evaluation);
    EXPECT_EQ(defaults.detector, Detector::Mask);
    EXPECT_EQ(defaults.threshold, 60);
    EXPECT_DOUBLE_EQ(defaults.normalThreshold, 0.7);

    evaluation.subjectDetector = Detector::Contour;
    evaluation.threshold = 90;
    evaluation.normalThreshold = 0.5;
    const ScoringSettings custom = ScoringSettings::from(evaluation);
    EXPECT_EQ(custom.detector, Detector::Contour);
    EXPECT_EQ(custom.threshold, 90);
    EXPECT_DOUBLE_EQ(custom.normalThreshold, 0.5);
}

TEST(Framing, ShareOfTheSubjectsBoxOutsideTheMarginOfTheFrame) {
    // A 100 x 50 frame with a 10% margin: the inner frame is [10, 90] x [5, 45].
    EXPECT_DOUBLE_EQ(framingShare({20, 10, 80, 40}, 100, 50, 0.1), 0.0);
    EXPECT_DOUBLE_EQ(framingShare({10, 5, 90, 45}, 100, 50, 0.1), 0.0);
    // Half of it below the inner frame's bottom.
    EXPECT_DOUBLE_EQ(framingShare({20, 35, 40, 55}, 100, 50, 0.1), 0.5);
    // Half past the right margin and half above the top one: a quarter inside.
    EXPECT_DOUBLE_EQ(framingShare({70, 0, 110, 10}, 100, 50, 0.1), 0.75);
    EXPECT_DOUBLE_EQ(framingShare({200, 10, 300, 40}, 100, 50, 0.1), 1.0);
    ScreenRect unbounded;
    unbounded.bounded = false;
    EXPECT_DOUBLE_EQ(framingShare(unbounded, 100, 50, 0.1), 1.0);
    EXPECT_DOUBLE_EQ(framingShare({}, 100, 50, 0.1), 0.0);  // nothing in view
}

TEST(Framing, OnAFootprintTrackASubjectPastBothSidesIsFramedButACutTopOrBottomIsNot) {
    // A 100 x 50 frame with a 10% margin: the inner frame is [10, 90] x [5, 45].
    const ScreenRect longer{-300, 10, 400, 40};  // a hull far longer than the frame
    // Its part between the sides fills the frame's width; vertically inside: framed.
    EXPECT_DOUBLE_EQ(framingShareAlong(longer, {0, 10, 100, 40}, 100, 50, 0.1), 0.0);
    // Cut at the bottom: the share of its height below the bottom margin counts.
    EXPECT_DOUBLE_EQ(framingShareAlong(longer, {0, 25, 100, 65}, 100, 50, 0.1), 0.5);
    // Cut at the top the same way.
    EXPECT_DOUBLE_EQ(framingShareAlong(longer, {0, -15, 100, 25}, 100, 50, 0.1), 0.5);
    // Reaching beside the camera (unbounded) is a pass along the hull too.
    ScreenRect beside;
    beside.bounded = false;
    EXPECT_DOUBLE_EQ(framingShareAlong(beside, {0, 10, 100, 40}, 100, 50, 0.1), 0.0);
    // Nothing of it between the sides: wholly beside the frame, as on the ellipse.
    EXPECT_DOUBLE_EQ(framingShareAlong(longer, {}, 100, 50, 0.1), 1.0);
    EXPECT_DOUBLE_EQ(framingShareAlong({}, {}, 100, 50, 0.1), 0.0);  // nothing in view
    // A subject that would fit across the frame (an end of the hull) counts its side margins
    // as before: half of it past the right margin.
    const ScreenRect end{70, 10, 110, 40};
    EXPECT_DOUBLE_EQ(framingShareAlong(end, {70, 10, 100, 40}, 100, 50, 0.1), 0.5);
    EXPECT_DOUBLE_EQ(framingShareAlong(end, {70, 10, 100, 40}, 100, 50, 0.1),
                     framingShare(end, 100, 50, 0.1));
    // applyFraming takes the rule from the settings.
    ScoringSettings settings;
    settings.framingMargin = 0.1;
    ViewScores scores;
    applyFraming(scores, longer, {0, 25, 100, 65}, 100, 50, settings);
    EXPECT_DOUBLE_EQ(scores.framingPenalty, framingShare(longer, 100, 50, 0.1));
    settings.sidesMayCut = true;
    applyFraming(scores, longer, {0, 25, 100, 65}, 100, 50, settings);
    EXPECT_DOUBLE_EQ(scores.framingPenalty, 0.5);
    SceneSettings scene;
    EXPECT_FALSE(ScoringSettings::from(scene).sidesMayCut);
    scene.orbit.shape = OrbitShape::Footprint;
    EXPECT_TRUE(ScoringSettings::from(scene).sidesMayCut);
}

TEST(Framing, ApplyingSetsThePenaltyAndLeavesTheWeight) {
    ViewScores scores;
    scores.thirdsError = 0.1;
    scores.normalsFraction = 0.2;
    scores.weight = 1.1;
    ScoringSettings settings;
    applyFraming(scores, {20, 35, 40, 55}, 100, 50, [] {
        ScoringSettings s;
        s.framingMargin = 0.1;
        return s;
    }());
    EXPECT_DOUBLE_EQ(scores.framingPenalty, 0.5);
    EXPECT_DOUBLE_EQ(scores.weight, 1.1);  // the paper's Eq. 2 as it was
    settings.framing = false;
    applyFraming(scores, {20, 35, 40, 55}, 100, 50, settings);
    EXPECT_EQ(scores.framingPenalty, 0.0);
}

}  // namespace
}  // namespace flypath

namespace flypath {
namespace {

TEST(SeveralSubjects, CoverageRewardsSeeingEverySubject) {
    ImageBuffers view = emptyView(100, 100);
    view.subject.assign(view.pixelCount(), 0);
    const auto paint = [&](Rect rect, std::uint8_t subject) {
        fillIds(view, rect, kIdSubject);
        for (int y = rect.y; y < rect.y + rect.height; ++y)
            for (int x = rect.x; x < rect.x + rect.width; ++x)
                view.subject[std::size_t(y) * 100 + x] = subject;
    };
    paint({10, 40, 50, 30}, 1);  // 15% of the frame, top at row 40
    paint({80, 60, 2, 1}, 2);    // 0.02%: in view but not yet "seen"
    ScoringSettings settings;
    settings.subjectWeights = {1.0, 3.0};
    settings.subjectSeenFraction = 0.005;
    const ViewScores scores = scoreView(view, settings);
    ASSERT_EQ(scores.subjects.size(), 2u);
    EXPECT_EQ(scores.subjects[0].pixels, 1500);
    EXPECT_TRUE(scores.subjects[0].seen);
    EXPECT_NEAR(scores.subjects[0].thirdsError, std::abs(0.40 - 1.0 / 3.0), 1e-12);
    EXPECT_EQ(scores.subjects[1].pixels, 2);
    EXPECT_FALSE(scores.subjects[1].seen);
    EXPECT_NEAR(scores.subjects[1].thirdsError, std::abs(0.60 - 1.0 / 3.0), 1e-12);
    // (1 x 1 + 3 x 0.0002 / 0.005) / 4.
    EXPECT_NEAR(scores.coverage, (1.0 + 3.0 * 0.04) / 4.0, 1e-12);
    // The union's scores are the paper's: top of the union at row 40.
    EXPECT_NEAR(scores.thirdsError, std::abs(0.40 - 1.0 / 3.0), 1e-12);
}

TEST(SeveralSubjects, OneSubjectKeepsThePapersScores) {
    ImageBuffers view = emptyView(100, 100);
    fillIds(view, {10, 33, 50, 30}, kIdSubject, 0.9f);
    const ViewScores scores = scoreView(view, ScoringSettings{});
    EXPECT_TRUE(scores.subjects.empty());
    EXPECT_EQ(scores.coverage, 1.0);
}

TEST(SeveralSubjects, PointsAreFramedNearAThirdsIntersectionWhenVisible) {
    CameraPose pose;  // at the origin looking down -z
    const double up = 10.0 * std::tan(glm::radians(25.0)) / 3.0;
    const double right = up * 160.0 / 90.0;
    std::vector<PointOfInterest> points(3);
    points[0].position = {-right, up, -10.0};  // on the upper-left intersection
    points[1].position = {-right, up, -10.0};  // the same, but occluded
    points[2].position = {0.0, 0.0, -10.0};    // the frame's middle
    ViewScores scores;
    scorePoints(scores, pose, points, 160, 90, 0.04, [](std::size_t i) { return i != 1; });
    ASSERT_EQ(scores.points.size(), 3u);
    EXPECT_NEAR(scores.points[0].thirdsDistance, 0.0, 1e-9);
    EXPECT_TRUE(scores.points[0].framed);
    EXPECT_FALSE(scores.points[1].visible);
    EXPECT_FALSE(scores.points[1].framed);
    EXPECT_TRUE(scores.points[2].visible);
    EXPECT_FALSE(scores.points[2].framed);
}

}  // namespace
}  // namespace flypath
