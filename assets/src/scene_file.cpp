// Scene JSON (schema in docs/scene_schema.md and README "The scene file"): parsing, validation and
// the built-in scene's location. Every problem becomes one message naming the file and the JSON
// path, e.g. "scene.json: orbit.radius_min: expected a number >= 0, got \"far\"".
#include "flypath/assets/scene_file.h"

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "flypath/core/settings.h"

namespace flypath {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Limits that keep a typo from asking for a week of rendering or all of memory.
constexpr int kMaxImageDimension = 16384;
constexpr int kMaxSamplesPerPixel = 4096;
constexpr double kMaxFps = 1000.0;
constexpr double kMaxFrames = 1'000'000.0;  // fps * seconds
constexpr int kMaxNodes = 100'000;
constexpr int kMaxRootCandidates = 1'000'000;
constexpr int kMaxBatch = 4096;
constexpr long kMaxEvaluations = 1'000'000'000;
constexpr int kMaxEnvironmentElements = 100'000;  // rocks, seaweed strands, bubbles
constexpr double kMaxSeafloorCellsPerSide = 8192.0;
// Every number's magnitude: positions, lengths and intensities past it overflow the renderer
// (Embree intersects in single precision; noise lattices and colours are converted to integers
// and floats). The same bound as the glTF loader's largest coordinate.
constexpr double kMaxMagnitude = 1e10;
constexpr double kMinFps = 0.001;            // 1,000,000 frames then last under 32 years
constexpr double kMinCausticsScale = 0.001;  // its reciprocal scales world positions
constexpr std::size_t kMaxValueShownInErrors = 40;

const std::initializer_list<const char*> kEnvironmentNames = {"underwater", "studio"};
const std::initializer_list<const char*> kCriterionNames = {"thirds", "normals", "combo", "flat",
                                                            "random"};
const std::initializer_list<const char*> kDetectorNames = {"mask", "contour"};

// Thrown and caught inside this file only: loadSceneFile turns it into an Error.
struct SceneFileProblem {
    std::string jsonPath;
    std::string problem;
};

[[noreturn]] void fail(std::string jsonPath, std::string problem) {
    throw SceneFileProblem{std::move(jsonPath), std::move(problem)};
}

std::string shown(const Json& value) {
    std::string text = value.dump();
    if (text.size() > kMaxValueShownInErrors) {
        text = text.substr(0, kMaxValueShownInErrors - 3) + "...";
    }
    return text;
}

std::string formatNumber(double value) {
    std::ostringstream out;
    out.precision(10);
    out << value;
    return out.str();
}

std::string quotedList(std::initializer_list<const char*> names) {
    std::string text;
    std::size_t i = 0;
    for (const char* name : names) {
        if (i > 0) text += (i + 1 == names.size()) ? " or " : ", ";
        text += '"' + std::string(name) + '"';
        ++i;
    }
    return text;
}

// An allowed interval for a number; open ends exclude the bound itself.
struct Range {
    double min = -INFINITY;
    double max = INFINITY;
    bool minOpen = false;
    bool maxOpen = false;

    static Range atLeast(double low) { return {low, INFINITY, false, false}; }
    static Range above(double low) { return {low, INFINITY, true, false}; }
    static Range between(double low, double high) { return {low, high, false, false}; }

    bool contains(double v) const {
        if (!std::isfinite(v) || std::fabs(v) > kMaxMagnitude) return false;
        if (minOpen ? v <= min : v < min) return false;
        if (maxOpen ? v >= max : v > max) return false;
        return true;
    }

    std::string describe(const char* what) const {
        const bool bounded = std::isfinite(min), boundedAbove = std::isfinite(max);
        std::string text = what;
        if (bounded && boundedAbove) {
            text += std::string(" in ") + (minOpen ? "(" : "[") + formatNumber(min) + ", " +
                    formatNumber(max) + (maxOpen ? ")" : "]");
        } else if (bounded) {
            text += std::string(minOpen ? " > " : " >= ") + formatNumber(min);
        } else if (boundedAbove) {
            text += std::string(maxOpen ? " < " : " <= ") + formatNumber(max);
        }
        return text;
    }
};

const Range kAnyNumber{};
const Range kNonNegative = Range::atLeast(0.0);
const Range kPositive = Range::above(0.0);
const Range kUnitInterval = Range::between(0.0, 1.0);
const Range kPitchDeg = Range::between(-90.0, 90.0);

// One JSON object of the scene. Each reader records its key as known and leaves the target
// untouched when the key is absent, so absent keys keep the struct defaults. finish() then
// rejects any key nobody asked for (typos must not be silently ignored).
class Section {
public:
    Section(const Json& object, std::string path) : object_(object), path_(std::move(path)) {
        if (!object_.is_object()) fail(path_, "expected an object, got " + shown(object_));
    }

    std::string pathOf(const std::string& key) const {
        return path_.empty() ? key : path_ + "." + key;
    }

    const Json* find(const char* key) {
        if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
        const auto it = object_.find(key);
        return it == object_.end() ? nullptr : &*it;
    }

    std::optional<Section> child(const char* key) {
        const Json* value = find(key);
        if (!value) return std::nullopt;
        return Section(*value, pathOf(key));
    }

    void number(const char* key, double& out, const Range& range = kAnyNumber) {
        if (const Json* value = find(key)) out = readNumber(*value, pathOf(key), range);
    }

    template <class Int>
    void integer(const char* key, Int& out, long long min, long long max) {
        if (const Json* value = find(key)) {
            out = static_cast<Int>(readInteger(*value, pathOf(key), min, max));
        }
    }

    void seed(const char* key, std::uint64_t& out) {
        const Json* value = find(key);
        if (!value) return;
        if (value->is_number_unsigned()) {
            out = value->get<std::uint64_t>();
        } else if (value->is_number_integer() && value->get<long long>() >= 0) {
            out = static_cast<std::uint64_t>(value->get<long long>());
        } else {
            fail(pathOf(key), "expected an integer >= 0, got " + shown(*value));
        }
    }

    void boolean(const char* key, bool& out) {
        const Json* value = find(key);
        if (!value) return;
        if (!value->is_boolean()) fail(pathOf(key), "expected true or false, got " + shown(*value));
        out = value->get<bool>();
    }

    void text(const char* key, std::string& out) {
        if (const Json* value = find(key)) out = readText(*value, pathOf(key));
    }

    void choice(const char* key, std::string& out, std::initializer_list<const char*> names) {
        if (const Json* value = find(key)) out = readChoice(*value, pathOf(key), names);
    }

    // A fixed-length array of numbers, e.g. a position or a colour.
    void numbers(const char* key, double* out, std::size_t count, const Range& range) {
        const Json* value = find(key);
        if (!value) return;
        const std::string path = pathOf(key);
        if (!value->is_array() || value->size() != count) {
            fail(path, "expected an array of " + std::to_string(count) + " numbers, got " +
                           shown(*value));
        }
        for (std::size_t i = 0; i < count; ++i) {
            out[i] = readNumber((*value)[i], path + "[" + std::to_string(i) + "]", range);
        }
    }

    void vec3(const char* key, glm::dvec3& out, const Range& range = kAnyNumber) {
        double values[3] = {out.x, out.y, out.z};
        numbers(key, values, 3, range);
        out = {values[0], values[1], values[2]};
    }

    void vec2(const char* key, glm::dvec2& out, const Range& range = kAnyNumber) {
        double values[2] = {out.x, out.y};
        numbers(key, values, 2, range);
        out = {values[0], values[1]};
    }

    // An image size [width, height].
    void size(const char* key, int& width, int& height) {
        const Json* value = find(key);
        if (!value) return;
        const std::string path = pathOf(key);
        if (!value->is_array() || value->size() != 2) {
            fail(path, "expected [width, height], got " + shown(*value));
        }
        width = static_cast<int>(readInteger((*value)[0], path + "[0]", 1, kMaxImageDimension));
        height = static_cast<int>(readInteger((*value)[1], path + "[1]", 1, kMaxImageDimension));
    }

    void finish() const {
        for (const auto& [key, value] : object_.items()) {
            if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
            std::string expected;
            for (std::size_t i = 0; i < known_.size(); ++i) {
                expected += (i > 0 ? ", " : "") + known_[i];
            }
            fail(pathOf(key), "unknown key (expected one of: " + expected + ")");
        }
    }

    static double readNumber(const Json& value, const std::string& path, const Range& range) {
        if (!value.is_number()) {
            fail(path, "expected " + range.describe("a number") + ", got " + shown(value));
        }
        const double number = value.get<double>();
        if (std::fabs(number) > kMaxMagnitude) {
            fail(path, "expected " + range.describe("a number") + " and at most " +
                           formatNumber(kMaxMagnitude) + " in magnitude, got " + shown(value));
        }
        if (!range.contains(number)) {
            fail(path, "expected " + range.describe("a number") + ", got " + shown(value));
        }
        return number;
    }

    static long long readInteger(const Json& value, const std::string& path, long long min,
                                 long long max) {
        const Range range = Range::between(static_cast<double>(min), static_cast<double>(max));
        const std::string expected =
            "expected " + (max == LLONG_MAX ? Range::atLeast(static_cast<double>(min)) : range)
                              .describe("an integer");
        long long number = 0;
        if (value.is_number_unsigned()) {
            if (value.get<std::uint64_t>() > static_cast<std::uint64_t>(LLONG_MAX)) {
                fail(path, expected + ", got " + shown(value));
            }
            number = static_cast<long long>(value.get<std::uint64_t>());
        } else if (value.is_number_integer()) {
            number = value.get<long long>();
        } else if (value.is_number_float() && std::isfinite(value.get<double>()) &&
                   value.get<double>() == std::floor(value.get<double>()) &&
                   std::fabs(value.get<double>()) < 9.0e15) {
            number = static_cast<long long>(value.get<double>());  // 12.0 is an integer too
        } else {
            fail(path, expected + ", got " + shown(value));
        }
        if (number < min || number > max) fail(path, expected + ", got " + shown(value));
        return number;
    }

    static std::string readText(const Json& value, const std::string& path) {
        if (!value.is_string() || value.get<std::string>().empty()) {
            fail(path, "expected a non-empty string, got " + shown(value));
        }
        return value.get<std::string>();
    }

    static std::string readChoice(const Json& value, const std::string& path,
                                  std::initializer_list<const char*> names) {
        if (value.is_string()) {
            for (const char* name : names) {
                if (value.get<std::string>() == name) return name;
            }
        }
        fail(path, "expected " + quotedList(names) + ", got " + shown(value));
    }

private:
    const Json& object_;
    std::string path_;
    std::vector<std::string> known_;
};

void readSubject(Section section, SubjectSettings& subject, const fs::path& sceneDir) {
    const Json* model = section.find("model");
    if (!model)
        fail(section.pathOf("model"),
             "required (the subject's model: a .gltf, .glb, .obj or .ply file)");
    const std::string modelPath = section.pathOf("model");
    const fs::path modelFile = Section::readText(*model, modelPath);
    subject.model = (sceneDir / modelFile).lexically_normal();
    std::error_code error;
    if (!fs::is_regular_file(subject.model, error)) {
        fail(modelPath, "model file not found: " + subject.model.string());
    }
    section.vec3("translation", subject.translation);
    section.vec3("rotation_deg", subject.rotationDeg);
    section.number("scale", subject.scale, kPositive);
    section.boolean("place_on_ground", subject.placeOnGround);
    section.finish();
}

void readUnderwater(Section section, UnderwaterSettings& water) {
    section.vec3("water_color", water.waterColor, kUnitInterval);
    section.number("fog_density", water.fogDensity, kNonNegative);
    section.vec3("absorption", water.absorption, kNonNegative);
    section.number("seafloor_extent", water.seafloorExtent, kPositive);
    section.number("seafloor_resolution", water.seafloorResolution, kPositive);
    section.vec2("slope", water.slope, Range::between(-1.0, 1.0));
    section.number("ripple_amplitude", water.rippleAmplitude, kNonNegative);
    section.number("ripple_wavelength", water.rippleWavelength, kPositive);
    section.number("dune_amplitude", water.duneAmplitude, kNonNegative);
    section.integer("rocks", water.rocks, 0, kMaxEnvironmentElements);
    section.number("rock_size_min", water.rockSizeMin, kPositive);
    section.number("rock_size_max", water.rockSizeMax, kPositive);
    section.integer("seaweed", water.seaweed, 0, kMaxEnvironmentElements);
    section.number("seaweed_height_min", water.seaweedHeightMin, kPositive);
    section.number("seaweed_height_max", water.seaweedHeightMax, kPositive);
    section.number("seaweed_sway", water.seaweedSway, kNonNegative);
    section.integer("bubbles", water.bubbles, 0, kMaxEnvironmentElements);
    section.number("bubble_radius", water.bubbleRadius, kPositive);
    section.number("bubble_rise_speed", water.bubbleRiseSpeed, kNonNegative);
    section.number("caustics_strength", water.causticsStrength, kNonNegative);
    section.number("caustics_scale", water.causticsScale, Range::atLeast(kMinCausticsScale));
    section.number("caustics_speed", water.causticsSpeed, kNonNegative);
    section.number("sun_elevation_deg", water.sunElevationDeg, Range::between(0.0, 90.0));
    section.number("sun_azimuth_deg", water.sunAzimuthDeg, Range::between(-360.0, 360.0));
    section.number("sun_intensity", water.sunIntensity, kNonNegative);
    section.number("ambient", water.ambient, kNonNegative);
    section.number("shadow_fade_depth", water.shadowFadeDepth, kPositive);
    section.number("surface_height", water.surfaceHeight);
    section.finish();

    const std::string& path = "environment.underwater.";
    if (water.rockSizeMin > water.rockSizeMax) {
        fail(path + "rock_size_max", formatNumber(water.rockSizeMax) +
                                         " is less than rock_size_min " +
                                         formatNumber(water.rockSizeMin));
    }
    if (water.seaweedHeightMin > water.seaweedHeightMax) {
        fail(path + "seaweed_height_max", formatNumber(water.seaweedHeightMax) +
                                              " is less than seaweed_height_min " +
                                              formatNumber(water.seaweedHeightMin));
    }
    const double cellsPerSide = 2.0 * water.seafloorExtent / water.seafloorResolution;
    if (cellsPerSide > kMaxSeafloorCellsPerSide) {
        fail(path + "seafloor_resolution",
             "too fine for seafloor_extent " + formatNumber(water.seafloorExtent) + ": " +
                 formatNumber(std::ceil(cellsPerSide)) + " cells a side, at most " +
                 formatNumber(kMaxSeafloorCellsPerSide));
    }
}

void readStudio(Section section, StudioSettings& studio) {
    section.vec3("ground_color", studio.groundColor, kUnitInterval);
    section.vec3("sky_color", studio.skyColor, kUnitInterval);
    section.number("sun_elevation_deg", studio.sunElevationDeg, Range::between(0.0, 90.0));
    section.number("sun_azimuth_deg", studio.sunAzimuthDeg, Range::between(-360.0, 360.0));
    section.number("sun_intensity", studio.sunIntensity, kNonNegative);
    section.number("ambient", studio.ambient, kNonNegative);
    section.finish();
}

// "environment": "studio", or {"type": "studio", "underwater": {...}, "studio": {...}}. Both
// settings blocks may be present so that switching `type` keeps each environment's tuning.
void readEnvironment(const Json& value, SceneSettings& scene) {
    if (value.is_string()) {
        scene.environment = Section::readChoice(value, "environment", kEnvironmentNames);
        return;
    }
    if (!value.is_object()) {
        fail("environment",
             "expected " + quotedList(kEnvironmentNames) + " or an object, got " + shown(value));
    }
    Section section(value, "environment");
    section.choice("type", scene.environment, kEnvironmentNames);
    if (auto underwater = section.child("underwater"))
        readUnderwater(*underwater, scene.underwater);
    if (auto studio = section.child("studio")) readStudio(*studio, scene.studio);
    section.finish();
}

void readOrbit(Section section, OrbitSettings& orbit) {
    if (section.find("centre")) orbit.centreGiven = true;
    section.vec3("centre", orbit.centre);
    section.number("radius_min", orbit.radiusMin, kNonNegative);
    section.number("radius_max", orbit.radiusMax, kPositive);
    section.number("radius_delta", orbit.radiusDelta, kNonNegative);
    section.number("z_scale", orbit.zScale, kPositive);
    section.number("arc_deg", orbit.arcDeg, Range{0.0, 360.0, true, false});
    section.number("max_height", orbit.maxHeight);
    section.number("min_clearance", orbit.minClearance, kNonNegative);
    section.finish();
    if (orbit.radiusMin > orbit.radiusMax) {
        fail("orbit.radius_max", formatNumber(orbit.radiusMax) + " is less than radius_min " +
                                     formatNumber(orbit.radiusMin));
    }
}

void readCamera(Section section, CameraSettings& camera) {
    section.number("fov_deg", camera.fovDeg, Range{0.0, 180.0, true, true});
    section.number("height_min", camera.heightMin);
    section.number("height_max", camera.heightMax);
    section.number("pitch_min_deg", camera.pitchMinDeg, kPitchDeg);
    section.number("pitch_max_deg", camera.pitchMaxDeg, kPitchDeg);
    section.number("height_delta", camera.heightDelta, kNonNegative);
    section.number("pitch_delta_deg", camera.pitchDeltaDeg, Range::between(0.0, 180.0));
    section.finish();
    if (camera.heightMin > camera.heightMax) {
        fail("camera.height_max", formatNumber(camera.heightMax) + " is less than height_min " +
                                      formatNumber(camera.heightMin));
    }
    if (camera.pitchMinDeg > camera.pitchMaxDeg) {
        fail("camera.pitch_max_deg", formatNumber(camera.pitchMaxDeg) +
                                         " is less than pitch_min_deg " +
                                         formatNumber(camera.pitchMinDeg));
    }
}

// `thirds` is given as a thirds *error* threshold in high_weight (the paper's 0.04, as the README
// "planner" section states it) and stored as the quality 1 - error the planner compares against.
void readHighWeight(Section section, CriterionValues& values) {
    double thirdsError = 1.0 - values.thirds;
    section.number("thirds", thirdsError, kUnitInterval);
    values.thirds = 1.0 - thirdsError;
    section.number("normals", values.normals, kUnitInterval);
    section.number("combo", values.combo, Range::between(0.0, 2.0));
    section.finish();
}

void readQualities(Section section, CriterionValues& values) {
    section.number("thirds", values.thirds, kUnitInterval);
    section.number("normals", values.normals, kUnitInterval);
    section.number("combo", values.combo, Range::between(0.0, 2.0));
    section.finish();
}

void readPlanner(Section section, PlannerSettings& planner) {
    section.integer("nodes", planner.nodes, 2, kMaxNodes);
    section.integer("root_candidates", planner.rootCandidates, 1, kMaxRootCandidates);
    section.integer("batch", planner.batch, 1, kMaxBatch);
    section.choice("criterion", planner.criterion, kCriterionNames);
    section.seed("seed", planner.seed);
    section.integer("max_evaluations", planner.maxEvaluations, 1, kMaxEvaluations);
    if (auto highWeight = section.child("high_weight"))
        readHighWeight(*highWeight, planner.highWeight);
    if (auto start = section.child("expansion_start"))
        readQualities(*start, planner.expansionStart);
    section.number("expansion_decay", planner.expansionDecay, Range{0.0, 1.0, true, false});
    section.number("pitch_limit_min_deg", planner.pitchLimitMinDeg, kPitchDeg);
    section.number("pitch_limit_max_deg", planner.pitchLimitMaxDeg, kPitchDeg);
    section.finish();
    if (planner.pitchLimitMinDeg > planner.pitchLimitMaxDeg) {
        fail("planner.pitch_limit_max_deg", formatNumber(planner.pitchLimitMaxDeg) +
                                                " is less than pitch_limit_min_deg " +
                                                formatNumber(planner.pitchLimitMinDeg));
    }
    if (planner.maxEvaluations < planner.rootCandidates) {
        fail("planner.max_evaluations", std::to_string(planner.maxEvaluations) +
                                            " is less than root_candidates " +
                                            std::to_string(planner.rootCandidates));
    }
}

void readEvaluation(Section section, EvaluationSettings& evaluation) {
    section.size("size", evaluation.width, evaluation.height);
    section.choice("subject_detector", evaluation.subjectDetector, kDetectorNames);
    section.integer("threshold", evaluation.threshold, 0, 255);
    section.number("normal_threshold", evaluation.normalThreshold, Range::between(-1.0, 1.0));
    section.integer("spp", evaluation.spp, 1, kMaxSamplesPerPixel);
    section.boolean("framing", evaluation.framing);
    section.number("framing_margin", evaluation.framingMargin, Range::between(0.0, 0.25));
    section.finish();
}

void readRender(Section section, RenderSettings& render) {
    section.size("size", render.width, render.height);
    section.number("fps", render.fps, Range::between(kMinFps, kMaxFps));
    section.number("seconds", render.seconds, kPositive);
    section.integer("spp", render.spp, 1, kMaxSamplesPerPixel);
    section.finish();
    if (render.fps * render.seconds > kMaxFrames) {
        fail("render.seconds", formatNumber(render.seconds) + " s at " + formatNumber(render.fps) +
                                   " fps is more than " + formatNumber(kMaxFrames) + " frames");
    }
}

// Checks between sections, once every section has its final values.
void checkAcrossSections(const SceneSettings& scene) {
    if (scene.camera.heightMax > scene.orbit.maxHeight) {
        fail("camera.height_max", formatNumber(scene.camera.heightMax) +
                                      " is above orbit.max_height " +
                                      formatNumber(scene.orbit.maxHeight));
    }
    const PlannerSettings& planner = scene.planner;
    if (scene.camera.pitchMinDeg < planner.pitchLimitMinDeg ||
        scene.camera.pitchMaxDeg > planner.pitchLimitMaxDeg) {
        fail("camera.pitch_min_deg",
             "the initial pitch range [" + formatNumber(scene.camera.pitchMinDeg) + ", " +
                 formatNumber(scene.camera.pitchMaxDeg) + "] is outside planner's pitch limits [" +
                 formatNumber(planner.pitchLimitMinDeg) + ", " +
                 formatNumber(planner.pitchLimitMaxDeg) + "]");
    }
}

SceneSettings readScene(const Json& root, const fs::path& sceneFile) {
    SceneSettings scene;
    scene.file = sceneFile;
    Section section(root, "");
    section.text("description", scene.description);
    section.seed("seed", scene.seed);
    auto subject = section.child("subject");
    if (!subject) fail("subject", "required (an object naming the model)");
    readSubject(*subject, scene.subject, sceneFile.parent_path());
    if (const Json* environment = section.find("environment")) readEnvironment(*environment, scene);
    if (auto orbit = section.child("orbit")) readOrbit(*orbit, scene.orbit);
    if (auto camera = section.child("camera")) readCamera(*camera, scene.camera);
    if (auto planner = section.child("planner")) readPlanner(*planner, scene.planner);
    if (auto evaluation = section.child("evaluation"))
        readEvaluation(*evaluation, scene.evaluation);
    if (auto render = section.child("render")) readRender(*render, scene.render);
    section.finish();
    checkAcrossSections(scene);
    return scene;
}

fs::path absoluteNormal(const fs::path& path) {
    std::error_code error;
    fs::path absolute = fs::absolute(path, error);
    return (error ? path : absolute).lexically_normal();
}

}  // namespace

bool isEnvironmentName(const std::string& name) {
    for (const char* known : kEnvironmentNames) {
        if (name == known) return true;
    }
    return false;
}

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
    } catch (const SceneFileProblem& problem) {
        return Error::badInput(name + ": " + problem.jsonPath + ": " + problem.problem);
    }
}

SceneSettings sceneForModel(const fs::path& model, const std::string& environment) {
    if (!isEnvironmentName(environment)) {
        // The command line validates the name first; reaching this is a programming error.
        throw std::invalid_argument("unknown environment \"" + environment + "\" (expected " +
                                    quotedList(kEnvironmentNames) + ")");
    }
    SceneSettings scene;
    scene.subject.model = absoluteNormal(model);
    scene.subject.placeOnGround = true;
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
