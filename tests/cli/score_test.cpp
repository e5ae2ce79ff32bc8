// flypath score, end to end: the JSON contract, and its values recomputed from the AOVs that
// `still` writes for the same camera (docs/scoring.md "The scores"), the overlay and the contour
// detector.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "cli/cli_fixtures.h"
#include "flypath/assets/image_io.h"

namespace flypath {
namespace {

using namespace cli_testing;

nlohmann::json score(const std::vector<std::string>& arguments) {
    const CommandResult result = runFlypath(args({"score", "--quiet"}, arguments));
    EXPECT_EQ(result.exitCode, 0) << describe(result);
    EXPECT_EQ(std::count(result.out.begin(), result.out.end(), '\n'), 1) << result.out;
    try {
        return nlohmann::json::parse(result.out);
    } catch (const nlohmann::json::exception& e) {
        ADD_FAILURE() << "score did not print JSON: " << e.what() << "\n" << result.out;
        return {};
    }
}

struct ExpectedScores {
    double thirdsError = 1.0;
    double normalsFraction = 0.0;
    long subjectPixels = 0;
    int bbox[4] = {0, 0, 0, 0};
};

// docs/scoring.md "The scores", from the id and eye-space normal channels: the mask detector's
// bounding box, thirds_error = |top/H - 1/3|, normals_fraction = subject pixels with n.z > 0.7 over
// W*H.
ExpectedScores scoresFromAovs(const ImageBuffers& image) {
    ExpectedScores expected;
    int minX = image.width, minY = image.height, maxX = -1, maxY = -1;
    long facing = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(image.width) + std::size_t(x);
            if (image.id[i] != kIdSubject) continue;
            ++expected.subjectPixels;
            minX = std::min(minX, x);
            minY = std::min(minY, y);
            maxX = std::max(maxX, x);
            maxY = std::max(maxY, y);
            if (image.normal[3 * i + 2] > 0.7f) ++facing;
        }
    }
    if (expected.subjectPixels > 0) {
        expected.thirdsError = std::abs(double(minY) / image.height - 1.0 / 3.0);
        expected.bbox[0] = minX;
        expected.bbox[1] = minY;
        expected.bbox[2] = maxX - minX + 1;
        expected.bbox[3] = maxY - minY + 1;
    }
    expected.normalsFraction = double(facing) / double(image.pixelCount());
    return expected;
}

TEST(ScoreCommand, PrintsEveryContractField) {
    const nlohmann::json scores = score({"--camera", "30,auto,auto,15"});
    for (const char* field :
         {"thirds_error", "normals_fraction", "weight", "framing_penalty", "quality"}) {
        ASSERT_TRUE(scores.contains(field)) << field;
        EXPECT_TRUE(scores[field].is_number()) << field;
    }
    ASSERT_TRUE(scores.contains("detector"));
    EXPECT_EQ(scores["detector"], "mask");
    ASSERT_TRUE(scores.contains("bbox"));
    ASSERT_TRUE(scores["bbox"].is_array());
    ASSERT_EQ(scores["bbox"].size(), 4u);
    for (const auto& v : scores["bbox"]) EXPECT_TRUE(v.is_number_integer());
    ASSERT_TRUE(scores.contains("subject_pixels"));
    EXPECT_TRUE(scores["subject_pixels"].is_number_integer());
    EXPECT_GT(scores["subject_pixels"].get<long>(), 0);
}

// The same camera rendered by `still` at the evaluation size gives the AOVs the scores come from.
TEST(ScoreCommand, ValuesFollowFromTheStillAovs) {
    TempDir work;
    for (const std::string camera :
         {"30,auto,auto,15", "120,26,6,10", "250,29,11,30", "0,25,4,0"}) {
        SCOPED_TRACE(camera);
        const auto exr = work / "view.exr";
        const CommandResult still = runFlypath(
            {"still", "--camera", camera, "--size", "320x180", "--spp", "1", "-o", exr, "--quiet"});
        ASSERT_EQ(still.exitCode, 0) << describe(still);
        const auto image = readExr(exr);
        ASSERT_TRUE(image) << image.error().message;
        const ExpectedScores expected = scoresFromAovs(*image);
        ASSERT_GT(expected.subjectPixels, 0) << "pick cameras that see the wreck";

        const nlohmann::json scores = score({"--camera", camera});
        EXPECT_EQ(scores["subject_pixels"].get<long>(), expected.subjectPixels);
        EXPECT_EQ(scores["bbox"], nlohmann::json(expected.bbox));
        EXPECT_NEAR(scores["thirds_error"].get<double>(), expected.thirdsError, 1e-12);
        EXPECT_NEAR(scores["normals_fraction"].get<double>(), expected.normalsFraction, 1e-12);
        const double weight = 1.0 - expected.thirdsError + expected.normalsFraction;
        EXPECT_NEAR(scores["weight"].get<double>(), weight, 1e-12);
        const double penalty = scores["framing_penalty"].get<double>();
        EXPECT_GE(penalty, 0.0);
        EXPECT_LE(penalty, 1.0);
        EXPECT_NEAR(scores["quality"].get<double>(), std::max(0.0, weight - penalty), 1e-12)
            << "combo: quality = weight - framing penalty";
    }
}

// The evaluation is framed as the video (320 wide at render.size's aspect) unless the scene
// gives evaluation.size; the paper's scene scores at 4:3 without the framing term.
TEST(ScoreCommand, TheEvaluationSizeFollowsTheRenderAspect) {
    EXPECT_EQ(score({"--camera", "30,auto,auto,15"})["size"], nlohmann::json({320, 180}));
    const std::string paper = std::string(FLYPATH_SOURCE_SCENES_DIR) + "/shipwreck/paper.json";
    // Close in, where the frame cuts the wreck.
    const nlohmann::json scores = score({paper, "--camera", "30,20,6,10"});
    EXPECT_EQ(scores["size"], nlohmann::json({320, 240}));
    EXPECT_EQ(scores["framing_penalty"].get<double>(), 0.0);
    EXPECT_EQ(scores["quality"].get<double>(), scores["weight"].get<double>());
    const nlohmann::json framed = score({"--camera", "30,20,6,10"});
    EXPECT_GT(framed["framing_penalty"].get<double>(), 0.0);
    TempDir dir;
    writeText(dir / "square.json",
              "{\"subject\": {\"model\": \"" + std::string(FLYPATH_SOURCE_SCENES_DIR) +
                  "/shipwreck/wreck.glb\"}, \"render\": {\"size\": [720, 720]}}");
    EXPECT_EQ(score({(dir / "square.json").string(), "--camera", "30,auto,auto,15"})["size"],
              nlohmann::json({320, 320}));
}

TEST(ScoreCommand, QualityFollowsTheCriterion) {
    const nlohmann::json thirds = score({"--camera", "30,auto,auto,15", "--criterion", "thirds"});
    EXPECT_NEAR(thirds["quality"].get<double>(),
                std::max(0.0, 1.0 - thirds["thirds_error"].get<double>() -
                                  thirds["framing_penalty"].get<double>()),
                1e-12);
    const nlohmann::json normals = score({"--camera", "30,auto,auto,15", "--criterion", "normals"});
    EXPECT_NEAR(normals["quality"].get<double>(), normals["normals_fraction"].get<double>(), 1e-12);
}

TEST(ScoreCommand, OverlayIsAPngOfTheEvaluationSize) {
    TempDir out;
    const nlohmann::json scores =
        score({"--camera", "30,auto,auto,15", "--overlay", out / "overlay.png"});
    EXPECT_EQ(scores["detector"], "mask");
    const auto overlay = readPngAsColor(out / "overlay.png");
    ASSERT_TRUE(overlay) << overlay.error().message;
    EXPECT_EQ(overlay->width, 320);
    EXPECT_EQ(overlay->height, 180);  // the evaluation size: 320 wide at the video's 16:9
    EXPECT_EQ(folderEntries(out.path()), std::vector<std::string>{"overlay.png"});
}

TEST(ScoreCommand, ContourDetector) {
    const nlohmann::json scores = score({"--camera", "30,auto,auto,15", "--detector", "contour"});
    EXPECT_EQ(scores["detector"], "contour");
    const auto bbox = scores["bbox"].get<std::vector<int>>();
    ASSERT_EQ(bbox.size(), 4u);
    EXPECT_GE(bbox[0], 0);
    EXPECT_GE(bbox[1], 0);
    EXPECT_LE(bbox[0] + bbox[2], 320);
    EXPECT_LE(bbox[1] + bbox[3], 180);
    if (bbox[2] > 0) {
        EXPECT_NEAR(scores["thirds_error"].get<double>(), std::abs(bbox[1] / 180.0 - 1.0 / 3.0),
                    1e-12);
    }
    EXPECT_NEAR(
        scores["weight"].get<double>(),
        1.0 - scores["thirds_error"].get<double>() + scores["normals_fraction"].get<double>(),
        1e-12);
}

TEST(ScoreCommand, SmallSceneWithModelInStudio) {
    const nlohmann::json scores =
        score({"--model", wreckModel(), "--environment", "studio", "--camera", "30,auto,auto,15"});
    EXPECT_GT(scores["subject_pixels"].get<long>(), 0);
}

TEST(ScoreBadInput, MissingCameraBadCameraBadOverlayBadDetector) {
    TempDir out;
    expectBadInput(runFlypath({"score", "--quiet"}), "--camera");
    expectBadInput(runFlypath({"score", "--camera", "1,2,3", "--quiet"}), "--camera");
    expectBadInput(runFlypath({"score", "--camera", "30,auto,auto,15", "--overlay",
                               out / "overlay.jpg", "--quiet"}),
                   "overlay.jpg");
    expectBadInput(runFlypath({"score", "--camera", "30,auto,auto,15", "--overlay",
                               "/proc/flypath_overlay.png", "--quiet"}),
                   "/proc/flypath_overlay.png");
    expectBadInput(
        runFlypath({"score", "--camera", "30,auto,auto,15", "--detector", "eyeball", "--quiet"}),
        "--detector");
    expectBadInput(runFlypath({"score", "--model", out / "none.glb", "--camera", "30,auto,auto,15",
                               "--quiet"}),
                   "none.glb");
    EXPECT_TRUE(folderEntries(out.path()).empty());
}

}  // namespace
}  // namespace flypath

namespace flypath {
namespace {

// Several subjects: `score` lists each with its share and its own thirds error, the coverage,
// and the points of interest.
TEST(ScoreCommand, SiteListsEverySubjectAndPoint) {
    const auto site = std::filesystem::path(FLYPATH_SOURCE_SCENES_DIR) / "site" / "scene.json";
    const nlohmann::json out = score({site.string(), "--camera", "60,30,16,35"});
    ASSERT_TRUE(out.contains("subjects")) << out.dump();
    ASSERT_EQ(out["subjects"].size(), 2u);
    EXPECT_EQ(out["subjects"][0]["name"], "wreck");
    EXPECT_EQ(out["subjects"][1]["name"], "crate");
    const long pixels =
        out["subjects"][0]["pixels"].get<long>() + out["subjects"][1]["pixels"].get<long>();
    EXPECT_EQ(pixels, out["subject_pixels"].get<long>());
    EXPECT_GT(out["subjects"][1]["pixels"].get<long>(), 0);
    EXPECT_GT(out["coverage"].get<double>(), 0.0);
    EXPECT_LE(out["coverage"].get<double>(), 1.0);
    ASSERT_EQ(out["points_of_interest"].size(), 1u);
    EXPECT_EQ(out["points_of_interest"][0]["name"], "crate lid");
}

}  // namespace
}  // namespace flypath
