// Polygons as triangles (assets/src/polygon_triangulation.h): every triangle inside the outline
// and their areas adding up to its area, for convex, concave and keyhole outlines.
#include "polygon_triangulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace flypath {
namespace {

double signedArea(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    return 0.5 * (double(b.x - a.x) * (c.y - a.y) - double(b.y - a.y) * (c.x - a.x));
}

// The triangles of `outline` (in the z = 0 plane, counter-clockwise): n - 2 of them, each
// counter-clockwise, their areas summing to the outline's.
void expectTiles(const std::vector<glm::vec3>& outline, double area) {
    std::vector<glm::uvec3> triangles;
    polygon::triangulate(outline.data(), outline.size(), triangles);
    ASSERT_EQ(triangles.size(), outline.size() - 2);
    double sum = 0.0;
    for (const glm::uvec3& t : triangles) {
        const double a = signedArea(outline[t.x], outline[t.y], outline[t.z]);
        EXPECT_GE(a, 0.0) << t.x << " " << t.y << " " << t.z;
        sum += a;
    }
    EXPECT_NEAR(sum, area, 1e-6);
}

TEST(PolygonTriangulation, ConvexAndConcaveQuads) {
    expectTiles({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}}, 2.0);
    // A dart: its corner 2 is concave, so the split must start there (a fan from 0 would put
    // a triangle outside).
    expectTiles({{0, 0, 0}, {2, 1, 0}, {0.5f, 1, 0}, {0, 2, 0}}, 1.25);
}

TEST(PolygonTriangulation, AConcaveOutlineKeepsItsShape) {
    // An L of area 3: from corner 0 a fan's triangle (0, 3, 4) would cross the notch.
    expectTiles({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}}, 3.0);
}

TEST(PolygonTriangulation, AKeyholeKeepsItsHole) {
    // A 4 x 4 square with a 2 x 2 hole, joined by a bridge from (0, 0) to (1, 1) walked both
    // ways: area 12.
    expectTiles({{0, 0, 0},
                 {4, 0, 0},
                 {4, 4, 0},
                 {0, 4, 0},
                 {0, 0, 0},
                 {1, 1, 0},
                 {1, 3, 0},
                 {3, 3, 0},
                 {3, 1, 0},
                 {1, 1, 0}},
                12.0);
}

TEST(PolygonTriangulation, LargePolygonsAreFanned) {
    std::vector<glm::vec3> circle;
    for (int i = 0; i < 1000; ++i) {
        const double angle = 6.283185307179586 * i / 1000;
        circle.push_back({float(std::cos(angle)), float(std::sin(angle)), 0.0f});
    }
    std::vector<glm::uvec3> triangles;
    polygon::triangulate(circle.data(), circle.size(), triangles);
    ASSERT_EQ(triangles.size(), 998u);
    for (std::size_t k = 0; k < triangles.size(); ++k) EXPECT_EQ(triangles[k].x, 0u);
}

}  // namespace
}  // namespace flypath
