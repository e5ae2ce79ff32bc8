#pragma once
// What Assimp reads from an OBJ, PLY, STL, FBX, COLLADA, 3DS or OFF file, copied out of its aiScene
// into plain arrays: the only part of loading that runs Assimp's code, so that it can run in a
// child process (isolated_import.h) and hand its result back as bytes (encode/decode below).
// Turning it into a Model (placement, textures, limits) is assimp_loader.cpp's, in the calling
// process. Private to the assets module.
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "file_sandbox.h"
#include "flypath/assets/model_loader.h"

namespace flypath::assimp {

struct ImportedMesh {
    std::string name;
    bool hasTriangles = false;   // Assimp's aiPrimitiveType_TRIANGLE; else points or lines only
    std::uint32_t material = 0;  // index into ImportedScene::materials (Assimp's)
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;     // empty when absent
    std::vector<glm::vec2> uvs;         // the first texture coordinates, empty when absent
    std::vector<glm::vec4> colors;      // the first vertex colours as stored, empty when absent
    std::vector<glm::uvec3> triangles;  // the faces of three corners (points and lines dropped)
};

struct ImportedMaterial {
    std::string name;
    std::optional<glm::vec4> diffuse;
    std::optional<float> opacity;
    std::optional<std::string> diffuseTexture;  // as the material names it
};

struct ImportedNode {
    int parent = -1;                    // an earlier node's index, -1 for the root
    std::array<float, 16> transform{};  // aiMatrix4x4, row-major
    std::vector<std::uint32_t> meshes;  // indices into ImportedScene::meshes
};

// A file Assimp asked for besides the model (a material library), and what came of it.
struct OpenedFile {
    std::string name;     // as Assimp named it
    std::string refusal;  // why it was not read; empty when it was
};

struct ImportedScene {
    bool loaded = false;        // false: Assimp refused the file, for `importerError`
    std::string importerError;  // Assimp's message, on one line
    std::vector<ImportedMesh> meshes;
    std::vector<ImportedMaterial> materials;
    std::vector<ImportedNode> nodes;  // parents before children, in Assimp's order
    std::vector<OpenedFile> opened;   // in the order Assimp asked
    // The images embedded in the file (FBX, COLLADA), which materials name "*N": the encoded
    // file (PNG, JPEG, ...) as stored, empty for the ones Assimp holds as raw texels.
    std::vector<std::vector<unsigned char>> embedded;
};

// Runs Assimp on `bytes` (the model file, read by the caller), named `name` (the file's stem
// with the format's extension, which picks Assimp's importer).
// The files it asks for go through `sandbox`, each at most `maxFileBytes`. Throws
// std::bad_alloc when memory runs out.
ImportedScene importScene(const std::vector<unsigned char>& bytes, const std::string& name,
                          const files::Sandbox& sandbox, std::uint64_t maxFileBytes);

// Materials that stand for none, which the loader leaves out: Assimp's for faces without a
// material (which obj_reader.h gives them too).
bool isStandInMaterial(const std::string& name);

// The scene as bytes and back; decode returns nothing for bytes encode did not write whole.
std::vector<unsigned char> encode(const ImportedScene& scene);
std::optional<ImportedScene> decode(const std::vector<unsigned char>& bytes);

}  // namespace flypath::assimp
