#pragma once
// One mesh's triangles in its own coordinates, placed in the world as the renderer needs them:
// positions transformed (and bounded), normals transformed or computed, winding kept for
// mirroring transforms. Shared by the glTF and the OBJ/PLY loaders. Private to the assets module.
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "flypath/core/expected.h"
#include "flypath/core/mesh.h"

namespace flypath::mesh {

struct Geometry {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // empty when the file has none
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec4> colors;
    std::vector<glm::uvec3> triangles;
    int material = -1;
};

// The geometry in world space. A position past +-1e10 is an error: "FILE: <mover> to a position
// beyond +-1e10 ...", with `mover` naming what moved it ("node 3 moves mesh 0 primitive 1").
// The first copies the geometry; the second takes its arrays and works in them in place.
Expected<TriangleMesh> place(const Geometry& geometry, const glm::dmat4& worldFromMesh,
                             const std::string& fileLabel, const std::string& mover);
Expected<TriangleMesh> place(Geometry&& geometry, const glm::dmat4& worldFromMesh,
                             const std::string& fileLabel, const std::string& mover);

}  // namespace flypath::mesh
