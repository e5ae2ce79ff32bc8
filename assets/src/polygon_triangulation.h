#pragma once
// A polygon face (OBJ, PLY) as triangles: a triangle as it is, a quad split at its concave
// corner if it has one (as Assimp splits it), and larger polygons by ear clipping in their best-
// fitting plane, so that concave outlines keep their shape (up to 256 corners; larger ones are
// fanned). Private to the assets module.
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace flypath::polygon {

// Appends to `out` the triangles of the polygon whose corners are `corners` (`n` of them, in
// order) as indices 0..n-1 into those corners.
void triangulate(const glm::vec3* corners, std::size_t n, std::vector<glm::uvec3>& out);

}  // namespace flypath::polygon
