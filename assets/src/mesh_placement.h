#pragma once
// One mesh's triangles in its own coordinates, placed in the world as the renderer needs them:
// positions transformed (and bounded), normals transformed or computed, winding kept for
// mirroring transforms. Shared by the glTF and the OBJ/PLY loaders. Private to the assets module.
#include <cmath>
#include <glm/glm.hpp>
#include <optional>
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

// The bounds of placed positions, in double, for the re-centring (ModelLoadOptions::recentre).
class PlacedBounds {
public:
    void add(const std::vector<glm::vec3>& positions, const glm::dmat4& worldFromMesh);
    void add(const glm::dvec3& p);
    bool empty() const { return !(min_.x <= max_.x); }
    // Their centre on a grid as coarse as they are large (gridCentre).
    glm::dvec3 centre() const;

private:
    glm::dvec3 min_{INFINITY};
    glm::dvec3 max_{-INFINITY};
};

// The centre of the box [min, max] rounded to a multiple of twice the power of two above its
// largest side: zero for a model within its own size of the origin (its coordinates are kept bit
// for bit), and within its size of a model far away (where float resolves it as finely).
glm::dvec3 gridCentre(const glm::dvec3& min, const glm::dvec3& max);

// When the float32 positions of one mesh, as the file stores them, have already lost precision
// (its triangles' median edge is under 4 float steps at its largest coordinate), what to tell
// the user: "its float32 coordinates have lost precision: ...". Nothing when they have not.
std::optional<std::string> lostPrecision(const std::vector<glm::vec3>& positions,
                                         const std::vector<glm::uvec3>& triangles);

}  // namespace flypath::mesh
