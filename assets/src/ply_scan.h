#pragma once
// A PLY file's header and body: scanned first, every count checked against the bytes that
// really follow and against the loader's limits, then read. Private to the assets module.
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
    // double), which are shifted before they become float; per axis, empty (min > max) for
    // float ones.
    glm::dvec3 preciseMin{INFINITY};
    glm::dvec3 preciseMax{-INFINITY};
    // Header lines outside the PLY grammar (Blender 2.47 writes "Created by ..."), which Assimp
    // and MeshLab skip: "PLY header line 3: ... ignored".
    std::vector<std::string> warnings;
};

Expected<Summary> scan(const unsigned char* data, std::size_t size, const std::string& fileLabel,
                       const GltfLoadOptions& options);

// A PLY's vertices and faces as flypath reads them itself, without Assimp: positions less
// `shift` (taken off in double), normals, colours (integer channels scaled to [0, 1]), texture
// coordinates (v flipped, as Assimp gives them) and every face as triangles
// (polygon_triangulation.h).
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // empty unless the vertices have nx, ny and nz
    std::vector<glm::vec4> colors;   // empty unless they have red, green and blue
    std::vector<glm::vec2> uvs;      // empty unless they have u and v (or s and t)
    std::vector<glm::uvec3> triangles;
};

// The file scan accepted (`summary` is what it returned), read whole.
Expected<Mesh> read(const unsigned char* data, std::size_t size, const std::string& fileLabel,
                    const GltfLoadOptions& options, const Summary& summary,
                    const glm::dvec3& shift);

// The shift of the coordinates a file holds finer than float (text, doubles): the centre of their
// bounds on a coarse grid (mesh::gridCentre); a float axis keeps its coordinates (shift 0).
glm::dvec3 shiftOf(const Summary& summary);

// The vertices of a PLY without faces (which scan accepted, `summary` what it returned), a point
// cloud: x, y, z in double, nx, ny, nz when the file has them, and red, green, blue (and alpha) as
// 0..1 for floats or over their integer type's largest value. The summary's warnings are the
// caller's to pass on.
Expected<points::Cloud> readVertices(const unsigned char* data, std::size_t size,
                                     const std::string& fileLabel, const GltfLoadOptions& options,
                                     const Summary& summary);

}  // namespace flypath::ply
