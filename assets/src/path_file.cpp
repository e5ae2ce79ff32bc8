#include "flypath/assets/path_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>
#include <utility>

#include "flypath/core/atomic_file.h"
#include "settings_schema.h"

namespace flypath {
namespace {

using OrderedJson = nlohmann::ordered_json;
using Json = nlohmann::json;

constexpr const char* kFormat = "flypath-path";
// Version 2 added yaw_deg, each keyframe's subjects and points_of_interest, the playback's
// measured rates and eased keyframes; version 1 files read with their defaults. Version 3 adds
// the footprint track (settings.orbit.shape and its geometry, each keyframe's and roadmap
// node's arc_position, standoff and aim); plans on the ellipse are written as version 2, as
// they always were.
constexpr int kVersion = kPathFileVersion;
constexpr int kEllipseVersion = 2;

OrderedJson vec3(const glm::dvec3& v) { return OrderedJson::array({v.x, v.y, v.z}); }

constexpr int kMaxBestOf = 10'000;

// The settings a plan used, as scene files hold them (settings_schema.h), plus best_of.
OrderedJson settingsJson(const PathFile& file) {
    OrderedJson settings = OrderedJson::object();
    schema::Writer writer(settings);
    schema::describePlanSettings(
        writer, file.orbit, file.camera, file.planner, file.evaluation, file.render,
        [&](schema::Writer& planner) { planner.integer("best_of", file.bestOf, 1, kMaxBestOf); });
    if (file.origin) writer.vec3("origin", *file.origin);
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
using schema::kMaxMagnitude;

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

// An optional array of objects at parent[key]: read(entry, "where.key[i]", i) for each.
template <class Read>
void eachObject(const Json& parent, const std::string& key, const std::string& where, Read read) {
    auto list = parent.find(key);
    if (list == parent.end()) return;
    const std::string field = join(where, key);
    if (!list->is_array()) throw FieldError{field, "expected an array"};
    for (std::size_t i = 0; i < list->size(); ++i) {
        const std::string at = field + "[" + std::to_string(i) + "]";
        read(object((*list)[i], at), at, i);
    }
}

// Absent: the defaults. Present: read and checked as a scene file's sections are. Either way
// the evaluation size ends resolved, as a plan writes it: the default height 0 ("the render's
// aspect") is no size the reader accepts, so a file without it wrote one it could not read.
void readSettings(const Json& root, PathFile& file) {
    auto it = root.find("settings");
    if (it == root.end()) {
        resolveEvaluationSize(file.evaluation, file.render);
        return;
    }
    // Files from before the framing term have no evaluation.framing: they were planned without.
    if (const auto evaluation = it->find("evaluation");
        evaluation != it->end() && evaluation->is_object() && !evaluation->contains("framing"))
        file.evaluation.framing = false;
    schema::Reader settings(*it, "settings");
    schema::describePlanSettings(
        settings, file.orbit, file.camera, file.planner, file.evaluation, file.render,
        [&](schema::Reader& planner) { planner.integer("best_of", file.bestOf, 1, kMaxBestOf); });
    bool originGiven = false;
    glm::dvec3 origin(0.0);
    settings.vec3("origin", origin, schema::kAnyNumber, &originGiven);
    if (originGiven) file.origin = origin;
    settings.finish();
    schema::checkAcrossSections(file.orbit, file.camera, file.planner, "settings.");
    resolveEvaluationSize(file.evaluation, file.render);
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
    if (auto environment = value.find("environment"); environment != value.end())
        scene.environment =
            schema::Reader::readChoice<EnvironmentType>(*environment, "scene.environment");
    if (auto up = value.find("up"); up != value.end())
        scene.up = schema::Reader::readChoice<UpAxis>(*up, "scene.up");
    if (auto lighting = value.find("lighting"); lighting != value.end())
        scene.lighting = schema::Reader::readChoice<SubjectLighting>(*lighting, "scene.lighting");
    return scene;
}

// Where a keyframe or roadmap node is on its track: angle_deg and radius on the ellipse; on a
// footprint track (version 3) standoff instead of radius, arc_position (angle_deg / 360) beside
// or instead of angle_deg, and the aim point.
void readTrackPlace(const Json& value, const std::string& at, CameraConfig& config,
                    std::optional<glm::dvec3>& aim) {
    if (value.contains("angle_deg") || !value.contains("arc_position")) {
        config.angleDeg = number(require(value, "angle_deg", at), join(at, "angle_deg"));
    } else {
        config.angleDeg = 360.0 * number(value["arc_position"], join(at, "arc_position"));
    }
    if (value.contains("standoff")) {
        config.radius = number(value["standoff"], join(at, "standoff"));
    } else {
        config.radius = number(require(value, "radius", at), join(at, "radius"));
    }
    if (auto found = value.find("aim"); found != value.end())
        aim = vector3(*found, join(at, "aim"));
}

// The same written: `track` is the keyframe's or node's object so far.
void writeTrackPlace(OrderedJson& track, const CameraConfig& config,
                     const std::optional<glm::dvec3>& aim, bool footprint) {
    if (!footprint) {
        track["angle_deg"] = config.angleDeg;
        track["radius"] = config.radius;
        return;
    }
    track["arc_position"] = config.angleDeg / 360.0;
    track["angle_deg"] = config.angleDeg;
    track["standoff"] = config.radius;
    if (aim) track["aim"] = vec3(*aim);
}

PathKeyframe readKeyframe(const Json& value, std::size_t i) {
    const std::string at = "keyframes[" + std::to_string(i) + "]";
    object(value, at);
    PathKeyframe key;
    key.index = smallInteger(require(value, "index", at), join(at, "index"));
    if (key.index != static_cast<int>(i))
        throw FieldError{join(at, "index"), "expected " + std::to_string(i)};
    readTrackPlace(value, at, key.config, key.aim);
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
    optional(value, "yaw_deg", at, key.config.yawDeg, number);
    eachObject(value, "subjects", at, [&](const Json& entry, const std::string& where, auto) {
        PathSubjectScore subject;
        subject.name = string(require(entry, "name", where), join(where, "name"));
        subject.pixelsFraction =
            number(require(entry, "pixels_fraction", where), join(where, "pixels_fraction"));
        subject.thirdsError =
            number(require(entry, "thirds_error", where), join(where, "thirds_error"));
        key.subjects.push_back(std::move(subject));
    });
    eachObject(
        value, "points_of_interest", at, [&](const Json& entry, const std::string& where, auto) {
            PathPointScore point;
            point.name = string(require(entry, "name", where), join(where, "name"));
            point.framed = boolean(require(entry, "framed", where), join(where, "framed"));
            optional(entry, "visible", where, point.visible, boolean);
            point.thirdsDistance =
                number(require(entry, "thirds_distance", where), join(where, "thirds_distance"));
            key.points.push_back(std::move(point));
        });
    return key;
}

std::vector<int> integers(const Json& parent, const char* key, const std::string& where) {
    std::vector<int> out;
    auto list = parent.find(key);
    if (list == parent.end()) return out;
    const std::string field = join(where, key);
    if (!list->is_array()) throw FieldError{field, "expected an array of integers"};
    for (std::size_t i = 0; i < list->size(); ++i)
        out.push_back(smallInteger((*list)[i], field + "[" + std::to_string(i) + "]"));
    return out;
}

PathFile readPathJson(const Json& root) {
    object(root, "(top level)");
    PathFile file;
    if (string(require(root, "format", ""), "format") != kFormat)
        throw FieldError{"format", std::string("expected \"") + kFormat + "\""};
    const long version = integer(require(root, "version", ""), "version");
    if (version < 1 || version > kVersion)
        throw FieldError{"version", "unsupported version " + std::to_string(version) +
                                        " (this flypath reads versions 1 to " +
                                        std::to_string(kVersion) + ")"};
    file.scene = readScene(require(root, "scene", ""));
    const std::string criterion = string(require(root, "criterion", ""), "criterion");
    const std::optional<Criterion> parsed = parseCriterion(criterion);
    if (!parsed) throw FieldError{"criterion", "expected " + enumChoices<Criterion>()};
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
    eachObject(
        roadmap, "tree", "roadmap", [&](const Json& entry, const std::string& at, std::size_t i) {
            PathRoadmapNode node;
            node.parent = smallInteger(require(entry, "parent", at), join(at, "parent"));
            if (node.parent < -1 || node.parent >= static_cast<int>(i))
                throw FieldError{join(at, "parent"), "expected -1 or an earlier node's index"};
            node.depth = smallInteger(require(entry, "depth", at), join(at, "depth"));
            readTrackPlace(entry, at, node.config, node.aim);
            node.config.height = number(require(entry, "height", at), join(at, "height"));
            node.config.pitchDeg = number(require(entry, "pitch_deg", at), join(at, "pitch_deg"));
            optional(entry, "yaw_deg", at, node.config.yawDeg, number);
            node.quality = number(require(entry, "quality", at), join(at, "quality"));
            node.valid = boolean(require(entry, "valid", at), join(at, "valid"));
            file.roadmap.push_back(node);
        });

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
    out.raisedKeyframes = integers(playback, "raised_keyframes", "playback");
    out.easedKeyframes = integers(playback, "eased_keyframes", "playback");
    optional(playback, "max_pitch_rate_deg_s", "playback", out.maxPitchRateDegS, number);
    optional(playback, "max_yaw_rate_deg_s", "playback", out.maxYawRateDegS, number);
    optional(playback, "max_height_rate", "playback", out.maxHeightRate, number);
    if (auto subjects = root.find("subjects"); subjects != root.end()) {
        if (!subjects->is_array()) throw FieldError{"subjects", "expected an array of names"};
        for (std::size_t i = 0; i < subjects->size(); ++i)
            file.subjectNames.push_back(
                string((*subjects)[i], "subjects[" + std::to_string(i) + "]"));
    }
    eachObject(root, "points_of_interest", "", [&](const Json& entry, const std::string& at, auto) {
        PathPoint point;
        point.name = string(require(entry, "name", at), join(at, "name"));
        point.position = vector3(require(entry, "position", at), join(at, "position"));
        optional(entry, "min_keyframes", at, point.minKeyframes, smallInteger);
        file.points.push_back(std::move(point));
    });
    readSettings(root, file);
    if (file.orbit.shape == OrbitShape::Footprint) {
        for (std::size_t i = 0; i < file.keyframes.size(); ++i)
            if (!file.keyframes[i].aim)
                throw FieldError{"keyframes[" + std::to_string(i) + "].aim",
                                 "missing (a footprint track's keyframes name their aim)"};
    }
    return file;
}

}  // namespace

std::string pathFileToJson(const PathFile& file) {
    OrderedJson root;
    root["format"] = kFormat;
    const bool footprint = file.orbit.shape == OrbitShape::Footprint;
    root["version"] = footprint ? kVersion : kEllipseVersion;
    if (file.scene.isModel()) {
        root["scene"] = {{"model", file.scene.model.string()},
                         {"environment", enumName(file.scene.environment)}};
        if (file.scene.up != UpAxis::Y) root["scene"]["up"] = enumName(file.scene.up);
        if (file.scene.lighting != SubjectLighting::Materials)
            root["scene"]["lighting"] = enumName(file.scene.lighting);
    } else {
        root["scene"] = file.scene.sceneFile.string();
    }
    root["criterion"] = criterionName(file.criterion);
    root["seed"] = file.seed;
    root["camera"] = {{"fov_deg", file.fovDeg}, {"aspect", file.aspect}};
    OrderedJson keyframes = OrderedJson::array();
    for (const PathKeyframe& key : file.keyframes) {
        OrderedJson entry = {{"index", key.index}};
        writeTrackPlace(entry, key.config, key.aim, footprint);
        entry.update(OrderedJson{{"height", key.config.height},
                                 {"pitch_deg", key.config.pitchDeg},
                                 {"yaw_deg", key.config.yawDeg},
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
        keyframes.push_back(std::move(entry));
        OrderedJson subjects = OrderedJson::array();
        for (const PathSubjectScore& subject : key.subjects) {
            subjects.push_back({{"name", subject.name},
                                {"pixels_fraction", subject.pixelsFraction},
                                {"thirds_error", subject.thirdsError}});
        }
        keyframes.back()["subjects"] = std::move(subjects);
        OrderedJson points = OrderedJson::array();
        for (const PathPointScore& point : key.points) {
            points.push_back({{"name", point.name},
                              {"framed", point.framed},
                              {"visible", point.visible},
                              {"thirds_distance", point.thirdsDistance}});
        }
        keyframes.back()["points_of_interest"] = std::move(points);
    }
    root["keyframes"] = std::move(keyframes);
    root["average_quality"] = file.averageQuality;
    OrderedJson roadmap = {{"nodes", file.roadmapNodes}, {"evaluations", file.evaluations}};
    if (!file.roadmap.empty()) {
        OrderedJson tree = OrderedJson::array();
        for (const PathRoadmapNode& node : file.roadmap) {
            OrderedJson entry = {{"parent", node.parent}, {"depth", node.depth}};
            writeTrackPlace(entry, node.config, node.aim, footprint);
            entry.update(OrderedJson{{"height", node.config.height},
                                     {"pitch_deg", node.config.pitchDeg},
                                     {"yaw_deg", node.config.yawDeg},
                                     {"quality", node.quality},
                                     {"valid", node.valid}});
            tree.push_back(std::move(entry));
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
    playbackJson["eased_keyframes"] = playback.easedKeyframes;
    playbackJson["max_pitch_rate_deg_s"] = playback.maxPitchRateDegS;
    playbackJson["max_yaw_rate_deg_s"] = playback.maxYawRateDegS;
    playbackJson["max_height_rate"] = playback.maxHeightRate;
    root["playback"] = std::move(playbackJson);
    root["subjects"] = file.subjectNames;
    OrderedJson points = OrderedJson::array();
    for (const PathPoint& point : file.points) {
        points.push_back({{"name", point.name},
                          {"position", vec3(point.position)},
                          {"min_keyframes", point.minKeyframes}});
    }
    root["points_of_interest"] = std::move(points);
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
    } catch (const schema::Problem& problem) {
        return Error::badInput(name + ": " + problem.jsonPath + ": " + problem.problem);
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
