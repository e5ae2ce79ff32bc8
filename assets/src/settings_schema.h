#pragma once
// The settings schema: one description of every setting, shared by scene files and path.json's
// "settings" block (docs/scene_schema.md). Each describe*() below lists a section's keys once,
// with their member, range and order checks, as calls on a visitor:
//   - Reader reads a JSON object into the struct: absent keys keep the struct's defaults,
//     present ones must be well typed and in range, unknown keys and enum names are errors
//     naming the JSON path ("orbit.radius_min: expected a number >= 0, got \"far\"").
//   - Writer writes the struct as a JSON object, keys in the order they are described.
// So a key, its range and its default exist in one place for both files.
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "flypath/core/settings.h"

namespace flypath::schema {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// Limits that keep a typo from asking for a week of rendering or all of memory.
constexpr int kMaxImageDimension = 16384;
constexpr int kMaxSamplesPerPixel = 4096;
constexpr int kMaxOcclusionRays = 16;  // studio.occlusion_rays, as the renderer traces at most
constexpr double kMaxFps = 1000.0;
constexpr double kMinFps = 0.001;           // 1,000,000 frames then last under 32 years
constexpr double kMaxFrames = 1'000'000.0;  // fps * seconds
constexpr int kMaxNodes = 100'000;
constexpr std::size_t kMaxSubjects = 255;  // the `subject` AOV holds 1-based indices in a byte
constexpr int kMaxRootCandidates = 1'000'000;
constexpr int kMaxBatch = 4096;
constexpr long kMaxEvaluations = 1'000'000'000;
constexpr int kMaxEnvironmentElements = 100'000;  // rocks, seaweed strands, bubbles
constexpr std::size_t kMaxFootprintPoints = 100'000;
constexpr double kMaxSeafloorCellsPerSide = 8192.0;
constexpr double kMinCausticsScale = 0.001;  // its reciprocal scales world positions
// Every number's magnitude: positions, lengths and intensities past it overflow the renderer
// (Embree intersects in single precision; noise lattices and colours are converted to integers
// and floats). The same bound as the glTF loader's largest coordinate.
constexpr double kMaxMagnitude = 1e10;

// A problem at a JSON path. Thrown by the readers and caught by the file's loader, which turns
// it into an Error naming the file; it never leaves the assets module.
struct Problem {
    std::string jsonPath;
    std::string problem;
};

[[noreturn]] void fail(std::string jsonPath, std::string problem);

// A JSON value for a message, cut to a readable length.
std::string shown(const Json& value);
// A number for a message: 10 significant digits, no trailing zeros.
std::string formatNumber(double value);

// An allowed interval for a number; open ends exclude the bound itself.
struct Range {
    double min = -INFINITY;
    double max = INFINITY;
    bool minOpen = false;
    bool maxOpen = false;

    static Range atLeast(double low) { return {low, INFINITY, false, false}; }
    static Range above(double low) { return {low, INFINITY, true, false}; }
    static Range between(double low, double high) { return {low, high, false, false}; }

    bool contains(double v) const;
    // "a number in [0, 1]", "a number >= 0", ...
    std::string describe(const char* what) const;
};

inline const Range kAnyNumber{};
inline const Range kNonNegative = Range::atLeast(0.0);
inline const Range kPositive = Range::above(0.0);
inline const Range kUnitInterval = Range::between(0.0, 1.0);
inline const Range kPitchDeg = Range::between(-90.0, 90.0);

// Reads one JSON object. Each reader records its key as known and leaves the target untouched
// when the key is absent; finish() then rejects any key nobody asked for (typos must not be
// silently ignored).
class Reader {
public:
    Reader(const Json& object, std::string path);

    std::string pathOf(const std::string& key) const;
    const Json* find(const char* key);

    // A nested object: read by `describe` if present, then checked for unknown keys.
    template <class Describe>
    void section(const char* key, Describe&& describe) {
        if (const Json* value = find(key)) {
            Reader child(*value, pathOf(key));
            describe(child);
            child.finish();
        }
    }

    // `given`, when set, records whether the key was present.
    void number(const char* key, double& out, const Range& range = kAnyNumber,
                bool* given = nullptr);
    template <class Int>
    void integer(const char* key, Int& out, long long min, long long max) {
        if (const Json* value = find(key)) {
            out = static_cast<Int>(readInteger(*value, pathOf(key), min, max));
        }
    }
    void seed(const char* key, std::uint64_t& out);
    void boolean(const char* key, bool& out);
    void text(const char* key, std::string& out);
    template <class Enum>
    void choice(const char* key, Enum& out, bool* given = nullptr) {
        if (const Json* value = find(key)) {
            out = readChoice<Enum>(*value, pathOf(key));
            if (given) *given = true;
        }
    }
    // A position or a colour. `given`, when set, records whether the key was present.
    void vec3(const char* key, glm::dvec3& out, const Range& range = kAnyNumber,
              bool* given = nullptr);
    void vec2(const char* key, glm::dvec2& out, const Range& range = kAnyNumber);
    // A list of [x, z] points, minCount to maxCount of them.
    void points2(const char* key, std::vector<glm::dvec2>& out, std::size_t minCount,
                 std::size_t maxCount);
    // Keys the writer writes only when `written` (they mean nothing otherwise); always read.
    template <class Describe>
    void group(bool /*written*/, Describe&& describe) {
        describe(*this);
    }
    // An image size: "width" and "height", or the shorthand "size": [width, height].
    void size(int& width, int& height);

    // low <= high, else an error at highKey ("12 is less than height_min 14").
    void order(const char* lowKey, double low, const char* highKey, double high);
    // A check across keys: an error at `key` saying `problem` unless `ok`.
    void require(bool ok, const char* key, const std::string& problem);

    void finish() const;

    static double readNumber(const Json& value, const std::string& path, const Range& range);
    static long long readInteger(const Json& value, const std::string& path, long long min,
                                 long long max);
    static std::string readText(const Json& value, const std::string& path);
    template <class Enum>
    static Enum readChoice(const Json& value, const std::string& path) {
        if (value.is_string()) {
            if (auto parsed = parseEnum<Enum>(value.get<std::string>())) return *parsed;
        }
        fail(path, "expected " + enumChoices<Enum>() + ", got " + shown(value));
    }

private:
    void numbers(const char* key, double* out, std::size_t count, const Range& range);

    const Json& object_;
    std::string path_;
    std::vector<std::string> known_;
};

// Writes one JSON object, keys in the order they are described. Checks are the reader's.
class Writer {
public:
    explicit Writer(OrderedJson& object) : object_(object) {}

    template <class Describe>
    void section(const char* key, Describe&& describe) {
        Writer child(object_[key] = OrderedJson::object());
        describe(child);
    }
    void number(const char* key, double value, const Range& = kAnyNumber, const bool* = nullptr) {
        object_[key] = value;
    }
    template <class Int>
    void integer(const char* key, Int value, long long, long long) {
        object_[key] = value;
    }
    void seed(const char* key, std::uint64_t value) { object_[key] = value; }
    void boolean(const char* key, bool value) { object_[key] = value; }
    void text(const char* key, const std::string& value) { object_[key] = value; }
    template <class Enum>
    void choice(const char* key, Enum value, const bool* = nullptr) {
        object_[key] = enumName(value);
    }
    void vec3(const char* key, const glm::dvec3& v, const Range& = kAnyNumber,
              const bool* = nullptr) {
        object_[key] = OrderedJson::array({v.x, v.y, v.z});
    }
    void vec2(const char* key, const glm::dvec2& v, const Range& = kAnyNumber) {
        object_[key] = OrderedJson::array({v.x, v.y});
    }
    void points2(const char* key, const std::vector<glm::dvec2>& points, std::size_t, std::size_t) {
        OrderedJson list = OrderedJson::array();
        for (const glm::dvec2& p : points) list.push_back(OrderedJson::array({p.x, p.y}));
        object_[key] = std::move(list);
    }
    template <class Describe>
    void group(bool written, Describe&& describe) {
        if (written) describe(*this);
    }
    void size(int width, int height) {
        object_["width"] = width;
        object_["height"] = height;
    }
    void order(const char*, double, const char*, double) {}
    void require(bool, const char*, const std::string&) {}

private:
    OrderedJson& object_;
};

// ---- The sections. `S` is the settings struct, const for the Writer.

template <class V, class S>
void describeOrbit(V& v, S& orbit) {
    v.vec3("centre", orbit.centre, kAnyNumber, &orbit.centreGiven);
    v.number("radius_min", orbit.radiusMin, kNonNegative);
    v.number("radius_max", orbit.radiusMax, kPositive);
    v.number("radius_delta", orbit.radiusDelta, kNonNegative);
    v.number("z_scale", orbit.zScale, kPositive);
    v.number("arc_deg", orbit.arcDeg, Range{0.0, 360.0, true, false});
    v.number("max_height", orbit.maxHeight);
    v.number("min_clearance", orbit.minClearance, kNonNegative);
    v.order("radius_min", orbit.radiusMin, "radius_max", orbit.radiusMax);
    // The footprint track's keys (docs/camera_track.md), written only on that track so that
    // ellipse plans write what they always did.
    v.group(orbit.shape == OrbitShape::Footprint, [&](auto& track) {
        track.choice("shape", orbit.shape, &orbit.shapeGiven);
        track.number("standoff_min", orbit.standoffMin, kNonNegative, &orbit.standoffMinGiven);
        track.number("standoff_max", orbit.standoffMax, kPositive, &orbit.standoffMaxGiven);
        track.number("standoff_delta", orbit.standoffDelta, kNonNegative,
                     &orbit.standoffDeltaGiven);
        track.require(!orbit.standoffMinGiven || !orbit.standoffMaxGiven ||
                          orbit.standoffMin <= orbit.standoffMax,
                      "standoff_max",
                      formatNumber(orbit.standoffMax) + " is less than standoff_min " +
                          formatNumber(orbit.standoffMin));
        track.points2("footprint", orbit.footprint, 1, kMaxFootprintPoints);
        track.points2("axis", orbit.axis, 2, 2);
        track.number("aim_height", orbit.aimHeight, kAnyNumber, &orbit.aimHeightGiven);
    });
}

template <class V, class S>
void describeCamera(V& v, S& camera) {
    v.number("fov_deg", camera.fovDeg, Range{0.0, 180.0, true, true});
    v.number("height_min", camera.heightMin);
    v.number("height_max", camera.heightMax);
    v.number("pitch_min_deg", camera.pitchMinDeg, kPitchDeg);
    v.number("pitch_max_deg", camera.pitchMaxDeg, kPitchDeg);
    v.number("height_delta", camera.heightDelta, kNonNegative);
    v.number("pitch_delta_deg", camera.pitchDeltaDeg, Range::between(0.0, 180.0));
    v.number("yaw_range_deg", camera.yawRangeDeg, Range::between(0.0, 180.0));
    v.number("yaw_delta_deg", camera.yawDeltaDeg, Range::between(0.0, 360.0));
    v.number("max_pitch_rate_deg_s", camera.maxPitchRateDegS, kNonNegative);
    v.number("max_yaw_rate_deg_s", camera.maxYawRateDegS, kNonNegative);
    v.number("max_height_rate", camera.maxHeightRate, kNonNegative);
    v.order("height_min", camera.heightMin, "height_max", camera.heightMax);
    v.order("pitch_min_deg", camera.pitchMinDeg, "pitch_max_deg", camera.pitchMaxDeg);
}

template <class V, class S>
void describePlanner(V& v, S& planner) {
    v.integer("nodes", planner.nodes, 2, kMaxNodes);
    v.integer("root_candidates", planner.rootCandidates, 1, kMaxRootCandidates);
    v.integer("batch", planner.batch, 1, kMaxBatch);
    v.choice("criterion", planner.criterion);
    v.seed("seed", planner.seed);
    v.integer("max_evaluations", planner.maxEvaluations, 1, kMaxEvaluations);
    // `thirds` here is the thirds *error* threshold (the paper's 0.04); the others are the
    // normals fraction and combo weight a node needs.
    v.section("high_weight", [&](auto& w) {
        w.number("thirds", planner.highWeightThirdsError, kUnitInterval);
        w.number("normals", planner.highWeightNormals, kUnitInterval);
        w.number("combo", planner.highWeightCombo, Range::between(0.0, 2.0));
    });
    v.section("expansion_start", [&](auto& w) {
        w.number("thirds", planner.expansionStart.thirds, kUnitInterval);
        w.number("normals", planner.expansionStart.normals, kUnitInterval);
        w.number("combo", planner.expansionStart.combo, Range::between(0.0, 2.0));
    });
    v.number("expansion_decay", planner.expansionDecay, Range{0.0, 1.0, true, false});
    v.number("pitch_limit_min_deg", planner.pitchLimitMinDeg, kPitchDeg);
    v.number("pitch_limit_max_deg", planner.pitchLimitMaxDeg, kPitchDeg);
    v.order("pitch_limit_min_deg", planner.pitchLimitMinDeg, "pitch_limit_max_deg",
            planner.pitchLimitMaxDeg);
    v.require(planner.maxEvaluations >= planner.rootCandidates, "max_evaluations",
              std::to_string(planner.maxEvaluations) + " is less than root_candidates " +
                  std::to_string(planner.rootCandidates));
}

template <class V, class S>
void describeEvaluation(V& v, S& evaluation) {
    v.size(evaluation.width, evaluation.height);
    v.choice("subject_detector", evaluation.subjectDetector);
    v.integer("threshold", evaluation.threshold, 0, 255);
    v.number("normal_threshold", evaluation.normalThreshold, Range::between(-1.0, 1.0));
    v.integer("spp", evaluation.spp, 1, kMaxSamplesPerPixel);
    v.boolean("framing", evaluation.framing);
    v.number("framing_margin", evaluation.framingMargin, Range::between(0.0, 0.25));
    v.number("subject_seen_fraction", evaluation.subjectSeenFraction, Range{0.0, 1.0, true, false});
    v.number("coverage_weight", evaluation.coverageWeight, kUnitInterval);
    v.number("point_framed_distance", evaluation.pointFramedDistance, Range{0.0, 1.0, true, false});
    v.number("point_weight", evaluation.pointWeight, Range::between(0.0, 2.0));
}

template <class V, class S>
void describeRender(V& v, S& render) {
    v.size(render.width, render.height);
    v.number("fps", render.fps, Range::between(kMinFps, kMaxFps));
    v.number("seconds", render.seconds, kPositive);
    v.choice("sampling", render.sampling);
    v.integer("spp", render.spp, 1, kMaxSamplesPerPixel);
    v.choice("tone_mapping", render.toneMapping);
    v.require(render.fps * render.seconds <= kMaxFrames, "seconds",
              formatNumber(render.seconds) + " s at " + formatNumber(render.fps) +
                  " fps is more than " + formatNumber(kMaxFrames) + " frames");
}

template <class V, class S>
void describeUnderwater(V& v, S& water) {
    v.vec3("water_color", water.waterColor, kUnitInterval);
    v.number("fog_density", water.fogDensity, kNonNegative);
    v.vec3("absorption", water.absorption, kNonNegative);
    v.number("seafloor_extent", water.seafloorExtent, kPositive);
    v.number("seafloor_resolution", water.seafloorResolution, kPositive);
    v.vec2("slope", water.slope, Range::between(-1.0, 1.0));
    v.number("ripple_amplitude", water.rippleAmplitude, kNonNegative);
    v.number("ripple_wavelength", water.rippleWavelength, kPositive);
    v.number("dune_amplitude", water.duneAmplitude, kNonNegative);
    v.integer("rocks", water.rocks, 0, kMaxEnvironmentElements);
    v.number("rock_size_min", water.rockSizeMin, kPositive);
    v.number("rock_size_max", water.rockSizeMax, kPositive);
    v.integer("seaweed", water.seaweed, 0, kMaxEnvironmentElements);
    v.number("seaweed_height_min", water.seaweedHeightMin, kPositive);
    v.number("seaweed_height_max", water.seaweedHeightMax, kPositive);
    v.number("seaweed_sway", water.seaweedSway, kNonNegative);
    v.integer("bubbles", water.bubbles, 0, kMaxEnvironmentElements);
    v.number("bubble_radius", water.bubbleRadius, kPositive);
    v.number("bubble_rise_speed", water.bubbleRiseSpeed, kNonNegative);
    v.number("caustics_strength", water.causticsStrength, kNonNegative);
    v.number("caustics_scale", water.causticsScale, Range::atLeast(kMinCausticsScale));
    v.number("caustics_speed", water.causticsSpeed, kNonNegative);
    v.number("sun_elevation_deg", water.sunElevationDeg, Range::between(0.0, 90.0));
    v.number("sun_azimuth_deg", water.sunAzimuthDeg, Range::between(-360.0, 360.0));
    v.number("sun_intensity", water.sunIntensity, kNonNegative);
    v.number("ambient", water.ambient, kNonNegative);
    v.number("shadow_fade_depth", water.shadowFadeDepth, kPositive);
    v.number("surface_height", water.surfaceHeight);
    v.order("rock_size_min", water.rockSizeMin, "rock_size_max", water.rockSizeMax);
    v.order("seaweed_height_min", water.seaweedHeightMin, "seaweed_height_max",
            water.seaweedHeightMax);
    const double cellsPerSide = 2.0 * water.seafloorExtent / water.seafloorResolution;
    v.require(cellsPerSide <= kMaxSeafloorCellsPerSide, "seafloor_resolution",
              "too fine for seafloor_extent " + formatNumber(water.seafloorExtent) + ": " +
                  formatNumber(std::ceil(cellsPerSide)) + " cells a side, at most " +
                  formatNumber(kMaxSeafloorCellsPerSide));
}

template <class V, class S>
void describeStudio(V& v, S& studio) {
    v.vec3("ground_color", studio.groundColor, kUnitInterval);
    v.vec3("sky_color", studio.skyColor, kUnitInterval);
    v.vec3("horizon_color", studio.horizonColor, kUnitInterval);
    v.number("sun_elevation_deg", studio.sunElevationDeg, Range::between(0.0, 90.0));
    v.number("sun_azimuth_deg", studio.sunAzimuthDeg, Range::between(-360.0, 360.0));
    v.number("sun_intensity", studio.sunIntensity, kNonNegative);
    v.number("sun_radius_deg", studio.sunRadiusDeg, Range::between(0.0, 45.0));
    v.number("ambient", studio.ambient, kNonNegative);
    v.integer("occlusion_rays", studio.occlusionRays, 0, kMaxOcclusionRays);
    v.number("occlusion_distance", studio.occlusionDistance, kPositive);
}

// The sections a plan depends on, as scene files and path.json both hold them. `extraPlanner`
// adds keys to the planner section (path.json's best_of).
template <class V, class Orbit, class Camera, class Planner, class Evaluation, class Render,
          class Extra>
void describePlanSettings(V& v, Orbit& orbit, Camera& camera, Planner& planner,
                          Evaluation& evaluation, Render& render, Extra&& extraPlanner) {
    v.section("orbit", [&](auto& s) { describeOrbit(s, orbit); });
    v.section("camera", [&](auto& s) { describeCamera(s, camera); });
    v.section("planner", [&](auto& s) {
        describePlanner(s, planner);
        extraPlanner(s);
    });
    v.section("evaluation", [&](auto& s) { describeEvaluation(s, evaluation); });
    v.section("render", [&](auto& s) { describeRender(s, render); });
}

// Checks between sections, once every section has its final values. `prefix` is the path of
// the object holding the sections ("" in scene files, "settings." in path.json).
void checkAcrossSections(const OrbitSettings& orbit, const CameraSettings& camera,
                         const PlannerSettings& planner, const std::string& prefix);

}  // namespace flypath::schema
