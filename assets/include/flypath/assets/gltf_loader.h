#pragma once
// glTF 2.0 loading (.gltf and .glb) with validation before use, as the Khronos validator
// would: every error is reported as "FILE: what is wrong (which element)".
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>

#include "flypath/core/expected.h"
#include "flypath/core/mesh.h"

namespace flypath {

struct GltfLoadOptions {
    // Buffer and image URIs may not leave the model's folder unless this is set.
    bool allowExternalFiles = false;
    std::uint64_t maxFileBytes = 1ull << 30;  // 1 GiB
    std::uint64_t maxTriangles = 100'000'000;
    // Of a point cloud (docs/own_model.md "Point clouds").
    std::uint64_t maxPoints = 20'000'000;
    int maxTextureDimension = 16384;
    // All of a model's textures with their mip levels (4 bytes a texel and a third more).
    std::uint64_t maxTextureBytes = 4ull << 30;  // 4 GiB
    std::uint64_t maxNodes = 100'000;
    int maxNodeDepth = 256;
    // The importers flypath does not own (Assimp, for OBJ and PLY) run in a child process, so
    // that a crash, a hang or a runaway allocation in one is an error naming the file, not the
    // end of the program. The child may use importSeconds of CPU time (and four times that of
    // wall-clock time) and importMemoryBytes of memory (0: the machine's physical memory).
    bool isolateImporters = true;
    double importSeconds = 600.0;
    std::uint64_t importMemoryBytes = 0;
    // Take the model's centre (in double, on a grid as coarse as the model is large) off every
    // placed position before it becomes float, keeping it in Model::origin: a georeferenced
    // model then keeps its shape, and one already near the origin keeps its coordinates.
    bool recentre = false;
};

// Loads every mesh of the default scene (or of all root nodes when there is none), applies the
// node transforms and `placement` (the scene file's subject placement), and returns world-space
// triangles.
Expected<Model> loadGltf(const std::filesystem::path& file, const GltfLoadOptions& options = {},
                         const glm::mat4& placement = glm::mat4(1.0f));

}  // namespace flypath
