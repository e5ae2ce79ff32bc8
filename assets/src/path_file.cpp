#include "flypath/assets/path_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>
#include <utility>

#include "flypath/core/atomic_file.h"

namespace flypath {
namespace {

using OrderedJson = nlohmann::ordered_json;
using Json = nlohmann::json;

constexpr const char* kFormat = "flypath-path";
constexpr int kVersion = 1;

OrderedJson vec3(const glm::dvec3& v) { return OrderedJson::array({v.x, v.y, v.z}); }

OrderedJson criterionValues(const CriterionValues& values) {
    return {{"thirds", values.thirds}, {"normals", values.normals}, {"combo", values.combo}};
}

OrderedJson settingsJson(const PathFile& file) {
    const OrbitSettings& orbit = file.orbit;
    const CameraSettings& camera = file.camera;
    const PlannerSettings& planner = file.planner;
    const EvaluationSettings& evaluation = file.evaluation;
    const RenderSettings& render = file.render;
    OrderedJson settings;
    settings["orbit"] = {{"centre", vec3(orbit.centre)},  {"radius_min", orbit.radiusMin},
                         {"radius_max", orbit.radiusMax}, {"radius_delta", orbit.radiusDelta},
                         {"z_scale", orbit.zScale},       {"arc_deg", orbit.arcDeg},
                         {"max_height", orbit.maxHeight}, {"min_clearance", orbit.minClearance}};
    settings["camera"] = {{"fov_deg", camera.fovDeg},
                          {"height_min", camera.heightMin},
                          {"height_max", camera.heightMax},
                          {"pitch_min_deg", camera.pitchMinDeg},
                          {"pitch_max_deg", camera.pitchMaxDeg},
                          {"height_delta", camera.heightDelta},
                          {"pitch_delta_deg", camera.pitchDeltaDeg}};
    settings["planner"] = {{"nodes", planner.nodes},
                           {"root_candidates", planner.rootCandidates},
                           {"batch", planner.batch},
                           {"criterion", planner.criterion},
                           {"seed", planner.seed},
                           {"max_evaluations", planner.maxEvaluations},
                           {"high_weight", criterionValues(planner.highWeight)},
                           {"expansion_start", criterionValues(planner.expansionStart)},
                           {"expansion_decay", planner.expansionDecay},
                           {"pitch_limit_min_deg", planner.pitchLimitMinDeg},
                           {"pitch_limit_max_deg", planner.pitchLimitMaxDeg},
                           {"best_of", file.bestOf}};
    settings["evaluation"] = {{"width", evaluation.width},
                              {"height", evaluation.height},
                              {"subject_detector", evaluation.subjectDetector},
                              {"threshold", evaluation.threshold},
                              {"normal_threshold", evaluation.normalThreshold},
                              {"spp", evaluation.spp},
                              {"framing", evaluation.framing},
                              {"framing_margin", evaluation.framingMargin}};
    settings["render"] = {{"width", render.width},
                          {"height", render.height},
                          {"fps", render.fps},
                          {"seconds", render.seconds},
                          {"spp", render.spp}};
    return settings;
}

// ---- Reading: a field error unwinds to pathFileFromJson, which turns it into Error::badInput.
// It never leaves this file.
struct FieldError {
    std::string field;
    std::string problem;
};

std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
}

const Json& require(const Json& object, const std::string& key, const std::string& where) {
    auto it = object.find(key);
    if (it == object.end()) throw FieldError{join(where, key), "missing"};
    return *it;
}

const Json& object(const Json& value, const std::string& field) {
    if (!value.is_object()) throw FieldError{field, "expected an object"};
    return value;
}

// As in scene files: past 1e10 the single-precision ray caster and the frame arithmetic
// overflow (a direction of 1e300 made the spline NaN and tripped Embree's ray check).
constexpr double kMaxMagnitude = 1e10;

double number(const Json& value, const std::string& field) {
    if (!value.is_number()) throw FieldError{field, "expected a number"};
    const double x = value.get<double>();
    if (!std::isfinite(x)) throw FieldError{field, "expected a finite number"};
    if (std::abs(x) > kMaxMagnitude)
        throw FieldError{field, "expected a number of magnitude at most 1e10"};
    return x;
}

long integer(const Json& value, const std::string& field) {
    if (!value.is_number_integer()) throw FieldError{field, "expected an integer"};
    if (value.is_number_unsigned() && value.get<std::uint64_t>() > 0x7fffffffffffffffull)
        throw FieldError{field, "expected an integer"};
    return value.get<long>();
}

int smallInteger(const Json& value, const std::string& field) {
    const long x = integer(value, field);
    if (x < -2147483647L || x > 2147483647L) throw FieldError{field, "expected an integer"};
    return static_cast<int>(x);
}

std::uint64_t unsignedInteger(const Json& value, const std::string& field) {
    if (!value.is_number_unsigned()) throw FieldError{field, "expected an integer >= 0"};
    return value.get<std::uint64_t>();
}

std::string string(const Json& value, const std::string& field) {
    if (!value.is_string()) throw FieldError{field, "expected a string"};
    return value.get<std::string>();
}

bool boolean(const Json& value, const std::string& field) {
    if (!value.is_boolean()) throw FieldError{field, "expected true or false"};
    return value.get<bool>();
}

glm::dvec3 vector3(const Json& value, const std::string& field) {
    const auto isFiniteNumber = [](const Json& x) {
        return x.is_number() && std::isfinite(x.get<double>());
    };
    if (!value.is_array() || value.size() != 3 || !isFiniteNumber(value[0]) ||
        !isFiniteNumber(value[1]) || !isFiniteNumber(value[2]))
        throw FieldError{field, "expected an array of 3 numbers"};
    for (int k = 0; k < 3; ++k) {
        if (std::abs(value[k].get<double>()) > kMaxMagnitude)
            throw FieldError{field, "expected a number of magnitude at most 1e10"};
    }
    return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

// Optional fields: absent keeps the default, present must be well-typed.
template <class T, class Parse>
void optional(const Json& parent, const std::string& key, const std::string& where, T& out,
              Parse parse) {
    auto it = parent.find(key);
    if (it != parent.end()) out = parse(*it, join(where, key));
}

void readCriterionValues(const Json& parent, const std::string& key, const std::string& where,
                         CriterionValues& values) {
    auto it = parent.find(key);
    if (it == parent.end()) return;
    const std::string field = join(where, key);
    object(*it, field);
    optional(*it, "thirds", field, values.thirds, number);
    optional(*it, "normals", field, values.normals, number);
    optional(*it, "combo", field, values.combo, number);
}

void readSettings(const Json& root, PathFile& file) {
    auto it = root.find("settings");
    if (it == root.end()) return;
    const Json& settings = object(*it, "settings");
    if (auto orbitIt = settings.find("orbit"); orbitIt != settings.end()) {
        const std::string at = "settings.orbit";
        const Json& orbit = object(*orbitIt, at);
        OrbitSettings& out = file.orbit;
        if (orbit.contains("centre")) {
            out.centre = vector3(orbit["centre"], join(at, "centre"));
            out.centreGiven = true;
        }
        optional(orbit, "radius_min", at, out.radiusMin, number);
        optional(orbit, "radius_max", at, out.radiusMax, number);
        optional(orbit, "radius_delta", at, out.radiusDelta, number);
        optional(orbit, "z_scale", at, out.zScale, number);
        optional(orbit, "arc_deg", at, out.arcDeg, number);
        optional(orbit, "max_height", at, out.maxHeight, number);
        optional(orbit, "min_clearance", at, out.minClearance, number);
    }
    if (auto cameraIt = settings.find("camera"); cameraIt != settings.end()) {
        const std::string at = "settings.camera";
        const Json& camera = object(*cameraIt, at);
        CameraSettings& out = file.camera;
        optional(camera, "fov_deg", at, out.fovDeg, number);
        optional(camera, "height_min", at, out.heightMin, number);
        optional(camera, "height_max", at, out.heightMax, number);
        optional(camera, "pitch_min_deg", at, out.pitchMinDeg, number);
        optional(camera, "pitch_max_deg", at, out.pitchMaxDeg, number);
        optional(camera, "height_delta", at, out.heightDelta, number);
        optional(camera, "pitch_delta_deg", at, out.pitchDeltaDeg, number);
    }
    if (auto plannerIt = settings.find("planner"); plannerIt != settings.end()) {
        const std::string at = "settings.planner";
        const Json& planner = object(*plannerIt, at);
        PlannerSettings& out = file.planner;
        optional(planner, "nodes", at, out.nodes, smallInteger);
        optional(planner, "root_candidates", at, out.rootCandidates, smallInteger);
        optional(planner, "batch", at, out.batch, smallInteger);
        optional(planner, "criterion", at, out.criterion, string);
        if (!parseCriterion(out.criterion))
            throw FieldError{
                join(at, "criterion"),
                "expected thirds, normals, combo, flat or random, got \"" + out.criterion + "\""};
        optional(planner, "seed", at, out.seed, unsignedInteger);
        optional(planner, "max_evaluations", at, out.maxEvaluations, integer);
        readCriterionValues(planner, "high_weight", at, out.highWeight);
        readCriterionValues(planner, "expansion_start", at, out.expansionStart);
        optional(planner, "expansion_decay", at, out.expansionDecay, number);
        optional(planner, "pitch_limit_min_deg", at, out.pitchLimitMinDeg, number);
        optional(planner, "pitch_limit_max_deg", at, out.pitchLimitMaxDeg, number);
        optional(planner, "best_of", at, file.bestOf, smallInteger);
    }
    if (auto evaluationIt = settings.find("evaluation"); evaluationIt != settings.end()) {
        const std::string at = "settings.evaluation";
        const Json& evaluation = object(*evaluationIt, at);
        EvaluationSettings& out = file.evaluation;
        optional(evaluation, "width", at, out.width, smallInteger);
        optional(evaluation, "height", at, out.height, smallInteger);
        optional(evaluation, "subject_detector", at, out.subjectDetector, string);
        if (!parseDetector(out.subjectDetector))
            throw FieldError{join(at, "subject_detector"),
                             "expected mask or contour, got \"" + out.subjectDetector + "\""};
        optional(evaluation, "threshold", at, out.threshold, smallInteger);
        optional(evaluation, "normal_threshold", at, out.normalThreshold, number);
        optional(evaluation, "spp", at, out.spp, smallInteger);
        // Files from before the framing term have no "framing": they were planned without it.
        out.framing = false;
        optional(evaluation, "framing", at, out.framing, boolean);
        optional(evaluation, "framing_margin", at, out.framingMargin, number);
    }
    if (auto renderIt = settings.find("render"); renderIt != settings.end()) {
        const std::string at = "settings.render";
        const Json& render = object(*renderIt, at);
        RenderSettings& out = file.render;
        optional(render, "width", at, out.width, smallInteger);
        optional(render, "height", at, out.height, smallInteger);
        optional(render, "fps", at, out.fps, number);
        optional(render, "seconds", at, out.seconds, number);
        optional(render, "spp", at, out.spp, smallInteger);
        // The scene schema's ranges: a path file is a scene's plan, with its render settings.
        if (!(out.fps >= 0.001 && out.fps <= 1000.0))
            throw FieldError{join(at, "fps"), "expected a number in [0.001, 1000]"};
        if (!(out.seconds > 0.0)) throw FieldError{join(at, "seconds"), "expected a number > 0"};
        if (out.fps * out.seconds > 1'000'000.0)
            throw FieldError{join(at, "seconds"), "fps x seconds is more than 1000000 frames"};
    }
}

SceneReference readScene(const Json& value) {
    SceneReference scene;
    if (value.is_string()) {
        scene.sceneFile = value.get<std::string>();
        if (scene.sceneFile.empty()) throw FieldError{"scene", "expected a non-empty path"};
        return scene;
    }
    if (!value.is_object())
        throw FieldError{"scene", R"(expected a scene path or {"model": ..., "environment": ...})"};
    scene.model = string(require(value, "model", "scene"), "scene.model");
    if (scene.model.empty()) throw FieldError{"scene.model", "expected a non-empty path"};
    optional(value, "environment", "scene", scene.environment, string);
    if (scene.environment != "underwater" && scene.environment != "studio")
        throw FieldError{"scene.environment", R"(expected "underwater" or "studio")"};
    return scene;
}

PathKeyframe readKeyframe(const Json& value, std::size_t i) {
    const std::string at = "keyframes[" + std::to_string(i) + "]";
    object(value, at);
    PathKeyframe key;
    key.index = smallInteger(require(value, "index", at), join(at, "index"));
    if (key.index != static_cast<int>(i))
        throw FieldError{join(at, "index"), "expected " + std::to_string(i)};
    key.config.angleDeg = number(require(value, "angle_deg", at), join(at, "angle_deg"));
    key.config.radius = number(require(value, "radius", at), join(at, "radius"));
    key.config.height = number(require(value, "height", at), join(at, "height"));
    key.config.pitchDeg = number(require(value, "pitch_deg", at), join(at, "pitch_deg"));
    key.pose.position = vector3(require(value, "position", at), join(at, "position"));
    key.pose.direction = vector3(require(value, "direction", at), join(at, "direction"));
    if (!(glm::length(key.pose.direction) > 1e-12))
        throw FieldError{join(at, "direction"), "expected a non-zero vector"};
    key.pose.up = vector3(require(value, "up", at), join(at, "up"));
    key.thirdsError = number(require(value, "thirds_error", at), join(at, "thirds_error"));
    key.normalsFraction =
        number(require(value, "normals_fraction", at), join(at, "normals_fraction"));
    key.weight = number(require(value, "weight", at), join(at, "weight"));
    optional(value, "framing_penalty", at, key.framingPenalty, number);
    key.quality = number(require(value, "quality", at), join(at, "quality"));
    optional(value, "valid", at, key.valid, boolean);
    optional(value, "clearance", at, key.clearance, number);
    return key;
}

PathFile readPathJson(const Json& root) {
    object(root, "(top level)");
    PathFile file;
    if (string(require(root, "format", ""), "format") != kFormat)
        throw FieldError{"format", std::string("expected \"") + kFormat + "\""};
    const long version = integer(require(root, "version", ""), "version");
    if (version != kVersion)
        throw FieldError{"version", "unsupported version " + std::to_string(version) +
                                        " (this flypath reads version " + std::to_string(kVersion) +
                                        ")"};
    file.scene = readScene(require(root, "scene", ""));
    const std::string criterion = string(require(root, "criterion", ""), "criterion");
    const std::optional<Criterion> parsed = parseCriterion(criterion);
    if (!parsed) throw FieldError{"criterion", "expected thirds, normals, combo, flat or random"};
    file.criterion = *parsed;
    file.seed = unsignedInteger(require(root, "seed", ""), "seed");

    const Json& camera = object(require(root, "camera", ""), "camera");
    file.fovDeg = number(require(camera, "fov_deg", "camera"), "camera.fov_deg");
    file.aspect = number(require(camera, "aspect", "camera"), "camera.aspect");
    if (!(file.fovDeg > 0.0 && file.fovDeg < 180.0))
        throw FieldError{"camera.fov_deg", "expected a number in (0, 180)"};
    if (!(file.aspect > 0.0)) throw FieldError{"camera.aspect", "expected a number > 0"};

    const Json& keyframes = require(root, "keyframes", "");
    if (!keyframes.is_array() || keyframes.size() < 2)
        throw FieldError{"keyframes", "expected an array of at least 2 keyframes"};
    for (std::size_t i = 0; i < keyframes.size(); ++i) {
        file.keyframes.push_back(readKeyframe(keyframes[i], i));
        file.keyframes.back().pose.fovDeg = file.fovDeg;
    }
    file.averageQuality = number(require(root, "average_quality", ""), "average_quality");

    const Json& roadmap = object(require(root, "roadmap", ""), "roadmap");
    file.roadmapNodes = integer(require(roadmap, "nodes", "roadmap"), "roadmap.nodes");
    file.evaluations = integer(require(roadmap, "evaluations", "roadmap"), "roadmap.evaluations");
    if (auto tree = roadmap.find("tree"); tree != roadmap.end()) {
        if (!tree->is_array()) throw FieldError{"roadmap.tree", "expected an array"};
        for (std::size_t i = 0; i < tree->size(); ++i) {
            const std::string at = "roadmap.tree[" + std::to_string(i) + "]";
            const Json& entry = object((*tree)[i], at);
            PathRoadmapNode node;
            node.parent = smallInteger(require(entry, "parent", at), join(at, "parent"));
            if (node.parent < -1 || node.parent >= static_cast<int>(i))
                throw FieldError{join(at, "parent"), "expected -1 or an earlier node's index"};
            node.depth = smallInteger(require(entry, "depth", at), join(at, "depth"));
            node.config.angleDeg = number(require(entry, "angle_deg", at), join(at, "angle_deg"));
            node.config.radius = number(require(entry, "radius", at), join(at, "radius"));
            node.config.height = number(require(entry, "height", at), join(at, "height"));
            node.config.pitchDeg = number(require(entry, "pitch_deg", at), join(at, "pitch_deg"));
            node.quality = number(require(entry, "quality", at), join(at, "quality"));
            node.valid = boolean(require(entry, "valid", at), join(at, "valid"));
            file.roadmap.push_back(node);
        }
    }

    if (auto timing = root.find("timing"); timing != root.end()) {
        object(*timing, "timing");
        optional(*timing, "seconds", "timing", file.seconds, number);
        optional(*timing, "threads", "timing", file.threads, smallInteger);
    }

    const Json& playback = object(require(root, "playback", ""), "playback");
    PathPlayback& out = file.playback;
    out.minClearance =
        number(require(playback, "min_clearance", "playback"), "playback.min_clearance");
    out.framesChecked =
        integer(require(playback, "frames_checked", "playback"), "playback.frames_checked");
    optional(playback, "worst_frame", "playback", out.worstFrame, integer);
    optional(playback, "fps", "playback", out.fps, number);
    optional(playback, "seconds", "playback", out.seconds, number);
    if (playback.contains("thirds_error_min") || playback.contains("thirds_error_max")) {
        out.framingChecked = true;
        out.thirdsErrorMin =
            number(require(playback, "thirds_error_min", "playback"), "playback.thirds_error_min");
        out.thirdsErrorMax =
            number(require(playback, "thirds_error_max", "playback"), "playback.thirds_error_max");
    }
    if (auto raised = playback.find("raised_keyframes"); raised != playback.end()) {
        if (!raised->is_array())
            throw FieldError{"playback.raised_keyframes", "expected an array of integers"};
        for (std::size_t i = 0; i < raised->size(); ++i)
            out.raisedKeyframes.push_back(
                smallInteger((*raised)[i], "playback.raised_keyframes[" + std::to_string(i) + "]"));
    }
    readSettings(root, file);
    return file;
}

}  // namespace

std::string pathFileToJson(const PathFile& file) {
    OrderedJson root;
    root["format"] = kFormat;
    root["version"] = kVersion;
    if (file.scene.isModel()) {
        root["scene"] = {{"model", file.scene.model.string()},
                         {"environment", file.scene.environment}};
    } else {
        root["scene"] = file.scene.sceneFile.string();
    }
    root["criterion"] = criterionName(file.criterion);
    root["seed"] = file.seed;
    root["camera"] = {{"fov_deg", file.fovDeg}, {"aspect", file.aspect}};
    OrderedJson keyframes = OrderedJson::array();
    for (const PathKeyframe& key : file.keyframes) {
        keyframes.push_back({{"index", key.index},
                             {"angle_deg", key.config.angleDeg},
                             {"radius", key.config.radius},
                             {"height", key.config.height},
                             {"pitch_deg", key.config.pitchDeg},
                             {"position", vec3(key.pose.position)},
                             {"direction", vec3(key.pose.direction)},
                             {"up", vec3(key.pose.up)},
                             {"thirds_error", key.thirdsError},
                             {"normals_fraction", key.normalsFraction},
                             {"weight", key.weight},
                             {"framing_penalty", key.framingPenalty},
                             {"quality", key.quality},
                             {"valid", key.valid},
                             {"clearance", key.clearance}});
    }
    root["keyframes"] = std::move(keyframes);
    root["average_quality"] = file.averageQuality;
    OrderedJson roadmap = {{"nodes", file.roadmapNodes}, {"evaluations", file.evaluations}};
    if (!file.roadmap.empty()) {
        OrderedJson tree = OrderedJson::array();
        for (const PathRoadmapNode& node : file.roadmap) {
            tree.push_back({{"parent", node.parent},
                            {"depth", node.depth},
                            {"angle_deg", node.config.angleDeg},
                            {"radius", node.config.radius},
                            {"height", node.config.height},
                            {"pitch_deg", node.config.pitchDeg},
                            {"quality", node.quality},
                            {"valid", node.valid}});
        }
        roadmap["tree"] = std::move(tree);
    }
    root["roadmap"] = std::move(roadmap);
    root["timing"] = {{"seconds", file.seconds}, {"threads", file.threads}};
    const PathPlayback& playback = file.playback;
    OrderedJson playbackJson = {{"min_clearance", playback.minClearance},
                                {"frames_checked", playback.framesChecked},
                                {"worst_frame", playback.worstFrame},
                                {"fps", playback.fps},
                                {"seconds", playback.seconds}};
    if (playback.framingChecked) {
        playbackJson["thirds_error_min"] = playback.thirdsErrorMin;
        playbackJson["thirds_error_max"] = playback.thirdsErrorMax;
    }
    playbackJson["raised_keyframes"] = playback.raisedKeyframes;
    root["playback"] = std::move(playbackJson);
    root["settings"] = settingsJson(file);
    return root.dump(2) + "\n";
}

Expected<PathFile> pathFileFromJson(const std::string& text, const std::string& name) {
    Json root;
    try {
        root = Json::parse(text);
    } catch (const Json::exception& error) {  // syntax, or a number out of range
        return Error::badInput(name + ": not valid JSON: " + error.what());
    }
    try {
        return readPathJson(root);
    } catch (const FieldError& error) {
        return Error::badInput(name + ": " + error.field + ": " + error.problem);
    }
}

Status writePathFile(const std::filesystem::path& file, const PathFile& contents) {
    const std::string text = pathFileToJson(contents);
    // Non-finite numbers turn into null on the way out; never write a file we could not read.
    Expected<PathFile> check = pathFileFromJson(text, file.string());
    if (!check) return Error::runtime("refusing to write " + check.error().message);
    // A temporary name per process, removed on failure; errors carry the reason (disk full).
    return writeFileAtomically(file, text);
}

Expected<PathFile> readPathFile(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return Error::badInput(file.string() + ": cannot open the path file");
    std::ostringstream text;
    text << in.rdbuf();
    return pathFileFromJson(text.str(), file.string());
}

}  // namespace flypath
