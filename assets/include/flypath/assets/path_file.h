#pragma once
// path.json (docs/file_formats.md "The path file"): everything render, still --keyframe, report and
// export-gltf need, written atomically (temporary file + rename) and read back with errors naming
// the field. Doubles are written with round-trip precision: read(write(x)) == x exactly.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/core/expected.h"
#include "flypath/core/settings.h"

namespace flypath {

// The newest version pathFileToJson writes (plans on the ellipse are written as version 2, as
// they always were); the reader takes every version from 1 to this.
inline constexpr int kPathFileVersion = 3;

// What was planned: a scene file, or (--model) a model in an environment. Paths absolute.
struct SceneReference {
    std::filesystem::path sceneFile;
    std::filesystem::path model;
    EnvironmentType environment = EnvironmentType::Underwater;
    UpAxis up = UpAxis::Y;                                  // --model's --up; written only when z
    SubjectLighting lighting = SubjectLighting::Materials;  // --lighting, with a model
    bool isModel() const { return !model.empty(); }
};

// A keyframe's view of one subject, and of one point of interest (path.json version 2).
struct PathSubjectScore {
    std::string name;
    double pixelsFraction = 0.0;
    double thirdsError = 1.0;
};
struct PathPointScore {
    std::string name;
    bool framed = false;
    bool visible = false;
    double thirdsDistance = 1.0;
};

struct PathKeyframe {
    int index = 0;
    CameraConfig config;
    CameraPose pose;  // position, direction, up (fovDeg is the file's camera.fov_deg)
    // Version 3, footprint tracks: what the view aims at before its yaw (the spline turns
    // the view about it between keyframes).
    std::optional<glm::dvec3> aim;
    double thirdsError = 1.0;
    double normalsFraction = 0.0;
    double weight = 0.0;
    double framingPenalty = 0.0;  // ViewScores::framingPenalty
    double quality = 0.0;
    bool valid = true;
    double clearance = 0.0;                  // at the keyframe, as the evaluator measured it
    std::vector<PathSubjectScore> subjects;  // one per subject of the scene
    std::vector<PathPointScore> points;      // one per point of interest
};

// A point of interest as the plan resolved it (the report draws it).
struct PathPoint {
    std::string name;
    glm::dvec3 position{0.0};
    int minKeyframes = 1;
};

// One roadmap node, for the report's roadmap view ("roadmap.tree").
struct PathRoadmapNode {
    int parent = -1;
    int depth = 0;
    CameraConfig config;
    double quality = 0.0;
    bool valid = true;
    std::optional<glm::dvec3> aim;  // version 3, footprint tracks
};

struct PathPlayback {
    double minClearance = 0.0;
    long framesChecked = 0;
    long worstFrame = 0;
    bool framingChecked = false;  // thirds_error_min/max only present when true
    double thirdsErrorMin = 0.0;
    double thirdsErrorMax = 0.0;
    double fps = 30.0;
    double seconds = 15.0;
    std::vector<int> raisedKeyframes;  // keyframes the clearance repair lifted
    std::vector<int> easedKeyframes;   // keyframes the motion limits eased
    // The fastest changes over the played frames (a second), whatever the limits.
    double maxPitchRateDegS = 0.0;
    double maxYawRateDegS = 0.0;
    double maxHeightRate = 0.0;
};

struct PathFile {
    SceneReference scene;
    Criterion criterion = Criterion::Combo;
    std::uint64_t seed = 0;
    double fovDeg = 50.0;
    double aspect = 4.0 / 3.0;
    std::vector<PathKeyframe> keyframes;
    double averageQuality = 0.0;
    long roadmapNodes = 0;
    long evaluations = 0;
    std::vector<PathRoadmapNode> roadmap;  // optional in the file
    double seconds = 0.0;  // timing: the only part that may differ between identical runs
    int threads = 1;
    PathPlayback playback;
    int bestOf = 1;
    std::vector<std::string> subjectNames;  // the scene's subjects, in order
    std::vector<PathPoint> points;          // the scene's points of interest
    // Settings snapshot ("settings"): what the plan used, orbit centre resolved. Optional in
    // the file; absent values keep these defaults.
    OrbitSettings orbit;
    CameraSettings camera;
    PlannerSettings planner;
    EvaluationSettings evaluation;
    RenderSettings render;
    // settings.origin: where the scene's origin lies in the model file's own coordinates (its
    // own up axis), for a subject placed on the ground; export-gltf --model-frame puts the
    // camera back there. Absent for scenes that keep the positions they are given.
    std::optional<glm::dvec3> origin;
};

std::string pathFileToJson(const PathFile& file);
// `name` prefixes every error: "path.json: keyframes[3].position: expected an array of 3 numbers".
Expected<PathFile> pathFileFromJson(const std::string& text, const std::string& name);

Status writePathFile(const std::filesystem::path& file, const PathFile& contents);
Expected<PathFile> readPathFile(const std::filesystem::path& file);

}  // namespace flypath
