#pragma once
// The bounds of an OBJ's vertex positions as its text holds them, in double: float at
// georeferenced coordinates (UTM metres, 5e5 and more) keeps only centimetres, so the reader
// (obj_reader.h) takes the centre off first. Private to the assets module.
#include <glm/glm.hpp>
#include <vector>

namespace flypath::obj {

struct PositionBounds {
    glm::dvec3 min{INFINITY};
    glm::dvec3 max{-INFINITY};
};

// The bounds of the x, y, z of every "v" line (what does not parse is left to Assimp to report).
PositionBounds positionBounds(const std::vector<unsigned char>& bytes);

}  // namespace flypath::obj
