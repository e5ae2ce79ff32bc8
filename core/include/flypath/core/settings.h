#pragma once
// Everything a scene JSON file names (docs/scene_schema.md), with the
// paper's values as defaults; assets reads and checks them (settings_schema.h).
#include <array>
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/core/expected.h"

namespace flypath {

// How the subject is found in a view, what the planner maximizes and how it searches (README
// "Commands", plan: planner/objectives.h maps each criterion to an objective and a planner mode)
// and the world around the subject.
enum class Detector { Mask, Contour };
enum class Criterion { Thirds, Normals, Combo, Flat, Random };
enum class EnvironmentType { Underwater, Studio };
// How final frames are sampled (docs/rendering.md "Sampling").
enum class Sampling { Adaptive, Fixed };
// Which axis of a model file points up (docs/scene_schema.md "subject"): flypath's world is y-up,
// so a z-up file's (x, y, z) becomes (x, z, -y).
enum class UpAxis { Y, Z };
// How scene light becomes display light (docs/rendering.md "Tone mapping"): Khronos PBR Neutral,
// or none (clipped at 1).
enum class ToneMapping { PbrNeutral, None };
// How a subject is lit (docs/own_model.md "Materials"): as its materials say (KHR_materials_unlit),
// or every material lit, or every material unlit (a scan whose textures hold baked light).
enum class SubjectLighting { Materials, Lit, Unlit };

// Each enum's names as scene files, path.json and the command line spell them, in the order
// messages list them. One table an enum (settings.cpp), read both ways.
template <class Enum>
struct EnumName {
    Enum value;
    const char* name;
};
std::span<const EnumName<Detector>> enumNames(Detector);
std::span<const EnumName<Criterion>> enumNames(Criterion);
std::span<const EnumName<EnvironmentType>> enumNames(EnvironmentType);
std::span<const EnumName<Sampling>> enumNames(Sampling);
std::span<const EnumName<OrbitShape>> enumNames(OrbitShape);
std::span<const EnumName<UpAxis>> enumNames(UpAxis);
std::span<const EnumName<ToneMapping>> enumNames(ToneMapping);
std::span<const EnumName<SubjectLighting>> enumNames(SubjectLighting);

template <class Enum>
std::optional<Enum> parseEnum(std::string_view name) {
    for (const auto& entry : enumNames(Enum{}))
        if (name == entry.name) return entry.value;
    return std::nullopt;
}

template <class Enum>
const char* enumName(Enum value) {
    for (const auto& entry : enumNames(Enum{}))
        if (entry.value == value) return entry.name;
    return enumNames(Enum{}).front().name;
}

// "a", "b" or "c": the names for a message.
template <class Enum>
std::string enumChoices() {
    std::string text;
    const auto names = enumNames(Enum{});
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) text += (i + 1 == names.size()) ? " or " : ", ";
        text += '"' + std::string(names[i].name) + '"';
    }
    return text;
}

inline std::optional<Detector> parseDetector(std::string_view name) {
    return parseEnum<Detector>(name);
}
inline std::optional<Criterion> parseCriterion(std::string_view name) {
    return parseEnum<Criterion>(name);
}
inline const char* detectorName(Detector detector) { return enumName(detector); }
inline const char* criterionName(Criterion criterion) { return enumName(criterion); }

struct SubjectSettings {
    std::string name;             // for messages, scores and the report ("subject" when unnamed)
    std::filesystem::path model;  // absolute after loading
    glm::dvec3 translation{0.0};
    glm::dvec3 rotationDeg{0.0};  // applied X, then Y, then Z
    double scale = 1.0;
    bool placeOnGround = false;  // --model: drop the model onto the ground, centred at x=z=0
    UpAxis up = UpAxis::Y;       // the model file's up axis, turned to y before the placement
    // How much seeing this subject counts in the coverage term (docs/sites.md "Several subjects").
    double weight = 1.0;
    SubjectLighting lighting = SubjectLighting::Materials;
};

// A thing the planner should frame (docs/sites.md "Points of interest"): a world position, or the
// origin of a named glTF node of one subject (placed with it).
struct PointOfInterest {
    std::string name;
    glm::dvec3 position{0.0};  // world space; resolved from `node` when one is named
    std::string subject;       // with `node`: the subject's name
    std::string node;          // a glTF node name, empty when the position is given
    int minKeyframes = 1;      // keyframes that should frame it
    // Resolved with the scene: the subject (0-based) the point belongs to, the named one or the
    // one whose bounding box holds the position; -1 for none. A point is visible when the ray
    // from the camera meets nothing before it but its own subject.
    int subjectIndex = -1;
};

struct CameraSettings {
    double fovDeg = 50.0;
    double heightMin = 4.0;
    double heightMax = 12.0;
    double pitchMinDeg = 0.0;
    double pitchMaxDeg = 45.0;
    double heightDelta = 2.5;
    double pitchDeltaDeg = 7.5;
    // Free yaw (docs/sites.md "Free yaw"): the view may turn up to yawRangeDeg either side of the
    // orbit centre, a planner dimension with its own delta. 0 is the paper's look-at-centre.
    double yawRangeDeg = 0.0;
    double yawDeltaDeg = 5.0;
    // Motion limits over the played frames (docs/sites.md "Motion limits"); 0 is no limit.
    double maxPitchRateDegS = 0.0;
    double maxYawRateDegS = 0.0;
    double maxHeightRate = 0.0;  // scene units a second
};

// A setting with one value an objective (planner/objectives.h).
struct CriterionValues {
    double thirds = 0.0;
    double normals = 0.0;
    double combo = 0.0;
};

struct PlannerSettings {
    int nodes = 12;
    int rootCandidates = 200;
    int batch = 8;
    Criterion criterion = Criterion::Combo;
    std::uint64_t seed = 7;
    long maxEvaluations = 50'000;
    // High-weight list membership: a thirds error at most highWeightThirdsError (the paper's 0.04),
    // a normals fraction or combo weight at least these (Objective::highWeightQuality gives the
    // quality).
    double highWeightThirdsError = 0.04;
    double highWeightNormals = 0.25;
    double highWeightCombo = 1.21;
    // The random-node expansion threshold starts here and is multiplied by expansionDecay after
    // every iteration, so expansion never stalls.
    CriterionValues expansionStart{0.80, 0.10, 0.90};
    double expansionDecay = 0.995;
    double pitchLimitMinDeg = -10.0;  // clamp range for children (degrees below the horizon)
    double pitchLimitMaxDeg = 60.0;
};

struct EvaluationSettings {
    // The evaluation render's size. Height 0 (the default, when a scene file gives no
    // evaluation.size) means "the final render's aspect": resolveEvaluationSize sets it to
    // width x render height / render width, so what is scored is framed as the video.
    int width = 320;
    int height = 0;
    Detector subjectDetector = Detector::Mask;
    int threshold = 60;  // contour detector: binary threshold on 0-255 gray
    double normalThreshold = 0.7;
    int spp = 1;
    // Framing term (docs/scoring.md "The framing term"): the thirds and combo qualities lose the
    // share of the subject's projected bounding box that lies outside the frame shrunk by
    // framingMargin (a fraction of the width and of the height on every side). Off reproduces the
    // paper's scores.
    bool framing = true;
    double framingMargin = 0.03;
    // Several subjects: a subject counts as seen from this share of the frame's pixels, and
    // coverageWeight is how much of the view's quality depends on seeing each (docs/sites.md
    // "Several subjects"). A point of interest is framed within pointFramedDistance of a
    // thirds intersection, and pointWeight is what framing a still-needed point adds.
    double subjectSeenFraction = 0.005;
    double coverageWeight = 0.5;
    double pointFramedDistance = 0.04;
    double pointWeight = 0.5;
};

struct RenderSettings {
    int width = 1280;
    int height = 720;
    double fps = 30.0;
    double seconds = 15.0;
    // "adaptive": one sample a pixel, more (up to spp) only where the image needs them;
    // "fixed": spp samples in every pixel (docs/rendering.md "Sampling").
    Sampling sampling = Sampling::Adaptive;
    int spp = 16;
    ToneMapping toneMapping = ToneMapping::PbrNeutral;
};

// The height of an image `width` pixels wide with the render's aspect (at least 1).
int heightForRenderAspect(int width, const RenderSettings& render);
// Gives evaluation.height its value when it is 0 (the render's aspect at evaluation.width).
void resolveEvaluationSize(EvaluationSettings& evaluation, const RenderSettings& render);

struct UnderwaterSettings {
    glm::dvec3 waterColor{0.11, 0.32, 0.37};     // linear, what far things fade into
    double fogDensity = 0.02;                    // per scene unit (exponential scattering)
    glm::dvec3 absorption{0.025, 0.010, 0.008};  // per unit and channel: red goes first
    double seafloorExtent = 120.0;               // half size of the seafloor square
    double seafloorResolution = 1.0;             // grid spacing (ripples are shaded, not meshed)
    glm::dvec2 slope{0.08, 0.03};                // dy/dx, dy/dz
    double rippleAmplitude = 0.05;
    double rippleWavelength = 2.2;
    double duneAmplitude = 0.9;
    int rocks = 70;
    double rockSizeMin = 0.4;
    double rockSizeMax = 2.6;
    int seaweed = 160;
    double seaweedHeightMin = 1.0;
    double seaweedHeightMax = 3.5;
    double seaweedSway = 0.35;  // metres of sway at the tip
    int bubbles = 120;
    double bubbleRadius = 0.06;
    double bubbleRiseSpeed = 0.8;
    double causticsStrength = 0.5;
    double causticsScale = 3.0;
    double causticsSpeed = 0.6;
    double sunElevationDeg = 65.0;
    double sunAzimuthDeg = 30.0;
    double sunIntensity = 1.7;
    double ambient = 0.55;
    double shadowFadeDepth = 40.0;  // shadows fade over this distance below the surface
    double surfaceHeight = 30.0;    // world y of the water surface
};

struct StudioSettings {
    glm::dvec3 groundColor{0.16, 0.16, 0.16};  // the floor's albedo
    glm::dvec3 skyColor{0.24, 0.24, 0.25};     // the backdrop at the zenith
    // The backdrop at the horizon: the lit floor's colour, so that the floor runs into it.
    glm::dvec3 horizonColor{0.35, 0.35, 0.35};
    double sunElevationDeg = 55.0;  // the key light
    double sunAzimuthDeg = 35.0;
    double sunIntensity = 1.8;
    double sunRadiusDeg = 2.0;  // its angular radius: how soft its shadows are
    double ambient = 0.7;       // the sky's light
    // Sky occlusion: rays a sample and how far they look, in reference units (the built-in
    // wreck's radius is 13); 0 rays light every point by the whole sky.
    int occlusionRays = 6;
    double occlusionDistance = 4.0;
};

struct SceneSettings {
    std::filesystem::path file;  // the scene file (absolute), empty for --model scenes
    std::string description;     // free text for people reading the scene file
    std::uint64_t seed = 1;      // environment seed
    // One or more; subject pixels carry the 1-based index in the `subject` AOV. The first is
    // the one `subject` (the shorthand) names.
    std::vector<SubjectSettings> subjects{SubjectSettings{}};
    std::vector<PointOfInterest> pointsOfInterest;
    EnvironmentType environment = EnvironmentType::Underwater;
    UnderwaterSettings underwater;
    StudioSettings studio;
    OrbitSettings orbit;
    CameraSettings camera;
    PlannerSettings planner;
    EvaluationSettings evaluation;
    RenderSettings render;
};

}  // namespace flypath
