// One real model in every format flypath reads: the built-in wreck (scenes/shipwreck/wreck.glb)
// written here as plain glTF, Draco-compressed (draco::Encoder), meshopt-compressed
// (meshopt_encode*), as triangle strips, as fans and strips, as PLY and as OBJ+MTL. Each loads,
// and each shows the same subject: at one camera its subject pixels are within 2% of the
// plain glTF's (docs/own_model.md "Formats").
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "flypath/assets/model_loader.h"
#include "flypath/assets/scene_file.h"
#include "flypath/core/camera.h"
#include "flypath/renderer/render_scene.h"
#include "flypath/scoring/scores.h"
#include "support/compressed_gltf.h"
#include "support/gltf_builder.h"
#include "support/render_support.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using nlohmann::json;
using namespace flypath::testing;
namespace fs = std::filesystem;

// The wreck's one mesh, in the coordinates its file has after loading.
struct Source {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec4> colors;  // linear
    std::vector<std::uint32_t> indices;
};

Source loadWreck() {
    Expected<Model> model =
        loadModel(fs::path(FLYPATH_SOURCE_SCENES_DIR) / "shipwreck" / "wreck.glb");
    EXPECT_TRUE(model) << model.error().message;
    Source source;
    for (const TriangleMesh& mesh : model->meshes) {
        const auto base = std::uint32_t(source.positions.size());
        source.positions.insert(source.positions.end(), mesh.positions.begin(),
                                mesh.positions.end());
        source.normals.insert(source.normals.end(), mesh.normals.begin(), mesh.normals.end());
        if (mesh.colors.empty()) {
            source.colors.insert(source.colors.end(), mesh.positions.size(), glm::vec4(1.0f));
        } else {
            source.colors.insert(source.colors.end(), mesh.colors.begin(), mesh.colors.end());
        }
        for (const glm::uvec3& t : mesh.triangles) {
            source.indices.insert(source.indices.end(), {base + t.x, base + t.y, base + t.z});
        }
    }
    return source;
}

std::vector<float> flatten(const std::vector<glm::vec3>& v) {
    std::vector<float> out;
    for (const glm::vec3& p : v) out.insert(out.end(), {p.x, p.y, p.z});
    return out;
}

// POSITION, NORMAL and COLOR_0 accessors over plain float data; their attribute object.
json plainAttributes(GltfBuilder& builder, const Source& s) {
    std::vector<float> colors;
    for (const glm::vec4& c : s.colors) colors.insert(colors.end(), {c.r, c.g, c.b, c.a});
    return {
        {"POSITION", builder.addAccessor(builder.addView(flatten(s.positions)), kFloat,
                                         s.positions.size(), "VEC3")},
        {"NORMAL", builder.addAccessor(builder.addView(flatten(s.normals)), kFloat,
                                       s.normals.size(), "VEC3")},
        {"COLOR_0", builder.addAccessor(builder.addView(colors), kFloat, s.colors.size(), "VEC4")}};
}

fs::path writePlain(const Source& s, const fs::path& file) {
    GltfBuilder builder;
    const json attributes = plainAttributes(builder, s);
    builder.addMesh(
        {{"attributes", attributes}, {"indices", builder.addIndices(s.indices, kUnsignedInt)}});
    builder.setScene({builder.addNode({{"mesh", 0}})});
    return builder.writeGlb(file);
}

fs::path writeDraco(const Source& s, const fs::path& file) {
    draco::Mesh mesh;
    const int n = int(s.positions.size());
    mesh.set_num_points(n);
    auto add = [&](draco::GeometryAttribute::Type type, int components, const float* values) {
        return int(addDracoAttribute(mesh, type, components, draco::DT_FLOAT32, false, values,
                                     sizeof(float) * components)
                       ->unique_id());
    };
    const std::vector<float> positions = flatten(s.positions), normals = flatten(s.normals);
    std::vector<float> colors;
    for (const glm::vec4& c : s.colors) colors.insert(colors.end(), {c.r, c.g, c.b, c.a});
    const json ids = {{"POSITION", add(draco::GeometryAttribute::POSITION, 3, positions.data())},
                      {"NORMAL", add(draco::GeometryAttribute::NORMAL, 3, normals.data())},
                      {"COLOR_0", add(draco::GeometryAttribute::COLOR, 4, colors.data())}};
    addDracoFaces(mesh, s.indices);
    draco::Encoder encoder;  // edgebreaker, gltf-transform's default quantization
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 14);
    encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 10);
    encoder.SetAttributeQuantization(draco::GeometryAttribute::COLOR, 8);
    draco::EncoderBuffer out;
    EXPECT_TRUE(encoder.EncodeMeshToBuffer(mesh, &out).ok());

    GltfBuilder builder;
    const std::vector<unsigned char> bytes(out.data(), out.data() + out.size());
    const int view = builder.addView(bytes);
    const json attributes = {{"POSITION", builder.addAccessor(-1, kFloat, n, "VEC3")},
                             {"NORMAL", builder.addAccessor(-1, kFloat, n, "VEC3")},
                             {"COLOR_0", builder.addAccessor(-1, kFloat, n, "VEC4")}};
    builder.addMesh(
        {{"attributes", attributes},
         {"indices", builder.addAccessor(-1, kUnsignedInt, s.indices.size(), "SCALAR")},
         {"extensions",
          {{"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", ids}}}}}});
    builder.setScene({builder.addNode({{"mesh", 0}})});
    builder.useExtension("KHR_draco_mesh_compression", true);
    return builder.writeGlb(file);
}

fs::path writeMeshopt(const Source& s, const fs::path& file) {
    GltfBuilder builder;
    std::size_t fallback = 0;
    auto compressed = [&](const std::vector<unsigned char>& bytes, std::size_t count,
                          std::size_t stride, const char* mode, const char* filter,
                          bool attributes) {
        return addMeshoptView(builder, bytes, count, stride, mode, filter, attributes, fallback);
    };
    const std::size_t n = s.positions.size();
    const std::vector<float> positions = flatten(s.positions);
    std::vector<float> normals4;
    for (const glm::vec3& v : s.normals) normals4.insert(normals4.end(), {v.x, v.y, v.z, 0});
    std::vector<std::int8_t> octahedral(n * 4);
    meshopt_encodeFilterOct(octahedral.data(), n, 4, 8, normals4.data());
    std::vector<std::uint8_t> colors;
    for (const glm::vec4& c : s.colors) {
        for (int k = 0; k < 4; ++k) colors.push_back(std::uint8_t(std::lround(255.0f * c[k])));
    }
    const std::vector<unsigned char> indices = meshoptIndices(s.indices, n, true);
    const json attributes = {
        {"POSITION", builder.addAccessor(compressed(meshoptVertices(positions.data(), n, 12), n, 12,
                                                    "ATTRIBUTES", nullptr, true),
                                         kFloat, n, "VEC3")},
        {"NORMAL", builder.addAccessor(compressed(meshoptVertices(octahedral.data(), n, 4), n, 4,
                                                  "ATTRIBUTES", "OCTAHEDRAL", true),
                                       kByte, n, "VEC3", {{"normalized", true}})},
        {"COLOR_0", builder.addAccessor(compressed(meshoptVertices(colors.data(), n, 4), n, 4,
                                                   "ATTRIBUTES", nullptr, true),
                                        kUnsignedByte, n, "VEC4", {{"normalized", true}})}};
    builder.addMesh({{"attributes", attributes},
                     {"indices", builder.addAccessor(compressed(indices, s.indices.size(), 4,
                                                                "TRIANGLES", nullptr, false),
                                                     kUnsignedInt, s.indices.size(), "SCALAR")}});
    builder.setScene({builder.addNode({{"mesh", 0}})});
    builder.extraBuffers.push_back(
        {{"byteLength", fallback},
         {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    builder.useExtension("EXT_meshopt_compression", true);
    builder.useExtension("KHR_mesh_quantization", true);
    return builder.writeGlb(file);
}

std::vector<std::uint32_t> stripOf(const std::vector<std::uint32_t>& indices,
                                   std::size_t vertices) {
    std::vector<std::uint32_t> strip(meshopt_stripifyBound(indices.size()));
    // Restart index 0: strips are joined with degenerate triangles (glTF has no restart).
    strip.resize(meshopt_stripify(strip.data(), indices.data(), indices.size(), vertices, 0));
    return strip;
}

fs::path writeStrip(const Source& s, const fs::path& file) {
    GltfBuilder builder;
    const json attributes = plainAttributes(builder, s);
    builder.addMesh(
        {{"attributes", attributes},
         {"indices", builder.addIndices(stripOf(s.indices, s.positions.size()), kUnsignedInt)},
         {"mode", 5}});
    builder.setScene({builder.addNode({{"mesh", 0}})});
    return builder.writeGlb(file);
}

// Fans around vertices (greedy: chains of at least four triangles sharing the centre vertex,
// each a mode-6 primitive), the triangles left over as one strip.
fs::path writeFansAndStrip(const Source& s, const fs::path& file, std::size_t& fans) {
    const std::size_t triangles = s.indices.size() / 3;
    std::vector<std::vector<std::uint32_t>> around(s.positions.size());
    for (std::uint32_t t = 0; t < triangles; ++t) {
        for (int k = 0; k < 3; ++k) around[s.indices[3 * t + k]].push_back(t);
    }
    std::vector<bool> used(triangles, false);
    std::vector<std::vector<std::uint32_t>> fanIndices;
    for (std::uint32_t centre = 0; centre < s.positions.size(); ++centre) {
        // Each unused triangle around the centre as the edge (a, b) after the centre.
        std::map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> next;  // a -> (b, t)
        for (std::uint32_t t : around[centre]) {
            if (used[t]) continue;
            int k = 0;
            while (s.indices[3 * t + k] != centre) ++k;
            next.emplace(s.indices[3 * t + (k + 1) % 3],
                         std::make_pair(s.indices[3 * t + (k + 2) % 3], t));
        }
        std::set<std::uint32_t> ends;
        for (const auto& [a, bt] : next) ends.insert(bt.first);
        for (const auto& [start, unused] : next) {
            if (ends.count(start)) continue;  // not the start of a chain
            std::vector<std::uint32_t> chain = {centre, start};
            std::vector<std::uint32_t> chainTriangles;
            for (auto it = next.find(start); it != next.end() && !used[it->second.second];
                 it = next.find(chain.back())) {
                chainTriangles.push_back(it->second.second);
                chain.push_back(it->second.first);
                if (chainTriangles.size() > 64) break;
            }
            if (chainTriangles.size() < 4) continue;
            for (std::uint32_t t : chainTriangles) used[t] = true;
            fanIndices.push_back(chain);
        }
    }
    std::vector<std::uint32_t> rest;
    for (std::size_t t = 0; t < triangles; ++t) {
        if (!used[t]) rest.insert(rest.end(), &s.indices[3 * t], &s.indices[3 * t] + 3);
    }
    fans = fanIndices.size();

    GltfBuilder builder;
    const json attributes = plainAttributes(builder, s);
    json primitives = json::array();
    for (const auto& fan : fanIndices) {
        primitives.push_back({{"attributes", attributes},
                              {"indices", builder.addIndices(fan, kUnsignedInt)},
                              {"mode", 6}});
    }
    primitives.push_back(
        {{"attributes", attributes},
         {"indices", builder.addIndices(stripOf(rest, s.positions.size()), kUnsignedInt)},
         {"mode", 5}});
    builder.document["meshes"].push_back({{"primitives", primitives}});
    builder.setScene({builder.addNode({{"mesh", 0}})});
    return builder.writeGlb(file);
}

std::uint8_t srgb8(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    const float encoded = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return std::uint8_t(std::lround(255.0f * encoded));
}

fs::path writePly(const Source& s, const fs::path& file) {
    std::vector<unsigned char> bytes =
        plyHeader(s.positions.size(),
                  "property float x\nproperty float y\nproperty float z\n"
                  "property float nx\nproperty float ny\nproperty float nz\n"
                  "property uchar red\nproperty uchar green\nproperty uchar blue\n",
                  s.indices.size() / 3, "uchar int");
    auto put = [&](const void* data, std::size_t size) { appendBytes(bytes, data, size); };
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
        put(&s.positions[v], 12);
        put(&s.normals[v], 12);
        const std::uint8_t rgb[3] = {srgb8(s.colors[v].r), srgb8(s.colors[v].g),
                                     srgb8(s.colors[v].b)};
        put(rgb, 3);
    }
    for (std::size_t i = 0; i < s.indices.size(); i += 3) {
        const std::uint8_t three = 3;
        put(&three, 1);
        put(&s.indices[i], 12);
    }
    writeBytes(file, bytes);
    return file;
}

fs::path writeObj(const Source& s, const fs::path& file) {
    writeText(file.parent_path() / "wreck.mtl", "newmtl wood\nKd 0.55 0.4 0.3\n");
    std::string text =
        "# the built-in wreck, written by flypath's tests\nmtllib wreck.mtl\no wreck\n";
    char line[128];
    for (const glm::vec3& p : s.positions) {
        std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p.x, p.y, p.z);
        text += line;
    }
    for (const glm::vec3& n : s.normals) {
        std::snprintf(line, sizeof line, "vn %.6g %.6g %.6g\n", n.x, n.y, n.z);
        text += line;
    }
    text += "usemtl wood\n";
    for (std::size_t i = 0; i < s.indices.size(); i += 3) {
        std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", s.indices[i] + 1,
                      s.indices[i] + 1, s.indices[i + 1] + 1, s.indices[i + 1] + 1,
                      s.indices[i + 2] + 1, s.indices[i + 2] + 1);
        text += line;
    }
    writeText(file, text);
    return file;
}

// The subject pixels of `model` seen from one camera of the studio scene planned for `plain`.
long subjectPixels(Model model, const fs::path& plain) {
    SceneSettings settings = sceneForModel(plain, EnvironmentType::Studio);
    Expected<RenderScene> scene = RenderScene::fromModel(std::move(model), std::move(settings));
    EXPECT_TRUE(scene) << scene.error().message;
    if (!scene) return -1;
    const CameraPose pose = midRangePose(scene->settings(), 40.0);
    return scoreView(unshadedView(*scene, pose, 480, 270), ScoringSettings{}).subjectPixels;
}

TEST(ModelFormats, EveryFormatOfTheWreckShowsTheSameSubject) {
    TempDir dir;
    const Source wreck = loadWreck();
    ASSERT_GT(wreck.indices.size(), 30000u);
    const fs::path plain = writePlain(wreck, dir / "plain.glb");
    Expected<Model> reference = loadModel(plain);
    ASSERT_TRUE(reference) << reference.error().message;
    const long expected = subjectPixels(std::move(reference).value(), plain);
    ASSERT_GT(expected, 1000);

    std::size_t fans = 0;
    const std::vector<std::pair<const char*, fs::path>> versions = {
        {"Draco", writeDraco(wreck, dir / "draco.glb")},
        {"meshopt", writeMeshopt(wreck, dir / "meshopt.glb")},
        {"strip", writeStrip(wreck, dir / "strip.glb")},
        {"fans and strip", writeFansAndStrip(wreck, dir / "fans.glb", fans)},
        {"PLY", writePly(wreck, dir / "wreck.ply")},
        {"OBJ", writeObj(wreck, dir / "wreck.obj")},
    };
    EXPECT_GT(fans, 100u);
    for (const auto& [name, file] : versions) {
        SCOPED_TRACE(name);
        Expected<Model> model = loadModel(file);
        ASSERT_TRUE(model) << model.error().message;
        EXPECT_TRUE(model->warnings.empty()) << model->warnings.front();
        EXPECT_NEAR(double(model->triangleCount()), double(wreck.indices.size() / 3),
                    0.001 * double(wreck.indices.size() / 3));
        const long pixels = subjectPixels(std::move(model).value(), plain);
        std::printf("%-15s %ld subject pixels (plain glTF %ld, %+.3f%%)\n", name, pixels, expected,
                    100.0 * double(pixels - expected) / double(expected));
        EXPECT_NEAR(double(pixels), double(expected), 0.02 * double(expected));
    }
}

}  // namespace
}  // namespace flypath
