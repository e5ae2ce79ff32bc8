// Fuzz target body: the path.json reader (pathFileFromJson); what it accepts must write back
// (pathFileToJson) to a file it accepts again and that writes the same, and must be safe for what
// render, report and export-gltf do with it: the playback spline through the keyframes, the frame
// count of the path's render settings, and tiny renders from a keyframe and a frame, at the frame's
// time, of a scene built once (a one-triangle model in the studio; the path's own scene is a file
// the fuzzer cannot name).
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "flypath/assets/path_file.h"
#include "flypath/assets/scene_file.h"
#include "flypath/planner/spline.h"
#include "flypath/renderer/render_scene.h"
#include "fuzz_targets.h"

namespace {

flypath::RenderScene& studioScene() {
    static flypath::RenderScene scene = [] {
        flypath::Model model;
        flypath::TriangleMesh mesh;
        mesh.positions = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
        mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
        mesh.triangles = {{0, 1, 2}};
        model.meshes.push_back(mesh);
        flypath::Expected<flypath::RenderScene> built = flypath::RenderScene::fromModel(
            std::move(model),
            flypath::sceneForModel("triangle.glb", flypath::EnvironmentType::Studio));
        if (!built) throw flypath::fuzzing::FuzzFinding(built.error().message);
        return std::move(built).value();
    }();
    return scene;
}

void render(const flypath::CameraPose& pose) {
    flypath::RenderOptions options;
    options.width = 4;
    options.height = 3;
    options.parallel = false;
    flypath::ImageBuffers out;
    studioScene().render(pose, options, out);
}

}  // namespace

void flypath::fuzzing::runPathFileInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const flypath::Expected<flypath::PathFile> path = flypath::pathFileFromJson(text, "path.json");
    if (!path) return;
    const std::string written = flypath::pathFileToJson(*path);
    const flypath::Expected<flypath::PathFile> again =
        flypath::pathFileFromJson(written, "rewritten.json");
    if (!again) {
        throw FuzzFinding("a path file it read does not read back after writing (" +
                          again.error().message + ")");
    }
    if (flypath::pathFileToJson(*again) != written) {
        throw FuzzFinding("a path file it read, written and read back, writes differently");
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
    const long frame = std::max(0L, count - 1);
    flypath::CameraPose pose = spline.poseAt(flypath::playbackFrameParameter(frame, count));
    pose.fovDeg = path->fovDeg;
    (void)studioScene().setTime(double(frame) / path->render.fps);  // what render_job does
    render(pose);
    render(spline.keyframes().front());
}
