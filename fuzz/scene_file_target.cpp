// Fuzz target body: the scene JSON reader (loadSceneFile) on one file, then what plan, still and
// render do with the settings it accepts: the scene built around the subject, camera poses at
// the ends of every configured range, clearance queries and tiny renders at a time inside the
// fly-through. The subject file "wreck.glb" next to the input is a one-triangle model, so that
// inputs naming it get past the model check and the scene builds fast; the environment's
// element counts and seafloor resolution are capped for the same reason (their limits are
// the reader's job, checked above).
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "flypath/assets/scene_file.h"
#include "flypath/core/settings.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/renderer/render_scene.h"
#include "fuzz_support.h"
#include "fuzz_targets.h"

namespace {

// A .glb with one triangle, POSITION only.
std::string triangleGlb() {
    const std::string json =
        R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":36}],)"
        R"("bufferViews":[{"buffer":0,"byteLength":36}],"accessors":[{"bufferView":0,)"
        R"("componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}]})";
    std::string padded = json + std::string((4 - json.size() % 4) % 4, ' ');
    const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    auto u32 = [](std::uint32_t v) {
        return std::string{char(v & 0xFF), char(v >> 8 & 0xFF), char(v >> 16 & 0xFF),
                           char(v >> 24 & 0xFF)};
    };
    std::string bin(reinterpret_cast<const char*>(positions), sizeof positions);
    std::string body = u32(std::uint32_t(padded.size())) + u32(0x4E4F534A) + padded +
                       u32(std::uint32_t(bin.size())) + u32(0x004E4942) + bin;
    return "glTF" + u32(2) + u32(std::uint32_t(12 + body.size())) + body;
}

void check(bool condition, const char* what) {
    if (!condition) throw flypath::fuzzing::FuzzFinding(what);
}

void useScene(flypath::SceneSettings settings) {
    flypath::UnderwaterSettings& water = settings.underwater;
    water.seafloorResolution = std::max(water.seafloorResolution, water.seafloorExtent / 16.0);
    water.rocks = std::min(water.rocks, 3);
    water.seaweed = std::min(water.seaweed, 9);
    water.bubbles = std::min(water.bubbles, 40);
    flypath::BuildOptions options;  // small limits, in case an input names some other file
    options.limits.maxFileBytes = 1 << 20;
    options.limits.maxTriangles = 10'000;
    options.limits.maxTextureDimension = 256;
    flypath::Expected<flypath::RenderScene> scene = flypath::loadRenderScene(settings, options);
    if (!scene) return;
    const flypath::SceneSettings& s = scene->settings();
    (void)scene->groundHeight(s.orbit.centre.x, s.orbit.centre.z);
    (void)scene->setTime(s.render.seconds);

    flypath::RenderOptions evaluation;  // what the planner renders for each candidate view
    evaluation.width = 4;
    evaluation.height = 3;
    evaluation.spp = std::min(s.evaluation.spp, 2);
    evaluation.parallel = false;
    evaluation.shade = s.evaluation.subjectDetector == flypath::Detector::Contour;
    evaluation.subjectOnly = !evaluation.shade;
    flypath::RenderOptions frame = evaluation;  // a final frame
    frame.shade = true;
    frame.subjectOnly = false;
    flypath::ImageBuffers out;
    const double angles[] = {0.0, s.orbit.arcDeg};
    const double radii[] = {s.orbit.radiusMin, s.orbit.radiusMax};
    const double heights[] = {s.camera.heightMin, s.orbit.maxHeight};
    const double pitches[] = {s.planner.pitchLimitMinDeg, s.planner.pitchLimitMaxDeg};
    for (int corner = 0; corner < 4; ++corner) {
        const flypath::CameraConfig config{angles[corner & 1], radii[corner >> 1 & 1],
                                           heights[corner & 1], pitches[corner >> 1 & 1]};
        const flypath::CameraPose pose = flypath::poseFromConfig(config, s.orbit, s.camera.fovDeg);
        volatile double clearance = scene->clearance(pose.position);
        (void)clearance;
        scene->render(pose, corner == 3 ? frame : evaluation, out);
        check(out.id.size() == 12, "render buffers of the size asked for");
    }
}

}  // namespace

void flypath::fuzzing::runSceneFileInput(const std::uint8_t* data, std::size_t size) {
    static const bool modelWritten = [] {
        const std::string model = triangleGlb();
        std::ofstream(scratchFolder() / "wreck.glb", std::ios::binary)
            .write(model.data(), std::streamsize(model.size()));
        return true;
    }();
    (void)modelWritten;
    const auto file = writeInput("scene.json", data, size);
    Expected<SceneSettings> settings = loadSceneFile(file);
    if (settings) useScene(std::move(settings).value());
}
