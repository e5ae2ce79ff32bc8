// path.json: round trip and the reader's errors.
#include "flypath/assets/path_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "flypath/pipeline/plan_scene.h"
#include "flypath/planner/spline.h"
#include "support/test_support.h"

namespace flypath {
namespace {

PathFile samplePathFile() {
    PlannedPath plan;
    plan.criterion = Criterion::Thirds;
    plan.seed = 11;
    plan.evaluations = 431;
    for (int k = 0; k < 4; ++k) {
        RoadmapNode node;
        node.config = {120.0 * k / 3.0, 26.0 + 0.1 * k, 7.0 + k / 3.0, 21.5 - k / 7.0};
        node.depth = k;
        node.parent = k - 1;
        node.evaluation.scores.thirdsError = 0.01 + k / 97.0;
        node.evaluation.scores.normalsFraction = 0.2 + k / 89.0;
        node.evaluation.scores.weight =
            1.0 - node.evaluation.scores.thirdsError + node.evaluation.scores.normalsFraction;
        node.evaluation.quality = 1.0 - node.evaluation.scores.thirdsError;
        node.evaluation.valid = true;
        node.evaluation.clearance = 3.0 + k / 11.0;
        plan.keyframes.push_back(node);
        plan.roadmap.push_back(node);
        plan.pathNodes.push_back(k);
    }
    SceneSettings settings;
    settings.orbit.centre = {1.0 / 3.0, 0.1, -2.0 / 7.0};
    settings.orbit.arcDeg = 120.0;
    settings.planner.seed = 9;
    PathPlayback playback;
    playback.minClearance = 2.0 / 3.0;
    playback.framesChecked = 450;
    playback.worstFrame = 17;
    playback.framingChecked = true;
    playback.thirdsErrorMin = 0.001;
    playback.thirdsErrorMax = 0.3;
    playback.raisedKeyframes = {2};
    SceneReference scene;
    scene.sceneFile = "/abs/scenes/shipwreck/scene.json";
    PathFile file = makePathFile(plan, settings, scene, playback);
    file.seconds = 0.9;
    file.threads = 2;
    return file;
}

TEST(PathFile, RoundTripIsExact) {
    const testing::TempDir dir;
    const PathFile file = samplePathFile();
    ASSERT_TRUE(writePathFile(dir / "path.json", file));
    EXPECT_FALSE(std::filesystem::exists(dir / "path.json.tmp"));
    Expected<PathFile> read = readPathFile(dir / "path.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(pathFileToJson(*read), pathFileToJson(file));
    ASSERT_EQ(read->keyframes.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
        const PathKeyframe& a = file.keyframes[k];
        const PathKeyframe& b = read->keyframes[k];
        EXPECT_EQ(a.pose.position, b.pose.position);
        EXPECT_EQ(a.pose.direction, b.pose.direction);
        EXPECT_EQ(a.config.height, b.config.height);
        EXPECT_EQ(a.thirdsError, b.thirdsError);
        EXPECT_EQ(a.clearance, b.clearance);
    }
    EXPECT_EQ(read->scene.sceneFile, file.scene.sceneFile);
    EXPECT_EQ(read->criterion, Criterion::Thirds);
    EXPECT_EQ(read->seed, 11u);
    EXPECT_EQ(read->orbit.centre, file.orbit.centre);
    EXPECT_EQ(read->playback.minClearance, 2.0 / 3.0);
    EXPECT_EQ(read->playback.raisedKeyframes, std::vector<int>{2});
    EXPECT_EQ(read->roadmap.size(), 4u);
    EXPECT_EQ(read->evaluations, 431);
}

TEST(PathFile, HoldsTheContractFields) {
    const nlohmann::json json = nlohmann::json::parse(pathFileToJson(samplePathFile()));
    EXPECT_EQ(json["format"], "flypath-path");
    EXPECT_EQ(json["version"], 2);
    EXPECT_EQ(json["criterion"], "thirds");
    for (const char* key : {"scene", "seed", "camera", "keyframes", "average_quality", "roadmap",
                            "timing", "playback"})
        EXPECT_TRUE(json.contains(key)) << key;
    for (const char* key :
         {"index", "angle_deg", "radius", "height", "pitch_deg", "position", "direction", "up",
          "thirds_error", "normals_fraction", "weight", "quality"})
        EXPECT_TRUE(json["keyframes"][0].contains(key)) << key;
    EXPECT_EQ(json["playback"]["frames_checked"], 450);
}

TEST(PathFile, ModelScenesRoundTrip) {
    PathFile file = samplePathFile();
    file.scene = SceneReference{};
    file.scene.model = "/abs/models/duck.glb";
    file.scene.environment = EnvironmentType::Studio;
    const nlohmann::json json = nlohmann::json::parse(pathFileToJson(file));
    EXPECT_EQ(json["scene"]["model"], "/abs/models/duck.glb");
    EXPECT_EQ(json["scene"]["environment"], "studio");
    Expected<PathFile> read = pathFileFromJson(pathFileToJson(file), "path.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_TRUE(read->scene.isModel());
    EXPECT_EQ(read->scene.environment, EnvironmentType::Studio);
    // The lighting is written only when --lighting gave it, and read back.
    EXPECT_FALSE(json["scene"].contains("lighting"));
    EXPECT_EQ(read->scene.lighting, SubjectLighting::Materials);
    file.scene.lighting = SubjectLighting::Unlit;
    EXPECT_EQ(nlohmann::json::parse(pathFileToJson(file))["scene"]["lighting"], "unlit");
    read = pathFileFromJson(pathFileToJson(file), "path.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(read->scene.lighting, SubjectLighting::Unlit);
}

TEST(PathFile, TheModelsOriginAndUpAxisRoundTripExactly) {
    PathFile file = samplePathFile();
    file.scene = SceneReference{};
    file.scene.model = "/abs/models/scan.ply";
    file.scene.up = UpAxis::Z;
    file.origin = glm::dvec3(512345.67000000004, 4123456.7800000003, 99.876543210987654);
    const nlohmann::json json = nlohmann::json::parse(pathFileToJson(file));
    EXPECT_EQ(json["scene"]["up"], "z");
    ASSERT_TRUE(json["settings"].contains("origin"));
    EXPECT_EQ(json["settings"]["origin"][1].get<double>(), file.origin->y);
    Expected<PathFile> read = pathFileFromJson(pathFileToJson(file), "path.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(read->scene.up, UpAxis::Z);
    ASSERT_TRUE(read->origin);
    EXPECT_EQ(*read->origin, *file.origin);
    // Neither is written when there is none to record: plans of the built-in scene stay as
    // they were.
    const nlohmann::json plain = nlohmann::json::parse(pathFileToJson(samplePathFile()));
    EXPECT_FALSE(plain["settings"].contains("origin"));
    Expected<PathFile> plainRead = pathFileFromJson(plain.dump(), "path.json");
    ASSERT_TRUE(plainRead) << plainRead.error().message;
    EXPECT_FALSE(plainRead->origin);
    EXPECT_EQ(plainRead->scene.up, UpAxis::Y);
}

// Applies `edit` to a valid file and returns the reader's error message.
template <class Edit>
std::string errorAfter(Edit edit) {
    nlohmann::json json = nlohmann::json::parse(pathFileToJson(samplePathFile()));
    edit(json);
    Expected<PathFile> read = pathFileFromJson(json.dump(), "path.json");
    if (read) return "(no error)";
    EXPECT_EQ(read.error().kind, Error::Kind::BadInput);
    return read.error().message;
}

TEST(PathFile, RecordsTheEvaluationSizeAndFraming) {
    PathFile file = samplePathFile();
    file.evaluation.width = 320;
    file.evaluation.height = 180;
    file.evaluation.framingMargin = 0.05;
    file.keyframes[1].framingPenalty = 0.25;
    const nlohmann::json json = nlohmann::json::parse(pathFileToJson(file));
    EXPECT_EQ(json["settings"]["evaluation"]["width"], 320);
    EXPECT_EQ(json["settings"]["evaluation"]["height"], 180);
    EXPECT_EQ(json["settings"]["evaluation"]["framing"], true);
    EXPECT_EQ(json["settings"]["evaluation"]["framing_margin"], 0.05);
    EXPECT_EQ(json["keyframes"][1]["framing_penalty"], 0.25);
    Expected<PathFile> read = pathFileFromJson(json.dump(), "path.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(read->evaluation.height, 180);
    EXPECT_TRUE(read->evaluation.framing);
    EXPECT_EQ(read->evaluation.framingMargin, 0.05);
    EXPECT_EQ(read->keyframes[1].framingPenalty, 0.25);
    // A file from before the framing term was planned without it.
    nlohmann::json old = json;
    old["settings"]["evaluation"].erase("framing");
    old["settings"]["evaluation"].erase("framing_margin");
    old["keyframes"][1].erase("framing_penalty");
    read = pathFileFromJson(old.dump(), "path.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_FALSE(read->evaluation.framing);
    EXPECT_EQ(read->keyframes[1].framingPenalty, 0.0);
}

TEST(PathFile, ErrorsNameTheField) {
    EXPECT_EQ(pathFileFromJson("{not json", "path.json")
                  .error()
                  .message.rfind("path.json: not valid JSON", 0),
              0u);
    EXPECT_EQ(errorAfter([](auto& j) { j["format"] = "other"; }),
              "path.json: format: expected \"flypath-path\"");
    EXPECT_EQ(errorAfter([](auto& j) { j["version"] = 4; }),
              "path.json: version: unsupported version 4 (this flypath reads versions 1 to 3)");
    EXPECT_EQ(errorAfter([](auto& j) { j.erase("seed"); }), "path.json: seed: missing");
    EXPECT_EQ(errorAfter([](auto& j) {
                  j["keyframes"][3]["position"] = {1, 2};
              }),
              "path.json: keyframes[3].position: expected an array of 3 numbers");
    EXPECT_EQ(errorAfter([](auto& j) { j["keyframes"][1]["height"] = "high"; }),
              "path.json: keyframes[1].height: expected a number");
    EXPECT_EQ(errorAfter([](auto& j) { j["keyframes"][2].erase("quality"); }),
              "path.json: keyframes[2].quality: missing");
    EXPECT_EQ(
        errorAfter([](auto& j) { j["keyframes"] = nlohmann::json::array({j["keyframes"][0]}); }),
        "path.json: keyframes: expected an array of at least 2 keyframes");
    EXPECT_EQ(errorAfter([](auto& j) { j["camera"]["fov_deg"] = nullptr; }),
              "path.json: camera.fov_deg: expected a number");
    EXPECT_EQ(errorAfter([](auto& j) { j["criterion"] = "pretty"; }),
              "path.json: criterion: expected \"thirds\", \"normals\", \"combo\", \"flat\" or "
              "\"random\"");
    EXPECT_EQ(errorAfter([](auto& j) { j["scene"] = 3; }),
              "path.json: scene: expected a scene path or {\"model\": ..., \"environment\": ...}");
    EXPECT_EQ(errorAfter([](auto& j) { j["roadmap"].erase("evaluations"); }),
              "path.json: roadmap.evaluations: missing");
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["orbit"]["radius_min"] = true; }),
              "path.json: settings.orbit.radius_min: expected a number >= 0, got true");
    EXPECT_EQ(errorAfter([](auto& j) { j["playback"].erase("min_clearance"); }),
              "path.json: playback.min_clearance: missing");
}

// Enum values are checked where they are read, never left for a silent fallback later.
TEST(PathFile, UnknownCriterionOrDetectorInTheSettingsIsAnError) {
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["planner"]["criterion"] = "prettiest"; }),
              "path.json: settings.planner.criterion: expected \"thirds\", \"normals\", \"combo\", "
              "\"flat\" or \"random\", got \"prettiest\"");
    EXPECT_EQ(
        errorAfter([](auto& j) { j["settings"]["evaluation"]["subject_detector"] = "yolo"; }),
        "path.json: settings.evaluation.subject_detector: expected \"mask\" or \"contour\", got "
        "\"yolo\"");
}

// One schema serves scene files and path.json (assets/src/settings_schema.h): the settings
// block has the scene file's key names, meanings, ranges and checks.
TEST(PathFile, SettingsFollowTheSceneSchema) {
    const nlohmann::json json = nlohmann::json::parse(pathFileToJson(samplePathFile()));
    const nlohmann::json& settings = json["settings"];
    EXPECT_EQ(settings["planner"]["high_weight"]["thirds"], 0.04);  // the error, as in scenes
    EXPECT_EQ(settings["planner"]["criterion"], "combo");
    EXPECT_EQ(settings["evaluation"]["width"], 320);
    EXPECT_EQ(settings["render"]["height"], 720);
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["orbit"]["radius_min"] = -1.0; }),
              "path.json: settings.orbit.radius_min: expected a number >= 0, got -1.0");
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["camera"]["height_min"] = 50.0; }),
              "path.json: settings.camera.height_max: 12 is less than height_min 50");
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["planner"]["nodes"] = 1; }),
              "path.json: settings.planner.nodes: expected an integer in [2, 100000], got 1");
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["render"]["colour"] = true; }),
              "path.json: settings.render.colour: unknown key (expected one of: size, width, "
              "height, fps, seconds, sampling, spp, tone_mapping)");
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["camera"]["height_max"] = 25.0; }),
              "path.json: settings.camera.height_max: 25 is above orbit.max_height 20");
    // A scene's sections read as path.json settings give the same values.
    EXPECT_EQ(errorAfter([](auto& j) {
                  j["settings"]["evaluation"] = {{"size", {160, 90}}, {"spp", 2}};
              }),
              "(no error)");
}

// Fuzz findings (tests/data/fuzz/path_file): huge numbers made the spline NaN or the frame
// count overflow; they are now the reader's errors, as in scene files.
TEST(PathFile, RejectsHugeNumbersAndRenderSettingsOutOfRange) {
    EXPECT_EQ(errorAfter([](auto& j) {
                  j["keyframes"][1]["direction"] = {-1.0, -1e300, 1e10};
              }),
              "path.json: keyframes[1].direction: expected a number of magnitude at most 1e10");
    EXPECT_EQ(errorAfter([](auto& j) {
                  j["keyframes"][0]["position"] = {0.0, 2e18, 0.0};
              }),
              "path.json: keyframes[0].position: expected a number of magnitude at most 1e10");
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["render"]["seconds"] = 1e9; }),
              "path.json: settings.render.seconds: 1000000000 s at 30 fps is more than 1000000 "
              "frames");
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["render"]["fps"] = 0.0; }),
              "path.json: settings.render.fps: expected a number in [0.001, 1000], got 0.0");
    EXPECT_EQ(errorAfter([](auto& j) { j["settings"]["render"]["seconds"] = -1.0; }),
              "path.json: settings.render.seconds: expected a number > 0, got -1.0");
    EXPECT_EQ(playbackFrameCount(30.0, 1e300), 1'000'000'000'000'000L);
}

TEST(PathFile, RejectsNonFiniteNumbers) {
    std::string text = pathFileToJson(samplePathFile());
    const std::string key = "\"average_quality\": ";
    const std::size_t at = text.find(key) + key.size();
    text.replace(at, text.find(',', at) - at, "1e999");
    Expected<PathFile> read = pathFileFromJson(text, "path.json");
    ASSERT_FALSE(read);
    // The JSON parser rejects it before any field is read; the message quotes the number.
    EXPECT_EQ(read.error().kind, Error::Kind::BadInput);
    EXPECT_NE(read.error().message.find("1e999"), std::string::npos) << read.error().message;
    EXPECT_EQ(read.error().message.rfind("path.json: ", 0), 0u);

    // The writer refuses to produce such a file.
    const testing::TempDir dir;
    PathFile file = samplePathFile();
    file.keyframes[1].pose.position.x = std::nan("");
    const Status status = writePathFile(dir / "path.json", file);
    ASSERT_FALSE(status);
    EXPECT_NE(status.error().message.find("keyframes[1].position"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(dir / "path.json"));
}

TEST(PathFile, MissingFileIsBadInput) {
    Expected<PathFile> read = readPathFile("/nonexistent/path.json");
    ASSERT_FALSE(read);
    EXPECT_EQ(read.error().kind, Error::Kind::BadInput);
    EXPECT_NE(read.error().message.find("/nonexistent/path.json"), std::string::npos);
}

}  // namespace
}  // namespace flypath

namespace flypath {
namespace {

TEST(PathFileVersion2, SubjectsPointsYawAndRatesRoundTrip) {
    PathFile file = samplePathFile();
    file.keyframes[1].config.yawDeg = -7.25;
    file.keyframes[1].subjects = {{"wreck", 0.31, 0.012}, {"crate", 0.007, 0.2}};
    file.keyframes[1].points = {{"crate lid", true, true, 0.021}};
    file.subjectNames = {"wreck", "crate"};
    file.points = {{"crate lid", {8.6, 2.3, 12.3}, 2}};
    file.playback.easedKeyframes = {3};
    file.playback.maxPitchRateDegS = 3.9;
    file.playback.maxYawRateDegS = 1.5;
    file.playback.maxHeightRate = 0.75;
    const std::string text = pathFileToJson(file);
    Expected<PathFile> read = pathFileFromJson(text, "path.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(pathFileToJson(*read), text);
    EXPECT_EQ(read->keyframes[1].config.yawDeg, -7.25);
    ASSERT_EQ(read->keyframes[1].subjects.size(), 2u);
    EXPECT_EQ(read->keyframes[1].subjects[1].name, "crate");
    EXPECT_EQ(read->keyframes[1].subjects[1].pixelsFraction, 0.007);
    ASSERT_EQ(read->keyframes[1].points.size(), 1u);
    EXPECT_TRUE(read->keyframes[1].points[0].framed);
    EXPECT_EQ(read->points[0].minKeyframes, 2);
    EXPECT_EQ(read->playback.easedKeyframes, std::vector<int>{3});
    EXPECT_EQ(read->playback.maxPitchRateDegS, 3.9);
    const nlohmann::json json = nlohmann::json::parse(text);
    for (const char* key : {"yaw_deg", "subjects", "points_of_interest"})
        EXPECT_TRUE(json["keyframes"][0].contains(key)) << key;
    for (const char* key : {"max_pitch_rate_deg_s", "max_yaw_rate_deg_s", "max_height_rate"})
        EXPECT_TRUE(json["playback"].contains(key)) << key;
}

// samplePathFile planned on a footprint track.
PathFile footprintPathFile() {
    PlannedPath plan;
    plan.criterion = Criterion::Combo;
    plan.seed = 5;
    for (int k = 0; k < 3; ++k) {
        RoadmapNode node;
        node.config = {180.0 * k, 12.0 + k / 3.0, 6.0, 15.0};
        node.depth = k;
        node.parent = k - 1;
        node.evaluation.valid = true;
        plan.keyframes.push_back(node);
        plan.roadmap.push_back(node);
        plan.pathNodes.push_back(k);
    }
    SceneSettings settings;
    settings.orbit.shape = OrbitShape::Footprint;
    settings.orbit.footprint = {{-20, -3}, {20, -3}, {20, 3}, {-20, 3}};
    settings.orbit.axis = {{-17, 0}, {17, 0}};
    settings.orbit.aimHeight = 2.5;
    settings.orbit.standoffMin = 11.0;
    settings.orbit.standoffMax = 16.0;
    settings.orbit.standoffDelta = 1.0 / 3.0;
    SceneReference scene;
    scene.model = "/abs/long.glb";
    return makePathFile(plan, settings, scene, PathPlayback{});
}

TEST(PathFileVersion3, FootprintTracksWriteArcPositionStandoffAimAndTheirGeometry) {
    const PathFile file = footprintPathFile();
    const nlohmann::json json = nlohmann::json::parse(pathFileToJson(file));
    EXPECT_EQ(json["version"], 3);
    const auto& key = json["keyframes"][1];
    EXPECT_EQ(key["arc_position"], 0.5);
    EXPECT_EQ(key["angle_deg"], 180.0);
    EXPECT_EQ(key["standoff"], 12.0 + 1.0 / 3.0);
    EXPECT_FALSE(key.contains("radius"));
    // Half way round the 40 x 6 rectangle: beside the middle of the other long side, aiming at
    // the middle of the axis.
    EXPECT_NEAR(key["position"][2].get<double>(), -3.0 - (12.0 + 1.0 / 3.0), 1e-9);
    EXPECT_NEAR(key["aim"][0].get<double>(), 0.0, 1e-9);
    EXPECT_EQ(key["aim"][1], 2.5);
    EXPECT_TRUE(json["roadmap"]["tree"][2].contains("aim"));
    EXPECT_EQ(json["roadmap"]["tree"][2]["standoff"], 12.0 + 2.0 / 3.0);
    const auto& orbit = json["settings"]["orbit"];
    EXPECT_EQ(orbit["shape"], "footprint");
    EXPECT_EQ(orbit["standoff_delta"], 1.0 / 3.0);
    EXPECT_EQ(orbit["footprint"].size(), 4u);
    EXPECT_EQ(orbit["axis"][1][0], 17.0);
    EXPECT_EQ(orbit["aim_height"], 2.5);

    Expected<PathFile> read = pathFileFromJson(pathFileToJson(file), "path.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(pathFileToJson(*read), pathFileToJson(file));
    EXPECT_EQ(read->orbit.shape, OrbitShape::Footprint);
    EXPECT_EQ(read->orbit.footprint, file.orbit.footprint);
    EXPECT_EQ(read->keyframes[1].config.radius, 12.0 + 1.0 / 3.0);
    ASSERT_TRUE(read->keyframes[1].aim);
    EXPECT_EQ(*read->keyframes[1].aim, *file.keyframes[1].aim);
    ASSERT_TRUE(read->roadmap[2].aim);

    // A footprint file's keyframes must name their aim.
    nlohmann::json broken = json;
    broken["keyframes"][0].erase("aim");
    Expected<PathFile> missing = pathFileFromJson(broken.dump(), "path.json");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("keyframes[0].aim"), std::string::npos);
    // arc_position alone (no angle_deg) is read as the share of 360 degrees.
    nlohmann::json arcOnly = json;
    arcOnly["keyframes"][1].erase("angle_deg");
    Expected<PathFile> fromArc = pathFileFromJson(arcOnly.dump(), "path.json");
    ASSERT_TRUE(fromArc) << fromArc.error().message;
    EXPECT_EQ(fromArc->keyframes[1].config.angleDeg, 180.0);
}

TEST(PathFileVersion3, EllipsePlansAreWrittenAsVersion2WithoutTrackKeys) {
    const nlohmann::json json = nlohmann::json::parse(pathFileToJson(samplePathFile()));
    EXPECT_EQ(json["version"], 2);
    EXPECT_FALSE(json["keyframes"][0].contains("arc_position"));
    EXPECT_FALSE(json["keyframes"][0].contains("aim"));
    EXPECT_FALSE(json["roadmap"]["tree"][0].contains("standoff"));
    EXPECT_FALSE(json["settings"]["orbit"].contains("shape"));
    EXPECT_FALSE(json["settings"]["orbit"].contains("standoff_min"));
    // A version 3 file may still name the ellipse.
    nlohmann::json named = json;
    named["version"] = 3;
    named["settings"]["orbit"]["shape"] = "ellipse";
    Expected<PathFile> read = pathFileFromJson(named.dump(), "path.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(read->orbit.shape, OrbitShape::Ellipse);
    named["settings"]["orbit"]["shape"] = "square";
    EXPECT_FALSE(pathFileFromJson(named.dump(), "path.json"));
}

TEST(PathFileVersion2, VersionOneFilesStillLoad) {
    // A version 1 file as flypath wrote it: no yaw, no subjects, no points, no rates.
    nlohmann::json json = nlohmann::json::parse(pathFileToJson(samplePathFile()));
    json["version"] = 1;
    for (auto& key : json["keyframes"]) {
        key.erase("yaw_deg");
        key.erase("subjects");
        key.erase("points_of_interest");
    }
    for (auto& node : json["roadmap"]["tree"]) node.erase("yaw_deg");
    for (const char* key :
         {"eased_keyframes", "max_pitch_rate_deg_s", "max_yaw_rate_deg_s", "max_height_rate"})
        json["playback"].erase(key);
    json.erase("subjects");
    json.erase("points_of_interest");
    for (const char* key : {"yaw_range_deg", "yaw_delta_deg", "max_pitch_rate_deg_s",
                            "max_yaw_rate_deg_s", "max_height_rate"})
        json["settings"]["camera"].erase(key);
    for (const char* key :
         {"subject_seen_fraction", "coverage_weight", "point_framed_distance", "point_weight"})
        json["settings"]["evaluation"].erase(key);
    Expected<PathFile> read = pathFileFromJson(json.dump(), "old.json");
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(read->keyframes.size(), 4u);
    EXPECT_EQ(read->keyframes[2].config.yawDeg, 0.0);
    EXPECT_TRUE(read->keyframes[2].subjects.empty());
    EXPECT_TRUE(read->points.empty());
    EXPECT_EQ(read->camera.yawRangeDeg, 0.0);
    EXPECT_EQ(read->camera.maxPitchRateDegS, 0.0);
}

}  // namespace
}  // namespace flypath

namespace flypath {
namespace {

// A path file of every version the reader takes, written back, is a file it reads and that
// writes the same again: what an old or minimal file leaves out reads as values the writer
// and reader agree on. (A version 1 file without settings kept the evaluation height 0, "the
// render's aspect", and wrote it; the reader refuses a height of 0: fuzz_path_file's seed.)
TEST(PathFile, EveryVersionItReadsWritesBackToAFileItReads) {
    const nlohmann::json minimal = nlohmann::json::parse(R"({
        "format": "flypath-path", "version": 1, "scene": "/tmp/scene.json",
        "criterion": "combo", "seed": 7, "camera": {"fov_deg": 50, "aspect": 1.3333},
        "keyframes": [
          {"index": 0, "angle_deg": 0, "radius": 27, "height": 8, "pitch_deg": 20,
           "position": [27, 8, 0], "direction": [-1, -0.3, 0], "up": [0, 1, 0],
           "thirds_error": 0.01, "normals_fraction": 0.2, "weight": 1.2, "quality": 1.2},
          {"index": 1, "angle_deg": 90, "radius": 27, "height": 8, "pitch_deg": 20,
           "position": [22, 8, 3], "direction": [-1, -0.3, 0.1], "up": [0, 1, 0],
           "thirds_error": 0.01, "normals_fraction": 0.2, "weight": 1.2, "quality": 1.2}],
        "average_quality": 1.2, "roadmap": {"nodes": 2, "evaluations": 2},
        "playback": {"min_clearance": 3.2, "frames_checked": 450}})");
    const nlohmann::json full = nlohmann::json::parse(pathFileToJson(samplePathFile()));
    for (int version = 1; version <= kPathFileVersion; ++version) {
        for (nlohmann::json file : {minimal, full}) {
            file["version"] = version;
            SCOPED_TRACE("version " + std::to_string(version) +
                         (file.contains("settings") ? ", every field" : ", required fields"));
            const Expected<PathFile> read = pathFileFromJson(file.dump(), "path.json");
            ASSERT_TRUE(read) << read.error().message;
            const std::string written = pathFileToJson(*read);
            const Expected<PathFile> again = pathFileFromJson(written, "again.json");
            ASSERT_TRUE(again) << again.error().message;
            EXPECT_EQ(pathFileToJson(*again), written);
            // No settings: the defaults, the evaluation size resolved as a plan resolves it.
            if (!file.contains("settings")) {
                EXPECT_EQ(read->evaluation.width, 320);
                EXPECT_EQ(read->evaluation.height, 180);
            }
        }
    }
}

}  // namespace
}  // namespace flypath
