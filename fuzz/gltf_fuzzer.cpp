// libFuzzer target: the glTF loader on one .gltf (fuzz_gltf_text) or .glb (fuzz_gltf_binary)
// file, then every read a render makes of what it returned.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "flypath/renderer/gltf_loader.h"
#include "fuzz_support.h"

namespace {

// A loaded model must be safe to use: indices in range, attributes the right length, textures
// as large as they say. A violation aborts, which libFuzzer reports as a crash.
void check(bool condition) {
    if (!condition) std::abort();
}

void useModel(const flypath::Model& model) {
    const flypath::Bounds bounds = model.bounds();
    if (!bounds.empty()) {
        volatile float radius = bounds.radius();
        (void)radius;
    }
    std::size_t triangles = 0;
    for (const flypath::TriangleMesh& mesh : model.meshes) {
        check(mesh.normals.size() == mesh.positions.size());
        check(mesh.uvs.empty() || mesh.uvs.size() == mesh.positions.size());
        check(mesh.colors.empty() || mesh.colors.size() == mesh.positions.size());
        check(mesh.material >= -1 && mesh.material < int(model.materials.size()));
        for (const glm::uvec3& t : mesh.triangles) {
            for (int k = 0; k < 3; ++k) check(t[k] < mesh.positions.size());
        }
        triangles += mesh.triangles.size();
    }
    check(triangles == model.triangleCount());
    for (const flypath::Material& material : model.materials) {
        check(material.baseColorTexture >= -1 &&
              material.baseColorTexture < int(model.textures.size()));
    }
    const glm::vec2 uvs[] = {{0.0f, 0.0f},  {0.999f, 0.999f}, {-3.25f, 7.5f},
                             {1e9f, -1e9f}, {NAN, 0.5f},      {INFINITY, -INFINITY}};
    for (const flypath::Texture& texture : model.textures) {
        check(texture.width > 0 && texture.height > 0);
        check(texture.rgba.size() == std::size_t(texture.width) * std::size_t(texture.height) * 4);
        for (const glm::vec2& uv : uvs) {
            volatile float red = texture.sample(uv).r;
            (void)red;
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file =
        flypath::fuzzing::writeInput(std::string("model") + FLYPATH_FUZZ_EXTENSION, data, size);
    flypath::GltfLoadOptions options;
    // Small limits keep each run fast and memory bounded; the limit checks are fuzzed too.
    options.maxFileBytes = 4 << 20;  // room for the wreck seed (1.8 MB)
    options.maxTriangles = 200'000;
    options.maxTextureDimension = 1024;
    options.maxNodes = 10'000;
    options.maxNodeDepth = 64;
    const flypath::Expected<flypath::Model> model = flypath::loadGltf(file, options);
    if (model) useModel(*model);
    return 0;
}
