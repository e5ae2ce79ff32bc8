// Fuzz target body: the path.json reader (pathFileFromJson); what it accepts must write back
// (pathFileToJson) to a file it accepts again, and must be safe for what render, report and
// export-gltf do with it before any heavy work: the playback spline through the keyframes and
// the frame count of the path's render settings.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "flypath/planner/path_file.h"
#include "flypath/planner/spline.h"
#include "fuzz_targets.h"

void flypath::fuzzing::runPathFileInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const flypath::Expected<flypath::PathFile> path = flypath::pathFileFromJson(text, "path.json");
    if (!path) return;
    if (!flypath::pathFileFromJson(flypath::pathFileToJson(*path), "rewritten.json")) {
        throw FuzzFinding("a path file it read does not read back after writing");
    }

    std::vector<flypath::CameraPose> keys;
    for (const flypath::PathKeyframe& key : path->keyframes) {
        flypath::CameraPose pose = key.pose;
        pose.fovDeg = path->fovDeg;
        keys.push_back(pose);
    }
    const flypath::CameraSpline spline(std::move(keys), 16);  // the commands use 256 samples
    for (const double u : {0.0, 0.37, 1.0}) {
        volatile double x = spline.poseAt(u).position.x;
        (void)x;
    }
    const long count = flypath::playbackFrameCount(path->render.fps, path->render.seconds);
    volatile double last = flypath::playbackFrameParameter(count - 1, count);
    (void)last;
}
