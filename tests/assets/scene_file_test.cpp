#include "flypath/assets/scene_file.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "flypath/core/settings.h"
#include "support/test_support.h"

namespace flypath {
namespace {

namespace fs = std::filesystem;
using flypath::testing::TempDir;

void writeText(const fs::path& file, const std::string& text) {
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
    if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "\"" << text << "\" does not contain \"" << part << "\"";
}

// A scene folder with an (empty) model next to the scene file: the reader only checks that
// the model exists; loading it is the glTF loader's job.
class SceneFileTest : public ::testing::Test {
protected:
    SceneFileTest() { writeText(dir_ / "model.glb", ""); }

    Expected<SceneSettings> load(const std::string& json) {
        writeText(scenePath(), json);
        return loadSceneFile(scenePath());
    }

    // A minimal scene with `extra` added at the top level.
    Expected<SceneSettings> loadWith(const std::string& extra) {
        return load(R"({"subject": {"model": "model.glb"})" +
                    (extra.empty() ? std::string() : ", " + extra) + "}");
    }

    std::string errorOf(const std::string& extra) {
        const auto scene = loadWith(extra);
        EXPECT_FALSE(scene.ok()) << "accepted: " << extra;
        if (scene.ok()) return {};
        EXPECT_EQ(scene.error().kind, Error::Kind::BadInput);
        return scene.error().message;
    }

    // Each case (extra, part): the scene with EXTRA is refused with a message containing PART.
    void expectRefusals(std::initializer_list<std::pair<const char*, const char*>> cases) {
        for (const auto& [extra, part] : cases) EXPECT_TRUE(contains(errorOf(extra), part));
    }

    fs::path scenePath() const { return dir_ / "scene.json"; }

    TempDir dir_;
};

TEST_F(SceneFileTest, AbsentKeysTakeTheDefaults) {
    const auto scene = loadWith("");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const SceneSettings defaults;
    EXPECT_EQ(scene->file, fs::absolute(scenePath()).lexically_normal());
    EXPECT_EQ(scene->seed, defaults.seed);
    EXPECT_EQ(scene->environment, EnvironmentType::Underwater);
    EXPECT_EQ(scene->subjects[0].translation, defaults.subjects[0].translation);
    EXPECT_EQ(scene->subjects[0].scale, 1.0);
    EXPECT_FALSE(scene->subjects[0].placeOnGround);
    EXPECT_EQ(scene->subjects[0].up, UpAxis::Y);
    EXPECT_FALSE(scene->orbit.centreGiven);
    EXPECT_EQ(scene->orbit.radiusMin, 25.0);
    EXPECT_EQ(scene->orbit.radiusMax, 30.0);
    EXPECT_EQ(scene->orbit.zScale, 0.75);
    EXPECT_EQ(scene->camera.heightMin, 4.0);
    EXPECT_EQ(scene->camera.heightMax, 12.0);
    EXPECT_EQ(scene->camera.pitchMaxDeg, 45.0);
    EXPECT_EQ(scene->camera.heightDelta, 2.5);
    EXPECT_EQ(scene->camera.pitchDeltaDeg, 7.5);
    EXPECT_EQ(scene->planner.nodes, 12);
    EXPECT_EQ(scene->planner.rootCandidates, 200);
    EXPECT_EQ(scene->planner.criterion, Criterion::Combo);
    EXPECT_EQ(scene->planner.highWeightThirdsError, 0.04);
    // No evaluation.size: 320 wide, the height from the render's aspect when the scene is built.
    EXPECT_EQ(scene->evaluation.width, 320);
    EXPECT_EQ(scene->evaluation.height, 0);
    EvaluationSettings resolved = scene->evaluation;
    resolveEvaluationSize(resolved, scene->render);
    EXPECT_EQ(resolved.height, 180);
    EXPECT_TRUE(scene->evaluation.framing);
    EXPECT_EQ(scene->evaluation.framingMargin, 0.03);
    EXPECT_EQ(scene->evaluation.subjectDetector, Detector::Mask);
    EXPECT_EQ(scene->render.width, defaults.render.width);
    EXPECT_EQ(scene->underwater.fogDensity, defaults.underwater.fogDensity);
    EXPECT_EQ(scene->studio.ambient, defaults.studio.ambient);
}

TEST_F(SceneFileTest, ModelPathIsRelativeToTheSceneFile) {
    writeText(dir_ / "models" / "hull.glb", "");
    writeText(dir_ / "scenes" / "deep" / "scene.json",
              R"({"subject": {"model": "../../models/hull.glb"}})");
    const auto scene = loadSceneFile(dir_ / "scenes" / "deep" / "scene.json");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_TRUE(scene->subjects[0].model.is_absolute());
    EXPECT_EQ(scene->subjects[0].model,
              fs::absolute(dir_ / "models" / "hull.glb").lexically_normal());
}

TEST_F(SceneFileTest, MissingModelFileIsNamed) {
    const auto scene = load(R"({"subject": {"model": "nowhere.glb"}})");
    ASSERT_FALSE(scene.ok());
    EXPECT_TRUE(contains(scene.error().message, "scene.json: subject.model: model file not found"));
    EXPECT_TRUE(contains(scene.error().message, "nowhere.glb"));
}

TEST_F(SceneFileTest, SubjectIsRequired) {
    const auto scene = load(R"({"seed": 3})");
    ASSERT_FALSE(scene.ok());
    EXPECT_TRUE(contains(scene.error().message, "scene.json: subject: required"));
}

TEST_F(SceneFileTest, MissingFileIsAClearError) {
    const auto scene = loadSceneFile(dir_ / "absent.json");
    ASSERT_FALSE(scene.ok());
    EXPECT_EQ(scene.error().kind, Error::Kind::BadInput);
    EXPECT_TRUE(contains(scene.error().message, "absent.json: scene file not found"));
}

TEST_F(SceneFileTest, MalformedJsonGivesLineAndColumn) {
    const auto scene = load("{\n  \"seed\": 3,\n  \"orbit\": {\"radius_min\": }\n}\n");
    ASSERT_FALSE(scene.ok());
    EXPECT_TRUE(contains(scene.error().message, "scene.json: malformed JSON"));
    EXPECT_TRUE(contains(scene.error().message, "line 3, column 27"));
}

TEST_F(SceneFileTest, CommentsAreAllowed) {
    const auto scene = load("{\n  // the subject\n  \"subject\": {\"model\": \"model.glb\"}\n}");
    EXPECT_TRUE(scene.ok()) << scene.error().message;
}

TEST_F(SceneFileTest, UnknownKeyIsNamedWithItsPath) {
    expectRefusals({
        {R"("orbit": {"radius_mn": 3})",
         "scene.json: orbit.radius_mn: unknown key (expected one of: centre, "
         "radius_min"},
        {R"("colour": 3)", "scene.json: colour: unknown key"},
        {R"("planner": {"high_weight": {"thrids": 0.1}})",
         "planner.high_weight.thrids: unknown key"},
        {R"("environment": {"underwater": {"fog": 0.1}})",
         "environment.underwater.fog: unknown key"},
    });
}

TEST_F(SceneFileTest, WrongTypeNamesThePathAndTheValue) {
    expectRefusals({
        {R"("orbit": {"radius_min": "far"})",
         R"(scene.json: orbit.radius_min: expected a number >= 0, got "far")"},
        {R"("planner": {"nodes": 12.5})",
         "planner.nodes: expected an integer in [2, 100000], got 12.5"},
        {R"("subject": {"model": "model.glb", "translation": [1, "a", 3]})",
         R"(subject.translation[1]: expected a number, got "a")"},
        {R"("subject": {"model": "model.glb", "translation": [1, 2]})",
         "subject.translation: expected an array of 3 numbers, got [1,2]"},
        {R"("camera": 5)", "camera: expected an object, got 5"},
        {R"("seed": -1)", "seed: expected an integer >= 0, got -1"},
        {R"("environment": "moon")",
         R"(environment: expected "underwater" or "studio", got "moon")"},
        {R"("environment": 1)", R"(environment: expected "underwater" or "studio" or an object)"},
        {R"("planner": {"criterion": "pretty"})",
         R"(planner.criterion: expected "thirds", "normals", "combo", "flat")"},
        {R"("subject": {"model": "model.glb", "place_on_ground": 1})",
         "subject.place_on_ground: expected true or false, got 1"},
        {R"("subject": {"model": "model.glb", "up": "x"})",
         R"(subject.up: expected "y" or "z", got "x")"},
    });
}

TEST_F(SceneFileTest, OutOfRangeValuesAreRejected) {
    expectRefusals({
        {R"("planner": {"nodes": 1})", "planner.nodes: expected an integer in [2, 100000], got 1"},
        {R"("camera": {"fov_deg": 180})", "camera.fov_deg: expected a number in (0, 180), got 180"},
        {R"("render": {"size": [1280, 20000]})",
         "render.size[1]: expected an integer in [1, 16384], got 20000"},
        {R"("evaluation": {"size": [0, 240]})",
         "evaluation.size[0]: expected an integer in [1, 16384], got 0"},
        {R"("render": {"width": 640, "size": [640, 360]})",
         "render.size: give either size or width and height, not both"},
        {R"("evaluation": {"height": 0})",
         "evaluation.height: expected an integer in [1, 16384], got 0"},
        {R"("evaluation": {"framing_margin": 0.3})",
         "evaluation.framing_margin: expected a number in [0, 0.25], got 0.3"},
        {R"("evaluation": {"framing": 1})", "evaluation.framing"},
        {R"("subject": {"model": "model.glb", "scale": 0})",
         "subject.scale: expected a number > 0, got 0"},
        {R"("planner": {"high_weight": {"thirds": 1.5}})",
         "planner.high_weight.thirds: expected a number in [0, 1], got 1.5"},
        {R"("environment": {"underwater": {"water_color": [0, 2, 0]}})",
         "environment.underwater.water_color[1]: expected a number in [0, 1]"},
    });
}

TEST_F(SceneFileTest, CrossFieldChecksNameTheField) {
    expectRefusals({
        {R"("orbit": {"radius_min": 30, "radius_max": 20})",
         "scene.json: orbit.radius_max: 20 is less than radius_min 30"},
        {R"("camera": {"height_min": 9, "height_max": 5})",
         "camera.height_max: 5 is less than height_min 9"},
        {R"("camera": {"height_max": 25})", "camera.height_max: 25 is above orbit.max_height 20"},
        {R"("camera": {"pitch_min_deg": 30, "pitch_max_deg": 10})",
         "camera.pitch_max_deg: 10 is less than pitch_min_deg 30"},
        {R"("planner": {"root_candidates": 500, "max_evaluations": 100})",
         "planner.max_evaluations: 100 is less than root_candidates 500"},
        {R"("environment": {"underwater": {"seafloor_resolution": 0.001}})",
         "environment.underwater.seafloor_resolution: too fine"},
        {R"("render": {"fps": 1000, "seconds": 100000})",
         "render.seconds: 100000 s at 1000 fps is more than"},
    });
}

// The image size as path.json's settings write it: two keys.
TEST_F(SceneFileTest, SizeAsWidthAndHeight) {
    const auto scene = loadWith(R"("render": {"width": 640, "height": 360},
                                   "evaluation": {"width": 160})");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_EQ(scene->render.width, 640);
    EXPECT_EQ(scene->render.height, 360);
    EXPECT_EQ(scene->evaluation.width, 160);
    EXPECT_EQ(scene->evaluation.height, 0);  // the render's aspect, when the scene is built
}

TEST_F(SceneFileTest, EnvironmentAsAString) {
    const auto scene = loadWith(R"("environment": "studio")");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_EQ(scene->environment, EnvironmentType::Studio);
}

TEST_F(SceneFileTest, EnvironmentObjectKeepsBothSettingsBlocks) {
    const auto scene = loadWith(
        R"("environment": {"type": "studio", "underwater": {"rocks": 3}, "studio": {"ambient": 0.2}})");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_EQ(scene->environment, EnvironmentType::Studio);
    EXPECT_EQ(scene->underwater.rocks, 3);
    EXPECT_EQ(scene->studio.ambient, 0.2);
    const auto untyped = loadWith(R"("environment": {"underwater": {"rocks": 4}})");
    ASSERT_TRUE(untyped.ok()) << untyped.error().message;
    EXPECT_EQ(untyped->environment, EnvironmentType::Underwater);
}

TEST_F(SceneFileTest, EveryKeyIsReadBack) {
    const auto scene = load(R"({
      "description": "all keys",
      "seed": 18446744073709551615,
      "subject": {"model": "model.glb", "translation": [1, 2, 3], "rotation_deg": [4, 5, 6],
                  "scale": 1.5, "place_on_ground": true, "up": "z"},
      "environment": {
        "type": "underwater",
        "underwater": {
          "water_color": [0.1, 0.2, 0.3], "fog_density": 0.01, "absorption": [0.4, 0.5, 0.6],
          "seafloor_extent": 90, "seafloor_resolution": 0.5, "slope": [0.1, -0.2],
          "ripple_amplitude": 0.2, "ripple_wavelength": 3, "dune_amplitude": 1.1,
          "rocks": 11, "rock_size_min": 0.5, "rock_size_max": 3,
          "seaweed": 12, "seaweed_height_min": 0.8, "seaweed_height_max": 2.5,
          "seaweed_sway": 0.4, "bubbles": 13, "bubble_radius": 0.07, "bubble_rise_speed": 0.9,
          "caustics_strength": 0.7, "caustics_scale": 2.5, "caustics_speed": 0.3,
          "sun_elevation_deg": 70, "sun_azimuth_deg": 40, "sun_intensity": 2.5, "ambient": 0.3,
          "shadow_fade_depth": 35, "surface_height": 28},
        "studio": {"ground_color": [0.3, 0.3, 0.3], "sky_color": [0.6, 0.7, 0.8],
                   "sun_elevation_deg": 50, "sun_azimuth_deg": 20, "sun_intensity": 1.5,
                   "ambient": 0.5}},
      "orbit": {"centre": [7, 8, 9], "radius_min": 20, "radius_max": 35, "radius_delta": 2,
                "z_scale": 0.6, "arc_deg": 180, "max_height": 22, "min_clearance": 2},
      "camera": {"fov_deg": 60, "height_min": 3, "height_max": 14, "pitch_min_deg": 5,
                 "pitch_max_deg": 40, "height_delta": 1.5, "pitch_delta_deg": 10},
      "planner": {"nodes": 24, "root_candidates": 100, "batch": 4, "criterion": "thirds",
                  "seed": 99, "max_evaluations": 1000,
                  "high_weight": {"thirds": 0.05, "normals": 0.3, "combo": 1.3},
                  "expansion_start": {"thirds": 0.7, "normals": 0.05, "combo": 0.8},
                  "expansion_decay": 0.99, "pitch_limit_min_deg": -5, "pitch_limit_max_deg": 70},
      "evaluation": {"size": [160, 120], "subject_detector": "contour", "threshold": 80,
                     "normal_threshold": 0.6, "spp": 2, "framing": false, "framing_margin": 0.1},
      "render": {"size": [640, 360], "fps": 24, "seconds": 10, "spp": 8}
    })");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const SceneSettings& s = *scene;
    EXPECT_EQ(s.description, "all keys");
    EXPECT_EQ(s.seed, 18446744073709551615ull);
    EXPECT_EQ(s.subjects[0].translation, glm::dvec3(1, 2, 3));
    EXPECT_EQ(s.subjects[0].rotationDeg, glm::dvec3(4, 5, 6));
    EXPECT_EQ(s.subjects[0].scale, 1.5);
    EXPECT_TRUE(s.subjects[0].placeOnGround);
    EXPECT_EQ(s.subjects[0].up, UpAxis::Z);

    const UnderwaterSettings& w = s.underwater;
    EXPECT_EQ(w.waterColor, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_EQ(w.fogDensity, 0.01);
    EXPECT_EQ(w.absorption, glm::dvec3(0.4, 0.5, 0.6));
    EXPECT_EQ(w.seafloorExtent, 90.0);
    EXPECT_EQ(w.seafloorResolution, 0.5);
    EXPECT_EQ(w.slope, glm::dvec2(0.1, -0.2));
    EXPECT_EQ(w.rippleAmplitude, 0.2);
    EXPECT_EQ(w.rippleWavelength, 3.0);
    EXPECT_EQ(w.duneAmplitude, 1.1);
    EXPECT_EQ(w.rocks, 11);
    EXPECT_EQ(w.rockSizeMin, 0.5);
    EXPECT_EQ(w.rockSizeMax, 3.0);
    EXPECT_EQ(w.seaweed, 12);
    EXPECT_EQ(w.seaweedHeightMin, 0.8);
    EXPECT_EQ(w.seaweedHeightMax, 2.5);
    EXPECT_EQ(w.seaweedSway, 0.4);
    EXPECT_EQ(w.bubbles, 13);
    EXPECT_EQ(w.bubbleRadius, 0.07);
    EXPECT_EQ(w.bubbleRiseSpeed, 0.9);
    EXPECT_EQ(w.causticsStrength, 0.7);
    EXPECT_EQ(w.causticsScale, 2.5);
    EXPECT_EQ(w.causticsSpeed, 0.3);
    EXPECT_EQ(w.sunElevationDeg, 70.0);
    EXPECT_EQ(w.sunAzimuthDeg, 40.0);
    EXPECT_EQ(w.sunIntensity, 2.5);
    EXPECT_EQ(w.ambient, 0.3);
    EXPECT_EQ(w.shadowFadeDepth, 35.0);
    EXPECT_EQ(w.surfaceHeight, 28.0);

    EXPECT_EQ(s.studio.groundColor, glm::dvec3(0.3));
    EXPECT_EQ(s.studio.skyColor, glm::dvec3(0.6, 0.7, 0.8));
    EXPECT_EQ(s.studio.sunElevationDeg, 50.0);
    EXPECT_EQ(s.studio.sunAzimuthDeg, 20.0);
    EXPECT_EQ(s.studio.sunIntensity, 1.5);
    EXPECT_EQ(s.studio.ambient, 0.5);

    EXPECT_TRUE(s.orbit.centreGiven);
    EXPECT_EQ(s.orbit.centre, glm::dvec3(7, 8, 9));
    EXPECT_EQ(s.orbit.radiusMin, 20.0);
    EXPECT_EQ(s.orbit.radiusMax, 35.0);
    EXPECT_EQ(s.orbit.radiusDelta, 2.0);
    EXPECT_EQ(s.orbit.zScale, 0.6);
    EXPECT_EQ(s.orbit.arcDeg, 180.0);
    EXPECT_EQ(s.orbit.maxHeight, 22.0);
    EXPECT_EQ(s.orbit.minClearance, 2.0);

    EXPECT_EQ(s.camera.fovDeg, 60.0);
    EXPECT_EQ(s.camera.heightMin, 3.0);
    EXPECT_EQ(s.camera.heightMax, 14.0);
    EXPECT_EQ(s.camera.pitchMinDeg, 5.0);
    EXPECT_EQ(s.camera.pitchMaxDeg, 40.0);
    EXPECT_EQ(s.camera.heightDelta, 1.5);
    EXPECT_EQ(s.camera.pitchDeltaDeg, 10.0);

    const PlannerSettings& p = s.planner;
    EXPECT_EQ(p.nodes, 24);
    EXPECT_EQ(p.rootCandidates, 100);
    EXPECT_EQ(p.batch, 4);
    EXPECT_EQ(p.criterion, Criterion::Thirds);
    EXPECT_EQ(p.seed, 99u);
    EXPECT_EQ(p.maxEvaluations, 1000);
    EXPECT_EQ(p.highWeightThirdsError, 0.05);
    EXPECT_EQ(p.highWeightNormals, 0.3);
    EXPECT_EQ(p.highWeightCombo, 1.3);
    EXPECT_EQ(p.expansionStart.thirds, 0.7);
    EXPECT_EQ(p.expansionStart.normals, 0.05);
    EXPECT_EQ(p.expansionStart.combo, 0.8);
    EXPECT_EQ(p.expansionDecay, 0.99);
    EXPECT_EQ(p.pitchLimitMinDeg, -5.0);
    EXPECT_EQ(p.pitchLimitMaxDeg, 70.0);

    EXPECT_EQ(s.evaluation.width, 160);
    EXPECT_EQ(s.evaluation.height, 120);
    EXPECT_EQ(s.evaluation.subjectDetector, Detector::Contour);
    EXPECT_EQ(s.evaluation.threshold, 80);
    EXPECT_EQ(s.evaluation.normalThreshold, 0.6);
    EXPECT_EQ(s.evaluation.spp, 2);
    EXPECT_FALSE(s.evaluation.framing);
    EXPECT_EQ(s.evaluation.framingMargin, 0.1);

    EXPECT_EQ(s.render.width, 640);
    EXPECT_EQ(s.render.height, 360);
    EXPECT_EQ(s.render.fps, 24.0);
    EXPECT_EQ(s.render.seconds, 10.0);
    EXPECT_EQ(s.render.spp, 8);
}

TEST(SceneForModel, UsesTheModelOnTheGroundWithDefaults) {
    const SceneSettings scene = sceneForModel("relative/model.glb", EnvironmentType::Studio);
    EXPECT_TRUE(scene.subjects[0].model.is_absolute());
    EXPECT_EQ(scene.subjects[0].model.filename(), "model.glb");
    EXPECT_TRUE(scene.subjects[0].placeOnGround);
    EXPECT_EQ(scene.environment, EnvironmentType::Studio);
    EXPECT_TRUE(scene.file.empty());
    EXPECT_EQ(scene.planner.nodes, 12);
    EXPECT_EQ(parseEnum<EnvironmentType>("underwater"), EnvironmentType::Underwater);
    EXPECT_FALSE(parseEnum<EnvironmentType>("Underwater"));
}

TEST(BuiltInScene, IsFoundAndParsesWithThePapersValues) {
    const auto path = builtInScenePath();
    ASSERT_TRUE(path.ok()) << path.error().message;
    EXPECT_TRUE(fs::exists(*path));
    const auto scene = loadSceneFile(*path);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_EQ(scene->environment, EnvironmentType::Underwater);
    EXPECT_EQ(scene->subjects[0].model.filename(), "wreck.glb");
    EXPECT_EQ(scene->orbit.radiusMin, 25.0);
    EXPECT_EQ(scene->orbit.radiusMax, 30.0);
    EXPECT_EQ(scene->orbit.zScale, 0.75);
    EXPECT_EQ(scene->camera.heightMin, 4.0);
    EXPECT_EQ(scene->camera.heightMax, 12.0);
    EXPECT_EQ(scene->camera.pitchMinDeg, 0.0);
    EXPECT_EQ(scene->camera.pitchMaxDeg, 45.0);
    EXPECT_EQ(scene->camera.heightDelta, 2.5);
    EXPECT_EQ(scene->camera.pitchDeltaDeg, 7.5);
    EXPECT_EQ(scene->planner.nodes, 12);
    EXPECT_EQ(scene->planner.rootCandidates, 200);
    EXPECT_EQ(scene->planner.highWeightThirdsError, 0.04);
    EXPECT_EQ(scene->planner.highWeightNormals, 0.25);
    EXPECT_EQ(scene->planner.highWeightCombo, 1.21);
}

TEST(BuiltInScene, ScenesDirEnvironmentVariableComesFirst) {
    TempDir dir;
    writeText(dir / "shipwreck" / "scene.json", "{}");
    ASSERT_EQ(setenv("FLYPATH_SCENES_DIR", dir.path().c_str(), 1), 0);
    const auto path = builtInScenePath();
    unsetenv("FLYPATH_SCENES_DIR");
    ASSERT_TRUE(path.ok()) << path.error().message;
    EXPECT_EQ(*path, fs::absolute(dir / "shipwreck" / "scene.json").lexically_normal());
}

}  // namespace
}  // namespace flypath

namespace flypath {
namespace {

TEST_F(SceneFileTest, SeveralSubjectsWithNamesAndWeights) {
    writeText(dir_ / "crate.glb", "");
    const auto scene = load(R"({"subjects": [
        {"name": "wreck", "model": "model.glb"},
        {"model": "crate.glb", "translation": [8, 0, 12], "weight": 2}]})");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    ASSERT_EQ(scene->subjects.size(), 2u);
    EXPECT_EQ(scene->subjects[0].name, "wreck");
    EXPECT_EQ(scene->subjects[1].name, "subject 2");
    EXPECT_EQ(scene->subjects[1].weight, 2.0);
    EXPECT_EQ(scene->subjects[1].translation, glm::dvec3(8, 0, 12));
    const auto one = loadWith("");
    ASSERT_TRUE(one.ok());
    ASSERT_EQ(one->subjects.size(), 1u);
    EXPECT_EQ(one->subjects[0].name, "subject");
}

TEST_F(SceneFileTest, BadSubjectListsAreNamed) {
    EXPECT_TRUE(contains(errorOf(R"("subjects": [])"), "subjects: give \"subject\" or"));
    const auto empty = load(R"({"subjects": []})");
    ASSERT_FALSE(empty.ok());
    EXPECT_TRUE(contains(empty.error().message, "subjects: expected a non-empty array"));
    const auto twice = load(R"({"subjects": [{"name": "a", "model": "model.glb"},
                                              {"name": "a", "model": "model.glb"}]})");
    ASSERT_FALSE(twice.ok());
    EXPECT_TRUE(contains(twice.error().message, "subjects[1].name: \"a\" is already the name"));
    const auto weight = load(R"({"subjects": [{"model": "model.glb", "weight": 0}]})");
    ASSERT_FALSE(weight.ok());
    EXPECT_TRUE(contains(weight.error().message, "subjects[0].weight"));
    const auto ground = load(R"({"subjects": [{"model": "model.glb", "place_on_ground": true},
                                              {"model": "model.glb"}]})");
    ASSERT_FALSE(ground.ok());
    EXPECT_TRUE(contains(ground.error().message, "subjects[0].place_on_ground: works with one"));
}

TEST_F(SceneFileTest, PointsOfInterestByPositionOrNode) {
    const auto scene = loadWith(R"("points_of_interest": [
        {"name": "anchor", "position": [1, 2, 3], "min_keyframes": 3},
        {"node": "lid"}])");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    ASSERT_EQ(scene->pointsOfInterest.size(), 2u);
    EXPECT_EQ(scene->pointsOfInterest[0].position, glm::dvec3(1, 2, 3));
    EXPECT_EQ(scene->pointsOfInterest[0].minKeyframes, 3);
    EXPECT_EQ(scene->pointsOfInterest[1].name, "point 2");
    EXPECT_EQ(scene->pointsOfInterest[1].subject, "subject");  // the one subject
    EXPECT_EQ(scene->pointsOfInterest[1].node, "lid");
    EXPECT_EQ(scene->pointsOfInterest[1].minKeyframes, 1);
    EXPECT_TRUE(contains(errorOf(R"("points_of_interest": [{"name": "x"}])"),
                         "points_of_interest[0]: give either \"position\""));
    EXPECT_TRUE(
        contains(errorOf(R"("points_of_interest": [{"position": [0, 0, 0], "node": "lid"}])"),
                 "points_of_interest[0]: give either"));
    EXPECT_TRUE(contains(errorOf(R"("points_of_interest": [{"subject": "boat", "node": "lid"}])"),
                         "points_of_interest[0].subject: no subject is named \"boat\""));
    EXPECT_TRUE(
        contains(errorOf(R"("points_of_interest": [{"position": [0, 0, 0], "min_keyframes": -1}])"),
                 "points_of_interest[0].min_keyframes"));
    EXPECT_TRUE(contains(errorOf(R"("points_of_interest": {"position": [0, 0, 0]})"),
                         "points_of_interest: expected an array"));
}

TEST_F(SceneFileTest, YawAndMotionLimits) {
    const auto scene = loadWith(R"("camera": {"yaw_range_deg": 20, "yaw_delta_deg": 3,
        "max_pitch_rate_deg_s": 4, "max_yaw_rate_deg_s": 6, "max_height_rate": 0.5})");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_EQ(scene->camera.yawRangeDeg, 20.0);
    EXPECT_EQ(scene->camera.yawDeltaDeg, 3.0);
    EXPECT_EQ(scene->camera.maxPitchRateDegS, 4.0);
    EXPECT_EQ(scene->camera.maxYawRateDegS, 6.0);
    EXPECT_EQ(scene->camera.maxHeightRate, 0.5);
    EXPECT_TRUE(contains(errorOf(R"("camera": {"yaw_range_deg": 200})"), "camera.yaw_range_deg"));
    EXPECT_TRUE(contains(errorOf(R"("camera": {"max_pitch_rate_deg_s": -1})"),
                         "camera.max_pitch_rate_deg_s"));
}

}  // namespace
}  // namespace flypath
