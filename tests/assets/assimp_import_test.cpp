// What Assimp reads, as bytes and back (assimp_import.h), and the loader's two ways to run it:
// in a child process (the default) and in this one (the fuzz targets) give the same Model.
#include "assimp_import.h"

#include <gtest/gtest.h>

#include <cstring>

#include "flypath/assets/model_loader.h"
#include "support/gltf_builder.h"
#include "support/test_meshes.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using namespace flypath::testing;
namespace fs = std::filesystem;

assimp::ImportedScene sampleScene() {
    assimp::ImportedScene scene;
    scene.loaded = true;
    scene.importerError = "none";
    assimp::ImportedMesh mesh;
    mesh.name = "hull";
    mesh.hasTriangles = true;
    mesh.material = 1;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5f}};
    mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0.6f, 0.8f}};
    mesh.uvs = {{0, 0}, {1, 0}, {0, 1}};
    mesh.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 0.5f}};
    mesh.triangles = {{0, 1, 2}};
    scene.meshes.push_back(mesh);
    assimp::ImportedMesh lines;
    lines.name = "rigging";
    scene.meshes.push_back(lines);
    scene.materials.push_back({"DefaultMaterial", std::nullopt, std::nullopt, std::nullopt});
    scene.materials.push_back({"paint", glm::vec4(0.8f, 0.4f, 0.2f, 1), 0.5f, "paint.png"});
    assimp::ImportedNode root;
    root.transform = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assimp::ImportedNode child = root;
    child.parent = 0;
    child.transform[3] = 5;
    child.meshes = {0, 1};
    scene.nodes = {root, child};
    scene.opened = {{"missing.mtl", "was not found"}, {"model.mtl", ""}};
    return scene;
}

TEST(AssimpImport, EncodeAndDecodeKeepEverything) {
    const assimp::ImportedScene scene = sampleScene();
    const std::vector<unsigned char> bytes = assimp::encode(scene);
    const std::optional<assimp::ImportedScene> decoded = assimp::decode(bytes);
    ASSERT_TRUE(decoded);
    // Encoding is a function of the contents: equal bytes are equal scenes.
    EXPECT_TRUE(assimp::encode(*decoded) == bytes);
    EXPECT_EQ(decoded->meshes.at(0).colors.at(2).a, 0.5f);
    EXPECT_EQ(decoded->materials.at(1).diffuseTexture, "paint.png");
    EXPECT_FALSE(decoded->materials.at(0).opacity);
    EXPECT_EQ(decoded->nodes.at(1).parent, 0);
    EXPECT_EQ(decoded->nodes.at(1).transform[3], 5.0f);
    EXPECT_EQ(decoded->opened.at(0).refusal, "was not found");
}

TEST(AssimpImport, DecodeRefusesWhatEncodeDidNotWrite) {
    const std::vector<unsigned char> bytes = assimp::encode(sampleScene());
    for (std::size_t cut : {std::size_t(0), std::size_t(1), bytes.size() / 2, bytes.size() - 1}) {
        EXPECT_FALSE(assimp::decode(std::vector<unsigned char>(bytes.begin(), bytes.begin() + cut)))
            << cut;
    }
    std::vector<unsigned char> longer = bytes;
    longer.push_back(0);
    EXPECT_FALSE(assimp::decode(longer));
    // A child naming a later node as its parent.
    assimp::ImportedScene scene = sampleScene();
    scene.nodes[0].parent = 1;
    EXPECT_FALSE(assimp::decode(assimp::encode(scene)));
    // A count no file holds: refused, not allocated.
    std::vector<unsigned char> huge = bytes;
    const std::uint64_t count = ~std::uint64_t{0} / 2;
    std::memcpy(&huge[8 + 8 + 8 + 4], &count, sizeof count);  // magic, loaded, error "none"
    EXPECT_FALSE(assimp::decode(huge));
}

void expectSameModel(const Model& a, const Model& b) {
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (std::size_t m = 0; m < a.meshes.size(); ++m) {
        const TriangleMesh& x = a.meshes[m];
        const TriangleMesh& y = b.meshes[m];
        EXPECT_TRUE(x.positions == y.positions) << m;
        EXPECT_TRUE(x.normals == y.normals) << m;
        EXPECT_TRUE(x.uvs == y.uvs) << m;
        EXPECT_TRUE(x.colors == y.colors) << m;
        EXPECT_TRUE(x.triangles == y.triangles) << m;
        EXPECT_EQ(x.material, y.material) << m;
    }
    ASSERT_EQ(a.materials.size(), b.materials.size());
    for (std::size_t i = 0; i < a.materials.size(); ++i) {
        EXPECT_EQ(a.materials[i].baseColorFactor, b.materials[i].baseColorFactor);
        EXPECT_EQ(a.materials[i].baseColorTexture, b.materials[i].baseColorTexture);
    }
    ASSERT_EQ(a.textures.size(), b.textures.size());
    for (std::size_t i = 0; i < a.textures.size(); ++i) {
        EXPECT_TRUE(a.textures[i].rgba == b.textures[i].rgba);
    }
    EXPECT_EQ(a.warnings, b.warnings);
}

TEST(AssimpImport, AChildProcessLoadsWhatThisProcessLoads) {
    TempDir dir;
    const TestMesh mesh = gridMesh(7);
    writeText(dir / "grid.mtl", "newmtl painted\nKd 0.8 0.4 0.2\nd 0.5\nmap_Kd paint.png\n");
    writeBytes(dir / "paint.png", pngBytes(2, 1, {255, 0, 0, 255, 0, 0, 255, 255}));
    std::string obj = "mtllib grid.mtl\nmtllib absent.mtl\no grid\nusemtl painted\n";
    for (const glm::vec3& p : mesh.positions) {
        obj += "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) +
               "\n";
    }
    for (const glm::vec2& t : mesh.uvs) {
        obj += "vt " + std::to_string(t.x) + " " + std::to_string(t.y) + "\n";
    }
    for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
        obj += "f";
        for (int k = 0; k < 3; ++k) {
            const std::string v = std::to_string(mesh.indices[i + k] + 1);
            obj += " " + v + "/" + v;
        }
        obj += "\nl 1 2\n";  // and a line, which is skipped with a warning
    }
    writeText(dir / "grid.obj", obj);
    {
        std::vector<unsigned char> ply =
            plyHeader(3,
                      "property float x\nproperty float y\nproperty float z\n"
                      "property uchar red\nproperty uchar green\nproperty uchar blue\n",
                      1, "uchar uint");
        const float positions[9] = {0, 0, 0, 2, 0, 0, 0, 2, 1};
        for (int v = 0; v < 3; ++v) {
            appendBytes(ply, positions + 3 * v, 12);
            const unsigned char colour[3] = {std::uint8_t(80 * v), 200, 7};
            appendBytes(ply, colour, 3);
        }
        const unsigned char three = 3;
        const std::uint32_t corners[3] = {0, 1, 2};
        appendBytes(ply, &three, 1);
        appendBytes(ply, corners, 12);
        writeBytes(dir / "grid.ply", ply);
    }
    for (const char* name : {"grid.obj", "grid.ply"}) {
        SCOPED_TRACE(name);
        GltfLoadOptions here;
        here.isolateImporters = false;
        const Expected<Model> inProcess = loadModel(dir / name, here);
        const Expected<Model> isolated = loadModel(dir / name);
        ASSERT_TRUE(inProcess) << inProcess.error().message;
        ASSERT_TRUE(isolated) << isolated.error().message;
        EXPECT_GT(isolated->triangleCount(), 0u);
        expectSameModel(*inProcess, *isolated);
    }
}

}  // namespace
}  // namespace flypath
