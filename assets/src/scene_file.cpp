// Scene JSON (schema in docs/scene_schema.md): parsing, validation and
// the built-in scene's location. The sections a plan depends on are described once in
// settings_schema.h, which path.json shares. Every problem becomes one message naming the file and
// the JSON path, e.g. "scene.json: orbit.radius_min: expected a number >= 0, got \"far\"".
#include "flypath/assets/scene_file.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flypath/assets/model_loader.h"
#include "flypath/core/settings.h"
#include "settings_schema.h"

namespace flypath {
namespace {

namespace fs = std::filesystem;
using namespace schema;

void readSubject(Reader section, SubjectSettings& subject, const fs::path& sceneDir) {
    section.text("name", subject.name);
    const Json* model = section.find("model");
    if (!model)
        fail(section.pathOf("model"),
             "required (the subject's model: a glTF, OBJ, PLY, STL, FBX, COLLADA, 3DS or OFF "
             "file)");
    const std::string modelPath = section.pathOf("model");
    const fs::path modelFile = Reader::readText(*model, modelPath);
    subject.model = (sceneDir / modelFile).lexically_normal();
    std::error_code error;
    if (fs::is_directory(subject.model, error)) {
        fail(modelPath, "is a directory, not a model file: " + subject.model.string());
    }
    if (!fs::is_regular_file(subject.model, error)) {
        fail(modelPath, "model file not found: " + subject.model.string());
    }
    section.vec3("translation", subject.translation);
    section.vec3("rotation_deg", subject.rotationDeg);
    section.number("scale", subject.scale, kPositive);
    section.boolean("place_on_ground", subject.placeOnGround);
    subject.up = naturalUpAxis(subject.model);
    section.choice("up", subject.up);
    section.number("weight", subject.weight, kPositive);
    section.choice("lighting", subject.lighting);
    section.finish();
}

// "subject": {...} (one) or "subjects": [{...}, ...] (one or more, each named uniquely).
void readSubjects(Reader& root, SceneSettings& scene, const fs::path& sceneDir) {
    const Json* one = root.find("subject");
    const Json* many = root.find("subjects");
    if (one && many) fail("subjects", "give \"subject\" or \"subjects\", not both");
    if (!one && !many) {
        fail("subject", "required (an object naming the model, or \"subjects\": a list of them)");
    }
    scene.subjects.clear();
    if (one) {
        scene.subjects.emplace_back();
        readSubject(Reader(*one, "subject"), scene.subjects.back(), sceneDir);
        if (scene.subjects.back().name.empty()) scene.subjects.back().name = "subject";
        return;
    }
    if (!many->is_array() || many->empty()) {
        fail("subjects", "expected a non-empty array of subject objects, got " + shown(*many));
    }
    if (many->size() > kMaxSubjects) {
        fail("subjects", "at most " + std::to_string(kMaxSubjects) + " subjects, got " +
                             std::to_string(many->size()));
    }
    for (std::size_t i = 0; i < many->size(); ++i) {
        const std::string path = "subjects[" + std::to_string(i) + "]";
        scene.subjects.emplace_back();
        SubjectSettings& subject = scene.subjects.back();
        readSubject(Reader((*many)[i], path), subject, sceneDir);
        if (subject.name.empty()) subject.name = "subject " + std::to_string(i + 1);
        if (subject.placeOnGround && many->size() > 1) {
            fail(path + ".place_on_ground",
                 "works with one subject (several subjects keep the positions they are given)");
        }
        for (std::size_t j = 0; j < i; ++j) {
            if (scene.subjects[j].name == subject.name) {
                fail(path + ".name", "\"" + subject.name + "\" is already the name of subjects[" +
                                         std::to_string(j) + "]");
            }
        }
    }
}

// "points_of_interest": [{"name", "position": [x, y, z]} or {"name", "subject", "node"},
// optional "min_keyframes"].
void readPointsOfInterest(const Json& list, SceneSettings& scene) {
    if (!list.is_array()) fail("points_of_interest", "expected an array, got " + shown(list));
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = "points_of_interest[" + std::to_string(i) + "]";
        Reader section(list[i], path);
        PointOfInterest point;
        section.text("name", point.name);
        if (point.name.empty()) point.name = "point " + std::to_string(i + 1);
        bool positionGiven = false;
        section.vec3("position", point.position, Range{-kMaxMagnitude, kMaxMagnitude},
                     &positionGiven);
        section.text("subject", point.subject);
        section.text("node", point.node);
        section.integer("min_keyframes", point.minKeyframes, 0, kMaxNodes);
        section.finish();
        if (positionGiven == !point.node.empty()) {
            fail(path, "give either \"position\": [x, y, z] or \"subject\" and \"node\"");
        }
        if (!point.node.empty()) {
            if (point.subject.empty() && scene.subjects.size() == 1)
                point.subject = scene.subjects[0].name;
            bool known = false;
            for (const SubjectSettings& subject : scene.subjects)
                known |= subject.name == point.subject;
            if (!known) {
                fail(path + ".subject",
                     point.subject.empty()
                         ? std::string("required with \"node\" (the subject's name)")
                         : "no subject is named \"" + point.subject + "\"");
            }
        } else if (!point.subject.empty()) {
            fail(path + ".subject", "only with \"node\" (a position is already in world space)");
        }
        scene.pointsOfInterest.push_back(std::move(point));
    }
}

// "environment": "studio", or {"type": "studio", "underwater": {...}, "studio": {...}}. Both
// settings blocks may be present so that switching `type` keeps each environment's tuning.
void readEnvironment(const Json& value, SceneSettings& scene) {
    if (value.is_string()) {
        scene.environment = Reader::readChoice<EnvironmentType>(value, "environment");
        return;
    }
    if (!value.is_object()) {
        fail("environment",
             "expected " + enumChoices<EnvironmentType>() + " or an object, got " + shown(value));
    }
    Reader section(value, "environment");
    section.choice("type", scene.environment);
    section.section("underwater", [&](Reader& s) { describeUnderwater(s, scene.underwater); });
    section.section("studio", [&](Reader& s) { describeStudio(s, scene.studio); });
    section.finish();
}

SceneSettings readScene(const Json& root, const fs::path& sceneFile) {
    SceneSettings scene;
    scene.file = sceneFile;
    Reader section(root, "");
    section.text("description", scene.description);
    section.seed("seed", scene.seed);
    readSubjects(section, scene, sceneFile.parent_path());
    if (const Json* points = section.find("points_of_interest"))
        readPointsOfInterest(*points, scene);
    if (const Json* environment = section.find("environment")) readEnvironment(*environment, scene);
    describePlanSettings(section, scene.orbit, scene.camera, scene.planner, scene.evaluation,
                         scene.render, [](Reader&) {});
    section.finish();
    checkAcrossSections(scene.orbit, scene.camera, scene.planner, "");
    return scene;
}

fs::path absoluteNormal(const fs::path& path) {
    std::error_code error;
    fs::path absolute = fs::absolute(path, error);
    return (error ? path : absolute).lexically_normal();
}

}  // namespace

Expected<SceneSettings> loadSceneFile(const fs::path& file) {
    const std::string name = file.string();
    std::error_code error;
    if (!fs::exists(file, error)) return Error::badInput(name + ": scene file not found");
    if (!fs::is_regular_file(file, error)) {
        return Error::badInput(name + ": not a scene file (expected a JSON file)");
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) return Error::badInput(name + ": cannot read the scene file");
    std::stringstream text;
    text << in.rdbuf();

    Json root;
    try {
        // Comments are allowed so scene files can explain their choices.
        root = Json::parse(text.str(), nullptr, /*allow_exceptions=*/true,
                           /*ignore_comments=*/true);
    } catch (const Json::exception& parseError) {
        // what(): "[json.exception.parse_error.101] parse error at line 3, column 5: ..." or,
        // for a number too large for a double (out_of_range, not a parse_error),
        // "[json.exception.out_of_range.406] number overflow parsing '1e400'".
        std::string detail = parseError.what();
        const std::size_t start = detail.find("] ");
        if (start != std::string::npos) detail = detail.substr(start + 2);
        return Error::badInput(name + ": malformed JSON: " + detail);
    }

    try {
        return readScene(root, absoluteNormal(file));
    } catch (const Problem& problem) {
        return Error::badInput(name + ": " + problem.jsonPath + ": " + problem.problem);
    }
}

SceneSettings sceneForModel(const fs::path& model, EnvironmentType environment, UpAxis up) {
    SceneSettings scene;
    scene.subjects = {SubjectSettings{}};
    scene.subjects[0].name = "subject";
    scene.subjects[0].model = absoluteNormal(model);
    scene.subjects[0].placeOnGround = true;
    scene.subjects[0].up = up;
    scene.environment = environment;
    return scene;
}

Expected<fs::path> builtInScenePath() {
    const fs::path relativeScene = fs::path("shipwreck") / "scene.json";
    std::vector<fs::path> candidates;
    if (const char* scenesDir = std::getenv("FLYPATH_SCENES_DIR"); scenesDir && *scenesDir) {
        candidates.push_back(fs::path(scenesDir) / relativeScene);
    }
    std::error_code error;
    const fs::path executable = fs::read_symlink("/proc/self/exe", error);
    if (!error) {
        candidates.push_back(
            (executable.parent_path() / ".." / FLYPATH_INSTALL_SCENES_DIR / relativeScene)
                .lexically_normal());
    }
    candidates.push_back(fs::path(FLYPATH_SOURCE_SCENES_DIR) / relativeScene);

    std::string tried;
    for (const fs::path& candidate : candidates) {
        if (fs::is_regular_file(candidate, error)) return absoluteNormal(candidate);
        tried += (tried.empty() ? "" : ", ") + candidate.string();
    }
    return Error::runtime("the built-in shipwreck scene was not found (looked for " + tried +
                          "; set FLYPATH_SCENES_DIR to the folder holding shipwreck/)");
}

}  // namespace flypath
