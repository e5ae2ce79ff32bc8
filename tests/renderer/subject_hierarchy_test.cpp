#include "subject_hierarchy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/constants.hpp>

#include "support/test_meshes.h"

namespace flypath {
namespace {

// A closed box mesh from lo to hi.
TriangleMesh boxMesh(const glm::vec3& lo, const glm::vec3& hi) {
    TriangleMesh mesh = testing::boxCorners(lo, hi);
    mesh.normals.assign(8, glm::vec3(0, 1, 0));
    const unsigned faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                                  {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
    for (const auto& f : faces) {
        mesh.triangles.push_back({f[0], f[1], f[2]});
        mesh.triangles.push_back({f[0], f[2], f[3]});
    }
    return mesh;
}

CameraPose looking(const glm::dvec3& position, const glm::dvec3& direction) {
    CameraPose pose;
    pose.position = position;
    pose.direction = direction;
    pose.fovDeg = 50.0;
    return pose;
}

// A 200 x 2 x 2 bar along x, seen from the side: far wider than the frame. (The hierarchy
// holds its boxes in single precision: a thousandth of a pixel.)
TEST(SubjectHierarchy, BetweenTheSidesAHullLongerThanTheFrameMeetsTheTopAndBottomItShows) {
    const SubjectHierarchy tree({boxMesh({-100, 0, -1}, {100, 2, 1})});
    const CameraPose pose = looking({0, 1, 10}, {0, 0, -1});
    const ScreenRect whole = tree.screenRect(pose, 320, 180);
    ASSERT_TRUE(whole.bounded);
    EXPECT_GT(whole.x1 - whole.x0, 320.0);
    const ScreenRect between = tree.screenRectBetweenSides(pose, 320, 180);
    ASSERT_TRUE(between.bounded);
    // The near face (9 away) spans the frame's width; its top and bottom edges (1 above and
    // below the eye) are fy / 9 from the middle row.
    const double fy = 90.0 / std::tan(glm::radians(25.0));
    EXPECT_NEAR(between.x0, 0.0, 1e-3);
    EXPECT_NEAR(between.x1, 320.0, 1e-3);
    EXPECT_NEAR(between.y0, 90.0 - fy / 9.0, 1e-3);
    EXPECT_NEAR(between.y1, 90.0 + fy / 9.0, 1e-3);
}

// Looking along the bar, 2 to 4 to its side: it reaches behind the camera (unbounded), and the
// part in view starts where it enters the frame's left edge, 2 / tan(half width) away.
TEST(SubjectHierarchy, BetweenTheSidesIsBoundedWhereTheWholeReachesBehindTheCamera) {
    const SubjectHierarchy tree({boxMesh({-100, 0, -1}, {100, 2, 1})});
    const CameraPose pose = looking({0, 1, 3}, {1, 0, 0});
    EXPECT_FALSE(tree.screenRect(pose, 320, 180).bounded);
    const ScreenRect between = tree.screenRectBetweenSides(pose, 320, 180);
    ASSERT_TRUE(between.bounded);
    // At the left edge x / depth = tan(half width), so 1 above the eye at depth 2 / that
    // projects fy tan(half width) / 2 = 90 x (16 / 9) / 2 = 80 rows above the middle.
    EXPECT_NEAR(between.x0, 0.0, 1e-3);
    EXPECT_NEAR(between.y0, 10.0, 1e-3);
    EXPECT_NEAR(between.y1, 170.0, 1e-3);
    EXPECT_LT(between.x1, 160.0);  // all of it left of the middle
    // Nothing between the sides: empty.
    const ScreenRect away = tree.screenRectBetweenSides(looking({0, 1, 3}, {0, 0, 1}), 320, 180);
    EXPECT_TRUE(away.bounded);
    EXPECT_TRUE(away.empty());
}

// A model whose triangles are all left out (here by a filter that keeps none; in fuzz_gltf_text
// a glTF whose positions have no buffer view) has no boxes: an empty hierarchy, where building
// its tree recursed without end.
TEST(SubjectHierarchy, NoTriangleKeptIsAnEmptyHierarchy) {
    const SubjectHierarchy none(
        {boxMesh({0, 0, 0}, {1, 1, 1})},
        [](const glm::vec3&, const glm::vec3&, const glm::vec3&) { return false; });
    EXPECT_TRUE(none.empty());
    EXPECT_EQ(none.leafCount(), 0u);
}

}  // namespace
}  // namespace flypath
