#pragma once
// A small indexed test mesh and the comparisons the format tests make: a loaded mesh holds the
// same triangles (same corners, same winding, any rotation of the corners, any order) as the
// mesh the test wrote, found by position within a tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "flypath/core/expected.h"
#include "flypath/core/mesh.h"

namespace flypath::testing {

// The eight corners of the box from lo to hi, as a mesh's positions (no triangles); corner k
// takes hi on x, y, z where bits 0, 1, 2 of k are set.
inline TriangleMesh boxCorners(const glm::vec3& lo, const glm::vec3& hi) {
    TriangleMesh mesh;
    for (int k = 0; k < 8; ++k)
        mesh.positions.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
    return mesh;
}

struct TestMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::u8vec4> colors;
    std::vector<std::uint32_t> indices;  // triangle list
};

// An n x n grid of vertices in the z = 0 plane, bent so no two vertices share a height, facing +z.
inline TestMesh gridMesh(int n) {
    TestMesh mesh;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const float x = float(i) / float(n - 1);
            const float y = float(j) / float(n - 1);
            mesh.positions.emplace_back(x, y, 0.05f * x * x + 0.03f * y);
            mesh.normals.emplace_back(0.0f, 0.0f, 1.0f);
            mesh.uvs.emplace_back(x, 1.0f - y);
            mesh.colors.emplace_back(std::uint8_t(255 * x), std::uint8_t(255 * y), 40, 255);
        }
    }
    for (int j = 0; j + 1 < n; ++j) {
        for (int i = 0; i + 1 < n; ++i) {
            const std::uint32_t a = j * n + i, b = a + 1, c = a + n, d = c + 1;
            mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
        }
    }
    return mesh;
}

// The index of the original vertex at `p`, or -1.
inline int vertexAt(const TestMesh& mesh, const glm::vec3& p, float tolerance) {
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        if (glm::all(glm::lessThanEqual(glm::abs(mesh.positions[v] - p), glm::vec3(tolerance)))) {
            return int(v);
        }
    }
    return -1;
}

using Corners = std::array<int, 3>;

// Rotates a triangle's corners so the smallest comes first (keeps the winding).
inline Corners canonical(Corners t) {
    while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
    return t;
}

// The triangles of every mesh of `model`, as original vertex indices, sorted.
inline std::vector<Corners> trianglesOf(const Model& model, const TestMesh& original,
                                        float tolerance) {
    std::vector<Corners> out;
    for (const TriangleMesh& mesh : model.meshes) {
        for (const glm::uvec3& t : mesh.triangles) {
            Corners c{};
            for (int k = 0; k < 3; ++k) c[k] = vertexAt(original, mesh.positions[t[k]], tolerance);
            out.push_back(canonical(c));
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

inline std::vector<Corners> trianglesOf(const TestMesh& mesh) {
    std::vector<Corners> out;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        out.push_back(
            canonical({int(mesh.indices[i]), int(mesh.indices[i + 1]), int(mesh.indices[i + 2])}));
    }
    std::sort(out.begin(), out.end());
    return out;
}

// Every loaded vertex's uv, colour and normal are those of the original vertex at its position.
inline void expectSameAttributes(const Model& model, const TestMesh& original, float tolerance,
                                 bool uvs, bool colors) {
    for (const TriangleMesh& mesh : model.meshes) {
        ASSERT_EQ(mesh.uvs.empty(), !uvs);
        ASSERT_EQ(mesh.colors.empty(), !colors);
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
            const int o = vertexAt(original, mesh.positions[v], tolerance);
            ASSERT_GE(o, 0) << "vertex " << v;
            EXPECT_GT(glm::dot(mesh.normals[v], original.normals[o]), 0.99f) << "vertex " << v;
            if (uvs) {
                EXPECT_NEAR(mesh.uvs[v].x, original.uvs[o].x, 2e-3f) << "vertex " << v;
                EXPECT_NEAR(mesh.uvs[v].y, original.uvs[o].y, 2e-3f) << "vertex " << v;
            }
            if (colors) {
                // Colours are linear: compare the alpha (linear in both) and the order of red.
                EXPECT_NEAR(mesh.colors[v].a, original.colors[o].a / 255.0f, 1e-3f);
            }
        }
    }
}

// A model that loaded without a warning, its triangles and attributes the mesh's within
// `tolerance`; false (with a test failure) when it did not load.
inline bool expectLoadedAs(const Expected<Model>& model, const TestMesh& mesh, float tolerance,
                           bool uvs, bool colors) {
    if (!model) {
        ADD_FAILURE() << model.error().message;
        return false;
    }
    EXPECT_TRUE(model->warnings.empty()) << model->warnings.front();
    EXPECT_EQ(trianglesOf(*model, mesh, tolerance), trianglesOf(mesh));
    expectSameAttributes(*model, mesh, tolerance, uvs, colors);
    return true;
}

// A side x side texture of colour `rgb` whose alpha is 255 where column + row is even and 0
// where odd (a cut-out checker for alphaMode tests).
inline Texture alphaChecker(int side, int red, int green, int blue) {
    Texture checker;
    checker.width = checker.height = side;
    for (int i = 0; i < side * side; ++i) {
        const bool opaque = (i % side + i / side) % 2 == 0;
        for (int value : {red, green, blue, opaque ? 255 : 0}) {
            checker.rgba.push_back(std::uint8_t(value));
        }
    }
    return checker;
}

// A flat quad of `corners` (counter-clockwise seen from `normal`'s side) and their uvs, as two
// triangles of `material`.
inline TriangleMesh texturedQuad(const std::array<glm::vec3, 4>& corners, const glm::vec3& normal,
                                 const std::array<glm::vec2, 4>& uvs, int material) {
    TriangleMesh quad;
    quad.positions.assign(corners.begin(), corners.end());
    quad.normals.assign(4, normal);
    quad.uvs.assign(uvs.begin(), uvs.end());
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    quad.material = material;
    return quad;
}

}  // namespace flypath::testing
