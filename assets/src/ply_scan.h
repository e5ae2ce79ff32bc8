#pragma once
// A PLY file's header and body, walked before Assimp reads it: Assimp allocates what the header
// declares (an element's count) and what each row declares (a list's length) before it reads
// the values, so every count is checked here against the bytes that really follow and against
// the loader's limits. Private to the assets module.
#include <cstddef>
#include <cstdint>
#include <string>

#include "flypath/assets/gltf_loader.h"
#include "flypath/core/expected.h"

namespace flypath::ply {

struct Summary {
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    std::uint64_t triangles = 0;  // what the faces triangulate to (an n-gon gives n - 2)
    bool hasColors = false;
    bool binary = false;
};

Expected<Summary> scan(const unsigned char* data, std::size_t size, const std::string& fileLabel,
                       const GltfLoadOptions& options);

}  // namespace flypath::ply
