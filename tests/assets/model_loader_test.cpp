// OBJ (with MTL and textures) and PLY (with vertex colours) through Assimp onto the same Model,
// with the glTF loader's limits, URI sandbox and error style; files written here as text.
#include "flypath/assets/model_loader.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "support/gltf_builder.h"
#include "support/load_errors.h"
#include "support/survey_models.h"
#include "support/test_meshes.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using namespace flypath::testing;
namespace fs = std::filesystem;

// The grid as OBJ text: v, vt (v up, as OBJ has it), vn, and faces v/vt/vn.
std::string objText(const TestMesh& mesh, const std::string& header = "",
                    const std::string& material = "") {
    std::string text = header;
    for (const glm::vec3& p : mesh.positions) {
        text += "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) +
                "\n";
    }
    for (const glm::vec2& t : mesh.uvs) {
        text += "vt " + std::to_string(t.x) + " " + std::to_string(1.0f - t.y) + "\n";
    }
    for (const glm::vec3& n : mesh.normals) {
        text += "vn " + std::to_string(n.x) + " " + std::to_string(n.y) + " " +
                std::to_string(n.z) + "\n";
    }
    if (!material.empty()) text += "usemtl " + material + "\n";
    for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
        text += "f";
        for (int k = 0; k < 3; ++k) {
            const std::string v = std::to_string(mesh.indices[i + k] + 1);
            text += " " + v + "/" + v + "/" + v;
        }
        text += "\n";
    }
    return text;
}

std::string plyAscii(const TestMesh& mesh) {
    std::string text = "ply\nformat ascii 1.0\ncomment made by flypath's tests\nelement vertex " +
                       std::to_string(mesh.positions.size()) +
                       "\nproperty float x\nproperty float y\nproperty float z\n"
                       "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                       "element face " +
                       std::to_string(mesh.indices.size() / 3) +
                       "\nproperty list uchar int vertex_indices\nend_header\n";
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        const glm::vec3& p = mesh.positions[v];
        const glm::u8vec4& c = mesh.colors[v];
        text += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + " " +
                std::to_string(c.r) + " " + std::to_string(c.g) + " " + std::to_string(c.b) + "\n";
    }
    for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
        text += "3 " + std::to_string(mesh.indices[i]) + " " + std::to_string(mesh.indices[i + 1]) +
                " " + std::to_string(mesh.indices[i + 2]) + "\n";
    }
    return text;
}

std::vector<unsigned char> plyBinary(const TestMesh& mesh, const char* countType = "uchar") {
    std::vector<unsigned char> bytes =
        plyHeader(mesh.positions.size(),
                  "property float x\nproperty float y\nproperty float z\n"
                  "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                  "property uchar alpha\n",
                  mesh.indices.size() / 3, std::string(countType) + " uint");
    auto put = [&](const void* data, std::size_t size) { appendBytes(bytes, data, size); };
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        put(&mesh.positions[v], 12);
        put(&mesh.colors[v], 4);
    }
    const bool wide = std::string(countType) == "int";
    for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
        if (wide) {
            const std::int32_t three = 3;
            put(&three, 4);
        } else {
            const std::uint8_t three = 3;
            put(&three, 1);
        }
        put(&mesh.indices[i], 12);
    }
    return bytes;
}

TEST(ObjLoader, LoadsGeometryUvsNormalsAndTheMtlMaterialWithItsTexture) {
    TempDir dir;
    const TestMesh mesh = gridMesh(6);
    writeText(dir / "grid.mtl", "newmtl painted\nKd 0.8 0.4 0.2\nd 0.5\nmap_Kd paint.png\n");
    const std::vector<unsigned char> texels = {255, 0, 0,   255, 0,   255, 0,   255,
                                               0,   0, 255, 255, 255, 255, 255, 255};
    writeBytes(dir / "paint.png", pngBytes(2, 2, texels));
    const auto file = dir / "grid.obj";
    writeText(file, objText(mesh, "mtllib grid.mtl\no grid\n", "painted"));

    const Expected<Model> model = loadModel(file);
    ASSERT_TRUE(expectLoadedAs(model, mesh, 1e-5f, true, false));
    ASSERT_EQ(model->materials.size(), 1u);
    EXPECT_NEAR(model->materials[0].baseColorFactor.r, 0.8f, 1e-6f);
    EXPECT_NEAR(model->materials[0].baseColorFactor.a, 0.5f, 1e-6f);
    EXPECT_EQ(model->materials[0].alphaMode, AlphaMode::Blend) << "d below 1 covers in part";
    ASSERT_EQ(model->materials[0].baseColorTexture, 0);
    ASSERT_EQ(model->textures.size(), 1u);
    EXPECT_EQ(model->textures[0].width, 2);
    EXPECT_EQ(model->textures[0].rgba[0], 255);  // texel (0,0) red, row 0 at the top
    EXPECT_EQ(model->meshes.at(0).material, 0);
}

TEST(ObjLoader, MtlTrIsOneMinusDAndAnOpaqueMaterialStaysOpaque) {
    for (const auto& [line, alpha, mode] : {std::tuple{"Tr 0.25", 0.75f, AlphaMode::Blend},
                                            std::tuple{"d 1", 1.0f, AlphaMode::Opaque}}) {
        SCOPED_TRACE(line);
        TempDir dir;
        const TestMesh mesh = gridMesh(2);
        writeText(dir / "grid.mtl", std::string("newmtl glass\nKd 0.5 0.5 0.5\n") + line + "\n");
        const auto file = dir / "grid.obj";
        writeText(file, objText(mesh, "mtllib grid.mtl\no grid\n", "glass"));
        const Expected<Model> model = loadModel(file);
        ASSERT_TRUE(model) << model.error().message;
        ASSERT_EQ(model->materials.size(), 1u);
        EXPECT_NEAR(model->materials[0].baseColorFactor.a, alpha, 1e-6f);
        EXPECT_EQ(model->materials[0].alphaMode, mode);
    }
}

TEST(ObjLoader, PolygonsAreTriangulatedAndPlacementIsApplied) {
    TempDir dir;
    const auto file = dir / "quad.obj";
    writeText(file, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    // Scale 2, then move 5 along x.
    const glm::mat4 placement(glm::vec4(2, 0, 0, 0), glm::vec4(0, 2, 0, 0), glm::vec4(0, 0, 2, 0),
                              glm::vec4(5, 0, 0, 1));
    Expected<Model> model = loadModel(file, {}, placement);
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->triangleCount(), 2u);
    const Bounds bounds = model->bounds();
    EXPECT_NEAR(bounds.min.x, 5.0f, 1e-6f);
    EXPECT_NEAR(bounds.max.x, 7.0f, 1e-6f);
    for (const glm::vec3& n : model->meshes[0].normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
    EXPECT_EQ(model->meshes[0].material, -1);  // no usemtl: the default material
}

TEST(ObjLoader, TheSandboxAppliesToTheMtlAndTextures) {
    TempDir dir;
    fs::create_directories(dir / "model");
    writeText(dir / "outside.mtl", "newmtl m\nKd 1 0 0\n");
    const auto escape = dir / "model" / "escape.obj";
    writeText(escape, "mtllib ../outside.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    testing::expectErrorMentions(testing::modelLoadError(escape), escape,
                                 {"../outside.mtl", "leaves the model's folder"});
    GltfLoadOptions allow;
    allow.allowExternalFiles = true;
    Expected<Model> allowed = loadModel(escape, allow);
    ASSERT_TRUE(allowed) << allowed.error().message;
    EXPECT_NEAR(allowed->materials.at(0).baseColorFactor.g, 0.0f, 1e-6f);

    writeBytes(dir / "outside.png", pngBytes(1, 1, {1, 2, 3, 255}));
    writeText(dir / "model" / "tex.mtl", "newmtl m\nmap_Kd ../outside.png\n");
    const auto texture = dir / "model" / "texture.obj";
    writeText(texture,
              "mtllib tex.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n");
    testing::expectErrorMentions(testing::modelLoadError(texture), texture,
                                 {"texture", "../outside.png", "leaves"});
    EXPECT_TRUE(loadModel(texture, allow));

    // Missing MTL and texture files: warnings, and the model loads.
    const auto missing = dir / "model" / "missing.obj";
    writeText(missing, "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    Expected<Model> model = loadModel(missing);
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_FALSE(model->warnings.empty());
    EXPECT_NE(model->warnings[0].find("nowhere.mtl"), std::string::npos) << model->warnings[0];
}

TEST(ObjLoader, BrokenFilesAndLimitsAreErrorsNamingTheFile) {
    TempDir dir;
    const auto file = dir / "model.obj";
    // Lines alone (no faces) are points: point_cloud_test.cpp.
    writeText(file, "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nf 1 2\n");
    EXPECT_EQ(loadModel(file).value().pointCount(), 3u);

    // In flypath's words, by line, not Assimp's.
    writeText(file, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    testing::expectErrorMentions(
        testing::modelLoadError(file), file,
        {"line 4: face corner \"9\" names vertex 9, but 3 vertices come before it"});
    writeText(file, "v 0 0 0\nv 1 0 0\n# a comment\nf 1 2 x/1\n");
    testing::expectErrorMentions(testing::modelLoadError(file), file,
                                 {"line 4: face corner \"x/1\" is not a vertex number"});
    writeText(file, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n");
    testing::expectErrorMentions(testing::modelLoadError(file), file, {"names vertex -4"});
    writeText(file, "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    EXPECT_EQ(loadModel(file).value().pointCount(), 3u);  // a point cloud
    writeText(file, "# nothing but a comment\n");
    testing::expectErrorMentions(testing::modelLoadError(file), file, {"no vertices and no faces"});

    writeText(file, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
    GltfLoadOptions options;
    options.maxTriangles = 1;
    testing::expectErrorMentions(testing::modelLoadError(file, options), file,
                                 {"maxTriangles (1)"});
    options = {};
    options.maxFileBytes = 10;
    testing::expectErrorMentions(testing::modelLoadError(file, options), file,
                                 {"maxFileBytes (10)"});

    testing::expectErrorMentions(testing::modelLoadError(dir / "absent.obj"), dir / "absent.obj",
                                 {"not found"});
}

TEST(PlyLoader, AsciiAndBinaryLoadWithVertexColours) {
    TempDir dir;
    const TestMesh mesh = gridMesh(5);
    writeText(dir / "ascii.ply", plyAscii(mesh));
    writeBytes(dir / "binary.ply", plyBinary(mesh));
    writeBytes(dir / "wide.ply", plyBinary(mesh, "int"));
    for (const char* name : {"ascii.ply", "binary.ply", "wide.ply"}) {
        SCOPED_TRACE(name);
        Expected<Model> model = loadModel(dir / name);
        ASSERT_TRUE(model) << model.error().message;
        EXPECT_TRUE(model->warnings.empty());
        EXPECT_EQ(trianglesOf(*model, mesh, 1e-5f), trianglesOf(mesh));
        const TriangleMesh& loaded = model->meshes.at(0);
        ASSERT_EQ(loaded.colors.size(), loaded.positions.size());
        for (std::size_t v = 0; v < loaded.positions.size(); ++v) {
            const int o = vertexAt(mesh, loaded.positions[v], 1e-5f);
            ASSERT_GE(o, 0);
            // 8-bit PLY colours are sRGB: 255 -> 1, 0 -> 0, linear in between.
            const float red = mesh.colors[o].r / 255.0f;
            const float linear =
                red <= 0.04045f ? red / 12.92f : std::pow((red + 0.055f) / 1.055f, 2.4f);
            EXPECT_NEAR(loaded.colors[v].r, linear, 1e-5f);
            EXPECT_NEAR(loaded.colors[v].a, 1.0f, 1e-6f);
        }
    }
}

TEST(PlyLoader, CountsAreCheckedAgainstTheFileBeforeAssimpReadsIt) {
    TempDir dir;
    const TestMesh mesh = gridMesh(3);
    const auto file = dir / "model.ply";

    // A face list claiming 2^30 indices in a few bytes.
    std::vector<unsigned char> bytes = plyBinary(mesh, "int");
    const std::string text(bytes.begin(), bytes.end());
    const std::size_t body = text.find("end_header\n") + 11;
    const std::size_t firstFace = body + mesh.positions.size() * 16;
    const std::int32_t huge = 1 << 30;
    std::memcpy(&bytes[firstFace], &huge, 4);
    writeBytes(file, bytes);
    testing::expectErrorMentions(testing::modelLoadError(file), file,
                                 {"face row 0", "vertex_indices", "1073741824"});

    // More vertices declared than follow.
    std::string ascii = plyAscii(mesh);
    ascii.replace(ascii.find("element vertex 9"), 16, "element vertex 90000");
    writeText(file, ascii);
    testing::expectErrorMentions(testing::modelLoadError(file), file,
                                 {"element vertex", "ends early"});

    // Values Assimp would give up on half-way, and face indices past the vertices.
    ascii = plyAscii(mesh);
    const std::size_t asciiHeader = ascii.find("end_header\n");
    ASSERT_NE(asciiHeader, std::string::npos);
    ascii[asciiHeader + 11] = '\x17';
    writeText(file, ascii);
    testing::expectErrorMentions(testing::modelLoadError(file), file,
                                 {"element vertex row 0 property x", "not a number"});
    ascii = plyAscii(mesh);
    ascii.replace(ascii.find("\n3 0 1 4"), 8, "\n3 0 1 99");
    writeText(file, ascii);
    testing::expectErrorMentions(testing::modelLoadError(file), file,
                                 {"face row 0", "vertex 99", "9 vertices"});
    ascii = plyAscii(mesh);
    ascii.replace(ascii.find("\n3 0 1 4"), 8, "\n0");
    writeText(file, ascii);
    testing::expectErrorMentions(testing::modelLoadError(file), file,
                                 {"face row 0", "0 vertex indices", "at least 3"});
    bytes = plyBinary(mesh);
    const std::uint32_t past = 9;
    std::memcpy(&bytes[bytes.size() - 4], &past, 4);
    writeBytes(file, bytes);
    testing::expectErrorMentions(testing::modelLoadError(file), file,
                                 {"face row 7", "vertex 9", "9 vertices"});

    // The limits.
    writeText(file, plyAscii(mesh));
    GltfLoadOptions options;
    options.maxTriangles = 7;
    testing::expectErrorMentions(testing::modelLoadError(file, options), file,
                                 {"maxTriangles (7)"});

    // Points only, and not a PLY at all.
    writeText(file,
              "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
              "property float z\nend_header\n0 0 0\n");
    // One point: a point cloud without extent.
    testing::expectErrorMentions(testing::modelLoadError(file), file, {"zero extent"});
    writeText(file, "a cube\nfacet normal 0 0 1\n");
    testing::expectErrorMentions(testing::modelLoadError(file), file, {"not a PLY file"});
}

TEST(PlyLoader, HeaderLinesOutsideTheGrammarAreWarningsAsAssimpReadsThem) {
    TempDir dir;
    const TestMesh mesh = gridMesh(3);
    const auto file = dir / "blender247.ply";
    // What Blender 2.47 wrote on the third line (assimp's test model PLY/Wuson.ply).
    std::string text = plyAscii(mesh);
    const std::string created = "Created by Blender3D 247 - www.blender.org, source file: \n";
    text.insert(text.find("comment"), created);
    writeText(file, text);
    Expected<Model> model = loadModel(file);
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(trianglesOf(*model, mesh, 1e-5f), trianglesOf(mesh));
    ASSERT_EQ(model->warnings.size(), 1u);
    EXPECT_NE(model->warnings[0].find(file.string() + ": PLY header line 3: \"Created by"),
              std::string::npos)
        << model->warnings[0];
    EXPECT_NE(model->warnings[0].find("ignored"), std::string::npos) << model->warnings[0];
    // Truncated data after such a header stays an error.
    writeText(file, text.substr(0, text.size() - 20));
    testing::expectErrorMentions(testing::modelLoadError(file), file, {"PLY element face row"});
}

// For the file's vertices as the test wrote them: how far the farthest loaded vertex, put back
// where the loader took it from (Model::origin), lies from its nearest file vertex.
double farthestFromTheFile(const Model& model, const std::vector<glm::dvec3>& file) {
    double farthest = 0.0;
    for (const TriangleMesh& mesh : model.meshes) {
        for (const glm::vec3& p : mesh.positions) {
            double nearest = INFINITY;
            for (const glm::dvec3& q : file)
                nearest = std::min(nearest, glm::length(glm::dvec3(p) + model.origin - q));
            farthest = std::max(farthest, nearest);
        }
    }
    return farthest;
}

TEST(ModelLoader, RecentringKeepsGeoreferencedCoordinatesToTheMicrometre) {
    TempDir dir;
    const StatueMesh statue = statueMesh();
    const std::vector<glm::dvec3> file = filePositions(statue, kUtmOffset);
    writeStatuePly(dir / "double.ply", statue, file);
    writeStatueObj(dir / "text.obj", statue, file);
    writeStatueGltf(dir / "node.gltf", statue, kUtmOffset);
    std::string ascii = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(file.size()) +
                        "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                        std::to_string(statue.triangles.size()) +
                        "\nproperty list uchar int vertex_indices\nend_header\n";
    char line[128];
    for (const glm::dvec3& p : file) {
        std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
        ascii += line;
    }
    for (const glm::uvec3& t : statue.triangles) {
        std::snprintf(line, sizeof line, "3 %u %u %u\n", t.x, t.y, t.z);
        ascii += line;
    }
    writeText(dir / "text.ply", ascii);
    GltfLoadOptions options;
    options.recentre = true;
    for (const char* name : {"double.ply", "text.ply", "text.obj", "node.gltf"}) {
        SCOPED_TRACE(name);
        Expected<Model> model = loadModel(dir / name, options);
        ASSERT_TRUE(model) << model.error().message;
        EXPECT_TRUE(model->warnings.empty());
        // Float at 4e6 resolves 0.25 (0.03 at 5e5): the shape would be gone.
        EXPECT_LT(farthestFromTheFile(*model, file), 1e-6);
        // Taken off on a grid of 1 (twice the power of two above the statue's 0.38).
        for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(model->origin[k] - kUtmOffset[k]), 0.7);
        // Not asked to, the loader keeps the file's coordinates.
        Expected<Model> kept = loadModel(dir / name);
        ASSERT_TRUE(kept) << kept.error().message;
        EXPECT_EQ(kept->origin, glm::dvec3(0.0));
    }
}

TEST(ModelLoader, AFloatFileThatLostPrecisionLoadsWithAWarningThatSaysSo) {
    TempDir dir;
    // At 5e6 a float resolves 0.5: the statue, made 4 units tall, keeps only a few grid points.
    StatueMesh statue = statueMesh();
    for (glm::dvec3& p : statue.positions) p *= 10.0;
    writeStatuePly(dir / "far.ply", statue, filePositions(statue, glm::dvec3(5e6)), false);
    writeStatuePly(dir / "near.ply", statue, filePositions(statue, glm::dvec3(0.0)), false);
    Expected<Model> far = loadModel(dir / "far.ply");
    ASSERT_TRUE(far) << far.error().message;
    ASSERT_EQ(far->warnings.size(), 1u);
    const std::string& warning = far->warnings[0];
    EXPECT_EQ(warning.rfind((dir / "far.ply").string() + ": mesh 0", 0), 0u) << warning;
    for (const char* part : {"float32 coordinates have already lost precision", "5e+06", "0.5"})
        EXPECT_NE(warning.find(part), std::string::npos) << part << " not in " << warning;
    Expected<Model> near = loadModel(dir / "near.ply");
    ASSERT_TRUE(near) << near.error().message;
    EXPECT_TRUE(near->warnings.empty());
    // glTF float vertices far out warn too; under a node translation they do not.
    writeStatueGltf(dir / "far.gltf",
                    StatueMesh{filePositions(statue, glm::dvec3(5e6)), statue.triangles},
                    glm::dvec3(0.0));
    Expected<Model> farGltf = loadModel(dir / "far.gltf");
    ASSERT_TRUE(farGltf) << farGltf.error().message;
    ASSERT_EQ(farGltf->warnings.size(), 1u);
    EXPECT_NE(farGltf->warnings[0].find("lost precision"), std::string::npos);
    writeStatueGltf(dir / "node.gltf", statue, glm::dvec3(5e6));
    Expected<Model> node = loadModel(dir / "node.gltf");
    ASSERT_TRUE(node) << node.error().message;
    EXPECT_TRUE(node->warnings.empty());
}

TEST(ModelLoader, AModelOfZeroExtentIsAnError) {
    TempDir dir;
    const auto point = dir / "point.obj";
    writeText(point, "v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1 2 3\n");
    testing::expectErrorMentions(testing::modelLoadError(point), point,
                                 {"the model has zero extent"});
    // A node scale of 0 collapses any mesh to its node's origin.
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["nodes"][0]["scale"] = {0.0, 0.0, 0.0};
    const auto scaled = builder.writeGlb(dir / "scaled.glb");
    testing::expectErrorMentions(testing::modelLoadError(scaled), scaled,
                                 {"the model has zero extent", "scale of 0"});
}

TEST(ModelLoader, AModelTooSmallToRenderIsAnError) {
    TempDir dir;
    // Subnormal coordinates (a fuzzer's find: Embree's builder aborted on the seafloor around it).
    GltfBuilder builder = GltfBuilder::triangle();
    builder.document["nodes"][0]["scale"] = {1e-40, 1e-40, 1e-40};
    const auto tiny = builder.writeGlb(dir / "tiny.glb");
    testing::expectErrorMentions(testing::modelLoadError(tiny), tiny,
                                 {"units across, too small to render", "subject.scale"});
    // A micrometre in metres is far above the limit.
    builder.document["nodes"][0]["scale"] = {1e-6, 1e-6, 1e-6};
    EXPECT_TRUE(loadModel(builder.writeGlb(dir / "micro.glb")).ok());
}

TEST(ModelLoader, AModelOfZeroAreaTrianglesOnlyIsAnError) {
    TempDir dir;
    const auto file = dir / "model.obj";
    // One with a repeated corner and one with collinear corners.
    writeText(file, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n");
    testing::expectErrorMentions(testing::modelLoadError(file), file,
                                 {"all its 2 triangles have zero area", "nothing to render"});
    // One triangle of some area is enough; the others cover no pixel and stay.
    writeText(file, "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 2\nf 1 2 4\n");
    Expected<Model> model = loadModel(file);
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->triangleCount(), 3u);
}

TEST(ModelLoader, ANanVertexIsNamed) {
    TempDir dir;
    const auto file = dir / "model.obj";
    writeText(file, "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    testing::expectErrorMentions(testing::modelLoadError(file), file, {"vertex 1 is NaN"});
}

TEST(ModelLoader, GltfIsRecognisedByContentAndOtherFilesByExtension) {
    TempDir dir;
    // A .glb named .obj is still glTF.
    const auto glb = GltfBuilder::triangle().writeGlb(dir / "really-gltf.obj");
    Expected<Model> model = loadModel(glb);
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->triangleCount(), 1u);

    const auto unknown = dir / "model.xyzw";
    writeText(unknown, "a cube\n");
    testing::expectErrorMentions(testing::modelLoadError(unknown), unknown, {"glTF", "OBJ", "PLY"});
}

}  // namespace
}  // namespace flypath
