// Fuzz target body: the model loader on one .gltf (fuzz_gltf_text), .glb (fuzz_gltf_binary),
// .obj (fuzz_obj), .ply (fuzz_ply), .xyz (fuzz_xyz: point lines), .las (fuzz_las) or .model file
// (fuzz_formats: STL, FBX, COLLADA, 3DS, OFF) (the
// glTF targets reach the Draco and meshopt decoders, whose seeds scripts/fuzz.sh writes), then
// every read a render makes of what it returned, then what `still --model` does with it: the scene
// around the model (placed on the ground, orbit scaled to it), a clearance query and a tiny render.
// Even-sized inputs get the studio, odd-sized ones the underwater environment with a minimal
// seafloor (the full one takes too long per input).
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "flypath/assets/model_loader.h"
#include "flypath/assets/scene_file.h"
#include "flypath/core/settings.h"
#include "flypath/renderer/render_scene.h"
#include "fuzz_support.h"
#include "fuzz_targets.h"

namespace {

// A loaded model must be safe to use: indices in range, attributes the right length, textures
// as large as they say.
void check(bool condition, const char* what) {
    if (!condition) throw flypath::fuzzing::FuzzFinding(what);
}

void useModel(const flypath::Model& model) {
    const flypath::Bounds bounds = model.bounds();
    if (!bounds.empty()) {
        volatile float radius = bounds.radius();
        (void)radius;
    }
    std::size_t triangles = 0;
    for (const flypath::TriangleMesh& mesh : model.meshes) {
        check(mesh.normals.size() == mesh.positions.size(), "a normal per vertex");
        check(mesh.uvs.empty() || mesh.uvs.size() == mesh.positions.size(), "a uv per vertex");
        check(mesh.colors.empty() || mesh.colors.size() == mesh.positions.size(),
              "a colour per vertex");
        check(mesh.material >= -1 && mesh.material < int(model.materials.size()),
              "a material in range");
        check(!mesh.isPointCloud() ||
                  (mesh.pointRadii.size() == mesh.positions.size() && mesh.triangles.empty()),
              "a radius per point, and no triangles");
        for (const float radius : mesh.pointRadii) check(radius > 0.0f, "a radius above 0");
        for (const glm::uvec3& t : mesh.triangles) {
            for (int k = 0; k < 3; ++k) check(t[k] < mesh.positions.size(), "indices in range");
        }
        triangles += mesh.triangles.size();
    }
    check(triangles == model.triangleCount(), "the triangle count");
    for (const flypath::Material& material : model.materials) {
        check(material.baseColorTexture >= -1 &&
                  material.baseColorTexture < int(model.textures.size()),
              "a texture in range");
    }
    const glm::vec2 uvs[] = {{0.0f, 0.0f},  {0.999f, 0.999f}, {-3.25f, 7.5f},
                             {1e9f, -1e9f}, {NAN, 0.5f},      {INFINITY, -INFINITY}};
    for (const flypath::Texture& texture : model.textures) {
        check(texture.width > 0 && texture.height > 0, "a texture size");
        check(texture.rgba.size() == std::size_t(texture.width) * std::size_t(texture.height) * 4,
              "texels for the size");
        for (const glm::vec2& uv : uvs) {
            volatile float red = texture.sample(uv).r;
            (void)red;
        }
    }
}

void useScene(const std::filesystem::path& file, flypath::Model model, bool underwater) {
    flypath::SceneSettings settings = flypath::sceneForModel(
        file, underwater ? flypath::EnvironmentType::Underwater : flypath::EnvironmentType::Studio);
    flypath::UnderwaterSettings& water = settings.underwater;
    water.seafloorResolution = water.seafloorExtent / 4.0;
    water.rocks = 2;
    water.seaweed = 9;
    water.bubbles = 40;
    flypath::Expected<flypath::RenderScene> scene =
        flypath::RenderScene::fromModel(std::move(model), std::move(settings));
    if (!scene) return;
    const flypath::SceneSettings& s = scene->settings();
    const flypath::CameraConfig config{30.0, 0.5 * (s.orbit.radiusMin + s.orbit.radiusMax),
                                       0.5 * (s.camera.heightMin + s.camera.heightMax),
                                       0.5 * (s.camera.pitchMinDeg + s.camera.pitchMaxDeg)};
    const flypath::CameraPose pose = flypath::poseFromConfig(config, s.orbit, s.camera.fovDeg);
    volatile double clearance = scene->clearance(pose.position);
    (void)clearance;
    (void)scene->setTime(1.5);
    flypath::RenderOptions options;
    options.width = 8;
    options.height = 6;
    options.parallel = false;
    flypath::ImageBuffers out;
    scene->render(pose, options, out);
    check(out.width == 8 && out.height == 6 && out.id.size() == 48 && out.depth.size() == 48,
          "render buffers of the size asked for");
}

}  // namespace

void flypath::fuzzing::runModelInput(const std::uint8_t* data, std::size_t size,
                                     const char* extension) {
    const auto file = writeInput(std::string("model") + extension, data, size);
    GltfLoadOptions options;
    // Small limits keep each run fast and memory bounded; the limit checks are fuzzed too.
    options.maxFileBytes = 4 << 20;
    options.maxTriangles = 200'000;
    options.maxTextureDimension = 1024;
    options.maxNodes = 10'000;
    options.maxNodeDepth = 64;
    // Assimp in this process, where the sanitizers and libFuzzer see what it does; the program
    // runs it in a child process (GltfLoadOptions::isolateImporters), which would hide that.
    options.isolateImporters = false;
    Expected<Model> model = loadModel(file, options);
    if (!model) return;
    useModel(*model);
    useScene(file, std::move(model).value(), size % 2 == 1);
}
