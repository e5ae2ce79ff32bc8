#pragma once
// An OBJ's vertex positions as its text holds them, in double: Assimp reads them as float, which
// at georeferenced coordinates (UTM metres, 5e5 and more) keeps only centimetres, so the loader
// shifts them near the origin in the text first (assimp_loader.cpp). Private to the assets module.
#include <glm/glm.hpp>
#include <vector>

namespace flypath::obj {

struct PositionBounds {
    glm::dvec3 min{INFINITY};
    glm::dvec3 max{-INFINITY};
};

// The bounds of the x, y, z of every "v" line (what does not parse is left to Assimp to report).
PositionBounds positionBounds(const std::vector<unsigned char>& bytes);

// The file with `shift` taken off every "v" line's x, y and z in double, written back with
// round-trip digits; everything else is copied as it is.
std::vector<unsigned char> shiftPositions(const std::vector<unsigned char>& bytes,
                                          const glm::dvec3& shift);

}  // namespace flypath::obj
