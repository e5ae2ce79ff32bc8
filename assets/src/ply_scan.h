#pragma once
// A PLY file's header and body, walked before Assimp reads it: Assimp allocates what the header
// declares (an element's count) and what each row declares (a list's length) before it reads
// the values, so every count is checked here against the bytes that really follow and against
// the loader's limits. Private to the assets module.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "flypath/assets/gltf_loader.h"
#include "flypath/core/expected.h"
#include "point_cloud.h"

namespace flypath::ply {

struct Summary {
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    std::uint64_t triangles = 0;  // what the faces triangulate to (an n-gon gives n - 2)
    bool hasColors = false;
    bool binary = false;
    // The bounds of the vertex coordinates the file holds finer than float (text, or binary
    // double), which Assimp would round to float; per axis, empty (min > max) for float ones.
    glm::dvec3 preciseMin{INFINITY};
    glm::dvec3 preciseMax{-INFINITY};
    // Header lines outside the PLY grammar (Blender 2.47 writes "Created by ..."), which Assimp
    // and MeshLab skip: "PLY header line 3: ... ignored".
    std::vector<std::string> warnings;
};

Expected<Summary> scan(const unsigned char* data, std::size_t size, const std::string& fileLabel,
                       const GltfLoadOptions& options);

// The file (which scan accepted) with `shift` taken off, in double, the vertex coordinates it
// holds finer than float: positions near the origin that Assimp's float keeps. Text is written
// back with round-trip digits, doubles in place.
std::vector<unsigned char> shiftPositions(const unsigned char* data, std::size_t size,
                                          const glm::dvec3& shift);

// The vertices of a PLY without faces, a point cloud: x, y, z in double, nx, ny, nz when the file
// has them, and red, green, blue (and alpha) as 0..1 for floats or over their integer type's
// largest value. The file is scanned (and refused) as by scan, the limit being maxPoints.
Expected<points::Cloud> readVertices(const unsigned char* data, std::size_t size,
                                     const std::string& fileLabel, const GltfLoadOptions& options);

}  // namespace flypath::ply
